"""A Delta robot (Clavel) written by hand for the tests: real parallelograms as loops inside each chain.

Leg i: an actuated revolute at the base (tangent axis ``a``), the upper arm to the elbow, then
two parallel rods, each with a universal joint at the elbow (axes ``a``, then ``b = unit(a x r)``
with ``r`` the rod direction) and a spherical joint at the platform (a point closure): the
parallelogram closes through the platform. Each leg lets the platform translate and turn about
``a`` and about ``a x b`` (two rods of equal length keep only the bars' relative rotation about
``b`` fixed, to first order), so its constraint-wrench system is the one couple along ``b``.
Per leg: a ``type: joint`` actuation wrench on the motor and that couple, acting on the upper
arm at the elbow.

From the same numbers the tests build:
- a URDF and spec for spm_vib (:func:`urdf_and_spec`);
- the ideal model in closed form (:func:`lumped_ideal_frequencies`): massless rods, the elbow
  mass a point mass at the elbow, the arm's own inertia about its axis;
- the compliant mechanism joint by joint in Pinocchio (:func:`compliant_reference_frequencies`).
Nothing here imports spm_vib.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
import scipy.linalg

PARAMETERS = Path(__file__).resolve().parents[1] / "spm_vib" / "description" / "benchmark_parameters.yaml"


@dataclass(frozen=True)
class Delta:
    base_radius: float = 0.20
    arm: float = 0.25
    rod: float = 0.55
    platform_radius: float = 0.05
    bar_width: float = 0.06
    arm_angle: float = -0.45  # rad below the horizontal at home
    elbow_mass: float = 0.35
    arm_inertia: float = 2.0e-3  # about the motor axis, kg m^2
    rod_mass: float = 0.0
    platform_mass: float = 0.6
    motor_stiffness: float = 4.0e4  # N m/rad
    couple_stiffness: float = 6.0e3  # N m/rad

    def legs(self):
        """Per leg: (a, B, E, P, r) at home, and the platform origin."""
        c, s = math.cos(self.arm_angle), math.sin(self.arm_angle)
        reach = self.platform_radius - self.base_radius - self.arm * c
        z = self.arm * s - math.sqrt(self.rod**2 - reach**2)
        origin = np.array([0.0, 0.0, z])
        legs = []
        for phi in (0.0, 2 * math.pi / 3, 4 * math.pi / 3):
            radial = np.array([math.cos(phi), math.sin(phi), 0.0])
            a = np.array([-math.sin(phi), math.cos(phi), 0.0])
            B = self.base_radius * radial
            E = B + self.arm * (c * radial + s * np.array([0.0, 0.0, 1.0]))
            P = origin + self.platform_radius * radial
            legs.append((a, B, E, P, (P - E) / np.linalg.norm(P - E)))
        return legs, origin


def _v(x) -> str:
    return " ".join(repr(float(v)) for v in x)


def _inertial(mass: float, offset, inertia: np.ndarray) -> str:
    I = inertia
    return (
        f'<inertial><origin xyz="{_v(offset)}" rpy="0 0 0"/><mass value="{float(mass)!r}"/>'
        f'<inertia ixx="{float(I[0, 0])!r}" ixy="{float(I[0, 1])!r}" ixz="{float(I[0, 2])!r}" '
        f'iyy="{float(I[1, 1])!r}" iyz="{float(I[1, 2])!r}" izz="{float(I[2, 2])!r}"/></inertial>'
    )


def arm_inertia(delta: Delta, a: np.ndarray) -> np.ndarray:
    """About the elbow point mass's centre: ``arm_inertia`` about ``a``, a little more about the others."""
    return delta.arm_inertia * (np.outer(a, a) + 0.6 * (np.eye(3) - np.outer(a, a)))


def rod_inertia(delta: Delta, r: np.ndarray) -> np.ndarray:
    transverse = delta.rod_mass * delta.rod**2 / 12
    return transverse * (np.eye(3) - np.outer(r, r)) + 1e-3 * transverse * np.outer(r, r)


