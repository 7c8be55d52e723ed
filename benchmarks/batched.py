"""Prototype of a batched numpy fast path for sweeps (not part of the package).

The per-pose pipeline (``spm_vib.sweep.sweep_poses``) spends its time in Python overhead
around many tiny numpy calls (a 3-vector ``np.cross`` costs ~15 us; one Pinocchio
``computeJointJacobians`` of the Tricept ~1 us). Here every pose of a sweep goes through the
same steps together:

1. assembly: full Newton steps on the closure equations of all poses at once, from the home
   configuration; per pose only Pinocchio's ``computeJointJacobians`` /
   ``updateFramePlacements`` and a few reads of ``data``; frame Jacobians from ``data.J``;
   one batched ``np.linalg.solve`` per iteration;
2. kinematics, ``M``, gravity, the wrenches, ``J`` (paper rows), ``K``, ``C`` as stacked arrays;
3. modes by a batched Cholesky reduction of ``K u = w^2 M u``; the VRI (Eq. 51-52).

Every check of the reference path is kept as a flag (Newton not converged, closure rank,
joint limits, chain rank, ``J`` rank, ``K`` not positive definite): a flagged pose is
recomputed by the reference path, which raises the proper error, so results and reasons are
those of ``sweep_poses``. Supported: the overall model; point and weld closures; independent
coordinates ``x y z tool_x tool_y tool_z`` or a 6-DOF robot; wrench directions
``along_joint``, ``normal_to`` and ``from``/``to``. Anything else raises ``NotImplementedError``.

    python benchmarks/batched.py        # checks against sweep_poses, then times both
"""

from __future__ import annotations

import os

if __name__ == "__main__":  # single core, before numpy (and its BLAS) is imported; not on import
    for _variable in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS"):
        os.environ[_variable] = "1"

import statistics  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import pinocchio as pin  # noqa: E402

import spm_vib  # noqa: E402
from spm_vib.assembly import check_target  # noqa: E402
from spm_vib.dynamics import GRAVITY  # noqa: E402
from spm_vib.errors import SpmVibError  # noqa: E402
from spm_vib.pose import COORDINATE_NAMES, Pose, pose_coordinates  # noqa: E402
from spm_vib.sweep import SweepResult, sweep_poses  # noqa: E402

_NEWTON_TOLERANCE = 1e-13
_MAX_ITERATIONS = 12
_RANK_RATIO = 1e-9


def _skew(r: np.ndarray) -> np.ndarray:
    """Stacked skew matrices of (..., 3) vectors."""
    S = np.zeros(r.shape[:-1] + (3, 3))
    S[..., 0, 1], S[..., 0, 2], S[..., 1, 2] = -r[..., 2], r[..., 1], -r[..., 0]
    S[..., 1, 0], S[..., 2, 0], S[..., 2, 1] = r[..., 2], -r[..., 1], r[..., 0]
    return S


