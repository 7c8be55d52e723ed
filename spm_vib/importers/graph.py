"""The mechanism graph shared by the importers: rigid bodies, joints and loop closures.

An importer turns its source into a :class:`Graph` (usually from a Pinocchio model of the
source's open tree, :func:`graph_from_pinocchio`, plus its loop closures); :meth:`Graph.layout`
then puts it into spm_vib's topology (docs/robot_format.md):

1. welds (``6d`` closures, MJCF ``<weld>``) merge their bodies into one rigid body;
2. redundant cut joints are merged: a body held by exactly two revolute joints on one line
   (e.g. a marker sphere between a coaxial pair of revolutes at a cut) would spin freely; the
   pair becomes one revolute and the body's inertia goes to the first neighbour (reported);
3. the platform is chosen: ``platform=LINK``, else the body on a free joint from the base, else
   the body with the most joints (each becomes a chain's closure; ties: a body carrying a
   marker frame named like an effector or tool, then the heaviest);
4. with the base and the platform removed, each connected set of bodies is a chain; its joints
   form a tree re-rooted at its one joint to the base (joints traversed against their source
   direction are reversed), every other joint becomes a closure: on the platform
   (``platform_frame``) or between two links of the chain (``link_frame``); revolute joints
   become revolute closures, spherical ones point closures.

Edge convention: an edge joins frame ``Ea`` on body ``a`` to frame ``Eb`` on body ``b``:
``X_b Eb = X_a Ea exp(theta s)`` with ``s`` the unit axis (``[0; axis]`` for a revolute,
``[axis; 0]`` for a prismatic) in those frames; closures (spherical, weld) have no variable.
"""

from __future__ import annotations

import math
from collections.abc import Set
from dataclasses import dataclass, field, replace

import numpy as np
import pinocchio as pin

from ..base.errors import DescriptionError

__all__ = ["Body", "Edge", "Graph", "Layout", "graph_from_pinocchio"]

_JOINT_KINDS = ("revolute", "prismatic")
#: A body heavier than this many times the median body mass is reported as a suspect marker link.
MARKER_MASS_RATIO = 100.0
#: Limits written for a revolute (rad) or prismatic (m) joint whose source gives none.
DEFAULT_LIMITS = {"revolute": (-2 * math.pi, 2 * math.pi), "prismatic": (-10.0, 10.0)}
_EFFECTOR_WORDS = ("effector", "tool", "end", "platform", "tcp")


@dataclass
class Body:
    """A rigid body: its inertia and named frames in its own frame, its world placement at the
    source's reference configuration (q = 0, or MJCF ``qpos0``)."""

    name: str
    inertia: pin.Inertia
    world: pin.SE3
    frames: dict[str, pin.SE3] = field(default_factory=dict)


@dataclass
class Edge:
    """A joint or closure between bodies ``a`` and ``b`` (see the module docstring)."""

    name: str
    kind: str  # revolute | prismatic | spherical | weld | floating
    a: int
    b: int
    Ea: pin.SE3
    Eb: pin.SE3
    axis: np.ndarray | None = None
    limits: tuple[float, float] | None = None
    actuated: bool = False

    def reversed(self) -> Edge:
        """The same edge from ``b`` to ``a``: ``X_a Ea = X_b Eb exp(theta (-s))``, same value."""
        return replace(self, a=self.b, b=self.a, Ea=self.Eb, Eb=self.Ea, axis=None if self.axis is None else -self.axis)


@dataclass
class Closure:
    """A closure of the layout: its type, the chain-side body and frame, the other body and frame."""

    name: str
    type: str  # point | weld | revolute
    body: int
    frame: pin.SE3
    other: int
    other_frame: pin.SE3
    on_platform: bool


@dataclass
class Chain:
    name: str
    edges: list[Edge]  # tree joints, parents first, oriented from the base outwards
    closures: list[Closure]


@dataclass
class Layout:
    """The graph in spm_vib's topology: bodies (merged), the platform, the chains, and what was done."""

    bodies: list[Body]
    platform: int
    chains: list[Chain]
    notes: list[str]
    todo: list[str]
    missing_limits: list[str]
    platform_link: str | None = None  # a named frame of the platform body to be its link frame
    platform_frame: pin.SE3 = field(default_factory=pin.SE3.Identity)


