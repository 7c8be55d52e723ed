"""Independent references for what mutation testing found unguarded (issue 8, item 4).

Each test compares the code with a reference it does not share code with: a closed form worked
in the test, an exact time integration of the matrix equation (the state-space propagator
``expm(A dt)``, scipy), Pinocchio's own algorithms on the mechanism's tree (generalised gravity,
constrained forward dynamics, frame placements), or the robot's spec file read as YAML. Every
docstring states the reference and the tolerance.
"""

from __future__ import annotations

import json

import numpy as np
import pinocchio as pin
import pytest
import scipy.linalg
import yaml
from _helpers import ROBOT_NAMES, assembled_poses, read_robot, robot, write_robot_copy
from test_cli import run_many

import spm_vib
from spm_vib.base.conventions import DIRECTION_NAMES, platform_state_from_pinocchio
from spm_vib.checks.pinocchio_reference import ClosedLoopTree
from spm_vib.description.mechanism import Mechanism
from spm_vib.mechanism.dynamics import platform_acceleration
from spm_vib.sweeps.sweep import SweepResult, sweep_poses

#: The models the command line offers (extend with "compliant" when it lands).
CLI_MODELS: tuple[str, ...] = ("overall", "ideal", "compliant")


# --- independent machinery ------------------------------------------------------------------


def propagate(M: np.ndarray, C: np.ndarray, K: np.ndarray, x0: np.ndarray, v0: np.ndarray, dt: float, steps: int) -> np.ndarray:
    """Exact free response of ``M x'' + C x' + K x = 0`` sampled every ``dt``: the state-space
    propagator ``expm(A dt)`` applied ``steps`` times (exact for a linear time-invariant system,
    no modal decomposition). ``x0``, ``v0``: (n,) or (n, k) for k runs at once; returns
    ``x`` (steps + 1, n, k)."""
    n = M.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    E = scipy.linalg.expm(A * dt)
    state = np.concatenate([np.atleast_2d(x0.T).T, np.atleast_2d(v0.T).T])
    out = np.empty((steps + 1, n, state.shape[1]))
    for k in range(steps + 1):
        out[k] = state[:n]
        state = E @ state
    return out


def zero_crossings(t: np.ndarray, signal: np.ndarray) -> np.ndarray:
    """Times where ``signal`` changes sign, by linear interpolation between samples."""
    i = np.flatnonzero(np.sign(signal[:-1]) * np.sign(signal[1:]) < 0)
    return t[i] - signal[i] * (t[i + 1] - t[i]) / (signal[i + 1] - signal[i])


def measured_period(M: np.ndarray, C: np.ndarray, K: np.ndarray, shape: np.ndarray, period_guess: float, periods: int = 6, samples: int = 200) -> float:
    """Period (s) of the free response started from the displacement ``shape``, read from the
    zero crossings of its projection ``shape^T M x(t)``: twice the mean spacing of crossings."""
    dt = period_guess / samples
    x = propagate(M, C, K, shape, np.zeros_like(shape), dt, periods * samples)[:, :, 0]
    t = np.arange(x.shape[0]) * dt
    crossings = zero_crossings(t, x @ (M @ shape))
    assert crossings.size >= 2 * periods - 1
    return 2.0 * float(np.mean(np.diff(crossings)))


def eq51(
    M: np.ndarray, K: np.ndarray, static_force: np.ndarray, c1: float, c2: float, normalisation: str, offset: str, basis: np.ndarray | None = None
) -> np.ndarray:
    """Eq. 51 worked from ``scipy.linalg.eigh(K, M)``: ``Phi`` with unit 2-norm or
    mass-normalised columns, ``lam_i = ||row i of basis Phi||^2``, ``lam_-j = ||row j of
    Phi^-1||^2``, ``s_j = (Phi^T F)_j / (Phi^T K Phi)_jj``,
    ``VRI_i = sqrt(lam_i sum_j (sqrt(c1^2 lam_-j + c2^2 lam_-j / w_j^2) -/+ |s_j|)^2)``."""
    w2, Phi = scipy.linalg.eigh(K, M)  # mass-normalised columns
    if normalisation == "unit":
        Phi = Phi / np.linalg.norm(Phi, axis=0)
    basis = np.eye(M.shape[0]) if basis is None else basis
    lam = np.sum((basis @ Phi) ** 2, axis=1)
    lam_inv = np.sum(np.linalg.inv(Phi) ** 2, axis=1)
    s = np.abs(Phi.T @ static_force) / np.diag(Phi.T @ K @ Phi)
    dynamic = np.sqrt(c1**2 * lam_inv + c2**2 * lam_inv / w2)
    terms = dynamic - s if offset == "subtract" else dynamic + s
    return np.sqrt(lam * np.sum(terms**2))


