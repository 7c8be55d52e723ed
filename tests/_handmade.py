"""Robots written by hand in the tests, and an independent Pinocchio model of their compliant mechanism.

A :class:`Robot` is geometry in the world at the home pose: legs of revolute and prismatic
joints (axis and point), bodies (mass, mass centre, inertia in world axes), a point or weld
closure, and the wrenches of each leg with where their compliance sits. From it:

- :func:`urdf_and_spec` writes a URDF (every frame world-aligned at home) and a spm_vib spec;
- :func:`reference_frequencies` builds the compliant mechanism joint by joint with
  ``pin.Model.addJoint`` (a locked actuator is simply absent, its virtual prismatic joint takes
  its place; each constraint wrench is a virtual joint before the closure or the next joint),
  closes it with Pinocchio's own constraint models (``PointAnchorConstraintModel``,
  ``FrameAnchorConstraintModel``) and solves ``eig(N^T K N, N^T M_tree N)`` on the closure
  null space ``N``.

Nothing here imports spm_vib: it is the reference the compliant model is tested against.
:func:`gough_stewart` reads only the numbers of ``benchmark_parameters.yaml`` (data), so the
bundled Gough-Stewart is checked against a model built from its documented parameters.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin
import scipy.linalg
import yaml

PARAMETERS = Path(__file__).resolve().parents[1] / "spm_vib" / "description" / "benchmark_parameters.yaml"


@dataclass
class Joint:
    name: str
    kind: str  # "R" or "P"
    axis: np.ndarray
    point: np.ndarray


@dataclass
class Body:
    link: str  # the link carried by joint ``after``
    after: str
    mass: float
    com: np.ndarray
    inertia: np.ndarray


@dataclass
class Wrench:
    """A wrench of a leg: its spec entry and where its virtual joint sits in the reference.

    ``before``: the joint the virtual joint precedes (``None``: before the closure). An actuation
    wrench replaces its (locked) joint.
    """

    spec: dict
    kind: str  # virtual joint "P" or "R"
    axis: np.ndarray
    point: np.ndarray
    before: str | None = None


@dataclass
class Leg:
    name: str
    joints: list[Joint]
    bodies: list[Body]
    closure: str  # "point" or "weld"
    closure_point: np.ndarray
    actuated: str | None  # None: a passive leg
    wrenches: list[Wrench]


@dataclass
class Robot:
    name: str
    legs: list[Leg]
    platform_origin: np.ndarray
    platform_mass: float
    platform_com: np.ndarray
    platform_inertia: np.ndarray
    independent_coordinates: list[str] | None = None
    workspace: dict = field(default_factory=dict)


def unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def rod_inertia(mass: float, length: float, radius: float, axis: np.ndarray) -> np.ndarray:
    """Solid cylinder about its mass centre, axis ``axis`` (world): ``It (I - a a^T) + Ia a a^T``."""
    transverse = mass * (3 * radius**2 + length**2) / 12
    axial = mass * radius**2 / 2
    a = unit(axis)
    return transverse * (np.eye(3) - np.outer(a, a)) + axial * np.outer(a, a)


def tangent(angle: float) -> np.ndarray:
    return np.array([-math.sin(angle), math.cos(angle), 0.0])


def circle(radius: float, angle: float, z: float = 0.0) -> np.ndarray:
    return np.array([radius * math.cos(angle), radius * math.sin(angle), z])


# --- the robots ----------------------------------------------------------------------------


def upu3(k_act: float = 2.0e7, k_couple: float = 4.0e4) -> Robot:
    """Tsai's translational 3-UPU: U (tangent axis, then unit(d x a1)) at the base, P along the
    leg, U with the same axes in reverse order at the platform, welded; one constraint couple
    per leg (along the leg at home: the couple normal to both U axes) on the tip link, whose
    virtual revolute sits before the weld, through the platform joint centre."""
    base_radius, platform_radius, height = 0.45, 0.2, 0.6
    origin = np.array([0.0, 0.0, height])
    legs = []
    for i, degrees in enumerate((90.0, 210.0, 330.0)):
        angle = math.radians(degrees)
        B, P = circle(base_radius, angle), origin + circle(platform_radius, angle)
        d = unit(P - B)
        a1, a2 = tangent(angle), unit(np.cross(P - B, tangent(angle)))
        n = f"leg{i + 1}"
        joints = [
            Joint(f"{n}_u1", "R", a1, B),
            Joint(f"{n}_u2", "R", a2, B),
            Joint(f"{n}_p", "P", d, B),
            Joint(f"{n}_u3", "R", a2, P),
            Joint(f"{n}_u4", "R", a1, P),
        ]
        bodies = [
            Body(f"{n}_cross", f"{n}_u1", 0.2, B.copy(), 1e-4 * np.eye(3)),
            Body(f"{n}_lower", f"{n}_u2", 2.0, B + 0.18 * d, rod_inertia(2.0, 0.36, 0.025, d)),
            Body(f"{n}_upper", f"{n}_p", 1.2, P - 0.14 * d, rod_inertia(1.2, 0.28, 0.02, d)),
            Body(f"{n}_cross2", f"{n}_u3", 0.2, P.copy(), 1e-4 * np.eye(3)),
            Body(f"{n}_tip", f"{n}_u4", 0.1, P.copy(), 5e-5 * np.eye(3)),
        ]
        wrenches = [
            Wrench(
                {
                    "name": f"{n}_actuation",
                    "chain": n,
                    "kind": "actuation",
                    "type": "force",
                    "joint": f"{n}_p",
                    "direction": {"from": f"{n}_u1", "to": f"{n}_u3"},
                    "point": f"{n}_u3",
                    "stiffness": k_act,
                    "damping": 1500.0,
                    "clearance": 1e-5,
                },
                "P",
                d,
                P,
                before=f"{n}_p",
            ),
            Wrench(
                {
                    "name": f"{n}_couple",
                    "chain": n,
                    "kind": "constraint",
                    "type": "torque",
                    "direction": {"normal_to": [f"{n}_u1", f"{n}_u2"]},
                    "link": f"{n}_tip",
                    "stiffness": k_couple,
                    "damping": 800.0,
                    "clearance": 1e-5,
                },
                "R",
                unit(np.cross(a1, a2)),
                P,
                before=None,
            ),
        ]
        legs.append(Leg(n, joints, bodies, "weld", P, f"{n}_p", wrenches))
    return Robot(
        "upu3_handmade",
        legs,
        origin,
        6.0,
        origin + np.array([0.0, 0.0, 0.015]),
        np.diag([0.06, 0.06, 0.11]),
        independent_coordinates=["x", "y", "z"],
        workspace={"x": [-0.03, 0.03], "y": [-0.03, 0.03], "z": [0.55, 0.65]},
    )


def rps3(k_act: float = 3.0e7, k_side: float = 6.0e7) -> Robot:
    """A 3-RPS with unequal legs: R (tangent axis) at the base, P along the leg, S at the
    platform (point closure); per leg a constraint force along the R axis through the S centre,
    on the upper link, whose virtual prismatic sits before the closure."""
    radii, height = (0.42, 0.38, 0.40), 0.65
    platform_radius = 0.18
    origin = np.array([0.02, -0.01, height])
    legs = []
    for i, degrees in enumerate((80.0, 205.0, 330.0)):
        angle = math.radians(degrees)
        B, P = circle(radii[i], angle), origin + circle(platform_radius, angle)
        d = unit(P - B)
        a1 = tangent(angle)
        # the leg must lie in the plane normal to the R axis: shift B along a1 onto that plane
        B = B + a1 * np.dot(P - B, a1)
        d = unit(P - B)
        n = f"leg{i + 1}"
        joints = [Joint(f"{n}_r", "R", a1, B), Joint(f"{n}_p", "P", d, B)]
        bodies = [
            Body(f"{n}_lower", f"{n}_r", 2.5, B + 0.2 * d, rod_inertia(2.5, 0.4, 0.03, d)),
            Body(f"{n}_upper", f"{n}_p", 1.4, P - 0.15 * d, rod_inertia(1.4, 0.3, 0.02, d)),
        ]
        wrenches = [
            Wrench(
                {
                    "name": f"{n}_actuation",
                    "chain": n,
                    "kind": "actuation",
                    "type": "force",
                    "joint": f"{n}_p",
                    "direction": {"from": f"{n}_r", "to": f"{n}_s"},
                    "point": f"{n}_s",
                    "stiffness": k_act,
                    "damping": 2000.0,
                    "clearance": 1e-5,
                },
                "P",
                d,
                P,
                before=f"{n}_p",
            ),
            Wrench(
                {
                    "name": f"{n}_side",
                    "chain": n,
                    "kind": "constraint",
                    "type": "force",
                    "direction": {"along_joint": f"{n}_r"},
                    "point": f"{n}_s",
                    "link": f"{n}_upper",
                    "stiffness": k_side,
                    "damping": 2000.0,
                    "clearance": 1e-5,
                },
                "P",
                a1,
                P,
                before=None,
            ),
        ]
        legs.append(Leg(n, joints, bodies, "point", P, f"{n}_p", wrenches))
    return Robot(
        "rps3_handmade",
        legs,
        origin,
        12.0,
        origin + np.array([0.005, 0.0, 0.02]),
        np.diag([0.09, 0.1, 0.17]),
        independent_coordinates=["z", "roll", "pitch"],
        workspace={"z": [0.6, 0.7], "roll": [-0.1, 0.1], "pitch": [-0.1, 0.1]},
    )


def _parameters(name: str) -> dict:
    return yaml.safe_load(PARAMETERS.read_text())[name]


def _disc(plate: dict, origin: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """Platform mass, mass centre (world) and inertia (a solid disc, axis z) from its parameters."""
    inertia = rod_inertia(plate["mass"], plate["thickness"], plate["radius"], np.array([0.0, 0.0, 1.0]))
    return plate["mass"], origin + np.array(plate["com"], dtype=float), inertia


def _gains(name: str, kind: str, numbers: dict) -> dict:
    return {
        "name": name,
        "kind": kind,
        "stiffness": float(numbers["stiffness"]),
        "damping": float(numbers["damping"]),
        "clearance": float(numbers["clearance"]),
    }


def _ups_hexapod(name: str, passive: tuple[int, ...] = ()) -> Robot:
    """A UPS hexapod rebuilt from the numbers of ``benchmark_parameters.yaml`` (``gough_stewart``
    or ``ups8``), following the conventions written at the top of that file. ``passive``: legs
    (1-based) whose prismatic joint is left free, with no actuation wrench."""
    p = _parameters(name)
    origin = np.array([0.0, 0.0, p["home_height"]])
    legs = []
    lower, upper, gains = p["lower_link"], p["upper_link"], p["wrenches_per_leg"]["actuation"]
    for i, (base_deg, platform_deg) in enumerate(zip(p["base_angles"], p["platform_angles"])):
        B = circle(p["base_radius"], math.radians(base_deg))
        P = origin + circle(p["platform_radius"], math.radians(platform_deg))
        d = unit(P - B)
        a1 = tangent(math.radians(base_deg))
        a2 = unit(np.cross(d, a1))
        n = f"leg{i + 1}"
        joints = [Joint(f"{n}_u1", "R", a1, B), Joint(f"{n}_u2", "R", a2, B), Joint(f"{n}_p", "P", d, B)]
        bodies = [
            Body(f"{n}_lower", f"{n}_u2", lower["mass"], B + lower["com_from_base_joint"] * d, rod_inertia(lower["mass"], lower["length"], lower["radius"], d)),
            Body(
                f"{n}_upper", f"{n}_p", upper["mass"], P - upper["com_from_platform_joint"] * d, rod_inertia(upper["mass"], upper["length"], upper["radius"], d)
            ),
        ]
        if i + 1 in passive:
            legs.append(Leg(n, joints, bodies, "point", P, None, []))
            continue
        spec = {
            "name": f"{n}_actuation",
            "chain": n,
            "kind": "actuation",
            "type": "force",
            "joint": f"{n}_p",
            "direction": {"from": f"{n}_u1", "to": f"{n}_s"},
            "point": f"{n}_s",
            "stiffness": gains["stiffness"],
            "damping": gains["damping"],
            "clearance": gains["clearance"],
        }
        legs.append(Leg(n, joints, bodies, "point", P, f"{n}_p", [Wrench(spec, "P", d, P, before=f"{n}_p")]))
    mass, com, inertia = _disc(p["platform"], origin)
    return Robot(f"{name}_reference", legs, origin, mass, com, inertia)


def gough_stewart() -> Robot:
    """The bundled Gough-Stewart rebuilt from the numbers of ``benchmark_parameters.yaml``."""
    return _ups_hexapod("gough_stewart")


def ups8(passive: tuple[int, ...] = ()) -> Robot:
    """The bundled redundant 8-UPS rebuilt from the numbers of ``benchmark_parameters.yaml``;
    ``passive`` legs (1-based) have a free prismatic joint and no actuation wrench."""
    return _ups_hexapod("ups8", passive)


def upu3_bundled() -> Robot:
    """The bundled 3-UPU (``upu3`` of ``benchmark_parameters.yaml``): U at B (a1 = tangent,
    a2 = unit(d x a1)), P along d, U at P (a2, then a1), welded; per leg the actuation force
    along the leg and the couple along a1 x a2 on the tip link (before the weld, through P)."""
    p = _parameters("upu3")
    origin = np.array([0.0, 0.0, p["home_height"]])
    lower, upper = p["lower_link"], p["upper_link"]
    gains = p["wrenches_per_leg"]
    legs = []
    for i, (base_deg, platform_deg) in enumerate(zip(p["base_angles"], p["platform_angles"])):
        B = circle(p["base_radius"], math.radians(base_deg))
        P = origin + circle(p["platform_radius"], math.radians(platform_deg))
        d = unit(P - B)
        a1 = tangent(math.radians(base_deg))
        a2 = unit(np.cross(d, a1))
        n = f"leg{i + 1}"
        joints = [
            Joint(f"{n}_u1", "R", a1, B),
            Joint(f"{n}_u2", "R", a2, B),
            Joint(f"{n}_p", "P", d, B),
            Joint(f"{n}_u3", "R", a2, P),
            Joint(f"{n}_u4", "R", a1, P),
        ]
        bodies = [
            Body(f"{n}_lower", f"{n}_u2", lower["mass"], B + lower["com_from_base_joint"] * d, rod_inertia(lower["mass"], lower["length"], lower["radius"], d)),
            Body(
                f"{n}_upper", f"{n}_p", upper["mass"], P - upper["com_from_platform_joint"] * d, rod_inertia(upper["mass"], upper["length"], upper["radius"], d)
            ),
        ]
        wrenches = [
            Wrench(_gains(f"{n}_actuation", "actuation", gains["actuation"]), "P", d, P, before=f"{n}_p"),
            Wrench(_gains(f"{n}_couple", "constraint", gains["constraint_couple"]), "R", unit(np.cross(a1, a2)), P, before=None),
        ]
        legs.append(Leg(n, joints, bodies, "weld", P, f"{n}_p", wrenches))
    mass, com, inertia = _disc(p["platform"], origin)
    return Robot("upu3_reference", legs, origin, mass, com, inertia)


def _rod(name: str, after: str, numbers: dict, start: np.ndarray, end: np.ndarray) -> Body:
    """A solid rod from joint centre ``start`` to ``end``, its mass centre midway."""
    return Body(
        name, after, numbers["mass"], (start + end) / 2, rod_inertia(numbers["mass"], float(np.linalg.norm(end - start)), numbers["radius"], end - start)
    )


def rrr3_planar() -> Robot:
    """The bundled planar 3-RRR (``rrr3_planar`` of ``benchmark_parameters.yaml``): vertical
    axes at A (actuated, a torsion spring on it), B (elbow) and C (welded to the platform); per
    chain on the distal link, before the revolute at C: a force along z through C and couples
    along the distal link and across it (in the plane)."""
    p = _parameters("rrr3_planar")
    origin = np.array([0.0, 0.0, p["plane_height"]])
    z = np.array([0.0, 0.0, 1.0])
    l1, l2 = p["proximal_length"], p["distal_length"]
    gains = p["wrenches_per_chain"]
    legs = []
    for i, (base_deg, platform_deg) in enumerate(zip(p["base_angles"], p["platform_angles"])):
        A = origin + circle(p["base_radius"], math.radians(base_deg))
        C = origin + circle(p["platform_radius"], math.radians(platform_deg))
        # elbow: the triangle A B C with |AB| = l1, |BC| = l2, B on the counter-clockwise side of A -> C
        span = np.linalg.norm(C - A)
        along = (span**2 + l1**2 - l2**2) / (2 * span)
        assert p["elbow"] == "counterclockwise"
        B = A + along * unit(C - A) + math.sqrt(l1**2 - along**2) * unit(np.cross(z, C - A))
        assert abs(np.linalg.norm(B - A) - l1) < 1e-12 and abs(np.linalg.norm(C - B) - l2) < 1e-12
        n = f"leg{i + 1}"
        joints = [Joint(f"{n}_r1", "R", z, A), Joint(f"{n}_r2", "R", z, B), Joint(f"{n}_r3", "R", z, C)]
        bodies = [_rod(f"{n}_proximal", f"{n}_r1", p["proximal_link"], A, B), _rod(f"{n}_distal", f"{n}_r2", p["distal_link"], B, C)]
        along_link = unit(C - B)
        wrenches = [
            Wrench(_gains(f"{n}_actuation", "actuation", gains["actuation"]), "R", z, A, before=f"{n}_r1"),
            Wrench(_gains(f"{n}_force_z", "constraint", gains["constraint_force_z"]), "P", z, C, before=f"{n}_r3"),
            Wrench(_gains(f"{n}_couple_along", "constraint", gains["constraint_couple_along_link"]), "R", along_link, C, before=f"{n}_r3"),
            Wrench(_gains(f"{n}_couple_across", "constraint", gains["constraint_couple_across_link"]), "R", np.cross(z, along_link), C, before=f"{n}_r3"),
        ]
        legs.append(Leg(n, joints, bodies, "weld", C, f"{n}_r1", wrenches))
    mass, com, inertia = _disc(p["platform"], origin)
    return Robot("rrr3_planar_reference", legs, origin, mass, com, inertia)


def rrr3_spherical() -> Robot:
    """The bundled spherical 3-RRR (``rrr3_spherical`` of ``benchmark_parameters.yaml``): the
    orthonormal cube-corner frame e_1..e_3 about O; chain i has axes u = e_i, w = e_(i+1),
    v = e_(i+2) at A = O + r_m u, B = O - r_e w, C = O - r_p v (C welded to the platform);
    the locked motor a torsion spring on the revolute at A, and on the distal link, before the
    revolute at C, three forces through O along the distal link's axes (z = B -> C, y = the part
    of w normal to z, x = y x z)."""
    p = _parameters("rrr3_spherical")
    O = np.array([0.0, 0.0, p["centre_height"]])
    e = [np.array([0.0, 0.0, -1 / math.sqrt(3)]) + math.sqrt(2 / 3) * circle(1.0, math.radians(a)) for a in p["axis_angles"]]
    assert np.allclose(np.array(e) @ np.array(e).T, np.eye(3), atol=1e-15)
    gains = p["wrenches_per_chain"]
    legs = []
    for i in range(3):
        u, w, v = e[i], e[(i + 1) % 3], e[(i + 2) % 3]
        A, B, C = O + p["motor_radius"] * u, O - p["elbow_radius"] * w, O - p["platform_joint_radius"] * v
        n = f"leg{i + 1}"
        joints = [Joint(f"{n}_r1", "R", u, A), Joint(f"{n}_r2", "R", w, B), Joint(f"{n}_r3", "R", v, C)]
        bodies = [_rod(f"{n}_proximal", f"{n}_r1", p["proximal_link"], A, B), _rod(f"{n}_distal", f"{n}_r2", p["distal_link"], B, C)]
        fz = unit(C - B)
        fy = unit(w - (w @ fz) * fz)
        fx = np.cross(fy, fz)
        force = gains["constraint_forces"]
        wrenches = [Wrench(_gains(f"{n}_actuation", "actuation", gains["actuation"]), "R", u, A, before=f"{n}_r1")]
        wrenches += [Wrench(_gains(f"{n}_force_{k}", "constraint", force), "P", axis, O, before=f"{n}_r3") for k, axis in zip("xyz", (fx, fy, fz))]
        legs.append(Leg(n, joints, bodies, "weld", C, f"{n}_r1", wrenches))
    mass, com, inertia = _disc(p["platform"], O)
    return Robot("rrr3_spherical_reference", legs, O, mass, com, inertia)


# --- URDF and spec -------------------------------------------------------------------------


def _vec(v) -> str:
    return " ".join(repr(float(x)) for x in v)


def _inertial(mass: float, offset: np.ndarray, inertia: np.ndarray) -> str:
    I = inertia
    return (
        f'<inertial><origin xyz="{_vec(offset)}" rpy="0 0 0"/><mass value="{float(mass)!r}"/>'
        f'<inertia ixx="{float(I[0, 0])!r}" ixy="{float(I[0, 1])!r}" ixz="{float(I[0, 2])!r}" iyy="{float(I[1, 1])!r}" iyz="{float(I[1, 2])!r}" izz="{float(I[2, 2])!r}"/></inertial>'
    )


def urdf_and_spec(robot: Robot) -> tuple[str, dict]:
    """A URDF (world-aligned frames at home) and a spm_vib spec mapping of ``robot``."""
    parts = ['<?xml version="1.0"?>', f'<robot name="{robot.name}">', '<link name="base"/>']
    parts.append(f'<link name="platform">{_inertial(robot.platform_mass, robot.platform_com - robot.platform_origin, robot.platform_inertia)}</link>')
    parts.append('<joint name="platform_joint" type="floating"><parent link="base"/><child link="platform"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>')
    chains, wrenches = [], []
    for leg in robot.legs:
        bodies = {b.after: b for b in leg.bodies}
        parent, parent_point = "base", np.zeros(3)
        for joint in leg.joints:
            body = bodies.get(joint.name)
            link = body.link if body else f"{joint.name}_link"
            inertial = _inertial(body.mass, body.com - joint.point, body.inertia) if body else ""
            parts.append(f'<link name="{link}">{inertial}</link>')
            kind = "revolute" if joint.kind == "R" else "prismatic"
            limit = (
                '<limit lower="-3" upper="3" effort="1" velocity="1"/>' if joint.kind == "R" else '<limit lower="-0.4" upper="0.4" effort="1" velocity="1"/>'
            )
            parts.append(
                f'<joint name="{joint.name}" type="{kind}"><parent link="{parent}"/><child link="{link}"/>'
                f'<origin xyz="{_vec(joint.point - parent_point)}" rpy="0 0 0"/><axis xyz="{_vec(joint.axis)}"/>{limit}</joint>'
            )
            parent, parent_point = link, joint.point
        chain_frame = f"{leg.name}_s"
        parts.append(f'<link name="{chain_frame}"/>')
        parts.append(
            f'<joint name="{chain_frame}_fixed" type="fixed"><parent link="{parent}"/><child link="{chain_frame}"/>'
            f'<origin xyz="{_vec(leg.closure_point - parent_point)}" rpy="0 0 0"/></joint>'
        )
        platform_frame = f"platform_{leg.name}"
        parts.append(f'<link name="{platform_frame}"/>')
        parts.append(
            f'<joint name="{platform_frame}_fixed" type="fixed"><parent link="platform"/><child link="{platform_frame}"/>'
            f'<origin xyz="{_vec(leg.closure_point - robot.platform_origin)}" rpy="0 0 0"/></joint>'
        )
        chains.append(
            {
                "name": leg.name,
                "joints": [j.name for j in leg.joints],
                "actuated": [leg.actuated] if leg.actuated else [],
                "closure": {"type": leg.closure, "chain_frame": chain_frame, "platform_frame": platform_frame},
            }
        )
        wrenches += [w.spec for w in leg.wrenches]
    parts.append("</robot>")
    spec = {
        "name": robot.name,
        "urdf": f"{robot.name}.urdf",
        "platform": "platform",
        "home_pose": {"position": robot.platform_origin.tolist(), "rpy": [0.0, 0.0, 0.0]},
        "chains": chains,
        "wrenches": wrenches,
    }
    if robot.independent_coordinates:
        spec["independent_coordinates"] = robot.independent_coordinates
    if robot.workspace:
        spec["workspace"] = robot.workspace
    return "\n".join(parts), spec


# --- the independent compliant reference ---------------------------------------------------


@dataclass
class Reference:
    """The compliant mechanism on the closure null space: ``M = N^T M_tree N``, ``K = N^T K N``,
    ``C = N^T C N``, gravity ``N^T (-g(q))`` (``computeGeneralizedGravity``) and clearance
    preload ``N^T (k l)``; and the same in the platform coordinates (:meth:`in_platform_coordinates`)."""

    M: np.ndarray
    K: np.ndarray
    gravity_force: np.ndarray
    clearance_force: np.ndarray
    C: np.ndarray | None = None
    N: np.ndarray | None = None
    M_tree: np.ndarray | None = None
    stiffness: np.ndarray | None = None
    damping: np.ndarray | None = None
    platform_map: np.ndarray | None = None

    def in_platform_coordinates(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(M, K, C)`` in the platform coordinates ``q`` (``G = N (P N)^-1``), for a closed tree
        whose motions are the platform's six (no internal freedom)."""
        assert self.N.shape[1] == 6, "internal freedoms: the platform coordinates are not a basis"
        G = self.N @ np.linalg.inv(self.platform_map @ self.N)
        return G.T @ self.M_tree @ G, (G.T * self.stiffness) @ G, (G.T * self.damping) @ G

    def static_energy(self, force: np.ndarray) -> float:
        """``F^T K^-1 F``: twice the strain energy of the static deflection (independent of coordinates)."""
        return float(force @ np.linalg.solve(self.K, force))

    @property
    def frequencies_hz(self) -> np.ndarray:
        return np.sqrt(scipy.linalg.eigh(self.K, self.M, eigvals_only=True)) / (2 * math.pi)


