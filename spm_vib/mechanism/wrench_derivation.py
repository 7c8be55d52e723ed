"""Wrench systems derived for the user: what ``spm-vib wrenches ROBOT`` prints.

For each chain at a configuration (:class:`~spm_vib.mechanism.kinematics.ChainKinematics`):

- its *constraint-wrench system*: a basis of the wrenches reciprocal to its twist system (they
  do no work on any platform twist the chain can follow), ``6 - d`` of them for a twist system
  of rank ``d``;
- the *actuation wrench* of each actuated joint: reciprocal to the chain's motions with that
  joint locked, doing work on the motion it drives, and orthogonal to the constraint system.

Each derived wrench is then *named* where one of the spec's direction forms fits: a force along
a joint's axis, normal to two joints' axes or between two frames, through a frame's origin; a
couple about such a direction. A basis is chosen greedily from the named candidates that lie in
the system; what no name fits is given as a fixed vector in the frame of the chain's last link
(valid near this configuration only) and flagged. :func:`wrenches_yaml` writes a ready
``wrenches:`` block with placeholder stiffness and damping.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
import scipy.linalg

from ..base.conventions import RANK_RATIO
from ..base.errors import AssemblyError
from ..base.pose import COORDINATE_NAMES, Pose, pose_coordinates
from ..description.mechanism import Mechanism, check_mechanism
from ..numerics.screws import force_wrench, torque_wrench, wrench_row
from .assembly import Configuration, assemble, home_configuration
from .kinematics import ChainKinematics, MechanismKinematics, mechanism_kinematics
from .wrench_system import joint_axis

__all__ = [
    "PLACEHOLDER_DAMPING",
    "PLACEHOLDER_STIFFNESS",
    "ChainWrenches",
    "DerivedWrench",
    "derive_wrenches",
    "derived_wrench_system",
    "nearby_configuration",
    "wrenches_yaml",
]

#: Placeholder stiffness (N/m or N m/rad) and damping written into a derived ``wrenches:`` block.
PLACEHOLDER_STIFFNESS = 1.0e7
PLACEHOLDER_DAMPING = 1.0e3
_IN_SPAN = 1e-9


@dataclass(frozen=True)
class DerivedWrench:
    """One derived wrench, as a spec entry and as a unit screw.

    Attributes:
        entry: the spec mapping (name, chain, kind, type, direction, point, link, joint) without
            stiffness and damping.
        wrench: unit wrench ``[f; m_o]`` (world) at the configuration.
        named: False where no direction form fits (a fixed vector in a link's frame).
    """

    entry: dict
    wrench: np.ndarray
    named: bool = True

    def describe(self) -> str:
        """One line: a force's direction and point, a couple's axis (world, round-off shown as 0)."""
        kind = self.entry["type"]
        f, m = self.wrench[0:3], self.wrench[3:6]
        show = lambda v: "[" + ", ".join(f"{0.0 if abs(x) < 1e-12 else x:.4g}" for x in v) + "]"  # noqa: E731
        if kind == "force":
            where = f"through {self.entry['point']!r}" if self.entry.get("point") else f"through {show(np.cross(f, m) / (f @ f))} m"
            return f"force along {show(f)} {where} ({_form(self.entry)})"
        if kind == "torque":
            return f"couple about {show(m)} ({_form(self.entry)})"
        return f"the wrench dual to joint {self.entry['joint']!r} (type: joint)"


def _form(entry: dict) -> str:
    direction = entry.get("direction", {})
    return ", ".join(f"{k}: {v}" for k, v in direction.items())


@dataclass(frozen=True)
class ChainWrenches:
    """A chain's derived wrench system.

    Attributes:
        twist_rank: rank ``d`` of the chain's twist system.
        constraint: the constraint-wrench basis (``6 - d`` wrenches).
        actuation: one actuation wrench per actuated joint.
        system: 6 x (6 - d), the constraint-wrench system as unit wrenches (columns).
    """

    chain: str
    twist_rank: int
    constraint: tuple[DerivedWrench, ...]
    actuation: tuple[DerivedWrench, ...]
    system: np.ndarray = field(repr=False)


def _reciprocal_basis(twists: np.ndarray) -> np.ndarray:
    """Wrenches (columns ``[f; m_o]``) reciprocal to every column of ``twists``."""
    if twists.shape[1] == 0:
        return np.eye(6)
    rows = scipy.linalg.null_space(twists.T, rcond=RANK_RATIO)  # r with r . V = 0: r = [m; f]
    return np.vstack([rows[3:6], rows[0:3]])


def _in_span(wrench: np.ndarray, basis: np.ndarray) -> bool:
    if basis.shape[1] == 0:
        return False
    residual = wrench - basis @ np.linalg.lstsq(basis, wrench, rcond=None)[0]
    return float(np.linalg.norm(residual)) <= _IN_SPAN * max(1.0, float(np.linalg.norm(wrench)))


Evaluate = Callable[[MechanismKinematics], np.ndarray]


class _Names:
    """Named direction and point candidates of one chain (joint axes, their normals, frame
    pairs; closure and joint frames), each evaluated at any configuration."""

    def __init__(self, mech: Mechanism, chain_index: int) -> None:
        chain = mech.chains[chain_index]
        model = mech.model
        self.directions: list[tuple[dict, Evaluate]] = []
        joints = [(mech.joint_name(j), j) for j in chain.joint_ids]
        for name, j in joints:
            self.directions.append(({"along_joint": name}, _along_joint(model, j)))
        for (n1, j1), (n2, j2) in itertools.combinations(joints, 2):
            self.directions.append(({"normal_to": [n1, n2]}, _normal_to_joints(model, j1, j2)))
        frames = self._frames(mech, chain_index)
        for f1, f2 in itertools.combinations(frames, 2):
            self.directions.append(({"from": model.frames[f1].name, "to": model.frames[f2].name}, _from_frame_to_frame(f1, f2)))
        self.points: list[tuple[str, Evaluate]] = [(model.frames[f].name, _frame_origin(f)) for f in frames]

    @staticmethod
    def _frames(mech: Mechanism, chain_index: int) -> list[int]:
        """The closure frames of the chain, then its joints' frames (one per position)."""
        chain = mech.chains[chain_index]
        model = mech.model
        frames = [f for c in chain.closures for f in (c.chain_frame_id, c.other_frame_id)]
        for joint_id in chain.joint_ids:
            frames += [i for i, f in enumerate(model.frames) if f.parentJoint == joint_id and f.type == pin.JOINT][:1]
        return list(dict.fromkeys(frames))

    def candidates(self) -> list[tuple[dict, Evaluate]]:
        """Every named force (direction through point), then every named couple."""
        result: list[tuple[dict, Evaluate]] = []
        for direction, axis in self.directions:
            for point, where in self.points:
                result.append(({"type": "force", "direction": direction, "point": point}, _force_along(axis, where)))
        for direction, axis in self.directions:
            result.append(({"type": "torque", "direction": direction}, _couple_about(axis)))
        return result


# The candidates' evaluations, each closing over its own joints or frames.


def _along_joint(model: pin.Model, j: int) -> Evaluate:
    return lambda k: joint_axis(model, k.tree_jacobians, j)


def _normal_to_joints(model: pin.Model, j1: int, j2: int) -> Evaluate:
    return lambda k: np.cross(joint_axis(model, k.tree_jacobians, j1), joint_axis(model, k.tree_jacobians, j2))


def _from_frame_to_frame(f1: int, f2: int) -> Evaluate:
    return lambda k: k.frame_positions[f2] - k.frame_positions[f1]


def _frame_origin(f: int) -> Evaluate:
    return lambda k: k.frame_positions[f]


def _force_along(axis: Evaluate, where: Evaluate) -> Evaluate:
    return lambda k: _unit_force(axis(k), where(k))


def _couple_about(axis: Evaluate) -> Evaluate:
    return lambda k: _unit_couple(axis(k))


def _unit_force(direction: np.ndarray, point: np.ndarray) -> np.ndarray:
    norm = np.linalg.norm(direction)
    return force_wrench(direction / norm, point) if norm > 1e-9 else np.zeros(6)


def _unit_couple(axis: np.ndarray) -> np.ndarray:
    norm = np.linalg.norm(axis)
    return torque_wrench(axis / norm) if norm > 1e-9 else np.zeros(6)


def _named_basis(candidates: list[tuple[dict, Evaluate]], systems: list[tuple[MechanismKinematics, np.ndarray]], size: int) -> list[tuple[dict, np.ndarray]]:
    """Greedily, named candidates in the system at every configuration of ``systems`` (the
    first one is where they are reported), independent of those chosen before."""
    chosen: list[tuple[dict, np.ndarray]] = []
    for entry, evaluate in candidates:
        if len(chosen) == size:
            break
        values = [evaluate(k) for k, _ in systems]
        if any(np.linalg.norm(v) == 0.0 or not _in_span(v, system) for v, (_, system) in zip(values, systems)):
            continue
        trial = np.column_stack([w for _, w in chosen] + [values[0]])
        if np.linalg.svd(trial, compute_uv=False)[-1] > 1e-6 * np.linalg.norm(trial):
            chosen.append((entry, values[0]))
    return chosen


def _last_link(mech: Mechanism, chain_index: int) -> str:
    chain = mech.chains[chain_index]
    return mech.link_name(chain.joint_ids[-1])


def _unnamed(mech: Mechanism, kinematics: MechanismKinematics, chain_index: int, wrench: np.ndarray) -> dict:
    """A couple (or the couple part of a wrench) as a fixed vector in the frame of the chain's last link."""
    link = _last_link(mech, chain_index)
    frame = mech.model.getFrameId(link)
    local = kinematics.frame_rotations[frame].T @ (wrench[3:6] if np.linalg.norm(wrench[0:3]) < 1e-9 else wrench[0:3])
    return {"direction": {"vector": [float(v) for v in local], "frame": link}}


def _constraint_wrenches(
    kinematics: MechanismKinematics, chain_index: int, systems: list[tuple[MechanismKinematics, np.ndarray]], names: _Names
) -> tuple[DerivedWrench, ...]:
    mech = kinematics.mechanism
    chain_name = mech.chains[chain_index].name
    system = systems[0][1]
    chosen = _named_basis(names.candidates(), systems, system.shape[1])
    result = []
    link = _last_link(mech, chain_index)
    for k, (entry, wrench) in enumerate(chosen):
        result.append(DerivedWrench({"name": f"{chain_name}_constraint_{k + 1}", "chain": chain_name, "kind": "constraint", **entry, "link": link}, wrench))
    if len(chosen) < system.shape[1]:  # complete the basis with what no name fits
        named = np.column_stack([w for _, w in chosen]) if chosen else np.zeros((6, 0))
        rest = system - named @ np.linalg.lstsq(named, system, rcond=None)[0] if chosen else system
        U, _, _ = np.linalg.svd(rest, full_matrices=False)
        for k in range(system.shape[1] - len(chosen)):
            wrench = U[:, k] / np.linalg.norm(U[:, k])
            entry = {
                "name": f"{chain_name}_constraint_{len(result) + 1}",
                "chain": chain_name,
                "kind": "constraint",
                "type": "torque",
                **_unnamed(mech, kinematics, chain_index, wrench),
                "link": link,
            }
            result.append(DerivedWrench(entry, wrench, named=False))
    return tuple(result)


def _actuation_system(chain: ChainKinematics, position: int) -> tuple[np.ndarray, np.ndarray]:
    """Wrenches reciprocal to the chain's motions with joint ``position`` locked (columns), and
    the twist of the motion that joint drives."""
    s = chain.screws.shape[1]
    theta, twists = chain.motions[:s], chain.motions[s:]
    row = theta[position]
    locked = scipy.linalg.null_space(row[None, :]) if theta.shape[1] > 1 else np.zeros((theta.shape[1], 0))
    return _reciprocal_basis(twists @ locked), twists @ (row / (row @ row))


def _actuation_wrenches(
    kinematics: MechanismKinematics, chain_index: int, systems: list[tuple[MechanismKinematics, np.ndarray]], names: _Names
) -> tuple[DerivedWrench, ...]:
    chain = kinematics.chains[chain_index]
    system = systems[0][1]
    result = []
    for position in chain.chain.actuated:
        joint = chain.chain.spec.joints[position]
        locked = [(k, _actuation_system(k.chains[chain_index], position)[0]) for k, _ in systems]
        candidates, drive = _actuation_system(chain, position)
        extra = candidates - system @ np.linalg.lstsq(system, candidates, rcond=None)[0] if system.shape[1] else candidates
        dual = np.linalg.svd(extra, full_matrices=False)[0][:, 0]
        if wrench_row(dual) @ drive < 0:
            dual = -dual
        entry = {"name": f"{chain.chain.name}_actuation_{joint}", "chain": chain.chain.name, "kind": "actuation", "joint": joint}
        named = next(
            ((e, w) for e, w in _named_basis(names.candidates(), locked, candidates.shape[1]) if not _in_span(w, system) and abs(wrench_row(w) @ drive) > 1e-6),
            None,
        )
        result.append(DerivedWrench({**entry, **named[0]}, named[1]) if named else DerivedWrench({**entry, "type": "joint"}, dual))
    return tuple(result)


def derive_wrenches(kinematics: MechanismKinematics, also_at: tuple[MechanismKinematics, ...] = ()) -> tuple[ChainWrenches, ...]:
    """Every chain's constraint-wrench system and actuation wrenches at ``kinematics``' configuration.

    Args:
        also_at: kinematics at other configurations (e.g. a pose near home): a direction form is
            used only if it gives a wrench of the system there too, so that the derived spec
            stays right away from the configuration it was derived at.
    """
    result = []
    everywhere = (kinematics, *also_at)
    for index, chain in enumerate(kinematics.chains):
        names = _Names(kinematics.mechanism, index)
        systems = [(k, _reciprocal_basis(k.chains[index].twist_system)) for k in everywhere]
        constraint = _constraint_wrenches(kinematics, index, systems, names)
        actuation = _actuation_wrenches(kinematics, index, systems, names)
        result.append(ChainWrenches(chain.chain.name, chain.twist_system.shape[1], constraint, actuation, systems[0][1]))
    return tuple(result)


def wrenches_yaml(derived: tuple[ChainWrenches, ...]) -> str:
    """A ``wrenches:`` block for the spec, every stiffness and damping a marked placeholder."""
    import yaml

    lines = ["wrenches:"]
    for chain in derived:
        lines.append(f"# chain {chain.chain}: twist system of rank {chain.twist_rank}, {len(chain.constraint)} constraint wrenches")
        for wrench in (*chain.actuation, *chain.constraint):
            entry = {**wrench.entry, "stiffness": PLACEHOLDER_STIFFNESS, "damping": PLACEHOLDER_DAMPING}
            body = yaml.safe_dump([entry], sort_keys=False, default_flow_style=None).rstrip().splitlines()
            note = "  # PLACEHOLDER stiffness and damping: fill in" + (
                "" if wrench.named else "; no direction form fits this wrench: a fixed vector, valid near this pose only"
            )
            lines.append(body[0] + note)
            lines += body[1:]
    return "\n".join(lines) + "\n"


def nearby_configuration(mechanism: Mechanism, seed: int = 0, size: float = 1e-2, attempts: int = 5) -> Configuration | None:
    """A configuration near home (independent coordinates moved by about ``size`` m or rad,
    seeded), to check that derived direction forms hold away from home; ``None`` if none assembles."""
    rng = np.random.default_rng(seed)
    names = mechanism.spec.independent_coordinates or COORDINATE_NAMES[:6]
    home = pose_coordinates(home_configuration(mechanism).pose, mechanism.spec.tool_point)
    for _ in range(attempts):
        values = {n: home[n] + size * rng.uniform(-1.0, 1.0) for n in names}
        target = Pose.from_vector([values[n] for n in names]) if mechanism.spec.independent_coordinates is None else values
        try:
            return assemble(mechanism, target)
        except AssemblyError:
            size /= 2
    return None


def derived_wrench_system(mechanism: Mechanism) -> tuple[ChainWrenches, ...]:
    """:func:`derive_wrenches` at the home pose, with direction forms checked at a nearby pose."""
    home = mechanism_kinematics(check_mechanism(mechanism), home_configuration(check_mechanism(mechanism)))
    nearby = nearby_configuration(mechanism)
    return derive_wrenches(home, () if nearby is None else (mechanism_kinematics(mechanism, nearby),))