def coupled_system() -> tuple[np.ndarray, np.ndarray]:
    """A hand-made 6-DOF ``(M, K)`` whose unit modes are far from orthogonal: modes 1-2
    at 0.15 rad from each other, 3-4 at 0.3 rad (``lam_-j`` up to about 45), distinct natural
    frequencies 10 ... 55.3 rad/s. ``M = S^-T diag(m) S^-1``, ``K = S^-T diag(m w^2) S^-1``."""
    Q = np.linalg.qr(np.random.default_rng(5).normal(size=(6, 6)))[0]
    S = Q.copy()
    S[:, 1] = Q[:, 0] * np.cos(0.15) + Q[:, 1] * np.sin(0.15)
    S[:, 3] = Q[:, 2] * np.cos(0.3) + Q[:, 3] * np.sin(0.3)
    S[:, 5] = Q[:, 5] + 0.4 * Q[:, 4]
    S /= np.linalg.norm(S, axis=0)
    S_inv = np.linalg.inv(S)
    m = np.array([2.0, 3.0, 1.5, 4.0, 2.5, 1.0])
    w = np.array([10.0, 13.7, 21.1, 29.3, 41.9, 55.3])
    M = S_inv.T @ np.diag(m) @ S_inv
    K = S_inv.T @ np.diag(m * w**2) @ S_inv
    return 0.5 * (M + M.T), 0.5 * (K + K.T)


# --- 1. the VRI (Eq. 51) with a full, non-orthogonal mode matrix -----------------------------


def test_vri_closed_form_with_non_orthogonal_modes():
    """Eq. 51 on a hand-made 6-DOF system whose unit mode shapes are far from orthogonal
    (``lam_-j`` up to ~45, so ``Phi^-1`` and ``Phi^T`` differ by far): the model's VRI equals
    the formula worked here from ``scipy.linalg.eigh(K, M)`` (:func:`eq51`), both
    normalisations, both offset modes, with static forces; 1e-10 relative."""
    M, K = coupled_system()
    Fg = np.array([0.3, -0.2, 0.5, 0.1, -0.4, 0.2])
    Fc = np.array([0.05, 0.1, -0.05, 0.2, 0.0, -0.1])
    model = spm_vib.StructuralModel("overall", M, K, 0.01 * K, np.eye(6), Fg, Fc)
    _, Phi = scipy.linalg.eigh(K, M)
    lam_inv = np.sum(np.linalg.inv(Phi / np.linalg.norm(Phi, axis=0)) ** 2, axis=1)
    assert lam_inv.max() > 40.0  # rows of Phi^-1 far from unit: Phi^T (unit rows) is no stand-in
    for normalisation in ("unit", "mass"):
        for offset in ("subtract", "add"):
            for c1, c2, gravity, clearance in ((1.0, 1.0, True, True), (0.02, 0.3, True, False), (0.5, 2.0, False, True)):
                F = gravity * Fg + clearance * Fc
                expected = eq51(M, K, F, c1, c2, normalisation, offset)
                got = model.vri(c1=c1, c2=c2, gravity=gravity, clearance=clearance, offset=offset, normalisation=normalisation)
                assert list(got.keys()) == list(DIRECTION_NAMES)
                np.testing.assert_allclose(list(got.values()), expected, rtol=1e-10, atol=0)


def test_forced_vri_closed_form_and_steady_state_bound():
    """Eq. 54 on the hand-made system with a non-orthogonal basis and a 3-coordinate model
    (``basis`` 6 x 3): the model's forced VRI equals the formula worked here from
    ``scipy.linalg.eigh`` (``lam_i`` from ``basis @ Phi``, modal force ``Phi^T F``, undamped
    modal receptance ``1 / (K_jj - M_jj W^2)``, static offsets ``|Phi^T F_s|_j / K_jj``), 1e-10
    relative; and with no static force it bounds the undamped steady state ``|(K - W^2 M)^-1 F|``
    of every platform direction (direct solve)."""
    M6, K6 = coupled_system()
    basis = np.linalg.qr(np.random.default_rng(3).normal(size=(6, 3)))[0] @ np.diag([1.0, 0.7, 1.3])
    M, K = basis.T @ M6 @ basis, basis.T @ K6 @ basis
    Fs = np.array([0.2, -0.1, 0.4])
    model = spm_vib.StructuralModel("ideal", M, K, np.zeros((3, 3)), basis, Fs, np.zeros(3))
    w2, Phi = scipy.linalg.eigh(K, M)
    F, W = np.array([1.5, -0.4, 0.9]), 0.8 * np.sqrt(w2[1])
    for normalisation in ("unit", "mass"):
        shapes = Phi / np.linalg.norm(Phi, axis=0) if normalisation == "unit" else Phi
        lam = np.sum((basis @ shapes) ** 2, axis=1)
        Mjj, Kjj = np.diag(shapes.T @ M @ shapes), np.diag(shapes.T @ K @ shapes)
        terms = np.abs(shapes.T @ F / (Kjj - Mjj * W**2)) + np.abs(shapes.T @ Fs) / Kjj
        expected = np.sqrt(lam * np.sum(terms**2))
        got = model.forced_vri(F, W, normalisation=normalisation)
        np.testing.assert_allclose(list(got.values()), expected, rtol=1e-10, atol=0)
        bound = np.array(list(model.forced_vri(F, W, gravity=False, clearance=False, normalisation=normalisation).values()))
        steady = np.abs(basis @ np.linalg.solve(K - W**2 * M, F))
        assert np.all(steady <= bound * (1 + 1e-12))


