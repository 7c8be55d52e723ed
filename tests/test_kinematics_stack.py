"""The stacked kinematics, deformation rows, mass matrix and gravity (N poses at once) against
independent references, and against the one-pose path they replace.

References (none shares code with spm_vib's screws): Pinocchio's closed-loop tree
(``spm_vib.checks.pinocchio_reference.ClosedLoopTree``: the closure Jacobians of Pinocchio's own
constraint models give the tree velocity ``v = G q_dot`` of a followable platform velocity and
the followable basis ``T``), ``pin.crba`` and ``pin.computeGeneralizedGravity`` of the tree,
central finite differences of Pinocchio's frame placements along ``v``, and closed forms from
Pinocchio's forward kinematics. Each test states its tolerance.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import pinocchio as pin
import pytest
import scipy.linalg
from _helpers import sample_targets

import spm_vib
from spm_vib.base.conventions import RANK_RATIO
from spm_vib.base.errors import NonFiniteResultError, SingularPoseError, SpmVibError, UnstableModelError
from spm_vib.checks.pinocchio_reference import ClosedLoopTree
from spm_vib.mechanism.assembly import Configuration, assemble
from spm_vib.mechanism.dynamics import gravity_vector, mass_matrix
from spm_vib.mechanism.kinematics import KinematicsStack, kinematics_stack, mechanism_kinematics, tree_arrays
from spm_vib.mechanism.wrench_system import deformation_jacobian, deformation_jacobians, full_rank, missing_stiffness, stiffness_failures
from spm_vib.numerics.stacked_linalg import full_rank_by_svd, inverses, null_space, row_null_space

NAMES = spm_vib.bundled_robot_names()
N_STACK = 5
#: Physics identities on exact quantities (rates, closure equations, M, G): relative to the scale.
TIGHT = 1e-9
#: The stack against the one-pose path: the same formulas on the same numbers, batched.
SAME = 1e-12
#: Central differences with step H: truncation H^2 ~ 1e-12, round-off ~1e-16 / H ~ 1e-10.
H = 1e-6
FD_TOL = 1e-7


@functools.cache
def _robot(name: str):
    return spm_vib.load_robot(name)


@functools.cache
def _configurations(name: str) -> tuple[Configuration, ...]:
    """Up to :data:`N_STACK` seeded poses in the workspace, assembled warm-started one after
    the other (poses that do not assemble are left out), and home."""
    mechanism = _robot(name)
    configurations, q = [mechanism.home], mechanism.home.q
    for target, _ in sample_targets(mechanism, N_STACK, seed=4242):
        try:
            configuration = assemble(mechanism, target, initial_q=q)
        except SpmVibError:
            continue
        configurations.append(configuration)
        q = configuration.q
    return tuple(configurations)


@functools.cache
def _stack(name: str) -> KinematicsStack:
    mechanism, configurations = _robot(name), _configurations(name)
    placements, screws = tree_arrays(mechanism, np.array([c.q for c in configurations]))
    return kinematics_stack(mechanism, placements, screws, configurations=configurations)


@functools.cache
def _tree(name: str) -> ClosedLoopTree:
    return ClosedLoopTree(_robot(name))


def _followable(name: str, i: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A random followable platform velocity ``q_dot`` at pose ``i`` and its tree velocity
    ``v = G q_dot``, both from Pinocchio's closure Jacobians."""
    T, G = _tree(name).velocity_basis(_configurations(name)[i].q)
    q_dot = T @ rng.standard_normal(T.shape[1])
    return q_dot, G @ q_dot


# --- the stack is the one-pose path, pose by pose ---------------------------------------------