def _add(model: pin.Model, parent: int, parent_point: np.ndarray, kind: str, axis: np.ndarray, point: np.ndarray, name: str) -> int:
    joint = pin.JointModelRevoluteUnaligned(unit(axis)) if kind == "R" else pin.JointModelPrismaticUnaligned(unit(axis))
    return model.addJoint(parent, joint, pin.SE3(np.eye(3), point - parent_point), name)


def reference(robot: Robot, rigid_constraints: bool = False) -> Reference:
    """Build the compliant mechanism joint by joint and linearise it on its closure null space.

    ``rigid_constraints``: leave out every constraint wrench's virtual joint (the real chains,
    only the locked actuators replaced by their springs): the ideal mechanism."""
    model = pin.Model()
    springs: list[tuple[int, float, float, float]] = []
    tips = []
    for leg in robot.legs:
        bodies = {b.after: b for b in leg.bodies}
        replaced = {w.before: w for w in leg.wrenches if w.spec["kind"] == "actuation"}
        soft = [] if rigid_constraints else [w for w in leg.wrenches if w.spec["kind"] == "constraint"]
        ahead: dict[str, list[Wrench]] = {}
        for w in soft:
            if w.before is not None:
                ahead.setdefault(w.before, []).append(w)
        parent, parent_point = 0, np.zeros(3)
        for joint in leg.joints:
            for w in ahead.get(joint.name, []):
                parent = _add(model, parent, parent_point, w.kind, w.axis, w.point, f"virtual_{w.spec['name']}")
                parent_point = w.point
                springs.append((parent, w.spec["stiffness"], w.spec["clearance"], w.spec["damping"]))
            if joint.name in replaced:  # the locked actuator: its virtual joint instead
                w = replaced[joint.name]
                jid = _add(model, parent, parent_point, w.kind, w.axis, joint.point, f"virtual_{w.spec['name']}")
                springs.append((jid, w.spec["stiffness"], w.spec["clearance"], w.spec["damping"]))
            else:
                jid = _add(model, parent, parent_point, joint.kind, joint.axis, joint.point, joint.name)
            if joint.name in bodies:
                b = bodies[joint.name]
                model.appendBodyToJoint(jid, pin.Inertia(b.mass, b.com - joint.point, b.inertia), pin.SE3.Identity())
            parent, parent_point = jid, joint.point
        for w in soft:
            if w.before is None:
                parent = _add(model, parent, parent_point, w.kind, w.axis, w.point, f"virtual_{w.spec['name']}")
                parent_point = w.point
                springs.append((parent, w.spec["stiffness"], w.spec["clearance"], w.spec["damping"]))
        tips.append((leg, parent, parent_point))
    platform = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "platform")
    model.appendBodyToJoint(platform, pin.Inertia(robot.platform_mass, robot.platform_com - robot.platform_origin, robot.platform_inertia), pin.SE3.Identity())
    constraints = []
    for leg, tip, tip_point in tips:
        kind = pin.PointAnchorConstraintModel if leg.closure == "point" else pin.FrameAnchorConstraintModel
        constraints.append(
            kind(model, tip, pin.SE3(np.eye(3), leg.closure_point - tip_point), platform, pin.SE3(np.eye(3), leg.closure_point - robot.platform_origin))
        )
    q = pin.neutral(model)
    start = model.idx_qs[platform]
    q[start : start + 7] = np.concatenate([robot.platform_origin, [0.0, 0.0, 0.0, 1.0]])
    data = model.createData()
    pin.computeJointJacobians(model, data, q)
    rows = []
    for constraint in constraints:
        cdata = constraint.createData()
        constraint.calc(model, data, cdata)
        assert np.max(np.abs(np.asarray(cdata.constraint_position_error))) < 1e-12, "the reference does not close at home"
        rows.append(constraint.jacobian(model, data, cdata))
    N = scipy.linalg.null_space(np.vstack(rows))
    M_tree = pin.crba(model, data, q)
    M_tree = np.triu(M_tree) + np.triu(M_tree, 1).T
    stiffness, preload, damping = np.zeros(model.nv), np.zeros(model.nv), np.zeros(model.nv)
    for jid, k, gap, c in springs:
        stiffness[model.idx_vs[jid]] = k
        preload[model.idx_vs[jid]] = k * gap
        damping[model.idx_vs[jid]] = c
    model.gravity = pin.Motion(np.array([0.0, 0.0, -9.81]), np.zeros(3))
    holding = pin.computeGeneralizedGravity(model, data, q)
    # the platform coordinates q = [w; v_c] of a tree velocity (the platform at home: identity rotation)
    P = np.zeros((6, model.nv))
    start = model.idx_vs[platform]
    P[0:3, start + 3 : start + 6] = np.eye(3)
    P[3:6, start : start + 3] = np.eye(3)
    P[3:6, start + 3 : start + 6] = -pin.skew(robot.platform_com - robot.platform_origin)
    return Reference(N.T @ M_tree @ N, (N.T * stiffness) @ N, N.T @ -holding, N.T @ preload, (N.T * damping) @ N, N, M_tree, stiffness, damping, P)


def write(robot: Robot, directory: Path) -> Path:
    """Write the URDF and spec of ``robot`` into ``directory``; return the spec's path."""
    urdf, spec = urdf_and_spec(robot)
    directory.mkdir(parents=True, exist_ok=True)
    (directory / spec["urdf"]).write_text(urdf)
    path = directory / f"{robot.name}.yaml"
    path.write_text(yaml.safe_dump(spec, sort_keys=False))
    return path