def test_forced_vri_and_response_take_gravity_and_clearance_separately():
    """With a gravity force and a clearance force that differ, each flag of ``forced_vri`` and
    ``forced_response`` selects its own static force: the forced VRI equals Eq. 54 worked with
    that force alone (1e-10 relative), the default includes both, and the response's static
    offset is ``K^-1`` times that force (direct solve, 1e-10)."""
    M, K = coupled_system()
    Fg = np.array([0.3, -0.2, 0.5, 0.1, -0.4, 0.2])
    Fc = np.array([0.05, 0.1, -0.05, 0.2, 0.0, -0.1])
    model = spm_vib.StructuralModel("overall", M, K, 0.01 * K, np.eye(6), Fg, Fc)
    w2, Phi = scipy.linalg.eigh(K, M)
    shapes = Phi / np.linalg.norm(Phi, axis=0)
    lam = np.sum(shapes**2, axis=1)
    Mjj, Kjj = np.diag(shapes.T @ M @ shapes), np.diag(shapes.T @ K @ shapes)
    F, W = np.array([1.0, 0.5, -0.3, 0.2, 0.1, -0.6]), 0.7 * np.sqrt(w2[2])
    t = np.linspace(0.0, 0.1, 5)
    for flags, static in (((True, False), Fg), ((False, True), Fc), ((True, True), Fg + Fc)):
        terms = np.abs(shapes.T @ F / (Kjj - Mjj * W**2)) + np.abs(shapes.T @ static) / Kjj
        expected = np.sqrt(lam * np.sum(terms**2))
        kwargs = dict(zip(("gravity", "clearance"), flags))
        np.testing.assert_allclose(list(model.forced_vri(F, W, **kwargs).values()), expected, rtol=1e-10, atol=0)
        response = model.forced_response(t, F, W, **kwargs)
        np.testing.assert_allclose(response.static, np.linalg.solve(K, static), rtol=1e-10, atol=1e-14)
    np.testing.assert_allclose(list(model.forced_vri(F, W).values()), list(model.forced_vri(F, W, gravity=True, clearance=True).values()), rtol=0, atol=0)


def test_modal_responses_report_consistent_fields():
    """Every field of a modal response is the one it says: ``time`` is the sampled times,
    ``coordinates = Phi @ modal`` (eigenvectors from scipy, 1e-12 relative), ``static`` is
    ``K^-1 F_static`` (direct solve, 1e-10), and the free response starts at ``x0`` and the
    forced one oscillates about ``static`` (the mean over whole periods, 1e-6)."""
    M, K = coupled_system()
    Fg = np.array([0.3, -0.2, 0.5, 0.1, -0.4, 0.2])
    model = spm_vib.StructuralModel("overall", M, K, 0.02 * K, np.eye(6), Fg, np.zeros(6))
    Phi = model.modes().shapes
    x0 = np.array([1e-3, -2e-3, 0.5e-3, 1e-3, 0.0, -1e-3])
    t = np.linspace(0.0, 0.5, 2001)
    W = 2.0 * np.pi * 8.0
    for response in (model.free_response(t, x0), model.forced_response(t, np.ones(6), W)):
        np.testing.assert_array_equal(response.time, t)
        np.testing.assert_allclose(response.coordinates, Phi @ response.modal, rtol=0, atol=1e-12 * np.abs(response.coordinates).max())
        np.testing.assert_allclose(response.static, np.linalg.solve(K, Fg), rtol=1e-10, atol=0)
    np.testing.assert_allclose(model.free_response(t, x0).coordinates[:, 0], x0, rtol=0, atol=1e-15)
    forced = model.forced_response(t, np.ones(6), W)
    periods = int(t[-1] * W / (2.0 * np.pi))
    window = t <= periods * 2.0 * np.pi / W
    mean = np.trapezoid(forced.coordinates[:, window], t[window], axis=1) / t[window][-1]
    np.testing.assert_allclose(mean, forced.static, rtol=0, atol=1e-6 * np.abs(forced.coordinates).max())


def test_vri_bounds_the_free_response_of_a_time_integration():
    """The physical meaning of Eq. 51 (no static force, no damping): from initial conditions
    of the stated sizes, ``||x0|| = c1``, ``||v0|| = c2``, the free response obeys
    ``max_t |P_i(t)| <= VRI_i``. Reference: the exact state-space propagator over 20 periods of
    the slowest mode, from 10 random initial conditions and the 24 worst-case ones
    (``x0``, ``v0`` along row j of ``Phi^-1``); tolerance 1e-9 relative. The bound is also not
    vacuous: the largest response reaches at least 25 % of it in every direction."""
    M, K = coupled_system()
    model = spm_vib.StructuralModel("overall", M, K, np.zeros((6, 6)), np.eye(6), np.zeros(6), np.zeros(6))
    c1, c2 = 0.01, 0.2
    vri = np.array(list(model.vri(c1=c1, c2=c2).values()))
    _, Phi = scipy.linalg.eigh(K, M)
    rows = np.linalg.inv(Phi)
    rows /= np.linalg.norm(rows, axis=1, keepdims=True)
    rng = np.random.default_rng(8)
    random_x, random_v = rng.normal(size=(6, 10)), rng.normal(size=(6, 10))
    x0 = np.hstack([rows.T, np.zeros((6, 6)), rows.T, rows.T, random_x / np.linalg.norm(random_x, axis=0)]) * c1
    v0 = np.hstack([np.zeros((6, 6)), rows.T, rows.T, -rows.T, random_v / np.linalg.norm(random_v, axis=0)]) * c2
    period = 2 * np.pi / 10.0
    x = propagate(M, np.zeros((6, 6)), K, x0, v0, period / 200, 20 * 200)
    peak = np.abs(x).max(axis=(0, 2))
    assert np.all(peak <= vri * (1 + 1e-9)), (peak, vri)
    assert np.all(peak >= 0.25 * vri), (peak, vri)