@pytest.mark.parametrize("name", NAMES)
def test_stack_gives_the_one_pose_results(name):
    """Every pose of the stack (``at(i)``, J of both row kinds, M, G) equals
    ``mechanism_kinematics`` and the one-pose functions at that configuration, to 1e-12 relative."""
    mechanism, stack = _robot(name), _stack(name)
    assert stack.n_poses == len(_configurations(name)) and all(f is None for f in stack.failures)
    M, G = mass_matrix(stack), gravity_vector(stack)
    rows = {kind: deformation_jacobians(stack, kind) for kind in ("paper", "reciprocal")}
    for i, configuration in enumerate(_configurations(name)):
        one, at = mechanism_kinematics(mechanism, configuration), stack.at(i)
        assert at.label == one.label == f"{name} at {configuration.pose}"

        def close(a, b, what, i=i):
            np.testing.assert_allclose(a, b, rtol=0, atol=SAME * max(1.0, float(np.max(np.abs(b)))), err_msg=f"{name} pose {i}: {what}")

        close(at.J_p, one.J_p, "J_p")
        for c_at, c_one in zip(at.chains, one.chains):
            for field in ("screws", "inverse", "projector", "link_maps", "closure_matrix", "closure_platform"):
                close(getattr(c_at, field), getattr(c_one, field), f"{c_one.chain.name}.{field}")
            assert c_at.twist_system.shape == c_one.twist_system.shape and c_at.motions.shape == c_one.motions.shape
        for b_at, b_one in zip(at.bodies, one.bodies):
            assert b_at.name == b_one.name
            close(b_at.twist_map, b_one.twist_map, f"{b_one.name} twist map")
        T_at, T_one = at.followable_basis, one.followable_basis
        assert T_at.shape == T_one.shape
        close(T_at @ T_at.T, T_one @ T_one.T, "followable projector")
        close(M[i], mass_matrix(one), "M")
        close(G[i], gravity_vector(one), "G")
        for kind, (J, failures) in rows.items():
            assert failures[i] is None
            close(J[i], deformation_jacobian(one, kind), f"J {kind}")


# --- against Pinocchio -------------------------------------------------------------------------


@pytest.mark.parametrize("name", NAMES)
def test_platform_twist_map_is_the_rigid_body_formula(name):
    """``J_p q_dot = [R0 w; R0 v_c + (R0 w) x (0 - c)]`` with the mass centre ``c`` from
    Pinocchio's forward kinematics (``oMi`` of the free-flyer acting on the lever), 1e-12."""
    mechanism, stack = _robot(name), _stack(name)
    data = mechanism.model.createData()
    R0 = mechanism.robot_axes
    lever = mechanism.model.inertias[mechanism.platform_joint_id].lever
    rng = np.random.default_rng(1)
    for i, configuration in enumerate(_configurations(name)):
        pin.forwardKinematics(mechanism.model, data, configuration.q)
        c = data.oMi[mechanism.platform_joint_id].act(lever)
        q_dot = rng.standard_normal(6)
        w, v_c = R0 @ q_dot[0:3], R0 @ q_dot[3:6]
        np.testing.assert_allclose(stack.J_p[i] @ q_dot, np.concatenate([w, v_c + np.cross(w, -c)]), rtol=0, atol=1e-12 * (1 + np.linalg.norm(c)))


