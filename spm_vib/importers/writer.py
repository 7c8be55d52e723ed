"""The shared writer of the importers: a :class:`~spm_vib.importers.graph.Layout` -> a robot folder.

It writes ``DIR/<name>.urdf`` (the open tree in spm_vib's format: ``base``, the platform on a
floating joint, each chain a branch from the base, every named source frame a massless fixed
link, each closure's two frames) and ``DIR/<name>.yaml`` (the spec), then loads the folder like
a bundled robot to check it. The spec's home pose is the closed configuration nearest to the
source's reference (q = 0; :func:`spm_vib.mechanism.assembly_modes.nearest_configuration`, the platform
free), kept by ``assembly_mode``; its independent coordinates are chosen among
``x y z roll pitch yaw`` by a pivoted QR of their rates on the closed mechanism's motions; its
wrenches are derived (as ``spm-vib wrenches`` does), every stiffness and damping a marked
placeholder.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin
import scipy.linalg
import yaml

from ..base.errors import DescriptionError
from ..base.pose import COORDINATE_NAMES, Pose
from .graph import DEFAULT_LIMITS, Layout

if TYPE_CHECKING:
    from ..description.mechanism import Mechanism

__all__ = ["ImportReport", "write_robot"]


@dataclass
class ImportReport:
    """What an import wrote and what the user must still do.

    Attributes:
        spec_path, urdf_path: the files written.
        todo: what the user must fill in or check (placeholders, missing limits, suspect masses).
        notes: what the importer decided (platform, merged joints, home pose, coordinates).
    """

    spec_path: Path
    urdf_path: Path
    todo: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    def text(self) -> str:
        lines = [f"wrote {self.urdf_path} and {self.spec_path}"]
        lines += ["", "what the importer did:"] + [f"  - {n}" for n in self.notes]
        lines += ["", "what you must fill in or check:"] + [f"  - {t}" for t in self.todo]
        return "\n".join(lines)


def _v(values: Iterable[float]) -> str:
    return " ".join(repr(float(0.0 if abs(x) < 1e-300 else x)) for x in values)


def _origin(M: pin.SE3) -> str:
    return f'<origin xyz="{_v(M.translation)}" rpy="{_v(pin.rpy.matrixToRpy(M.rotation))}" />'


def _inertial(inertia: pin.Inertia) -> str:
    if inertia.mass <= 0.0:
        return ""
    I = inertia.inertia
    return (
        f'\n    <inertial>{_origin(pin.SE3(np.eye(3), inertia.lever))}<mass value="{float(inertia.mass)!r}" />'
        f'<inertia ixx="{float(I[0, 0])!r}" ixy="{float(I[0, 1])!r}" ixz="{float(I[0, 2])!r}" iyy="{float(I[1, 1])!r}" '
        f'iyz="{float(I[1, 2])!r}" izz="{float(I[2, 2])!r}" /></inertial>\n  '
    )


class _Names:
    def __init__(self) -> None:
        self.used: set[str] = set()

    def take(self, name: str) -> str:
        candidate, k = name, 2
        while candidate in self.used:
            candidate, k = f"{name}_{k}", k + 1
        self.used.add(candidate)
        return candidate


def _urdf_and_chains(layout: Layout, name: str) -> tuple[str, list[dict[str, Any]], dict[int, str]]:
    bodies, P = layout.bodies, layout.platform
    names = _Names()
    T = {0: pin.SE3.Identity(), P: layout.platform_frame}
    for chain in layout.chains:
        for e in chain.edges:
            T[e.b] = e.Eb
    link = {0: names.take("base")}
    for g in [P] + [e.b for c in layout.chains for e in c.edges]:
        link[g] = names.take(layout.platform_link if g == P and layout.platform_link else bodies[g].name)
    if layout.platform_link and bodies[P].name != layout.platform_link:
        bodies[P].frames.setdefault(bodies[P].name, pin.SE3.Identity())
    for chain in layout.chains:
        for e in chain.edges:
            names.used.add(e.name)
    platform_joint = names.take("platform_joint")
    parts = [f'<?xml version="1.0"?>\n<robot name="{name}">']
    parts.append('  <link name="base" />')
    for g in [P] + [e.b for c in layout.chains for e in c.edges]:
        parts.append(f'  <link name="{link[g]}">{_inertial(T[g].inverse().act(bodies[g].inertia))}</link>')
    parts.append(f'  <joint name="{platform_joint}" type="floating"><parent link="base" /><child link="{link[P]}" />{_origin(pin.SE3.Identity())}</joint>')
    for chain in layout.chains:
        for e in chain.edges:
            assert e.axis is not None, "a chain's tree joints are revolute or prismatic (Graph.layout), so they have an axis"
            lower, upper = e.limits or DEFAULT_LIMITS[e.kind]
            parts.append(
                f'  <joint name="{e.name}" type="{e.kind}"><parent link="{link[e.a]}" /><child link="{link[e.b]}" />'
                f'{_origin(T[e.a].inverse() * e.Ea)}<axis xyz="{_v(e.axis)}" />'
                f'<limit lower="{float(lower)!r}" upper="{float(upper)!r}" effort="1000.0" velocity="10.0" /></joint>'
            )

    def marker(frame_name: str, g: int, placement: pin.SE3) -> str:
        frame = names.take(frame_name)
        joint = names.take(f"{frame}_fixed")
        parts.append(f'  <link name="{frame}" />')
        parts.append(f'  <joint name="{joint}" type="fixed"><parent link="{link[g]}" /><child link="{frame}" />{_origin(T[g].inverse() * placement)}</joint>')
        return frame

    frames = {}
    for g in link:
        for frame_name, placement in bodies[g].frames.items():
            frames[frame_name] = marker(frame_name, g, placement)
    chains = []
    for chain in layout.chains:
        closures = []
        for c in chain.closures:
            a = marker(f"{c.name}_chain", c.body, c.frame)
            b = marker(f"{c.name}_{'platform' if c.on_platform else 'link'}", c.other, c.other_frame)
            closures.append({"type": c.type, "chain_frame": a, ("platform_frame" if c.on_platform else "link_frame"): b})
        chains.append(
            {
                "name": chain.name,
                "joints": [e.name for e in chain.edges],
                "actuated": [e.name for e in chain.edges if e.actuated],
                "closures": closures,
            }
        )
    parts.append("</robot>\n")
    return "\n".join(parts), chains, link


def _dummy_wrenches(chains: list[dict[str, Any]], link_names: list[str]) -> list[dict[str, Any]]:
    """Stand-ins so that the spec parses before its wrenches are derived."""
    wrenches = [
        {"name": f"{c['name']}_{j}_stand_in", "chain": c["name"], "kind": "actuation", "type": "joint", "joint": j, "stiffness": 1.0, "damping": 0.0}
        for c in chains
        for j in c["actuated"]
    ]
    if not wrenches:
        c = chains[0]
        wrenches.append(
            {
                "name": "stand_in",
                "chain": c["name"],
                "kind": "constraint",
                "type": "torque",
                "direction": {"vector": [0.0, 0.0, 1.0], "frame": link_names[0]},
                "link": link_names[0],
                "stiffness": 1.0,
                "damping": 0.0,
            }
        )
    return wrenches


def _pose_dict(pose: Pose) -> dict[str, list[float]]:
    return {"position": [float(v) for v in pose.position], "rpy": [float(v) for v in pose.rpy]}


def _independent_coordinates(mechanism: Mechanism, q: np.ndarray, source: str) -> tuple[list[str] | None, int]:
    """The platform coordinates (of ``x y z roll pitch yaw``) that best fix the closed mechanism's motion at ``q``."""
    from ..mechanism.assembly import closure_system

    # the closures' rows, then the rows of the six platform coordinates (the rates of x y z roll pitch yaw)
    system = closure_system(mechanism, COORDINATE_NAMES[:6], platform_fixed=False)
    J = system.evaluate(q[None], np.zeros((1, 6)), with_jacobian=True).jacobian[0]
    closures, coordinates = J[:-6], J[-6:]
    N = scipy.linalg.null_space(closures, rcond=1e-9)
    d = N.shape[1]
    if d == 0:
        raise DescriptionError(source, "", "the closed mechanism cannot move at the source's reference configuration (a structure, or a singular pose)")
    if d == 6:
        return None, d
    rows = np.vstack([coordinates[0:3], mechanism.characteristic_length * coordinates[3:6]])  # rotations counted at L
    _, _, pivots = scipy.linalg.qr((rows @ N).T, pivoting=True)
    chosen = sorted(pivots[:d])
    return [COORDINATE_NAMES[k] for k in chosen], d