# --- 4. frequencies in Hz against the period of a time integration ---------------------------


def test_frequencies_hz_are_one_over_the_simulated_period():
    """For every mode of gough_stewart and tricept at home, the free response of ``M x'' + K x = 0``
    (the model's M, K; exact state-space propagator, 200 samples per period) started from the
    mode shape has the period ``1 / frequencies_hz`` (s), measured from its zero crossings over
    6 periods: 1e-8 relative (measured ~1e-15). With the model's proportional damping (gough_stewart: the same
    c/k on every wrench) the zero crossings give ``1 / damped_frequencies_hz``: 1e-8 relative."""
    for name in ("gough_stewart", "tricept"):
        model = spm_vib.vibration_model(robot(name))
        modes = model.modes()
        for k, f_hz in enumerate(modes.frequencies_hz):
            shape = modes.shapes[:, k]
            assert measured_period(model.M, np.zeros((6, 6)), model.K, shape, 1.0 / f_hz) == pytest.approx(1.0 / f_hz, rel=1e-8)
    model = spm_vib.vibration_model(robot("gough_stewart"))
    assert model.modes().damping_coupling < 1e-9
    damped = model.damped_modes()
    assert not np.any(damped.overdamped) and np.all(damped.damping_ratio > 1e-3)
    for k, f_hz in enumerate(damped.damped_frequencies_hz):
        period = measured_period(model.M, model.C, model.K, model.modes().shapes[:, k], 1.0 / f_hz)
        assert period == pytest.approx(1.0 / f_hz, rel=1e-8)


def test_sweep_frequencies_hz_are_one_over_the_simulated_period():
    """``sweep_poses`` at two random gough_stewart poses: each of its six ``frequencies_hz`` is
    one over the period measured from the zero crossings of an exact time integration (the
    per-pose model's M, K, started from the mode shape, undamped): 1e-8 relative."""
    mechanism = robot("gough_stewart")
    cases = assembled_poses("gough_stewart")[:2]
    targets = [case.target for case in cases]
    result = sweep_poses(mechanism, targets, progress=False)
    assert np.all(result.ok)
    for case, frequencies in zip(cases, result.frequencies_hz):
        model = spm_vib.vibration_model(mechanism, configuration=case.config)
        w2, shapes = scipy.linalg.eigh(model.K, model.M)
        for k in range(6):
            period = measured_period(model.M, np.zeros((6, 6)), model.K, shapes[:, k], 2 * np.pi / np.sqrt(w2[k]))
            assert frequencies[k] == pytest.approx(1.0 / period, rel=1e-8), k


# --- 2. the sign of gravity: Pinocchio's generalised gravity on the constrained tree ----------


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_gravity_force_equals_pinocchio_generalised_gravity_on_the_constrained_tree(name):
    """``gravity_force`` on the followable twists equals ``G^T (-g_tree)``: ``g_tree`` is
    ``pin.computeGeneralizedGravity`` of the whole tree (a copy of the model with a tilted
    gravity, so every component counts), ``G`` the tree velocities of a platform twist from
    Pinocchio's closure Jacobian (``ClosedLoopTree.velocity_basis``); at home and two random
    poses, 1e-9 relative. The sign is physical: lowering the platform (``q_dot`` along -z) is
    where gravity does positive work."""
    mechanism = robot(name)
    tree = ClosedLoopTree(mechanism)
    gravity = np.array([0.7, -0.4, -9.81])
    tilted = pin.Model(mechanism.model)
    tilted.gravity = pin.Motion(gravity, np.zeros(3))
    data = tilted.createData()
    for configuration in (mechanism.home, *(p.config for p in assembled_poses(name)[:2])):
        model = spm_vib.vibration_model(mechanism, configuration=configuration, gravity=gravity)
        T, G = tree.velocity_basis(configuration.q)
        reference = G.T @ -pin.computeGeneralizedGravity(tilted, data, configuration.q)
        np.testing.assert_allclose(T.T @ model.gravity_force, T.T @ reference, rtol=0, atol=1e-9 * np.linalg.norm(reference))
        np.testing.assert_allclose(T @ (T.T @ model.gravity_force), reference, rtol=0, atol=1e-9 * np.linalg.norm(reference))
        down = T @ np.linalg.lstsq(T, np.array([0, 0, 0, 0, 0, -1.0]), rcond=None)[0]  # followable, mostly downwards
        assert down[5] < 0 and model.gravity_force @ down > 0


# --- 3. the clearance force, overall and ideal ----------------------------------------------

CLEARANCES = (1.0e-5, 2.0e-5, 0.5e-5, 3.0e-5, 1.5e-5, 0.8e-5)
STIFFNESS_FACTORS = (1.0, 1.3, 0.7, 1.1, 0.9, 1.2)