@pytest.mark.parametrize("name", NAMES)
def test_chain_rates_are_the_closed_loop_tree_rates(name):
    """For a followable ``q_dot`` (Pinocchio's closure Jacobians) and ``V = J_p q_dot``: every
    chain's rates ``theta = inverse V`` are the joint rates of the tree velocity ``v = G q_dot``
    Pinocchio's constrained tree moves with, satisfy the closure equations ``A theta = B V`` and
    (serial chains) ``J_i theta = V``, and ``P V = V``; 1e-9 relative to ``|v|``."""
    stack = _stack(name)
    rng = np.random.default_rng(2)
    for i in range(stack.n_poses):
        q_dot, v = _followable(name, i, rng)
        V = stack.J_p[i] @ q_dot
        scale = TIGHT * (np.linalg.norm(v) + np.linalg.norm(V))
        for chain in stack.chains:
            theta = chain.inverse[i] @ V
            n = chain.chain.n_joints
            np.testing.assert_allclose(theta[:n], v[list(chain.chain.v_indices)], rtol=0, atol=scale, err_msg=f"{name} pose {i} {chain.chain.name}")
            np.testing.assert_allclose(chain.closure_matrix[i] @ theta, chain.closure_platform @ V, rtol=0, atol=scale)
            np.testing.assert_allclose(chain.projector[i] @ V, V, rtol=0, atol=scale)
            if chain.chain.is_serial_with_one_closure and chain.chain.primary_closure.on_platform:
                np.testing.assert_allclose(chain.screws[i] @ theta, V, rtol=0, atol=scale)
        T_ref, _ = _tree(name).velocity_basis(_configurations(name)[i].q)
        T, d = stack.followable[0][i], stack.followable[1][i]
        assert d == T_ref.shape[1] and np.allclose(T[:, d:], 0.0)
        np.testing.assert_allclose(T[:, :d] @ T[:, :d].T, T_ref @ T_ref.T, rtol=0, atol=1e-8)


@pytest.mark.parametrize("name", NAMES)
def test_body_twist_maps_match_finite_differences_of_pinocchio_placements(name):
    """Every body's ``twist_maps @ q_dot`` (the platform's and every massive link's, Eq. 5, 9)
    equals the world twist ``[w; v_o]`` read from Pinocchio's placements of its body frame at
    ``pin.integrate(q, +-H v)``, ``v = G q_dot`` (a closed motion to first order): central
    differences, 1e-7 relative."""
    mechanism, stack = _robot(name), _stack(name)
    model = mechanism.model
    data = model.createData()
    rng = np.random.default_rng(3)
    frames = [model.getFrameId(body.name, pin.BODY) for body in stack.at(0).bodies]
    for i, configuration in enumerate(_configurations(name)):
        q_dot, v = _followable(name, i, rng)
        placements = []
        for q in (configuration.q, pin.integrate(model, configuration.q, H * v), pin.integrate(model, configuration.q, -H * v)):
            pin.framesForwardKinematics(model, data, q)
            placements.append([data.oMf[f].copy() for f in frames])
        for b, (at, plus, minus) in enumerate(zip(*placements)):
            w = pin.log3(plus.rotation @ minus.rotation.T) / (2 * H)
            p_dot = (plus.translation - minus.translation) / (2 * H)
            twist = np.concatenate([w, p_dot - np.cross(w, at.translation)])  # v_o = v_p + w x (0 - p)
            np.testing.assert_allclose(
                stack.twist_maps[i, b] @ q_dot, twist, rtol=0, atol=FD_TOL * (1 + np.linalg.norm(twist)), err_msg=f"{name} pose {i} body {b}"
            )


@pytest.mark.parametrize("name", NAMES)
def test_mass_matrix_is_crba_of_the_constrained_tree(name):
    """``T^T M T = T^T G^T M_tree G T``, ``M_tree`` from ``pin.crba`` and ``T``, ``G`` from
    Pinocchio's closure Jacobians (``ClosedLoopTree.constrained_mass_matrix``), 1e-9 relative; M
    symmetric positive definite at every pose."""
    stack = _stack(name)
    M = mass_matrix(stack)
    for i, configuration in enumerate(_configurations(name)):
        T, M_ref = _tree(name).constrained_mass_matrix(configuration.q)
        assert np.linalg.norm(T.T @ (M[i] - M_ref) @ T) <= TIGHT * np.linalg.norm(T.T @ M_ref @ T)
        np.testing.assert_allclose(M[i], M[i].T, rtol=0, atol=1e-12 * np.linalg.norm(M[i]))
        assert np.linalg.eigvalsh(M[i])[0] > 0.0