def _joint(name, kind, parent, child, xyz, axis, limits="-3 3") -> str:
    lower, upper = limits.split()
    return (
        f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
        f'<origin xyz="{_v(xyz)}" rpy="0 0 0"/><axis xyz="{_v(axis)}"/>'
        f'<limit lower="{lower}" upper="{upper}" effort="1" velocity="1"/></joint>'
    )


def _fixed(name, parent, child, xyz) -> str:
    return (
        f'<link name="{child}"/><joint name="{name}" type="fixed"><parent link="{parent}"/><child link="{child}"/><origin xyz="{_v(xyz)}" rpy="0 0 0"/></joint>'
    )


def urdf_and_spec(delta: Delta) -> tuple[str, dict]:
    legs, origin = delta.legs()
    half = delta.bar_width / 2
    parts = [
        '<?xml version="1.0"?>',
        '<robot name="delta_handmade">',
        '<link name="base"/>',
        f'<link name="platform">{_inertial(delta.platform_mass, [0, 0, 0], np.diag([1e-3, 1e-3, 2e-3]))}</link>',
        '<joint name="platform_joint" type="floating"><parent link="base"/><child link="platform"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>',
    ]
    chains, wrenches = [], []
    for i, (a, B, E, P, r) in enumerate(legs):
        n = f"leg{i + 1}"
        b = np.cross(a, r) / np.linalg.norm(np.cross(a, r))
        parts.append(f'<link name="{n}_arm">{_inertial(delta.elbow_mass, E - B, arm_inertia(delta, a))}</link>')
        parts.append(_joint(f"{n}_r", "revolute", "base", f"{n}_arm", B, a))
        parts.append(_fixed(f"{n}_elbow_fixed", f"{n}_arm", f"{n}_elbow", E - B))
        closures, joints = [], [f"{n}_r"]
        for side, sign in (("a", 1.0), ("b", -1.0)):
            Es, Ps = E + sign * half * a, P + sign * half * a
            rod = f"{n}_rod_{side}"
            parts.append(f'<link name="{n}_{side}_cross"/>')
            parts.append(_joint(f"{n}_{side}_u1", "revolute", f"{n}_arm", f"{n}_{side}_cross", Es - B, a))
            inertial = _inertial(delta.rod_mass, (Ps - Es) / 2, rod_inertia(delta, r)) if delta.rod_mass > 0 else ""
            parts.append(f'<link name="{rod}">{inertial}</link>')
            parts.append(_joint(f"{n}_{side}_u2", "revolute", f"{n}_{side}_cross", rod, [0, 0, 0], b))
            parts.append(_fixed(f"{n}_{side}_s_fixed", rod, f"{n}_{side}_s", Ps - Es))
            parts.append(_fixed(f"platform_{n}_{side}_fixed", "platform", f"platform_{n}_{side}", Ps - origin))
            joints += [f"{n}_{side}_u1", f"{n}_{side}_u2"]
            closures.append({"type": "point", "chain_frame": f"{n}_{side}_s", "platform_frame": f"platform_{n}_{side}"})
        chains.append({"name": n, "joints": joints, "actuated": [f"{n}_r"], "closures": closures})
        gains = {"damping": 5.0, "clearance": 0.0}
        wrenches.append(
            {"name": f"{n}_motor", "chain": n, "kind": "actuation", "type": "joint", "joint": f"{n}_r", "stiffness": delta.motor_stiffness, **gains}
        )
        wrenches.append(
            {
                "name": f"{n}_couple_b",
                "chain": n,
                "kind": "constraint",
                "type": "torque",
                "direction": {"along_joint": f"{n}_a_u2"},
                "point": f"{n}_elbow",
                "link": f"{n}_arm",
                "stiffness": delta.couple_stiffness,
                **gains,
            }
        )
    parts.append("</robot>")
    spec = {
        "name": "delta_handmade",
        "urdf": "delta_handmade.urdf",
        "platform": "platform",
        "home_pose": {"position": origin.tolist(), "rpy": [0.0, 0.0, 0.0]},
        "independent_coordinates": ["x", "y", "z"],
        "chains": chains,
        "wrenches": wrenches,
    }
    return "\n".join(parts), spec