@pytest.fixture(scope="module")
def distinct_clearance_robots(tmp_path_factory) -> dict[str, tuple[Mechanism, dict]]:
    """gough_stewart and tricept with a different clearance and stiffness on every wrench:
    ``{name: (mechanism, spec mapping as written)}``."""
    robots = {}
    for name in ("gough_stewart", "tricept"):
        urdf, spec = read_robot(name)
        for wrench, clearance, factor in zip(spec["wrenches"], CLEARANCES, STIFFNESS_FACTORS):
            wrench["clearance"] = clearance
            wrench["stiffness"] = float(wrench["stiffness"]) * factor
        path = write_robot_copy(tmp_path_factory.mktemp(name), name, spec, urdf)
        robots[name] = (spm_vib.load_robot(str(path)), yaml.safe_load(path.read_text()))
    return robots


def _frame_position(model: pin.Model, data: pin.Data, name: str) -> np.ndarray:
    return data.oMf[model.getFrameId(name)].translation.copy()


def actuation_geometry(mechanism: Mechanism, spec: dict, q: np.ndarray) -> tuple[np.ndarray, list[dict]]:
    """From Pinocchio's frame placements at ``q`` and the spec's frame names only: the platform
    mass centre, and per actuation wrench (a force along ``direction.from -> to`` through
    ``point``) its base point ``from``, its platform point, its unit direction, its deformation
    row ``[(p - c) x u; u]`` (the rate ``u . v_p`` of the force line's length per
    ``q_dot = [w; v_c]``), stiffness and clearance."""
    model = mechanism.model
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    platform_joint = model.frames[model.getFrameId(spec["platform"])].parentJoint
    com = data.oMi[platform_joint].act(model.inertias[platform_joint].lever)
    wrenches = []
    for wrench in spec["wrenches"]:
        if wrench["kind"] != "actuation":
            continue
        assert wrench["type"] == "force"
        base = _frame_position(model, data, wrench["direction"]["from"])
        point = _frame_position(model, data, wrench["point"])
        u = _frame_position(model, data, wrench["direction"]["to"]) - base
        u /= np.linalg.norm(u)
        row = np.concatenate([np.cross(point - com, u), u])
        wrenches.append({"base": base, "point": point, "row": row, "k": float(wrench["stiffness"]), "l": float(wrench["clearance"])})
    return com, wrenches


def leg_stretch(com: np.ndarray, wrenches: list[dict], q: np.ndarray) -> np.ndarray:
    """First-order change of each force line's length ``|p - base|`` when the platform moves
    rigidly by ``q`` (rotation ``exp3(q[:3])`` about the mass centre, mass-centre translation
    ``q[3:]``): the central difference ``(s(q) - s(-q)) / 2`` of the moved geometry, free of the
    second-order terms."""

    def lengths(q: np.ndarray) -> np.ndarray:
        R = pin.exp3(q[0:3])
        return np.array([np.linalg.norm(com + q[3:6] + R @ (w["point"] - com) - w["base"]) for w in wrenches])

    return 0.5 * (lengths(q) - lengths(-q))


def test_overall_clearance_force_from_unit_wrenches_and_its_static_offset(distinct_clearance_robots):
    """gough_stewart (six actuation forces) with a different clearance and stiffness per leg,
    at home and a random pose, gravity off: ``clearance_force`` equals
    ``sum_n k_n l_n [(p_n - c) x u_n; u_n]`` from the spec's numbers and Pinocchio's frame
    placements, 1e-9 relative; and physically, the static offset ``K^-1 F_cle`` stretches every
    leg (along the spec's direction, from its base U joint to the platform) by its own
    clearance, opening the gap: 1e-6 of the largest clearance (measured on the moved
    geometry, :func:`leg_stretch`)."""
    mechanism, spec = distinct_clearance_robots["gough_stewart"]
    for configuration in (mechanism.home, assembled_poses("gough_stewart")[3].config):
        model = spm_vib.vibration_model(mechanism, configuration=configuration, gravity=np.zeros(3))
        com, wrenches = actuation_geometry(mechanism, spec, configuration.q)
        assert len(wrenches) == 6
        reference = sum(w["k"] * w["l"] * w["row"] for w in wrenches)
        np.testing.assert_allclose(model.clearance_force, reference, rtol=0, atol=1e-9 * np.linalg.norm(reference))
        offset = np.linalg.solve(model.K, model.static_force())
        clearances = np.array([w["l"] for w in wrenches])
        np.testing.assert_allclose(leg_stretch(com, wrenches, offset), clearances, rtol=0, atol=1e-6 * clearances.max())