@pytest.mark.parametrize("name", NAMES)
def test_gravity_vector_is_pinocchio_generalised_gravity_of_the_constrained_tree(name):
    """``T^T G_g = T^T G^T (-g_tree)``, ``g_tree`` = ``pin.computeGeneralizedGravity`` of the
    tree with a tilted gravity (every component counts), 1e-9 of the total weight times the
    robot's size (gravity may do no work on the followable motions, e.g. the planar 3-RRR)."""
    mechanism, stack = _robot(name), _stack(name)
    gravity = np.array([0.7, -0.4, -9.81])
    tilted = pin.Model(mechanism.model)
    tilted.gravity = pin.Motion(gravity, np.zeros(3))
    data = tilted.createData()
    G_stack = gravity_vector(stack, gravity)
    scale = TIGHT * float(np.sum(stack.masses)) * np.linalg.norm(gravity) * max(1.0, mechanism.size)
    for i, configuration in enumerate(_configurations(name)):
        T, G = _tree(name).velocity_basis(configuration.q)
        reference = G.T @ -pin.computeGeneralizedGravity(tilted, data, configuration.q)
        np.testing.assert_allclose(T.T @ G_stack[i], T.T @ reference, rtol=0, atol=scale)


@pytest.mark.parametrize("name", NAMES)
def test_joint_wrench_rows_and_constraint_rows_follow_the_wrench_definitions(name):
    """Row by row, against their definitions read on Pinocchio's closed-loop motion: an
    actuation row times a followable ``q_dot`` is its locked joint's rate in ``v = G q_dot``; a
    constraint row (paper or reciprocal) vanishes on every followable ``q_dot`` (a rigid
    constraint does no deformation along a motion the chains allow); 1e-9 relative."""
    mechanism, stack = _robot(name), _stack(name)
    rng = np.random.default_rng(5)
    J = {kind: deformation_jacobians(stack, kind)[0] for kind in ("paper", "reciprocal")}
    for i in range(stack.n_poses):
        q_dot, v = _followable(name, i, rng)
        scale = TIGHT * (np.linalg.norm(v) + np.linalg.norm(q_dot))
        for n, wrench in enumerate(mechanism.wrenches):
            chain = mechanism.chains[wrench.chain]
            if wrench.spec.kind == "actuation":
                np.testing.assert_allclose(J["paper"][i, n] @ q_dot, v[chain.v_indices[wrench.joint_position]], rtol=0, atol=scale)
            else:
                for kind in J:
                    assert abs(J[kind][i, n] @ q_dot) <= scale, (name, i, wrench.name, kind)


# --- failures: per pose, the one-pose path's errors, the others unaffected ---------------------


def _leg_collapsed(mechanism, configuration: Configuration, leg: int) -> Configuration:
    """``configuration`` with leg ``leg``'s prismatic joint set so that its spherical centre
    falls on its universal joint's centre: five revolute screws through one point and a prismatic
    one span 4 dimensions, the chain is singular (a configuration, not an assembled pose)."""
    model, data = mechanism.model, mechanism.model.createData()
    chain = mechanism.chains[leg]
    k = next(k for k, j in enumerate(chain.joint_ids) if model.joints[j].shortname().startswith("JointModelP"))

    def centres(q):
        pin.framesForwardKinematics(model, data, q)
        return data.oMi[chain.joint_ids[0]].translation.copy(), data.oMf[chain.chain_frame_id].translation.copy()

    q = configuration.q.copy()
    u, s0 = centres(q)
    q[chain.q_indices[k]] += 1.0
    axis = centres(q)[1] - s0
    q[chain.q_indices[k]] += -1.0 - axis @ (s0 - u) / (axis @ axis)
    return dataclasses.replace(configuration, q=q)