class Graph:
    """Bodies (index 0 is the base) and edges of a source mechanism; see the module docstring."""

    def __init__(self, source: str) -> None:
        self.source = source
        self.bodies: list[Body] = []
        self.edges: list[Edge] = []
        self.missing_limits: list[str] = []

    def fail(self, field: str, problem: str) -> DescriptionError:
        return DescriptionError(self.source, field, problem)

    # --- layout ---------------------------------------------------------------------------

    def layout(self, platform: str | None = None) -> Layout:
        notes: list[str] = []
        todo: list[str] = []
        todo += self._marker_masses()
        bodies, edges = self._merge_welds(notes)
        keep = {0}
        if platform is not None:
            keep.add(self._group_of_name(bodies, platform))
        floating = [e for e in edges if e.kind == "floating"]
        if floating:
            keep.add(floating[0].b)
        edges = self._merge_coaxial(bodies, edges, notes, keep)
        P = self._choose_platform(bodies, edges, platform, floating, notes)
        chains = self._chains(bodies, edges, P)
        layout = Layout(bodies=bodies, platform=P, chains=chains, notes=notes, todo=todo, missing_limits=list(self.missing_limits))
        if platform is not None and platform in bodies[P].frames:  # the named link's frame is the platform frame
            layout.platform_link, layout.platform_frame = platform, bodies[P].frames.pop(platform)
        return layout

    def _marker_masses(self) -> list[str]:
        masses = [b.inertia.mass for b in self.bodies[1:]]
        positive = [m for m in masses if m > 0]
        if len(positive) < 3:
            return []
        median = float(np.median(positive))
        return [
            f"link {b.name!r}: mass {b.inertia.mass:.6g} kg, {b.inertia.mass / median:.3g} times the median body mass "
            f"({median:.3g} kg): a marker link? give its real mass and inertia in the URDF"
            for b in self.bodies[1:]
            if b.inertia.mass > MARKER_MASS_RATIO * median
        ]

    def _merge_welds(self, notes: list[str]) -> tuple[list[Body], list[Edge]]:
        """Contract every weld: one body per weld-connected group, named after its first member."""
        n = len(self.bodies)
        group = list(range(n))
        placement = [pin.SE3.Identity() for _ in range(n)]  # member frame in its group's frame
        welds = [e for e in self.edges if e.kind == "weld"]
        for weld in welds:
            a, b = group[weld.a], group[weld.b]
            if a == b:
                notes.append(f"weld {weld.name!r} joins two links already rigidly joined: ignored")
                continue
            if b < a:
                weld = weld.reversed()
                a, b = b, a
            # X_b Eb = X_a Ea: member b's frame in group a's frame
            link = placement[weld.a] * weld.Ea * weld.Eb.inverse() * placement[weld.b].inverse()
            for m in range(n):
                if group[m] == b:
                    group[m], placement[m] = a, link * placement[m]
        index = {g: k for k, g in enumerate(sorted(set(group)))}
        bodies: list[Body] = []
        for g in sorted(set(group)):
            root = self.bodies[g]
            merged = Body(root.name, pin.Inertia.Zero(), root.world, {})
            for m in range(n):
                if group[m] == g:
                    member = self.bodies[m]
                    merged.inertia += placement[m].act(member.inertia)
                    if m != g:
                        merged.frames[member.name] = placement[m]
                    for name, frame in member.frames.items():
                        merged.frames[name] = placement[m] * frame
            bodies.append(merged)
        for g in sorted(set(group)):
            members = [self.bodies[m].name for m in range(n) if group[m] == g]
            if len(members) > 1:
                notes.append(f"welded links {', '.join(members)} are one rigid body {members[0]!r}")
        edges = []
        for e in self.edges:
            if e.kind == "weld":
                continue
            a, b = group[e.a], group[e.b]
            if a == b:
                raise self.fail(e.name, f"joint {e.name!r} joins two links that a weld makes one rigid body (it cannot move)")
            edges.append(replace(e, a=index[a], b=index[b], Ea=placement[e.a] * e.Ea, Eb=placement[e.b] * e.Eb))
        return bodies, edges

    def _group_of_name(self, bodies: list[Body], name: str) -> int:
        for i, body in enumerate(bodies):
            if body.name == name or name in body.frames:
                return i
        raise self.fail("--platform", f"no link {name!r}; links: {', '.join(b.name for b in bodies[1:])}")

    @staticmethod
    def _line(edge: Edge, side: str) -> tuple[np.ndarray, np.ndarray]:
        frame = edge.Ea if side == "a" else edge.Eb
        return frame.translation, frame.rotation @ edge.axis

    def _merge_coaxial(self, bodies: list[Body], edges: list[Edge], notes: list[str], keep: set[int]) -> list[Edge]:
        changed = True
        while changed:
            changed = False
            for g in range(1, len(bodies)):
                if g in keep:
                    continue
                incident = [e for e in edges if g in (e.a, e.b)]
                if len(incident) != 2 or any(e.kind != "revolute" for e in incident):
                    continue
                e1 = incident[0] if incident[0].b == g else incident[0].reversed()
                e2 = incident[1] if incident[1].a == g else incident[1].reversed()
                p1, d1 = self._line(e1, "b")
                p2, d2 = self._line(e2, "a")
                scale = max(1.0, float(np.linalg.norm(p1)), float(np.linalg.norm(p2)))
                if np.linalg.norm(np.cross(d1, d2)) > 1e-9 or np.linalg.norm(np.cross(p2 - p1, d1)) > 1e-9 * scale:
                    continue
                C = e1.Eb.inverse() * e2.Ea
                merged = Edge(
                    e1.name,
                    "revolute",
                    e1.a,
                    e2.b,
                    e1.Ea,
                    e2.Eb * C.inverse(),
                    e1.axis,
                    limits=None,
                    actuated=e1.actuated or e2.actuated,
                )
                if e1.name not in self.missing_limits:
                    self.missing_limits.append(e1.name)
                X = e1.a
                to_X = e1.Ea * e1.Eb.inverse()  # body g's frame in X's frame at theta = 0
                bodies[X].inertia += to_X.act(bodies[g].inertia)
                bodies[X].frames[bodies[g].name] = to_X
                for name, frame in bodies[g].frames.items():
                    bodies[X].frames[name] = to_X * frame
                bodies[g].inertia = pin.Inertia.Zero()
                edges = [e for e in edges if e is not incident[0] and e is not incident[1]] + [merged]
                notes.append(
                    f"redundant cut joints: {incident[0].name!r} and {incident[1].name!r} are revolutes on one line through link "
                    f"{bodies[g].name!r}, which would spin freely; merged into one revolute {e1.name!r} "
                    f"({bodies[g].name!r} and its inertia attached to {bodies[X].name!r})"
                )
                bodies[g].name = ""  # removed
                changed = True
                break
        return edges

    def _choose_platform(self, bodies: list[Body], edges: list[Edge], platform: str | None, floating: list[Edge], notes: list[str]) -> int:
        if platform is not None:
            P = self._group_of_name(bodies, platform)
            if floating and floating[0].b != P:
                raise self.fail("--platform", f"link {platform!r} is not the body on the free joint {floating[0].name!r} ({bodies[floating[0].b].name!r})")
            notes.append(f"platform: {bodies[P].name!r} (given)")
            return P
        if floating:
            notes.append(f"platform: {bodies[floating[0].b].name!r}, the body on the free joint {floating[0].name!r}")
            return floating[0].b
        candidates = [g for g in range(1, len(bodies)) if bodies[g].name]
        if not candidates:
            raise self.fail("", "no moving body to be the platform")

        def score(g: int) -> tuple[int, bool, float]:
            degree = sum(g in (e.a, e.b) for e in edges)
            marked = any(w in name.lower() for name in (bodies[g].name, *bodies[g].frames) for w in _EFFECTOR_WORDS)
            return (degree, marked, bodies[g].inertia.mass)

        P = max(candidates, key=score)
        notes.append(
            f"platform: {bodies[P].name!r}, the body closing the most loops ({score(P)[0]} joints; ties broken by an effector-like frame, "
            "then by mass); choose another with --platform LINK"
        )
        return P

    def _chains(self, bodies: list[Body], edges: list[Edge], P: int) -> list[Chain]:
        moving = [e for e in edges if e.kind != "floating"]
        members = [g for g in range(1, len(bodies)) if g != P and bodies[g].name]
        component: dict[int, int] = {}
        for g in members:
            if g in component:
                continue
            stack, component[g] = [g], g
            while stack:
                x = stack.pop()
                for e in moving:
                    for u, v in ((e.a, e.b), (e.b, e.a)):
                        if u == x and v not in (0, P) and v not in component:
                            component[v] = g
                            stack.append(v)
        for e in moving:
            if {e.a, e.b} == {0, P}:
                raise self.fail(e.name, f"joint {e.name!r} joins the base to the platform {bodies[P].name!r} directly; spm_vib chains need at least one joint")
        chains = []
        for root in dict.fromkeys(component.values()):
            group = {g for g, c in component.items() if c == root}
            base_edges = [e for e in moving if (e.a == 0 and e.b in group) or (e.b == 0 and e.a in group)]
            names = ", ".join(repr(bodies[g].name) for g in sorted(group))
            if len(base_edges) != 1:
                listed = ", ".join(repr(e.name) for e in base_edges) or "none"
                raise self.fail(
                    "",
                    f"the links {names} form a chain that must leave the base through one joint, it has {len(base_edges)}: {listed}; "
                    "choose another platform with --platform",
                )
            first = base_edges[0] if base_edges[0].a == 0 else base_edges[0].reversed()
            if first.kind not in _JOINT_KINDS:
                raise self.fail(first.name, f"joint {first.name!r} at the base is {first.kind}: spm_vib chains start with a revolute or prismatic joint")
            tree, reached, used = [first], {first.b}, {id(base_edges[0])}
            frontier = [first.b]
            while frontier:
                x = frontier.pop(0)
                for e in moving:
                    if id(e) in used or e.kind not in _JOINT_KINDS:
                        continue
                    for oriented in (e, e.reversed()):
                        if oriented.a == x and oriented.b in group and oriented.b not in reached:
                            tree.append(oriented)
                            reached.add(oriented.b)
                            used.add(id(e))
                            frontier.append(oriented.b)
                            break
            if reached != group:
                missing = ", ".join(repr(bodies[g].name) for g in sorted(group - reached))
                raise self.fail("", f"links {missing} hang only by spherical joints inside their chain: not expressible in spm_vib's format")
            chain_name = f"chain_{first.name}"
            closures = []
            for e in moving:
                if id(e) in used or not ({e.a, e.b} & group) or 0 in (e.a, e.b):
                    continue
                oriented = e if e.a in group else e.reversed()
                if oriented.actuated:
                    raise self.fail(
                        e.name, f"actuated joint {e.name!r} would become a loop closure of chain {chain_name!r}; choose another platform with --platform"
                    )
                if oriented.kind == "prismatic":
                    raise self.fail(
                        e.name,
                        f"prismatic joint {e.name!r} would become a loop closure of chain {chain_name!r} (closures are point, weld or revolute); choose another platform with --platform",
                    )
                closures.append(self._closure(oriented, oriented.b == P))
            if not any(c.on_platform for c in closures):
                raise self.fail("", f"chain {chain_name!r} (links {names}) does not reach the platform {bodies[P].name!r}")
            chains.append(Chain(chain_name, tree, closures))
        return chains

    @staticmethod
    def _closure(edge: Edge, on_platform: bool) -> Closure:
        if edge.kind == "spherical":
            return Closure(edge.name, "point", edge.a, edge.Ea, edge.b, edge.Eb, on_platform)
        # a revolute closure: the frames' z axes along the joint axis (welds were merged, prismatic
        # closures refused, so the joint is revolute and has its axis)
        assert edge.axis is not None, f"closure {edge.name!r} of kind {edge.kind!r} has no axis"
        R = _rotation_z_to(edge.axis)
        return Closure(edge.name, "revolute", edge.a, edge.Ea * R, edge.b, edge.Eb * R, on_platform)


