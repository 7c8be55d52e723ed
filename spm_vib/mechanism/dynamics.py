"""Dynamic model in platform coordinates (paper Eq. 11-26, docs/method.md sections 3-4).

With ``q_dot = [w; v_c]`` (platform angular velocity, mass-centre velocity; robot axes):

    M q_ddot + f(q_dot) = G g + J_p^T F_load + J_act^T tau + (constraint forces)

``M`` is positive definite (the paper writes it with Kane's minus sign, Eq. 26). Chains with
fewer than six screws add constraint forces; :func:`platform_acceleration` eliminates them on
the followable twists.

Sign of the platform's velocity-quadratic acceleration term (docs/method.md section 3): with
``A = [alpha; a_o - w x v_o]`` (time derivative of the spatial twist) and ``v_o = v_c + r_p x w``,
differentiating Eq. 5 gives ``f_p = [0; v_c x w]``. Appendix A, as extracted, has the opposite
sign. The Pinocchio cross-check (tests/test_dynamics.py, constrained forward dynamics of the
whole tree) agrees with ``[0; v_c x w]`` and not with the opposite sign.
"""

from __future__ import annotations

import math

import numpy as np

from ..base.conventions import skew
from ..base.errors import InvalidArgumentError, ModelError
from ..numerics import kernels
from ..numerics.screws import cross, lie_product, wrench_row
from .kinematics import Body, ChainKinematics, KinematicsStack, MechanismKinematics

__all__ = [
    "GRAVITY",
    "actuation_map",
    "body_gravity_force",
    "body_mass_matrix",
    "gravity_vector",
    "load_vector",
    "mass_matrix",
    "platform_acceleration",
    "velocity_terms",
]

#: Gravity acceleration in the world (m/s^2), z up.
GRAVITY = np.array([0.0, 0.0, -9.81])


def mass_matrix(kinematics: MechanismKinematics | KinematicsStack) -> np.ndarray:
    """``M = sum m J_v^T J_v + J_w^T I_w J_w`` over the platform and every link (Eq. 21-26), kg and kg m^2.

    6 x 6 for one pose, N x 6 x 6 for a :class:`~spm_vib.mechanism.kinematics.KinematicsStack`.
    """
    return body_mass_matrix(*kinematics.body_arrays)


def body_mass_matrix(mass: np.ndarray, J_v: np.ndarray, J_w: np.ndarray, inertia: np.ndarray) -> np.ndarray:
    """``M = sum_b m_b J_v^T J_v + J_w^T I_w J_w`` (Eq. 21-26) of bodies with masses ``m_b``
    (b; kg), mass-centre velocity maps ``J_v`` and angular velocity maps ``J_w`` (..., b, 3, n;
    per rate of any n coordinates) and inertias ``I_w`` about their mass centres in world axes
    (..., b, 3, 3; kg m^2): n x n (stacked as the maps are), in kg, kg m, kg m^2 as the
    coordinates mix rad and m. The platform coordinates' :func:`mass_matrix` and the compliant
    model's (:mod:`spm_vib.vibration.compliant`) are this sum."""
    mass, J_v, J_w, inertia = (np.asarray(a, dtype=float) for a in (mass, J_v, J_w, inertia))
    stack, (b, n) = J_v.shape[:-3], (len(mass), J_v.shape[-1])
    count, out = math.prod(stack), np.empty(stack + (n, n))
    kernels.body_mass_matrices(
        mass,
        np.ascontiguousarray(J_v).reshape(count, b, 3, n),
        np.ascontiguousarray(J_w).reshape(count, b, 3, n),
        np.ascontiguousarray(np.broadcast_to(inertia, stack + (b, 3, 3))).reshape(count, b, 3, 3),
        out.reshape(count, n, n),
    )
    return out


def gravity_vector(kinematics: MechanismKinematics | KinematicsStack, gravity: np.ndarray = GRAVITY) -> np.ndarray:
    """Generalised gravity force ``G g = sum m J_v^T g`` (N m, N), for gravity ``g`` (m/s^2, world).

    6 for one pose, N x 6 for a :class:`~spm_vib.mechanism.kinematics.KinematicsStack`.
    """
    mass, J_v, _, _ = kinematics.body_arrays
    return body_gravity_force(mass, J_v, gravity)


def body_gravity_force(mass: np.ndarray, J_v: np.ndarray, gravity: np.ndarray = GRAVITY) -> np.ndarray:
    """``sum_b m_b J_v^T g`` (n; stacked as ``J_v`` is): the generalised gravity force of bodies
    with masses ``m_b`` (b; kg) and mass-centre velocity maps ``J_v`` (..., b, 3, n) for gravity
    ``g`` (m/s^2, world), in the units of the n coordinates' forces (N, N m)."""
    mass, J_v, gravity = np.asarray(mass, dtype=float), np.asarray(J_v, dtype=float), np.asarray(gravity, dtype=float)
    if gravity.shape != (3,):
        raise InvalidArgumentError(f"gravity must be three numbers (m/s^2), got shape {gravity.shape}")
    stack, (b, n) = J_v.shape[:-3], (len(mass), J_v.shape[-1])
    count, out = math.prod(stack), np.empty(stack + (n,))
    kernels.body_gravity_forces(mass, np.ascontiguousarray(J_v).reshape(count, b, 3, n), gravity, out.reshape(count, n))
    return out


def load_vector(kinematics: MechanismKinematics, wrench: np.ndarray) -> np.ndarray:
    """Generalised force ``J_p^T F_load`` of a wrench ``[f; m_o]`` (N; N m about the world origin) on the platform."""
    return kinematics.J_p.T @ wrench_row(np.asarray(wrench, dtype=float))