def _log3(R: np.ndarray) -> np.ndarray:
    """Stacked SO(3) logarithms (rotation vectors) of (B, 3, 3) matrices, away from pi."""
    cos = np.clip((np.trace(R, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0)
    angle = np.arccos(cos)
    axis = np.stack([R[:, 2, 1] - R[:, 1, 2], R[:, 0, 2] - R[:, 2, 0], R[:, 1, 0] - R[:, 0, 1]], axis=1)
    sin = np.sin(angle)
    small = angle < 1e-6
    factor = np.where(small, 0.5 + angle**2 / 12.0, angle / (2.0 * np.where(small, 1.0, sin)))
    return factor[:, None] * axis


def _smallest_ratio(A: np.ndarray) -> np.ndarray:
    s = np.linalg.svd(A, compute_uv=False)
    return s[:, -1] / s[:, 0]


class BatchedPipeline:
    """Index tables of one mechanism for the batched pipeline."""

    def __init__(self, mechanism) -> None:
        self.mech = mechanism
        model = mechanism.model
        self.model, self.data = model, model.createData()
        spec = mechanism.spec
        self.six_dof = spec.independent_coordinates is None
        self.coordinates = () if self.six_dof else tuple(spec.independent_coordinates)
        unsupported = [c for c in self.coordinates if c not in ("x", "y", "z", "tool_x", "tool_y", "tool_z")]
        if unsupported:
            raise NotImplementedError(f"batched prototype: coordinates {unsupported}")
        for wrench in mechanism.wrenches:
            d = wrench.spec.direction
            known = d.along_joint or getattr(d, "normal_to", None) or (d.from_frame and d.to_frame)
            if not known or wrench.spec.type not in ("force", "torque"):
                raise NotImplementedError(f"batched prototype: wrench {wrench.name!r}")
        # frames whose placement is read: closures, platform, tool, wrench geometry
        frames = {mechanism.platform_frame_id, mechanism.tool_frame_id}
        for chain in mechanism.chains:
            frames |= {chain.chain_frame_id, chain.platform_frame_id}
        for w in mechanism.wrenches:
            frames |= {f for f in (w.from_frame_id, w.to_frame_id, w.point_frame_id) if f is not None}
        self.frames = sorted(frames)
        self.slot = {f: i for i, f in enumerate(self.frames)}
        # the frames the closure equations need, in the same slots (the others read as 0)
        needed = {mechanism.platform_frame_id, mechanism.tool_frame_id} | {f for c in mechanism.chains for f in (c.chain_frame_id, c.platform_frame_id)}
        self.equation_slots = np.array([self.slot[f] for f in self.frames if f in needed])
        self.equation_frames = [f for f in self.frames if f in needed]
        self.support = {}
        for f in self.frames:
            joint = model.frames[f].parentJoint
            mask = np.zeros(model.nv, dtype=bool)
            for j in list(model.supports[joint])[1:]:
                mask[model.idx_vs[j] : model.idx_vs[j] + model.nvs[j]] = True
            self.support[f] = mask
        chain_columns = [i for c in mechanism.chains for i in c.v_indices]
        start = model.idx_vs[mechanism.platform_joint_id]
        self.columns = np.array(chain_columns if self.six_dof else list(range(start, start + 6)) + chain_columns)
        self.platform_q = model.idx_qs[mechanism.platform_joint_id]
        # massive bodies: platform joint first, then chain links in the reference order
        self.platform_joint = mechanism.platform_joint_id
        self.links = [(c.index, k, j) for c in mechanism.chains for k, j in enumerate(c.joint_ids) if model.inertias[j].mass > 0.0]
        self.body_joints = [self.platform_joint] + [j for _, _, j in self.links]
        self.mass = np.array([model.inertias[j].mass for j in self.body_joints])
        self.lever = np.array([model.inertias[j].lever for j in self.body_joints])
        self.inertia = np.array([model.inertias[j].inertia for j in self.body_joints])
        self.q_limits = [(i, model.lowerPositionLimit[i], model.upperPositionLimit[i]) for c in mechanism.chains for i in c.q_indices]
        specs = [w.spec for w in mechanism.wrenches]
        self.stiffness = np.array([s.stiffness for s in specs])
        self.clearance = np.array([s.clearance for s in specs])

    # --- per-pose reads of Pinocchio ---

    def _read(self, q: np.ndarray, with_bodies: bool):
        """World joint Jacobians, frame placements (4 x 4; only the closure frames unless
        ``with_bodies``) and, ``with_bodies``, the placements of the massive bodies' joints."""
        model, data = self.model, self.data
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        oMf = data.oMf
        frames = np.zeros((len(self.frames), 4, 4))
        if with_bodies:
            frames[:] = [oMf[f].homogeneous for f in self.frames]
            oMi = data.oMi
            return data.J.copy(), frames, np.array([oMi[j].homogeneous for j in self.body_joints])
        frames[self.equation_slots] = [oMf[f].homogeneous for f in self.equation_frames]
        return data.J.copy(), frames, None

    def _frame_jacobian(self, J: np.ndarray, positions: np.ndarray, frame: int) -> np.ndarray:
        """LOCAL_WORLD_ALIGNED frame Jacobians (B, 6, nv) from world joint Jacobians."""
        p = positions[:, self.slot[frame]]
        out = J.copy()
        out[:, 0:3] += np.cross(J[:, 3:6].transpose(0, 2, 1), p[:, None, :]).transpose(0, 2, 1)
        out[:, :, ~self.support[frame]] = 0.0
        return out

    # --- assembly ---

    def _equations(self, J, positions, rotations, targets):
        mech, rows, jac = self.mech, [], []
        for chain in mech.chains:
            a, b = self.slot[chain.chain_frame_id], self.slot[chain.platform_frame_id]
            rows.append(positions[:, a] - positions[:, b])
            Jd = self._frame_jacobian(J, positions, chain.chain_frame_id) - self._frame_jacobian(J, positions, chain.platform_frame_id)
            if chain.is_point_closure:
                jac.append(Jd[:, 0:3])
            else:
                rows.append(_log3(rotations[:, a] @ rotations[:, b].transpose(0, 2, 1)))
                jac.append(Jd)
        if self.coordinates:
            J_platform = self._frame_jacobian(J, positions, mech.platform_frame_id)
            J_tool = self._frame_jacobian(J, positions, mech.tool_frame_id)
            values, coordinate_rows = [], []
            for k, name in enumerate(self.coordinates):
                axis = "xyz".index(name[-1])
                frame, Jf = (mech.tool_frame_id, J_tool) if name.startswith("tool") else (mech.platform_frame_id, J_platform)
                values.append(positions[:, self.slot[frame], axis] - targets[:, k])
                coordinate_rows.append(Jf[:, axis])
            rows.append(np.stack(values, axis=1))
            jac.append(np.stack(coordinate_rows, axis=1))
        return np.concatenate(rows, axis=1), np.concatenate(jac, axis=1)[:, :, self.columns]

    def assemble(self, targets: list) -> tuple[np.ndarray, np.ndarray]:
        """Configurations (B, nq) and a mask of the poses that passed every assembly check."""
        mech, model = self.mech, self.model
        n = len(targets)
        q = np.tile(mech.home.q, (n, 1))
        values = np.zeros((n, len(self.coordinates)))
        ok = np.ones(n, dtype=bool)
        for b, target in enumerate(targets):
            try:
                coordinates = check_target(mech, target)
            except SpmVibError:
                ok[b] = False
                continue
            if isinstance(target, Pose) and not self.six_dof:
                ok[b] = False  # dependent coordinates to check: the reference path does it
            elif self.six_dof:
                pose = Pose.from_vector([coordinates[k] for k in COORDINATE_NAMES[:6]])
                q[b, self.platform_q : self.platform_q + 7] = pin.SE3ToXYZQUAT(pose.placement)
            else:
                values[b] = [coordinates[k] for k in self.coordinates]
        active = np.flatnonzero(ok)
        converged = np.zeros(n, dtype=bool)
        dv = np.zeros(model.nv)
        for _ in range(_MAX_ITERATIONS + 1):
            if active.size == 0:
                break
            reads = [self._read(q[b], False) for b in active]
            J = np.array([r[0] for r in reads])
            frames = np.array([r[1] for r in reads])
            positions, rotations = frames[:, :, 0:3, 3], frames[:, :, 0:3, 0:3]
            residual, jacobian = self._equations(J, positions, rotations, values[active])
            done = np.max(np.abs(residual), axis=1) < _NEWTON_TOLERANCE
            if np.any(done):
                good = _smallest_ratio(jacobian[done]) >= _RANK_RATIO
                converged[active[done][good]] = True
            active, residual, jacobian = active[~done], residual[~done], jacobian[~done]
            if active.size == 0 or _ == _MAX_ITERATIONS:
                break
            if jacobian.shape[1] == jacobian.shape[2]:
                steps = np.linalg.solve(jacobian, -residual[..., None])[..., 0]
            else:
                steps = (np.linalg.pinv(jacobian) @ -residual[..., None])[..., 0]
            for b, step in zip(active, steps):
                dv[:] = 0.0
                dv[self.columns] = step
                q[b] = pin.integrate(model, q[b], dv)
        ok &= converged
        for i, lower, upper in self.q_limits:
            ok &= (q[:, i] >= lower - 1e-12) & (q[:, i] <= upper + 1e-12)
        return q, ok

    # --- model, modes, VRI ---

    def evaluate(self, q: np.ndarray, normalisation: str, gravity: bool, clearance: bool, offset: str, c1: float = 1.0, c2: float = 1.0):
        """Frequencies (B, 6), VRI (B, 6) and a mask of poses that passed the model's checks."""
        mech, model = self.mech, self.model
        reads = [self._read(qb, True) for qb in q]
        J = np.array([r[0] for r in reads])
        positions = np.array([r[1] for r in reads])[:, :, 0:3, 3]
        bodies = np.array([r[2] for r in reads])
        R_body, p_body = bodies[:, :, 0:3, 0:3], bodies[:, :, 0:3, 3]
        n = q.shape[0]
        ok = np.ones(n, dtype=bool)
        com = np.einsum("bkij,kj->bki", R_body, self.lever) + p_body
        J_p = np.tile(np.eye(6), (n, 1, 1))
        J_p[:, 3:6, 0:3] = _skew(com[:, 0])
        chains = []
        for chain in mech.chains:
            cols = list(chain.v_indices)
            screws = np.concatenate([J[:, 3:6, cols], J[:, 0:3, cols]], axis=1)
            if chain.is_point_closure:
                triad = np.zeros((n, 6, 3))
                triad[:, 0:3] = np.eye(3)
                triad[:, 3:6] = _skew(positions[:, self.slot[chain.platform_frame_id]])
                screws = np.concatenate([screws, triad], axis=2)
            ok &= _smallest_ratio(screws) >= _RANK_RATIO
            St = screws.transpose(0, 2, 1)
            inverse = np.linalg.inv(screws) if screws.shape[2] == 6 else np.linalg.solve(St @ screws, St)
            chains.append((screws, inverse))

        def partial(c: int, k: int) -> np.ndarray:
            screws, inverse = chains[c]
            return screws[:, :, : k + 1] @ inverse[:, : k + 1, :]

        twist_maps = [J_p] + [partial(c, k) @ J_p for c, k, _ in self.links]
        T = np.stack(twist_maps, axis=1)  # (B, bodies, 6, 6)
        Jw = T[:, :, 0:3]
        Jv = T[:, :, 3:6] - _skew(com) @ Jw
        inertia = R_body @ self.inertia[None] @ R_body.transpose(0, 1, 3, 2)
        M = np.einsum("k,bkij,bkil->bjl", self.mass, Jv, Jv) + np.einsum("bkij,bkil,bklm->bjm", Jw, inertia, Jw)
        gravity_force = np.einsum("k,bkij,i->bj", self.mass, Jv, GRAVITY)

        def joint_axis(joint: int) -> np.ndarray:
            col = model.idx_vs[joint]
            return J[:, 0:3, col] if model.joints[joint].shortname().startswith("JointModelP") else J[:, 3:6, col]

        rows = []
        for w in mech.wrenches:
            if w.axis_joint_id is not None:
                axis = joint_axis(w.axis_joint_id)
            elif getattr(w, "normal_joint_ids", None) is not None:
                axis = np.cross(*(joint_axis(j) for j in w.normal_joint_ids))
            else:
                axis = positions[:, self.slot[w.to_frame_id]] - positions[:, self.slot[w.from_frame_id]]
            direction = axis / np.linalg.norm(axis, axis=1, keepdims=True)
            screws, inverse = chains[w.chain]
            if w.spec.kind == "actuation":
                rows.append(np.einsum("bi,bij->bj", inverse[:, w.joint_position], J_p))
                continue
            relative = J_p - partial(w.chain, w.link_position) @ J_p
            if w.is_force:
                r = positions[:, self.slot[w.point_frame_id]]
                velocity = relative[:, 3:6] - _skew(r) @ relative[:, 0:3]
                rows.append(np.einsum("bi,bij->bj", direction, velocity))
            else:
                rows.append(np.einsum("bi,bij->bj", direction, relative[:, 0:3]))
        Jd = np.stack(rows, axis=1)
        ok &= _smallest_ratio(Jd) >= _RANK_RATIO
        K = np.einsum("bni,n,bnj->bij", Jd, self.stiffness, Jd)
        static = gravity * gravity_force + clearance * np.einsum("bni,n->bi", Jd, self.stiffness * self.clearance)

        # K u = w^2 M u by Cholesky reduction
        L_inv = np.linalg.inv(np.linalg.cholesky(M))
        A = L_inv @ K @ L_inv.transpose(0, 2, 1)
        eigenvalues, V = np.linalg.eigh(0.5 * (A + A.transpose(0, 2, 1)))
        scale = np.maximum(1.0, np.max(np.abs(eigenvalues), axis=1))
        ok &= eigenvalues[:, 0] > 1e-12 * scale
        shapes = L_inv.transpose(0, 2, 1) @ V
        if normalisation == "unit":
            shapes = shapes / np.linalg.norm(shapes, axis=1, keepdims=True)
        biggest = np.take_along_axis(shapes, np.argmax(np.abs(shapes), axis=1)[:, None, :], axis=1)
        shapes = shapes * np.sign(biggest)
        omega = np.sqrt(np.maximum(eigenvalues, 0.0))
        modal_stiffness = np.einsum("bij,bik,bkj->bj", shapes, K, shapes)
        lam = np.sum(shapes**2, axis=2)
        lam_inv = np.sum(np.linalg.inv(shapes) ** 2, axis=2)
        with np.errstate(divide="ignore", invalid="ignore"):
            dynamic = np.sqrt(c1**2 * lam_inv + c2**2 * lam_inv / omega**2)
            offsets = np.abs(np.einsum("bij,bi->bj", shapes, static) / modal_stiffness)
        terms = dynamic - offsets if offset == "subtract" else dynamic + offsets
        vri = np.sqrt(lam * np.sum(terms**2, axis=1, keepdims=True))
        return omega / (2.0 * np.pi), vri, ok


def batched_sweep(mechanism, targets, *, normalisation="unit", gravity=True, clearance=True, offset="subtract", pipeline=None) -> SweepResult:
    """``sweep_poses`` (overall model, paper rows) through the batched path; flagged poses go
    through the reference path. Every pose is assembled from home (the reference path starts
    from the previous pose)."""
    targets = list(targets)
    pipeline = pipeline or BatchedPipeline(mechanism)
    q, ok = pipeline.assemble(targets)
    frequencies = np.full((len(targets), 6), np.nan)
    vri = np.full((len(targets), 6), np.nan)
    index = np.flatnonzero(ok)
    if index.size:
        f, v, good = pipeline.evaluate(q[index], normalisation, gravity, clearance, offset)
        frequencies[index[good]], vri[index[good]] = f[good], v[good]
        ok[index[~good]] = False
    coordinates = {name: np.full(len(targets), np.nan) for name in COORDINATE_NAMES}
    for b in np.flatnonzero(ok):
        placement = pin.SE3(pin.XYZQUATToSE3(q[b, pipeline.platform_q : pipeline.platform_q + 7]))
        frame = mechanism.model.frames[mechanism.platform_frame_id].placement
        for name, value in pose_coordinates(Pose.from_placement(placement * frame), mechanism.spec.tool_point).items():
            coordinates[name][b] = value
    reasons, error_types = [""] * len(targets), [""] * len(targets)
    flagged = np.flatnonzero(~ok)
    if flagged.size:
        reference = sweep_poses(mechanism, [targets[i] for i in flagged], normalisation=normalisation, gravity=gravity, clearance=clearance, offset=offset, progress=False)
        for k, i in enumerate(flagged):
            ok[i] = reference.ok[k]
            reasons[i], error_types[i] = reference.reasons[k], reference.error_types[k]
            frequencies[i], vri[i] = reference.frequencies_hz[k], reference.vri[k]
            for name in COORDINATE_NAMES:
                coordinates[name][i] = reference.coordinates[name][k]
    return SweepResult(targets=targets, coordinates=coordinates, ok=ok, reasons=reasons, error_types=error_types,
                       frequencies_hz=frequencies, vri=vri, mode_shape_normalisation=normalisation, robot=mechanism.name,
                       gravity=bool(gravity), clearance=bool(clearance), offset=offset)


def compare(reference: SweepResult, batched: SweepResult) -> dict[str, float]:
    """Largest relative differences at poses with well separated frequencies, and at the others
    (repeated frequencies: the VRI depends on the eigen-solver's basis there)."""
    assert np.array_equal(reference.ok, batched.ok), "ok masks differ"
    assert reference.error_types == batched.error_types
    ok = reference.ok
    f = reference.frequencies_hz[ok]
    gaps = np.min(np.diff(f, axis=1) / f[:, 1:], axis=1)
    separated = gaps > 1e-6
    rel = lambda a, b: np.max(np.abs(a - b) / np.abs(b), axis=1)  # noqa: E731
    df = rel(batched.frequencies_hz[ok], f)
    dv = rel(batched.vri[ok], reference.vri[ok])
    dc = max(np.nanmax(np.abs(batched.coordinates[k][ok] - reference.coordinates[k][ok])) for k in COORDINATE_NAMES)
    return {
        "poses": int(ok.size), "ok": int(ok.sum()), "separated": int(separated.sum()),
        "frequency": float(df.max()), "vri_separated": float(dv[separated].max()) if separated.any() else 0.0,
        "vri_repeated": float(dv[~separated].max()) if (~separated).any() else 0.0, "coordinates": float(dc),
    }


def main() -> None:
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from pipeline import gough_targets, machine, tricept_targets

    for key, value in machine().items():
        print(f"  {key:10s} {value}")
    cases = []
    tricept, gough = spm_vib.load_robot("tricept"), spm_vib.load_robot("gough_stewart")
    cases.append(("tricept 21 x 21 grid", tricept, tricept_targets(tricept, 21)))
    cases.append(("gough_stewart 441 random poses", gough, gough_targets(gough, 441)))
    outside = [{"tool_x": 0.5, "tool_y": 0.0, "tool_z": 1.2}, {"tool_x": 0.0, "tool_y": 0.0, "tool_z": 1.2}]
    cases.append(("tricept with a pose outside the workspace", tricept, outside))
    for label, mechanism, targets in cases:
        pipeline = BatchedPipeline(mechanism)
        reference = sweep_poses(mechanism, targets, progress=False)
        for options in ({}, {"normalisation": "mass", "offset": "add", "gravity": False}):
            ref = reference if not options else sweep_poses(mechanism, targets, progress=False, **options)
            differences = compare(ref, batched_sweep(mechanism, targets, pipeline=pipeline, **options))
            assert differences["frequency"] < 1e-9 and differences["vri_separated"] < 1e-9 and differences["coordinates"] < 1e-9, differences
            print(f"{label} {options or ''}: agrees with sweep_poses: {differences}")
        if len(targets) < 100:
            continue
        for name, run in (("per-pose sweep_poses", lambda: sweep_poses(mechanism, targets, progress=False)),
                          ("batched prototype", lambda: batched_sweep(mechanism, targets, pipeline=pipeline))):
            times, cpu = [], []
            for _ in range(5):
                start, start_cpu = time.perf_counter(), time.process_time()
                run()
                times.append(time.perf_counter() - start)
                cpu.append(time.process_time() - start_cpu)
            print(f"  {name:22s} {len(targets) / statistics.median(times):8.0f} poses/s wall, {len(targets) / statistics.median(cpu):8.0f} poses/s CPU "
                  f"(median of 5; runs {', '.join(f'{t:.3f}' for t in times)} s)")
        start = time.process_time()
        q, _ = pipeline.assemble(targets)
        t_assembly = time.process_time() - start
        start = time.process_time()
        pipeline.evaluate(q, "unit", True, True, "subtract")
        t_model = time.process_time() - start
        print(f"  batched split (CPU): assembly {1e6 * t_assembly / len(targets):.0f} us/pose, model + modes + VRI {1e6 * t_model / len(targets):.0f} us/pose")
    print(f"load average: {', '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