def test_mixed_stack_fails_pose_by_pose_with_the_one_pose_errors():
    """A Gough-Stewart stack of good poses, two singular configurations (leg 2 collapsed, then
    legs 4 and 1 collapsed: the first singular chain in chain order is named) and a pose with
    non-finite input: each failure is the error the one-pose path raises (type and message), the
    good poses' arrays equal a stack of the good poses alone (to 1e-15), every array is finite,
    the later stages run on the whole stack, and ``at`` raises a failed pose's error."""
    name = "gough_stewart"
    mechanism = _robot(name)
    good = _configurations(name)[:3]
    singular_a = _leg_collapsed(mechanism, good[1], 2)
    singular_b = _leg_collapsed(mechanism, _leg_collapsed(mechanism, good[2], 4), 1)
    order = [good[0], singular_a, good[1], singular_b, good[2], good[0]]
    placements, screws = tree_arrays(mechanism, np.array([c.q for c in order]))
    placements[5, 3, 0, 0] = np.nan
    stack = kinematics_stack(mechanism, placements, screws, configurations=order)
    for n in (1, 3):
        with pytest.raises(SingularPoseError) as expected:
            mechanism_kinematics(mechanism, order[n])
        assert type(stack.failures[n]) is SingularPoseError and str(stack.failures[n]) == str(expected.value)
        with pytest.raises(SingularPoseError, match="is singular"):
            stack.at(n)
    assert "'leg3'" in str(stack.failures[1]) and "'leg2'" in str(stack.failures[3])
    assert isinstance(stack.failures[5], NonFiniteResultError) and str(stack.failures[5]).startswith(f"{name} at {good[0].pose}: non-finite")
    assert [f is None for f in stack.failures] == [True, False, True, False, True, False] and list(stack.ok) == [True, False, True, False, True, False]
    clean = _stack(name)
    J, failures = deformation_jacobians(stack)
    assert failures == stack.failures
    assert stiffness_failures(stack, J, failures) == stack.failures
    M, G, J_clean = mass_matrix(stack), gravity_vector(stack), deformation_jacobians(clean)[0]
    for array in (M, G, J, stack.twist_maps, *(c.inverse for c in stack.chains), stack.followable[0]):
        assert np.all(np.isfinite(array))
    assert np.all(np.linalg.eigvalsh(M)[:, 0] > 0.0)
    for n, i in ((0, 0), (2, 1), (4, 2)):
        np.testing.assert_allclose(M[n], mass_matrix(clean)[i], rtol=0, atol=1e-15 * np.linalg.norm(M[n]))
        np.testing.assert_allclose(J[n], J_clean[i], rtol=0, atol=1e-15 * np.linalg.norm(J[n]))
        np.testing.assert_allclose(stack.twist_maps[n], clean.twist_maps[i], rtol=0, atol=1e-15 * np.max(np.abs(stack.twist_maps[n])))


def test_stiffness_failures_give_the_one_pose_message_where_the_rows_lose_rank():
    """Deformation Jacobians made rank deficient at two poses (a row repeated; a row scaled to
    1e-12 of the others, below RANK_RATIO, which the certified bound cannot certify so the SVD
    decides): an :class:`UnstableModelError` with :func:`missing_stiffness`'s one-pose message
    there, ``None`` at the other poses (one scaled to 1e-6, ill-conditioned but of rank 6)."""
    name = "gough_stewart"
    mechanism, stack = _robot(name), _stack(name)
    J = deformation_jacobians(stack)[0].copy()
    J[1, 5] = J[1, 4]
    J[2, 0] *= 1e-12
    J[3, 0] *= 1e-6
    failures = stiffness_failures(stack, J)
    for n in (1, 2):
        one = missing_stiffness(mechanism_kinematics(mechanism, _configurations(name)[n]), J[n])
        assert type(failures[n]) is UnstableModelError and str(failures[n]) == one
    assert [f is None for f in failures] == [n not in (1, 2) for n in range(stack.n_poses)]
    assert list(full_rank(J)) == [np.linalg.svd(j, compute_uv=False)[-1] >= RANK_RATIO * np.linalg.svd(j, compute_uv=False)[0] for j in J]


