"""Batched fast path of a sweep: many poses through the overall model at once.

The per-pose path (:func:`spm_vib.vibration.model.vibration_model`) spends its time in Python
overhead around many small numpy calls, not in Pinocchio. Here all poses go through each step
together, with the same equations:

1. assembly: Newton steps on the closure equations of every pose at once, started from the
   home configuration; per pose only Pinocchio's ``computeJointJacobians`` and
   ``updateFramePlacements``; one stacked linear solve per iteration;
2. chain screws, ``J_i^+``, link maps, ``M``, gravity, the paper's deformation rows ``J``,
   ``K`` and the static forces as stacked arrays (Eq. 5-38);
3. modes by a stacked Cholesky reduction of ``K u = w^2 M u``; the VRI with the same kernel as
   the per-pose path (Eq. 51-52).

Every check of the per-pose path is kept as a per-pose flag (target invalid, Newton not
converged, closure rank, joint limits, chain rank, ``J`` rank, ``K`` not positive definite); a
flagged pose is left to the per-pose path, which raises the proper error, so the sweep's results
and reasons are those of the per-pose path. The per-pose path is the reference this one is
tested against (tests/test_batched.py).

Covered: the overall model with the paper's deformation rows; point and weld closures; 6-DOF
poses or any independent coordinates. :func:`unsupported_reason` says when it does not apply.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from .assembly import LIMIT_SLACK, MAX_ITERATIONS, NEWTON_TOLERANCE, Target, check_target, platform_configuration
from .conventions import RANK_RATIO, skew, twist_from_pinocchio
from .description.mechanism import Mechanism
from .dynamics import GRAVITY
from .errors import SpmVibError
from .pose import ANGLE_NAMES, COORDINATE_NAMES, Pose, pose_coordinates, wrap_angle
from .vibration.modes import REPEATED_TOLERANCE, canonical_repeated_basis, orient_columns
from .vibration.vri import free_vri_from_shapes
from .wrench_system import joint_axis

__all__ = ["BatchedPipeline", "unsupported_reason"]


def unsupported_reason(model: str, rows: str, metric: str = "mechanism", mechanism: Mechanism | None = None) -> str | None:
    """Why the batched path cannot evaluate these options (or this mechanism), or ``None`` if it can."""
    if model != "overall":
        return "the batched path evaluates the overall model only"
    if rows != "paper":
        return "the batched path forms the paper's deformation rows only"
    if metric != "mechanism":
        return "the batched path uses the mechanism metric of the pseudo-inverse only"
    if mechanism is not None and any(w.plane_frame_ids is not None or w.vector_frame_id is not None for w in mechanism.wrenches):
        return "the batched path does not know the normal_to_plane and vector-in-frame directions"
    if mechanism is not None and any(not c.is_serial_with_one_closure or c.primary_closure.type == "revolute" for c in mechanism.chains):
        return "the batched path takes serial chains closed once on the platform by a point or weld closure"
    return None


def _smallest_ratio(A: np.ndarray) -> np.ndarray:
    s = np.linalg.svd(A, compute_uv=False)
    return s[:, -1] / s[:, 0]


class BatchedPipeline:
    """Index tables of one mechanism, and the batched assembly and overall model."""

    def __init__(self, mechanism: Mechanism) -> None:
        self.mechanism = mechanism
        self.model = model = mechanism.model
        self.data = model.createData()
        spec = mechanism.spec
        self.six_dof = spec.independent_coordinates is None
        self.coordinates = () if self.six_dof else tuple(spec.independent_coordinates)
        frames = {mechanism.platform_frame_id, mechanism.tool_frame_id}
        frames |= {f for c in mechanism.chains for f in (c.chain_frame_id, c.platform_frame_id)}
        frames |= {f for w in mechanism.wrenches for f in (w.from_frame_id, w.to_frame_id, w.point_frame_id) if f is not None}
        self.frames = sorted(frames)
        self.slot = {f: i for i, f in enumerate(self.frames)}
        self.assembly_frames = sorted({mechanism.platform_frame_id, mechanism.tool_frame_id} | {f for c in mechanism.chains for f in (c.chain_frame_id, c.platform_frame_id)})
        self.assembly_slots = np.array([self.slot[f] for f in self.assembly_frames])
        self.support = {}
        for f in self.frames:
            mask = np.zeros(model.nv, dtype=bool)
            for j in list(model.supports[model.frames[f].parentJoint])[1:]:
                mask[model.idx_vs[j] : model.idx_vs[j] + model.nvs[j]] = True
            self.support[f] = mask
        chain_columns = [i for c in mechanism.chains for i in c.v_indices]
        start = model.idx_vs[mechanism.platform_joint_id]
        self.columns = np.array(chain_columns if self.six_dof else list(range(start, start + 6)) + chain_columns)
        self.platform_q = model.idx_qs[mechanism.platform_joint_id]
        self.links = [(c.index, k) for c in mechanism.chains for k, j in enumerate(c.joint_ids) if model.inertias[j].mass > 0.0]
        self.body_joints = [mechanism.platform_joint_id] + [mechanism.chains[c].joint_ids[k] for c, k in self.links]
        self.mass = np.array([model.inertias[j].mass for j in self.body_joints])
        self.lever = np.array([model.inertias[j].lever for j in self.body_joints])
        self.inertia = np.array([model.inertias[j].inertia for j in self.body_joints])
        self.q_limits = [(i, model.lowerPositionLimit[i], model.upperPositionLimit[i]) for c in mechanism.chains for i in c.q_indices]
        specs = [w.spec for w in mechanism.wrenches]
        self.stiffness = np.array([s.stiffness for s in specs])
        self.clearance = np.array([s.clearance for s in specs])

    # --- Pinocchio reads, pose by pose ---

    def _read(self, q: np.ndarray, bodies: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        """World joint Jacobians (6 x nv), frame placements (4 x 4; in assembly only the frames
        its equations use, the others left zero) and, if ``bodies``, the massive bodies' joint
        placements."""
        model, data = self.model, self.data
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        frames = np.zeros((len(self.frames), 4, 4))
        if not bodies:
            frames[self.assembly_slots] = [data.oMf[f].homogeneous for f in self.assembly_frames]
            return data.J.copy(), frames, None
        frames[:] = [data.oMf[f].homogeneous for f in self.frames]
        return data.J.copy(), frames, np.array([data.oMi[j].homogeneous for j in self.body_joints])

    def _reads(self, q: np.ndarray, bodies: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        reads = [self._read(qb, bodies) for qb in q]
        return np.array([r[0] for r in reads]), np.array([r[1] for r in reads]), np.array([r[2] for r in reads]) if bodies else None

    def _frame_jacobian(self, J: np.ndarray, positions: np.ndarray, frame: int) -> np.ndarray:
        """LOCAL_WORLD_ALIGNED frame Jacobians (B, 6, nv) ``[v; w]`` from world joint Jacobians."""
        p = positions[:, self.slot[frame]]
        out = J.copy()
        out[:, 0:3] += np.cross(J[:, 3:6].transpose(0, 2, 1), p[:, None, :]).transpose(0, 2, 1)
        out[:, :, ~self.support[frame]] = 0.0
        return out

    # --- assembly (spm_vib.assembly, batched) ---

    def _coordinate_equations(self, frames: np.ndarray, J: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        mech = self.mechanism
        positions = frames[:, :, 0:3, 3]
        J_platform = self._frame_jacobian(J, positions, mech.platform_frame_id)
        J_tool = self._frame_jacobian(J, positions, mech.tool_frame_id)
        rotations = frames[:, self.slot[mech.platform_frame_id], 0:3, 0:3]
        rpy = np.array([pin.rpy.matrixToRpy(R) for R in rotations])
        rpy_rates = np.array([pin.rpy.computeRpyJacobianInverse(a, pin.WORLD) for a in rpy])
        residuals, rows = [], []
        for k, name in enumerate(self.coordinates):
            if name in ANGLE_NAMES:
                axis = ("roll", "pitch", "yaw").index(name)
                residuals.append(wrap_angle(rpy[:, axis] - values[:, k]))
                rows.append(np.einsum("bi,bij->bj", rpy_rates[:, axis], J_platform[:, 3:6]))
            else:
                axis = "xyz".index(name[-1])
                frame, J_frame = (mech.tool_frame_id, J_tool) if name.startswith("tool") else (mech.platform_frame_id, J_platform)
                residuals.append(positions[:, self.slot[frame], axis] - values[:, k])
                rows.append(J_frame[:, axis])
        return np.stack(residuals, axis=1), np.stack(rows, axis=1)

    def _equations(self, J: np.ndarray, frames: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        positions, rotations = frames[:, :, 0:3, 3], frames[:, :, 0:3, 0:3]
        residuals, rows = [], []
        for chain in self.mechanism.chains:
            a, b = self.slot[chain.chain_frame_id], self.slot[chain.platform_frame_id]
            residuals.append(positions[:, a] - positions[:, b])
            J_diff = self._frame_jacobian(J, positions, chain.chain_frame_id) - self._frame_jacobian(J, positions, chain.platform_frame_id)
            if chain.is_point_closure:
                rows.append(J_diff[:, 0:3])
            else:
                residuals.append(np.array([pin.log3(R) for R in rotations[:, a] @ rotations[:, b].transpose(0, 2, 1)]))
                rows.append(J_diff)
        if self.coordinates:
            residual, row = self._coordinate_equations(frames, J, values)
            residuals.append(residual)
            rows.append(row)
        return np.concatenate(residuals, axis=1), np.concatenate(rows, axis=1)[:, :, self.columns]

    def assemble(self, targets: Sequence[Target]) -> tuple[np.ndarray, np.ndarray]:
        """Configurations (B, nq) from home, and a mask of the poses that passed every check of
        :func:`spm_vib.assembly.assemble`; the others are left to it."""
        mech, model = self.mechanism, self.model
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
                ok[b] = False  # its dependent coordinates are checked by the per-pose path
            elif self.six_dof:
                pose = Pose.from_vector([coordinates[k] for k in COORDINATE_NAMES[:6]])
                q[b, self.platform_q : self.platform_q + 7] = platform_configuration(mech, pose)
            else:
                values[b] = [coordinates[k] for k in self.coordinates]
        active = np.flatnonzero(ok)
        converged = np.zeros(n, dtype=bool)
        dv = np.zeros(model.nv)
        for iteration in range(MAX_ITERATIONS + 1):
            if active.size == 0:
                break
            J, frames, _ = self._reads(q[active], bodies=False)
            residual, jacobian = self._equations(J, frames, values[active])
            done = np.max(np.abs(residual), axis=1) < NEWTON_TOLERANCE
            if np.any(done):
                square_enough = jacobian.shape[1] >= jacobian.shape[2]
                full_rank = _smallest_ratio(jacobian[done]) >= RANK_RATIO
                converged[active[done][full_rank & square_enough]] = True
            active, residual, jacobian = active[~done], residual[~done], jacobian[~done]
            if active.size == 0 or iteration == MAX_ITERATIONS:
                break
            try:
                steps = np.linalg.solve(jacobian, -residual[..., None])[..., 0]
            except np.linalg.LinAlgError:  # non-square, or one pose exactly singular
                steps = (np.linalg.pinv(jacobian) @ -residual[..., None])[..., 0]
            for b, step in zip(active, steps):
                dv[:] = 0.0
                dv[self.columns] = step
                q[b] = pin.integrate(model, q[b], dv)
        ok &= converged
        for i, lower, upper in self.q_limits:
            ok &= (q[:, i] >= lower - LIMIT_SLACK) & (q[:, i] <= upper + LIMIT_SLACK)
        return q, ok

    def pose_coordinates(self, q: np.ndarray) -> dict[str, np.ndarray]:
        """Every named coordinate (:data:`~spm_vib.pose.COORDINATE_NAMES`) of each configuration."""
        mech = self.mechanism
        joint = self.model.jointPlacements[mech.platform_joint_id]
        frame = self.model.frames[mech.platform_frame_id].placement
        values = [
            pose_coordinates(Pose.from_placement(joint * pin.XYZQUATToSE3(qb[self.platform_q : self.platform_q + 7]) * frame), mech.spec.tool_point)
            for qb in q
        ]
        return {name: np.array([v[name] for v in values]) for name in COORDINATE_NAMES}

    # --- overall model, modes, VRI (spm_vib.kinematics ... spm_vib.vibration, batched) ---

    def evaluate(self, q: np.ndarray, normalisation: str, gravity: bool, clearance: bool, offset: str, c1: float = 1.0, c2: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Frequencies (B, 6) in Hz, VRI (B, 6) and a mask of the poses that passed the model's checks.

        Raises:
            numpy.linalg.LinAlgError: a stacked factorisation met an exactly singular pose; the
                caller leaves the whole batch to the per-pose path.
        """
        mech = self.mechanism
        J, frames, bodies = self._reads(q, bodies=True)
        positions = frames[:, :, 0:3, 3]
        R_body, p_body = bodies[:, :, 0:3, 0:3], bodies[:, :, 0:3, 3]
        n = q.shape[0]
        ok = np.ones(n, dtype=bool)
        com = np.einsum("bkij,kj->bki", R_body, self.lever) + p_body
        R0 = mech.robot_axes
        J_p = np.zeros((n, 6, 6))
        J_p[:, 0:3, 0:3] = J_p[:, 3:6, 3:6] = R0
        J_p[:, 3:6, 0:3] = skew(com[:, 0]) @ R0
        weight = np.zeros((n, 6, 6))  # the "mechanism" metric of spm_vib.kinematics.metric_weight
        weight[:, 0:3, 0:3] = np.eye(3)
        weight[:, 3:6, 0:3] = -skew(com[:, 0]) / mech.characteristic_length
        weight[:, 3:6, 3:6] = np.eye(3) / mech.characteristic_length
        chains = []
        for chain in mech.chains:
            columns = list(chain.v_indices)
            screws = twist_from_pinocchio(J[:, :, columns], axis=1)
            if chain.is_point_closure:
                triad = np.zeros((n, 6, 3))
                triad[:, 0:3] = np.eye(3)
                triad[:, 3:6] = skew(positions[:, self.slot[chain.platform_frame_id]])
                screws = np.concatenate([screws, triad], axis=2)
            weighted = weight @ screws
            ok &= _smallest_ratio(weighted) >= RANK_RATIO
            Wt = weighted.transpose(0, 2, 1)
            inverse = np.linalg.inv(screws) if screws.shape[2] == 6 else np.linalg.solve(Wt @ weighted, Wt @ weight)
            chains.append((screws, inverse))

        def partial_twist_map(c: int, k: int) -> np.ndarray:
            screws, inverse = chains[c]
            return screws[:, :, : k + 1] @ inverse[:, : k + 1, :] @ J_p

        twist_maps = np.stack([J_p] + [partial_twist_map(c, k) for c, k in self.links], axis=1)  # (B, bodies, 6, 6)
        J_w = twist_maps[:, :, 0:3]
        J_v = twist_maps[:, :, 3:6] - skew(com) @ J_w
        inertia = R_body @ self.inertia[None] @ R_body.transpose(0, 1, 3, 2)
        M = np.einsum("k,bkij,bkil->bjl", self.mass, J_v, J_v) + np.einsum("bkij,bkil,bklm->bjm", J_w, inertia, J_w)
        gravity_force = np.einsum("k,bkij,i->bj", self.mass, J_v, GRAVITY)

        rows = []
        for w in mech.wrenches:
            screws, inverse = chains[w.chain]
            if w.spec.kind == "actuation":
                rows.append(np.einsum("bi,bij->bj", inverse[:, w.joint_position], J_p))
                continue
            if w.axis_joint_id is not None:
                axis = joint_axis(self.model, J, w.axis_joint_id)
            elif w.normal_joint_ids is not None:
                axis = np.cross(*(joint_axis(self.model, J, j) for j in w.normal_joint_ids))
            else:
                axis = positions[:, self.slot[w.to_frame_id]] - positions[:, self.slot[w.from_frame_id]]
            length = np.linalg.norm(axis, axis=1, keepdims=True)
            ok &= length[:, 0] >= 1e-12  # the reference path raises DescriptionError there
            direction = axis / np.where(length < 1e-12, 1.0, length)
            relative = J_p - partial_twist_map(w.chain, w.link_position)
            if w.is_force:
                r = positions[:, self.slot[w.point_frame_id]]
                rows.append(np.einsum("bi,bij->bj", direction, relative[:, 3:6] - skew(r) @ relative[:, 0:3]))
            else:
                rows.append(np.einsum("bi,bij->bj", direction, relative[:, 0:3]))
        J_d = np.stack(rows, axis=1)
        ok &= _smallest_ratio(J_d) >= RANK_RATIO
        K = np.einsum("bni,n,bnj->bij", J_d, self.stiffness, J_d)
        static = gravity * gravity_force + clearance * np.einsum("bni,n->bi", J_d, self.stiffness * self.clearance)

        L_inv = np.linalg.inv(np.linalg.cholesky(M))
        A = L_inv @ K @ L_inv.transpose(0, 2, 1)
        eigenvalues, V = np.linalg.eigh(0.5 * (A + A.transpose(0, 2, 1)))
        ok &= eigenvalues[:, 0] > 1e-12 * np.maximum(1.0, np.max(np.abs(eigenvalues), axis=1))
        shapes = L_inv.transpose(0, 2, 1) @ V  # mass-normalised
        gaps = np.diff(eigenvalues, axis=1) <= REPEATED_TOLERANCE * np.abs(eigenvalues[:, 1:])
        for b in np.flatnonzero(gaps.any(axis=1)):
            shapes[b] = canonical_repeated_basis(eigenvalues[b], shapes[b], np.vstack([np.eye(6), np.eye(6)]))
        if normalisation == "unit":
            shapes = shapes / np.linalg.norm(shapes, axis=1, keepdims=True)
        shapes = orient_columns(shapes)
        omega = np.sqrt(np.maximum(eigenvalues, 0.0))
        modal_stiffness = np.einsum("bij,bik,bkj->bj", shapes, K, shapes)
        with np.errstate(divide="ignore", invalid="ignore"):  # flagged poses may divide by zero
            offsets = np.abs(np.einsum("bij,bi->bj", shapes, static) / modal_stiffness)
            vri = free_vri_from_shapes(shapes, shapes, omega, offsets, c1, c2, offset)
        return omega / (2.0 * np.pi), vri, ok