def _rotation_z_to(axis: np.ndarray) -> pin.SE3:
    """A rotation taking z to ``axis`` (unit)."""
    z = np.array([0.0, 0.0, 1.0])
    axis = axis / np.linalg.norm(axis)
    v, c = np.cross(z, axis), float(z @ axis)
    if np.linalg.norm(v) < 1e-12:
        return pin.SE3(np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0]), np.zeros(3))
    return pin.SE3(pin.exp3(v / np.linalg.norm(v) * math.atan2(np.linalg.norm(v), c)), np.zeros(3))


def _joint_kind(joint: pin.JointModel) -> tuple[str, np.ndarray | None]:
    """(kind, axis) of a one-joint Pinocchio model, from its motion subspace."""
    short = joint.shortname()
    if short == "JointModelFreeFlyer":
        return "floating", None
    if short == "JointModelSpherical" or short == "JointModelSphericalZYX":
        return "spherical", None
    data = joint.createData()
    joint.calc(data, np.array([1.0, 0.0]) if joint.nq == 2 else np.zeros(joint.nq))  # RUBX etc.: (cos, sin)
    S = np.asarray(data.S).reshape(6, -1)
    if S.shape[1] != 1:
        raise ValueError(short)
    v, w = S[0:3, 0], S[3:6, 0]
    if np.linalg.norm(w) > 1e-12 and np.linalg.norm(v) < 1e-12:
        return "revolute", w / np.linalg.norm(w)
    if np.linalg.norm(w) < 1e-12:
        return "prismatic", v / np.linalg.norm(v)
    raise ValueError(short)