def actuation_map(kinematics: MechanismKinematics) -> np.ndarray:
    """Rows ``e_j J_i^+ J_p`` of every actuated joint (n_act x 6): actuated joint rates per ``q_dot``.

    Its transpose maps actuator forces (N or N m) to generalised forces.
    """
    rows = [c.inverse[k] @ kinematics.J_p for c in kinematics.chains for k in c.chain.actuated]
    return np.vstack(rows) if rows else np.zeros((0, 6))


def _lie_terms(chain: ChainKinematics, rates: np.ndarray) -> list[np.ndarray]:
    """``$_L,ik = sum_{u<v<=k} w_u w_v LT[$_u; $_v]`` for k = 1..s (Eq. 15-17)."""
    terms, partial_twist, total = [], np.zeros(6), np.zeros(6)
    for rate, screw in zip(rates, chain.screws.T):
        total = total + rate * lie_product(partial_twist, screw)
        partial_twist = partial_twist + rate * screw
        terms.append(total)
    return terms


def _acceleration_bias(body: Body, twist_bias: np.ndarray, q_dot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Velocity-quadratic parts of a body's angular and mass-centre (classical) accelerations."""
    w, v_c = body.angular_map @ q_dot, body.com_velocity_map @ q_dot
    # a_c = (d/dt v_o) + alpha x r_c + w x v_c
    return twist_bias[0:3], twist_bias[3:6] - skew(body.com) @ twist_bias[0:3] + cross(w, v_c)


def _require_serial(kinematics: MechanismKinematics, chain: ChainKinematics) -> None:
    """The Lie-term recursion (Eq. 15-19) follows one serial branch; chains with loops inside
    (or several closures) have no velocity terms here yet."""
    if not chain.chain.is_serial_with_one_closure:
        raise ModelError(
            f"{kinematics.mechanism.name}: the velocity terms (Eq. 15-19) are implemented for serial chains closed once on the platform; "
            f"chain {chain.chain.name!r} has loops inside or several closures (its vibration model does not need them)"
        )


def _link_biases(kinematics: MechanismKinematics, q_dot: np.ndarray) -> tuple[np.ndarray, list[list[np.ndarray]]]:
    """``f_p`` and, per chain and joint position, ``f_ik`` (Eq. 19)."""
    twist = kinematics.J_p @ q_dot
    w, v_c = twist[0:3], kinematics.platform.com_velocity_map @ q_dot  # world axes
    f_p = np.concatenate([np.zeros(3), cross(v_c, w)])
    biases = []
    for chain in kinematics.chains:
        _require_serial(kinematics, chain)
        lie = _lie_terms(chain, chain.joint_rates(twist))
        screw_accelerations = chain.inverse @ (f_p - lie[-1])
        biases.append([chain.screws[:, : k + 1] @ screw_accelerations[: k + 1] + lie[k] for k in range(chain.chain.n_joints)])
    return f_p, biases


def velocity_terms(kinematics: MechanismKinematics, q_dot: np.ndarray) -> np.ndarray:
    """``f(q_dot)``: velocity-quadratic generalised inertia forces (N m, N), docs/method.md section 4."""
    q_dot = np.asarray(q_dot, dtype=float)
    f_p, biases = _link_biases(kinematics, q_dot)
    f = np.zeros(6)
    for body in kinematics.bodies:
        if body.chain is None:
            twist_bias = f_p
        else:
            assert body.position is not None, "a chain link has its place in the chain"
            twist_bias = biases[body.chain][body.position]
        f_alpha, f_a = _acceleration_bias(body, twist_bias, q_dot)
        J_w = body.angular_map
        w = J_w @ q_dot
        f += body.mass * body.com_velocity_map.T @ f_a + J_w.T @ (body.inertia @ f_alpha + cross(w, body.inertia @ w))
    return f


def platform_acceleration(
    kinematics: MechanismKinematics,
    q_dot: np.ndarray,
    actuator_forces: np.ndarray | None = None,
    gravity: np.ndarray = GRAVITY,
    load: np.ndarray | None = None,
) -> np.ndarray:
    """Forward dynamics: ``q_ddot = [alpha; a_c]`` for a followable ``q_dot``.

    Chains with fewer than six screws constrain the acceleration: ``J_p q_ddot + f_p - $_L,is``
    must lie in the span of ``J_i`` (differentiated closure). The dynamics are projected onto the
    followable twists ``T``, where constraint forces do no work.

    Args:
        q_dot: ``[w; v_c]`` (rad/s, m/s), followable.
        actuator_forces: one per actuated joint, chain by chain (N or N m); default zero.
        gravity: m/s^2.
        load: wrench ``[f; m_o]`` on the platform (N, N m about the world origin).
    """
    q_dot = np.asarray(q_dot, dtype=float)
    M = mass_matrix(kinematics)
    forces = gravity_vector(kinematics, gravity) - velocity_terms(kinematics, q_dot)
    if actuator_forces is not None:
        forces += actuation_map(kinematics).T @ np.asarray(actuator_forces, dtype=float)
    if load is not None:
        forces += load_vector(kinematics, load)
    f_p, _ = _link_biases(kinematics, q_dot)
    twist = kinematics.J_p @ q_dot
    rows, rhs = [], []
    for chain in kinematics.chains:
        if chain.twist_system.shape[1] == 6:
            continue
        projector = np.eye(6) - chain.projector
        lie_total = _lie_terms(chain, chain.joint_rates(twist))[-1]
        rows.append(projector @ kinematics.J_p)
        rhs.append(-projector @ (f_p - lie_total))
    T = kinematics.followable_basis
    particular = np.linalg.lstsq(np.vstack(rows), np.concatenate(rhs), rcond=None)[0] if rows else np.zeros(6)
    y = np.linalg.solve(T.T @ M @ T, T.T @ (forces - M @ particular))
    return T @ y + particular