def write_robot(layout: Layout, out: str | Path, name: str, source: str, description: str = "") -> ImportReport:
    """Write the robot folder ``out`` (URDF + spec) from ``layout`` and check that it loads.

    Raises:
        DescriptionError: the layout cannot be written or the written robot does not load
            (naming ``source``); AssemblyError: no closed configuration near the source's q = 0.
    """
    from ..description.mechanism import Mechanism
    from ..description.spec import parse_spec
    from ..mechanism.assembly_modes import nearest_configuration
    from ..mechanism.loading import load_robot
    from ..mechanism.wrench_derivation import derived_wrench_system, wrenches_yaml

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    urdf, chains, link = _urdf_and_chains(layout, name)
    link_names = [link[e.b] for c in layout.chains for e in c.edges]
    P = layout.platform
    spec: dict[str, Any] = {
        "name": name,
        "description": description or f"imported from {source}",
        "urdf": f"{name}.urdf",
        "platform": link[P],
        "home_pose": _pose_dict(Pose.from_placement(layout.bodies[P].world * layout.platform_frame)),
        "chains": chains,
    }
    stand_in = {**spec, "wrenches": _dummy_wrenches(chains, link_names)}
    mechanism = Mechanism(parse_spec(stand_in, source), urdf, source)
    model = mechanism.model
    reference = {}
    for chain in mechanism.chains:
        for joint, qi in zip(chain.spec.joints, chain.q_indices):
            reference[joint] = float(np.clip(0.0, model.lowerPositionLimit[qi], model.upperPositionLimit[qi]))
    closed = nearest_configuration(mechanism, reference)
    independent, dof = _independent_coordinates(mechanism, closed.q, source)
    spec["home_pose"] = _pose_dict(closed.pose)
    spec["independent_coordinates"] = independent
    spec["assembly_mode"] = reference
    gap = max(abs(math.remainder(closed.q[qi] - reference[j], 2 * math.pi)) for c in mechanism.chains for j, qi in zip(c.spec.joints, c.q_indices))
    mechanism = Mechanism(parse_spec({**spec, "wrenches": stand_in["wrenches"]}, source), urdf, source)
    derived = derived_wrench_system(mechanism)
    block = wrenches_yaml(derived)
    urdf_path, spec_path = out / f"{name}.urdf", out / f"{name}.yaml"
    report = ImportReport(spec_path, urdf_path, todo=list(layout.todo), notes=list(layout.notes))
    report.notes.append(
        f"{len(chains)} chains ({', '.join(c['name'] for c in chains)}), {dof} degrees of freedom"
        + (f", independent coordinates {', '.join(independent)}" if independent else "")
    )
    report.notes.append(
        f"home pose: the closed configuration nearest to the source's q = 0 (joints moved by up to {gap:.3g} m or rad), "
        f"platform at {closed.pose}; kept by assembly_mode (the q = 0 values)"
    )
    for joint in layout.missing_limits:
        report.todo.append(
            f"joint {joint!r}: no limits in the source (Pinocchio reads [0, 0]); written as +-2 pi rad (revolute) or +-10 m (prismatic): give the real range in {urdf_path.name}"
        )
    n_wrenches = sum(len(c.actuation) + len(c.constraint) for c in derived)
    report.todo.append(f"wrenches: stiffness and damping of all {n_wrenches} wrenches are PLACEHOLDERS (1e7, 1e3) in {spec_path.name}: fill in each one")
    for chain_wrenches in derived:
        for w in (*chain_wrenches.actuation, *chain_wrenches.constraint):
            if not w.named:
                report.todo.append(f"wrench {w.entry['name']!r}: no direction form fits; written as a fixed vector valid near home only: check it")
    report.todo.append("workspace: none given (optional): add a workspace box to reject poses outside it")
    header = ["# Imported by spm-vib import. Fill in before use:"] + [f"#   - {t}" for t in report.todo]
    body = yaml.safe_dump(spec, sort_keys=False, default_flow_style=None, width=120)
    urdf_path.write_text(urdf)
    spec_path.write_text("\n".join(header) + "\n" + body + block)
    load_robot(spec_path)
    return report