def graph_from_pinocchio(
    model: pin.Model,
    source: str,
    joint_names: dict[int, list[str]] | None = None,
    actuated: Set[str] = frozenset(),
    limits: dict[str, tuple[float, float] | None] | None = None,
) -> tuple[Graph, dict[int, int]]:
    """The graph of a Pinocchio model's tree (no closures yet) and the body index of each joint.

    Args:
        joint_names: per composite joint id, the names of its sub-joints (MJCF: the joints of one body).
        actuated: names of the actuated joints.
        limits: joint name -> (lower, upper), or ``None`` for none given, overriding the model's
            (default: the model's; ``lower == upper`` or infinite means none given).
    """
    graph = Graph(source)
    data = model.createData()
    q0 = pin.neutral(model)
    pin.forwardKinematics(model, data, q0)
    body_of_joint = {0: 0}
    graph.bodies.append(Body("base", pin.Inertia.Zero(), pin.SE3.Identity()))

    def add_edge(name: str, joint: pin.JointModel, a: int, Ea: pin.SE3, b: int, lower: float, upper: float) -> None:
        try:
            kind, axis = _joint_kind(joint)
        except ValueError:
            raise graph.fail(name, f"joint {name!r} is a {joint.shortname()}: the importers take revolute, prismatic, spherical and free joints") from None
        given = limits.get(name, (lower, upper)) if limits is not None and name in limits else (lower, upper)
        bounds = None
        if kind in _JOINT_KINDS:
            if given is None or not (np.isfinite(given[0]) and np.isfinite(given[1])) or given[0] >= given[1]:
                bounds = DEFAULT_LIMITS[kind]
                graph.missing_limits.append(name)
            else:
                bounds = (float(given[0]), float(given[1]))
        graph.edges.append(Edge(name, kind, a, b, Ea, pin.SE3.Identity(), axis, bounds, name in actuated))

    for j in range(1, model.njoints):
        joint = model.joints[j]
        parent = body_of_joint[model.parents[j]]
        placement = model.jointPlacements[j]
        iq = model.idx_qs[j]
        if joint.shortname() == "JointModelComposite":
            composite = joint.extract()
            names = (joint_names or {}).get(j) or [f"{model.names[j]}_{k}" for k in range(len(composite.joints))]
            world = data.oMi[model.parents[j]] * placement
            a = parent
            offset = 0
            for k, (sub, sub_placement) in enumerate(zip(composite.joints, composite.jointPlacements)):
                Ea = placement * sub_placement if k == 0 else sub_placement
                world = world * sub_placement
                last = k == len(composite.joints) - 1
                if last:
                    b = len(graph.bodies)
                    graph.bodies.append(Body(names[k], model.inertias[j].copy(), data.oMi[j]))
                else:
                    b = len(graph.bodies)
                    graph.bodies.append(Body(f"{names[k]}_link", pin.Inertia.Zero(), world))
                add_edge(names[k], sub, a, Ea, b, model.lowerPositionLimit[iq + offset], model.upperPositionLimit[iq + offset])
                offset += sub.nq
                a = b
            body_of_joint[j] = len(graph.bodies) - 1
            continue
        b = len(graph.bodies)
        graph.bodies.append(Body(model.names[j], model.inertias[j].copy(), data.oMi[j]))
        body_of_joint[j] = b
        add_edge(model.names[j], joint, parent, placement, b, model.lowerPositionLimit[iq], model.upperPositionLimit[iq] if joint.nq == 1 else np.inf)
    # name each body after its first link (BODY frame), and keep every other frame by name
    edge_names = {e.name for e in graph.edges}
    named = set()
    for frame in model.frames:
        if frame.name == "universe":
            continue
        b = body_of_joint[frame.parentJoint]
        if frame.type == pin.BODY and b not in named:
            named.add(b)
            if b != 0:
                graph.bodies[b].name = frame.name
                continue
        if frame.type == pin.JOINT and frame.name in edge_names:
            continue
        graph.bodies[b].frames[frame.name] = frame.placement
    for body in graph.bodies:
        body.frames.pop(body.name, None)
    return graph, body_of_joint