def test_ideal_clearance_force_has_the_actuation_stiffness(distinct_clearance_robots):
    """tricept (3 UPS actuation legs + a PU constraint chain) with a different clearance and
    stiffness per wrench, at home and a random pose, gravity off: the ideal model's basis spans
    Pinocchio's followable twists (``ClosedLoopTree.velocity_basis``, 1e-9), its
    ``clearance_force`` is ``basis^T sum_act k_n l_n [(p_n - c) x u_n; u_n]`` (actuation
    wrenches only, the spec's numbers, Pinocchio's frame placements; 1e-9 relative), and its
    static offset stretches each actuated leg by its own clearance (1e-6 of the largest)."""
    mechanism, spec = distinct_clearance_robots["tricept"]
    tree = ClosedLoopTree(mechanism)
    for configuration in (mechanism.home, assembled_poses("tricept")[3].config):
        ideal = spm_vib.vibration_model(mechanism, configuration=configuration, gravity=np.zeros(3)).ideal()
        T, _ = tree.velocity_basis(configuration.q)
        basis = ideal.basis
        assert basis.shape == T.shape == (6, 3)
        assert np.linalg.norm(T - basis @ np.linalg.lstsq(basis, T, rcond=None)[0]) < 1e-9
        com, wrenches = actuation_geometry(mechanism, spec, configuration.q)
        assert len(wrenches) == 3
        reference = basis.T @ sum(w["k"] * w["l"] * w["row"] for w in wrenches)
        np.testing.assert_allclose(ideal.clearance_force, reference, rtol=0, atol=1e-9 * np.linalg.norm(reference))
        offset = basis @ np.linalg.solve(ideal.K, ideal.static_force())
        clearances = np.array([w["l"] for w in wrenches])
        np.testing.assert_allclose(leg_stretch(com, wrenches, offset), clearances, rtol=0, atol=1e-6 * clearances.max())


# --- 5. a platform load against Pinocchio's constrained forward dynamics ----------------------


def pinocchio_loaded_acceleration(
    mechanism: Mechanism, tree: ClosedLoopTree, q: np.ndarray, q_dot: np.ndarray, forces: np.ndarray, load: np.ndarray
) -> np.ndarray:
    """``q_ddot = [alpha; a_c]`` of the platform from Pinocchio's constrained forward dynamics
    (``lcaba``) with the load ``[f; m_o]`` (world axes, moment about the world origin) as an
    external force on the platform joint, expressed in its LOCAL frame. ``lcaba`` takes no
    ``fext``, so the force enters as ``tau_ext = J_local^T f_local``; that this is Pinocchio's
    ``fext`` is checked on the tree's inverse dynamics (``pin.rnea`` with ``fext`` equals
    ``pin.rnea`` minus ``tau_ext``, 1e-9; ``aba`` cannot be used, the Tricept's PU chain has a
    massless tip link)."""
    model = mechanism.model
    data = model.createData()
    joint = mechanism.platform_joint_id
    _, G = tree.velocity_basis(q)
    v = G @ q_dot
    tau = np.zeros(model.nv)
    tau[list(mechanism.actuated_v_indices)] = forces
    pin.forwardKinematics(model, data, q)
    placement = data.oMi[joint].copy()
    f_local = placement.actInv(pin.Force(load[0:3], load[3:6]))
    tau_ext = pin.computeJointJacobian(model, data, q, joint).T @ f_local.vector
    fext = pin.StdVec_Force()
    for _ in range(model.njoints):
        fext.append(pin.Force.Zero())
    fext[joint] = f_local
    a_any = np.random.default_rng(0).normal(size=model.nv)
    with_fext = pin.rnea(model, model.createData(), q, v, a_any, fext)
    as_torque = pin.rnea(model, model.createData(), q, v, a_any) - tau_ext
    assert np.linalg.norm(with_fext - as_torque) <= 1e-9 * np.linalg.norm(with_fext)
    a = tree.forward_dynamics(q, v, tau + tau_ext)
    i = model.idx_vs[joint]
    r_com = placement.act(model.inertias[joint].lever)
    return platform_state_from_pinocchio(placement, r_com, v[i : i + 6], a[i : i + 6], tree.mechanism.robot_axes)[1]


@pytest.mark.parametrize("name", ["gough_stewart", "tricept"])
def test_platform_load_matches_pinocchio_constrained_dynamics(name):
    """``platform_acceleration(..., load=[f; m_o])`` equals Pinocchio's constrained forward
    dynamics with the same external force on the platform joint (LOCAL frame, see
    :func:`pinocchio_loaded_acceleration`), for random followable velocities, actuator forces and
    loads with a nonzero moment, at 3 poses: 1e-6 relative (measured ~1e-11; lcaba's proximal
    solver converges to about that). The load moves the acceleration by
    far more than that, and the load with force and moment swapped misses by far more."""
    mechanism = robot(name)
    tree = ClosedLoopTree(mechanism)
    gravity = np.array(mechanism.model.gravity.linear)
    rng = np.random.default_rng(21)
    n_act = len(mechanism.actuated_v_indices)
    for case in assembled_poses(name)[:3]:
        T = case.kin.followable_basis
        q_dot = T @ rng.normal(scale=1.0, size=T.shape[1])
        forces = rng.normal(scale=100.0, size=n_act)
        load = np.concatenate([rng.normal(scale=200.0, size=3), rng.normal(scale=40.0, size=3)])
        reference = pinocchio_loaded_acceleration(mechanism, tree, case.config.q, q_dot, forces, load)
        ours = platform_acceleration(case.kin, q_dot, forces, gravity, load)
        error = np.linalg.norm(ours - reference)
        assert error <= 1e-6 * np.linalg.norm(reference)
        unloaded = platform_acceleration(case.kin, q_dot, forces, gravity)
        assert np.linalg.norm(unloaded - reference) > 1e-2 * np.linalg.norm(reference)
        swapped = platform_acceleration(case.kin, q_dot, forces, gravity, np.concatenate([load[3:6], load[0:3]]))
        assert np.linalg.norm(swapped - reference) > 0.1 * np.linalg.norm(reference)