def lumped_ideal_frequencies(delta: Delta) -> np.ndarray:
    """Closed form: ``theta_i = (r . v) / (r . (a x (E - B)))``; ``M = m_p I + sum (I_a + m_e l^2) J_i^T J_i``,
    ``K = sum k J_i^T J_i`` (massless rods), natural frequencies in Hz."""
    assert delta.rod_mass == 0.0
    legs, _ = delta.legs()
    M, K = delta.platform_mass * np.eye(3), np.zeros((3, 3))
    for a, B, E, _, r in legs:
        J = r / (r @ np.cross(a, E - B))
        M += (delta.arm_inertia + delta.elbow_mass * delta.arm**2) * np.outer(J, J)
        K += delta.motor_stiffness * np.outer(J, J)
    return np.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True)) / (2 * math.pi)


def compliant_reference_frequencies(delta: Delta) -> np.ndarray:
    """The compliant Delta joint by joint: motor revolute (spring), arm, the couple's virtual
    revolute at the elbow (spring), both rods' universal joints; point anchors at the platform;
    ``eig(N^T K N, N^T M N)`` on the closure null space, Hz."""
    legs, origin = delta.legs()
    half = delta.bar_width / 2
    model = pin.Model()
    springs, anchors = [], []

    def add(parent, parent_point, axis, point, name):
        return model.addJoint(parent, pin.JointModelRevoluteUnaligned(axis / np.linalg.norm(axis)), pin.SE3(np.eye(3), point - parent_point), name)

    for i, (a, B, E, P, r) in enumerate(legs):
        b = np.cross(a, r) / np.linalg.norm(np.cross(a, r))
        motor = add(0, np.zeros(3), a, B, f"motor{i}")
        model.appendBodyToJoint(motor, pin.Inertia(delta.elbow_mass, E - B, arm_inertia(delta, a)), pin.SE3.Identity())
        springs.append((motor, delta.motor_stiffness))
        v2 = add(motor, B, b, E, f"couple_b{i}")
        springs.append((v2, delta.couple_stiffness))
        for sign in (1.0, -1.0):
            Es, Ps = E + sign * half * a, P + sign * half * a
            u1 = add(v2, E, a, Es, f"u1_{i}_{sign}")
            u2 = add(u1, Es, b, Es, f"u2_{i}_{sign}")
            if delta.rod_mass > 0:
                model.appendBodyToJoint(u2, pin.Inertia(delta.rod_mass, (Ps - Es) / 2, rod_inertia(delta, r)), pin.SE3.Identity())
            anchors.append((u2, Ps - Es, Ps - origin))
    platform = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "platform")
    model.appendBodyToJoint(platform, pin.Inertia(delta.platform_mass, np.zeros(3), np.diag([1e-3, 1e-3, 2e-3])), pin.SE3.Identity())
    q = pin.neutral(model)
    q[model.idx_qs[platform] : model.idx_qs[platform] + 3] = origin
    data = model.createData()
    pin.computeJointJacobians(model, data, q)
    rows = []
    for joint, on_rod, on_platform in anchors:
        constraint = pin.PointAnchorConstraintModel(model, joint, pin.SE3(np.eye(3), on_rod), platform, pin.SE3(np.eye(3), on_platform))
        cdata = constraint.createData()
        constraint.calc(model, data, cdata)
        assert np.max(np.abs(np.asarray(cdata.constraint_position_error))) < 1e-12
        rows.append(constraint.jacobian(model, data, cdata))
    N = scipy.linalg.null_space(np.vstack(rows))
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    k = np.zeros(model.nv)
    for joint, stiffness in springs:
        k[model.idx_vs[joint]] = stiffness
    return np.sqrt(scipy.linalg.eigh((N.T * k) @ N, N.T @ M @ N, eigvals_only=True)) / (2 * math.pi)