@pytest.mark.parametrize("name", ["tricept", "delta"])
def test_stack_of_zero_poses_and_default_labels(name):
    """An empty stack gives empty arrays; without configurations a pose is named by its index."""
    mechanism = _robot(name)
    placements, screws = tree_arrays(mechanism, np.array([c.q for c in _configurations(name)[:2]]))
    empty = kinematics_stack(mechanism, placements[:0], screws[:0])
    assert empty.n_poses == 0 and mass_matrix(empty).shape == (0, 6, 6) and deformation_jacobians(empty)[0].shape == (0, len(mechanism.wrenches), 6)
    unnamed = kinematics_stack(mechanism, placements, screws)
    assert unnamed.label(1) == f"{name} at pose 1" and unnamed.at(1).configuration is None
    named = kinematics_stack(mechanism, placements, screws, labels=["a", "b"])
    assert named.at(0).label == "a"


# --- the stacked linear algebra -----------------------------------------------------------------


@pytest.mark.parametrize("name", NAMES)
def test_selected_poses_are_the_stack_of_those_poses(name):
    """``select(rows)`` equals ``kinematics_stack`` of those configurations alone (the same
    numbers: every per-pose array, chain and failure, in the order of ``rows``)."""
    mechanism, stack, configurations = _robot(name), _stack(name), _configurations(name)
    rows = np.arange(len(configurations))[::-2]
    selected = stack.select(rows)
    placements, screws = tree_arrays(mechanism, np.array([configurations[i].q for i in rows]))
    alone = kinematics_stack(mechanism, placements, screws, configurations=[configurations[i] for i in rows])
    assert selected.n_poses == rows.size and selected.failures == alone.failures
    assert [selected.label(k) for k in range(rows.size)] == [alone.label(k) for k in range(rows.size)]
    for field in ("joint_rotations", "joint_translations", "screws", "frame_positions", "frame_rotations", "coms", "inertias", "twist_maps"):
        np.testing.assert_array_equal(getattr(selected, field), getattr(alone, field), err_msg=field)
    for a, b in zip(selected.chains, alone.chains):
        for field in ("screws", "inverse", "projector", "link_maps", "motions", "twist_system"):
            np.testing.assert_allclose(getattr(a, field), getattr(b, field), rtol=0, atol=SAME, err_msg=f"{a.chain.name}.{field}")


def test_row_null_space_spans_the_null_space_and_falls_back_to_the_svd():
    """``row_null_space``: orthonormal columns spanning scipy.linalg.null_space's space
    (projectors to 1e-12), zero padded beyond ``dims``; independent rows (the QR path) and
    dependent ones (the SVD path) in one stack, and more rows than columns."""
    rng = np.random.default_rng(8)
    matrices = rng.standard_normal((4, 5, 9))
    matrices[1, 4] = matrices[1, 0] + matrices[1, 2]  # rank 4: not certified, the SVD decides
    matrices[3, 3:] = 0.0  # rank 3
    tall = rng.standard_normal((2, 9, 5))
    tall[1, :, 4] = tall[1, :, 0]
    for stack in (matrices, tall):
        basis, dims = row_null_space(stack, RANK_RATIO)
        for matrix, B, d in zip(stack, basis, dims):
            _assert_scipy_null_space(matrix, B, d)
    assert list(row_null_space(matrices, RANK_RATIO)[1]) == [4, 5, 4, 6]


def test_inverses_survive_an_exactly_singular_matrix():
    """numpy's batched ``inv`` raises for the whole stack on one exactly singular matrix;
    ``inverses`` inverts the others (``A A^-1 = I`` to 1e-12) and flags it."""
    rng = np.random.default_rng(6)
    matrices = rng.standard_normal((4, 6, 6))
    matrices[2, :, 3] = matrices[2, :, 1]
    with pytest.raises(np.linalg.LinAlgError):
        np.linalg.inv(matrices)
    result, invertible = inverses(matrices)
    assert list(invertible) == [True, True, False, True]
    for k in (0, 1, 3):
        np.testing.assert_allclose(matrices[k] @ result[k], np.eye(6), rtol=0, atol=1e-12 * np.linalg.cond(matrices[k]))