# --- 6. command-line options change what they must ------------------------------------------

CLI_ROBOT = "tricept"  # its ideal model has 3 DOFs, not 6: a field of the wrong model shows
CLI_POSE = {"tool_x": 0.011, "tool_y": -0.007, "tool_z": 1.21}  # off the symmetric home: distinct frequencies
CLI_NORMALISATIONS = ("unit", "mass")
#: Every field of ``modes --json`` (besides the ideal model's ``basis``), each checked below.
JSON_FIELDS = {
    "robot",
    "model",
    "rows",
    "pose",
    "independent_coordinates",
    "coordinates",
    "frequencies_hz",
    "damped_frequencies_hz",
    "damping_ratios",
    "overdamped",
    "dominant_directions",
    "mode_shapes",
    "mode_shape_normalisation",
    "vri",
    "mass_matrix",
    "stiffness_matrix",
    "damping_matrix",
    "matrix_coordinates",
    "metric",
    "metric_note",
    "characteristic_length_m",
    "coordinate_axes",
}
MATRIX_COORDINATES = {"overall": "platform q", "ideal": "ideal x, q = basis @ x", "compliant": "compliant x = [q; internal], q = basis @ x"}


@pytest.fixture(scope="module")
def cli_runs(tmp_path_factory) -> dict[tuple[str, str, str], object]:
    """``spm-vib modes --json`` and ``spm-vib map --out`` for every model of :data:`CLI_MODELS`
    and both normalisations, run together: ``{(command, model, normalisation): result}``; a map
    result carries its ``.npz`` path as ``result.npz``."""
    tmp = tmp_path_factory.mktemp("cli_references")
    pose = ",".join(f"{k}={v}" for k, v in CLI_POSE.items())
    keys, argvs = [], []
    for model in CLI_MODELS:
        for normalisation in CLI_NORMALISATIONS:
            keys.append(("modes", model, normalisation))
            argvs.append(["modes", CLI_ROBOT, "--pose", pose, "--model", model, "--normalisation", normalisation, "--json"])
            keys.append(("map", model, normalisation))
            argvs.append(["map", CLI_ROBOT, "--grid", "2", "--model", model, "--normalisation", normalisation, "--out", tmp / f"{model}_{normalisation}.npz"])
    results = dict(zip(keys, run_many(argvs, cwd=tmp)))
    for (command, model, normalisation), result in results.items():
        assert result.returncode == 0, (command, model, normalisation, result.stderr)
        if command == "map":
            result.npz = tmp / f"{model}_{normalisation}.npz"
    return results


def state_space_damping(M: np.ndarray, K: np.ndarray, C: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    """Sorted damped frequencies (Hz; 0 for an over-damped mode) and sorted damping ratios from
    the eigenvalues of ``[[0, I], [-M^-1 K, -M^-1 C]]`` (``scipy.linalg.eig``), and the number of
    over-damped modes (at most one here, so its two real eigenvalues pair themselves)."""
    n = M.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    eigenvalues = scipy.linalg.eig(A, right=False)
    real = eigenvalues[np.abs(eigenvalues.imag) <= 1e-9 * np.abs(eigenvalues)].real
    upper = eigenvalues[eigenvalues.imag > 1e-9 * np.abs(eigenvalues)]
    assert real.size in (0, 2) and upper.size + real.size // 2 == n
    frequencies = list(upper.imag / (2 * np.pi))
    ratios = list(-upper.real / np.abs(upper))
    if real.size:
        frequencies.append(0.0)
        ratios.append(-real.sum() / (2 * np.sqrt(real.prod())))
    return np.sort(frequencies), np.sort(ratios), real.size // 2


@pytest.mark.slow
@pytest.mark.parametrize("model_kind", CLI_MODELS)
def test_cli_modes_json_fields_belong_to_the_chosen_model(cli_runs, model_kind):
    """``spm-vib modes tricept --model M --normalisation N --json`` for each model and both
    normalisations. From the JSON's own M, K, C: the frequencies are ``sqrt(eig(K, M)) / 2 pi``
    (scipy, 1e-9 relative); the damped frequencies and damping ratios are those of the exact
    state-space eigenvalues (``scipy.linalg.eig`` of the companion matrix, 1e-8); the mode shapes
    solve ``K u = w^2 M u`` with the declared normalisation (1e-8); the VRI is Eq. 51 worked from
    them (:func:`eq51`, static force from the API model; 1e-8 relative to the largest) and
    changes with ``--normalisation``. M, K, C, basis and the dimension are the chosen model's
    (the API's ``structural(M)``, 1e-12)."""
    api = spm_vib.vibration_model(robot(CLI_ROBOT), CLI_POSE).structural(model_kind)
    vris = {}
    for normalisation in CLI_NORMALISATIONS:
        data = json.loads(cli_runs["modes", model_kind, normalisation].stdout)
        assert set(data) - {"basis"} == JSON_FIELDS, "a new --json field: check it belongs to the model here"
        assert data["robot"] == CLI_ROBOT and data["rows"] == "paper" and data["coordinates"] == list(DIRECTION_NAMES)
        assert data["model"] == model_kind and data["mode_shape_normalisation"] == normalisation
        assert data["matrix_coordinates"] == MATRIX_COORDINATES[model_kind]
        assert data["metric"] == "mechanism" and data["metric_note"] is None
        assert data["independent_coordinates"] == pytest.approx(CLI_POSE, abs=1e-10)
        for name, value in CLI_POSE.items():
            assert data["pose"][name] == pytest.approx(value, abs=1e-10)
        M, K, C = (np.array(data[key]) for key in ("mass_matrix", "stiffness_matrix", "damping_matrix"))
        n = api.n
        assert M.shape == K.shape == C.shape == (n, n)
        for ours, theirs in ((M, api.M), (K, api.K), (C, api.C)):
            np.testing.assert_allclose(ours, theirs, rtol=1e-12, atol=1e-12 * np.abs(theirs).max())
        basis = np.array(data["basis"]) if model_kind != "overall" else np.eye(6)
        assert ("basis" in data) == (model_kind != "overall")
        np.testing.assert_allclose(basis, api.basis, rtol=0, atol=1e-12)
        # frequencies
        w2 = scipy.linalg.eigh(K, M, eigvals_only=True)
        assert np.min(np.diff(w2)) > 1e-4 * w2[-1]  # distinct: the VRI is well defined
        np.testing.assert_allclose(data["frequencies_hz"], np.sqrt(w2) / (2 * np.pi), rtol=1e-9)
        # damped modes
        frequencies, ratios, n_overdamped = state_space_damping(M, K, C)
        assert len(data["damped_frequencies_hz"]) == len(data["damping_ratios"]) == len(data["overdamped"]) == n
        np.testing.assert_allclose(np.sort(data["damped_frequencies_hz"]), frequencies, rtol=1e-8, atol=1e-9 * frequencies.max())
        np.testing.assert_allclose(np.sort(data["damping_ratios"]), ratios, rtol=1e-8)
        assert sum(data["overdamped"]) == n_overdamped
        assert data["overdamped"] == [f == 0.0 for f in data["damped_frequencies_hz"]]
        # mode shapes, in the model's coordinates
        shapes = np.array(data["mode_shapes"])
        assert shapes.shape == (6, n)
        Phi = np.linalg.lstsq(basis, shapes, rcond=None)[0]
        np.testing.assert_allclose(basis @ Phi, shapes, rtol=0, atol=1e-10 * np.abs(shapes).max())
        np.testing.assert_allclose(K @ Phi, M @ Phi * w2, rtol=0, atol=1e-8 * np.abs(K @ Phi).max())
        if normalisation == "unit":
            np.testing.assert_allclose(np.linalg.norm(Phi, axis=0), 1.0, rtol=1e-9)
        else:
            np.testing.assert_allclose(Phi.T @ M @ Phi, np.eye(n), rtol=0, atol=1e-8)
        # dominant: largest displacement, a rotation counted at the characteristic length
        lengths = np.abs(shapes) * np.array([data["characteristic_length_m"]] * 3 + [1.0] * 3)[:, None]
        assert data["dominant_directions"] == [DIRECTION_NAMES[int(np.argmax(lengths[:, k]))] for k in range(n)]
        # the VRI of this normalisation
        assert list(data["vri"]) == list(DIRECTION_NAMES)
        expected = eq51(M, K, api.static_force(), 1.0, 1.0, normalisation, "subtract", basis)
        vris[normalisation] = np.array(list(data["vri"].values()))
        np.testing.assert_allclose(vris[normalisation], expected, rtol=0, atol=1e-8 * expected.max())
    assert np.max(np.abs(vris["unit"] - vris["mass"])) > 0.1 * vris["unit"].max()


@pytest.mark.slow
@pytest.mark.parametrize("model_kind", CLI_MODELS)
def test_cli_map_normalise_changes_the_vri(cli_runs, model_kind):
    """``spm-vib map tricept --grid 2 --model M --normalisation N --out F.npz``: the saved VRI of
    every pose equals the API's ``vibration_model(robot, target).structural(M).vri(
    normalisation=N)`` at the saved targets (1e-7 relative to the largest: the batched and
    per-pose paths agree to about 1e-9), the printed global VRI is their maximum (6 digits),
    the file declares the normalisation, and unit and mass maps differ."""
    mechanism = robot(CLI_ROBOT)
    maps = {}
    for normalisation in CLI_NORMALISATIONS:
        result = cli_runs["map", model_kind, normalisation]
        saved = SweepResult.load_npz(result.npz)
        assert saved.mode_shape_normalisation == normalisation and saved.model == model_kind
        assert np.all(saved.ok) and saved.n_poses == 4
        expected = np.array(
            [list(spm_vib.vibration_model(mechanism, target).structural(model_kind).vri(normalisation=normalisation).values()) for target in saved.targets]
        )
        np.testing.assert_allclose(saved.vri, expected, rtol=0, atol=1e-7 * expected.max())
        for column, direction in enumerate(DIRECTION_NAMES):
            line = next(line for line in result.stdout.splitlines() if line.strip().startswith(direction))
            assert float(line.split()[1]) == pytest.approx(expected[:, column].max(), rel=1e-6, abs=1e-6 * expected.max())
        maps[normalisation] = saved.vri
    assert np.max(np.abs(maps["unit"] - maps["mass"])) > 0.1 * maps["unit"].max()