def _assert_scipy_null_space(matrix: np.ndarray, basis: np.ndarray, dims: int) -> None:
    """The first ``dims`` columns of ``basis`` span scipy.linalg.null_space's space (projectors
    to 1e-12) and are orthonormal (1e-12); the rest are zero."""
    reference = scipy.linalg.null_space(matrix, rcond=RANK_RATIO)
    assert dims == reference.shape[1]
    np.testing.assert_allclose(basis[:, :dims] @ basis[:, :dims].T, reference @ reference.T, rtol=0, atol=1e-12)
    np.testing.assert_allclose(basis[:, :dims].T @ basis[:, :dims], np.eye(dims), rtol=0, atol=1e-12)
    assert not np.any(basis[:, dims:])


def test_null_space_is_scipy_null_space_padded():
    """Per matrix, the first ``dims`` columns span scipy.linalg.null_space's space (projectors to
    1e-12), are orthonormal, and the rest are zero; ranks 2..5 of 4 x 7 and 6 x 7 matrices."""
    rng = np.random.default_rng(7)
    matrices = []
    for rank, rows in ((2, 4), (4, 4), (5, 6), (3, 6)):
        matrix = np.zeros((6, 7))
        matrix[:rows] = rng.standard_normal((rows, rank)) @ rng.standard_normal((rank, 7))
        matrices.append(matrix)
    basis, dims = null_space(np.array(matrices), RANK_RATIO)
    for matrix, B, d in zip(matrices, basis, dims):
        _assert_scipy_null_space(matrix, B, d)
    assert list(full_rank_by_svd(np.array([[2.0, 1.0], [1.0, 0.0], [0.0, 0.0], [1.0, 0.5e-9]]))) == [True, False, False, False]


def test_compiled_thin_qr_against_scipy():
    """The serial chains' thin QR (kernels.qr_with_inverse) against scipy's: Q R = A and the
    same projector Q Q^T and R^T R (signs aside), R^-1 R = I, to 1e-12; a matrix with a zero
    column, and one with a NaN, are flagged not invertible with R^-1 = 0."""
    from spm_vib.mechanism.kinematics import _thin_qr

    rng = np.random.default_rng(21)
    A = rng.standard_normal((40, 6, 5)) * rng.uniform(1e-3, 1e3, size=(40, 1, 5))
    A[1, :, 2] = 0.0
    A[2, 3, 1] = np.nan
    Q, R, R_inverse, invertible = _thin_qr(A)
    assert not invertible[1] and not invertible[2] and invertible[3:].all()
    assert np.all(R_inverse[1] == 0.0)
    for k in [0, *range(3, 40)]:
        q_ref, r_ref = scipy.linalg.qr(A[k], mode="economic")
        scale = np.abs(A[k]).max()
        np.testing.assert_allclose(Q[k] @ R[k], A[k], rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(Q[k].T @ Q[k], np.eye(5), rtol=0, atol=1e-12)
        np.testing.assert_allclose(Q[k] @ Q[k].T, q_ref @ q_ref.T, rtol=0, atol=1e-12)
        np.testing.assert_allclose(R[k].T @ R[k], r_ref.T @ r_ref, rtol=1e-12, atol=1e-12 * scale**2)
        assert np.all(np.tril(R[k], -1) == 0.0)
        np.testing.assert_allclose(R_inverse[k] @ R[k], np.eye(5), rtol=0, atol=1e-9)
    np.testing.assert_allclose(Q[1] @ R[1], A[1], rtol=0, atol=1e-12 * np.abs(A[1]).max())
