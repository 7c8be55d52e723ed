"""Meshcat visualisation of a robot and the animation of one of its vibration modes.

The robot is drawn from its URDF's visual geometry where it has some (boxes, cylinders, spheres
and meshes with their colours and origins, :mod:`spm_vib.display.urdf_visuals`), and with simple shapes
for the bodies that have none: a cylinder for every chain link (between the link's joint origin
and the origin of the next joint, or of the chain's closure frame), a rod and a barrel for every
prismatic stroke, spheres at the joints (not between two bodies that both have geometry), a disc
for the platform (through its closure points), a rod for the tool, a plate for the base. The
tool point is always marked by a small sphere. ``visuals=False`` draws the simple shapes only.

Mode ``K`` of the chosen model (:data:`MODEL_KINDS`) is animated as the platform motion
``q(t) = q_home (+) s sin(phase) * phi_K``, ``phi_K = basis @ shapes[:, K - 1]`` normalised to
unit 2-norm, in the robot axes (docs/conventions.md). Its world motion ``[w; v_c]`` is read
from the tree velocity ``v = kinematics.tree_velocity(phi_K)`` (which does the robot-axes
conversion): rotation ``s sin(phase) w`` about world axes through the mass centre, then
mass-centre translation ``s sin(phase) v_c``; every chain follows to first order,
``q_tree = pin.integrate(model, q_home, s sin(phase) * v)`` (for a mode of the overall model
that the chains cannot follow, the joint rates are the least-squares ones, so a stiff constraint
visibly "deforms"). The scale ``s`` makes the largest displacement of a platform point (closure
points, tool point) equal to ``amplitude`` (default :data:`DEFAULT_AMPLITUDE_FRACTION` of the
platform radius). The path of the platform mass centre is drawn as a red trace, and an arrow
at the home mass centre shows the mode's direction (green: translation of the mass centre;
purple: rotation axis, when the rotation dominates).

:func:`write_static_html` writes a self-contained HTML page (meshcat's ``static_html``, meshes
embedded) that plays the animation in any browser without a server, with a caption
(:attr:`ModeAnimation.caption`: robot, model, mode, frequency, damping ratio, normalisation,
amplitude) in the element :data:`CAPTION_ID`; :class:`MeshcatSession` runs a live meshcat server
(:func:`show_mode` draws into it, the caption a panel fixed in front of the camera).
"""

from __future__ import annotations

import contextlib
import io
import math
import subprocess
import warnings
from dataclasses import dataclass
from html import escape
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from ..base.errors import InvalidArgumentError
from ..base.extras import require_extra
from ..base.options import ModelKind
from ..base.pose import Pose
from ..description.mechanism import Chain, Mechanism
from ..mechanism.assembly import platform_configuration
from ..vibration.model import MODEL_KINDS, VibrationModel
from .urdf_visuals import Visual, mechanism_visuals

require_extra("viewer", "the meshcat viewer")
with warnings.catch_warnings():  # meshcat's server module imports the deprecated zmq.eventloop.ioloop
    warnings.simplefilter("ignore", DeprecationWarning)
    import meshcat
    import meshcat.animation
    import meshcat.geometry as g
    import meshcat.transformations as tf

if TYPE_CHECKING:
    from typing_extensions import Self

__all__ = [
    "CAPTION_ID",
    "DEFAULT_AMPLITUDE_FRACTION",
    "MODEL_KINDS",
    "MeshcatSession",
    "ModeAnimation",
    "RobotSketch",
    "draw_mode",
    "mode_animation",
    "show_mode",
    "static_mode_html",
    "write_static_html",
]

#: Default largest platform-point displacement, as a fraction of the platform radius.
DEFAULT_AMPLITUDE_FRACTION = 0.1
#: Path of the robot in the meshcat scene tree.
SCENE_ROOT = "spm_vib"

_MIN_LENGTH = 1e-6
_COLOURS = {
    "link": 0x1F5FBF,
    "rod": 0x8FB8EF,
    "barrel": 0x123F80,
    "joint": 0x333333,
    "platform": 0xF07F0E,
    "tool": 0xC0392B,
    "base": 0x9A9A9A,
    "trace": 0xD62728,
    "arrow_translation": 0x2CA02C,
    "arrow_rotation": 0x9467BD,
    "marker": 0xD62728,
}


def _phong(colour: int, opacity: float = 1.0) -> g.MeshPhongMaterial:
    return g.MeshPhongMaterial(color=colour, opacity=opacity)


def _cylinder_transform(start: np.ndarray, end: np.ndarray) -> tuple[np.ndarray, float]:
    """4x4 placing a unit-height meshcat cylinder (axis y) from ``start`` to ``end``, and its length."""
    axis = end - start
    length = float(np.linalg.norm(axis))
    T = np.eye(4)
    T[:3, 3] = 0.5 * (start + end)
    if length < 1e-12:
        return T, length
    d = axis / length
    y = np.array([0.0, 1.0, 0.0])
    c = float(np.clip(y @ d, -1.0, 1.0))
    cross = np.cross(y, d)
    s = float(np.linalg.norm(cross))
    if s < 1e-12:
        R = np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    else:
        R = pin.exp3(cross / s * math.atan2(s, c))
    T[:3, :3] = R
    return T, length


def _se3_matrix(M: pin.SE3) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = M.rotation
    T[:3, 3] = M.translation
    return T


@dataclass(frozen=True)
class _Segment:
    """A cylinder between two points of the tree (drawn at its home length, a prismatic stroke stretched)."""

    name: str
    kind: str  # link, rod, barrel
    radius: float
    chain: int
    start: tuple  # ("A"|"B"|"end", k)
    end: tuple
    home_length: float
    fixed_length: float | None = None  # barrels: length along start -> end direction

    @property
    def varies(self) -> bool:
        """A prismatic stroke: its length changes with the configuration."""
        return self.kind == "rod"


class RobotSketch:
    """The simple-shape drawing of a mechanism, placed at any tree configuration.

    Args:
        mechanism: the robot.
        q_home: configuration that decides which segments have a length (zero-length ones,
            e.g. the massless cross of a universal joint, are not drawn).
    """

    def __init__(self, mechanism: Mechanism, q_home: np.ndarray, visuals: bool = True) -> None:
        self.mechanism = mechanism
        model = mechanism.model
        self.data = model.createData()
        self.visuals: tuple[Visual, ...] = mechanism_visuals(mechanism) if visuals else ()
        #: Pinocchio joints whose body has URDF geometry (0: the base): no simple shapes for them.
        self.bodies_with_geometry = frozenset(v.joint_id for v in self.visuals)
        self.platform_has_geometry = mechanism.platform_joint_id in self.bodies_with_geometry
        own = self.bodies_with_geometry.__contains__
        points, _ = self._points(q_home)
        platform_local = self._platform_local_points()
        point_closures = [p for c, p in zip(mechanism.chains, platform_local) if c.is_point_closure]
        closure_points = np.array(point_closures or platform_local)
        self.disc_centre = closure_points.mean(axis=0)
        self.platform_radius = float(max(0.05, np.max(np.linalg.norm(closure_points - self.disc_centre, axis=1))))
        self.platform_points_local = np.vstack([np.array(platform_local), np.asarray(mechanism.spec.tool_point, dtype=float)[None, :]])
        scale = self.platform_radius
        self.link_radius = 0.06 * scale
        self.sphere_radius = 0.11 * scale
        self.segments: list[_Segment] = []
        self.joint_points: list[tuple[str, tuple]] = []
        for ci, chain in enumerate(mechanism.chains):
            A, B, end = points[ci]
            n = chain.n_joints
            seen: list[np.ndarray] = []

            def add_sphere(key: tuple, where: np.ndarray, bodies: tuple[int, ...], seen: list[np.ndarray] = seen, chain: Chain = chain, ci: int = ci) -> None:
                if all(np.linalg.norm(where - p) > _MIN_LENGTH for p in seen):
                    seen.append(where)
                    if not all(own(b) for b in bodies):  # a joint between bodies that all have geometry: none
                        self.joint_points.append((f"{chain.name}/joint_{len(seen)}", (ci, key)))

            for k, joint_id in enumerate(chain.joint_ids):
                parent = int(model.parents[joint_id])
                add_sphere(("A", k), A[k], (parent, joint_id))
                if self._is_prismatic(joint_id):
                    stroke = float(np.linalg.norm(B[k] - A[k]))
                    if stroke > _MIN_LENGTH:
                        if not own(joint_id):  # the stroke moves with the joint's body, the barrel with its parent
                            self.segments.append(_Segment(f"{chain.name}/stroke_{k}", "rod", 0.6 * self.link_radius, ci, ("A", k), ("B", k), stroke))
                        if not own(parent):
                            self.segments.append(
                                _Segment(f"{chain.name}/barrel_{k}", "barrel", 1.5 * self.link_radius, ci, ("A", k), ("B", k), 0.55 * stroke, 0.55 * stroke)
                            )
                    add_sphere(("B", k), B[k], (joint_id,))
                nxt = ("A", k + 1) if k + 1 < n else ("end", 0)
                nxt_point = A[k + 1] if k + 1 < n else end
                length = float(np.linalg.norm(nxt_point - B[k]))
                if length > _MIN_LENGTH and not own(joint_id):
                    self.segments.append(_Segment(f"{chain.name}/link_{k}", "link", self.link_radius, ci, ("B", k), nxt, length))
            add_sphere(("end", 0), end, (int(model.frames[chain.chain_frame_id].parentJoint), mechanism.platform_joint_id))
        base = np.array([points[ci][0][0] for ci in range(len(mechanism.chains))])
        self.base_centre = base.mean(axis=0)
        self.base_radius = float(np.max(np.linalg.norm(base[:, :2] - self.base_centre[:2], axis=1))) + 2 * self.sphere_radius
        self.tool_point = np.asarray(mechanism.spec.tool_point, dtype=float)

    @property
    def _has_tool_rod(self) -> bool:
        return bool(np.linalg.norm(self.tool_point - self.disc_centre) > _MIN_LENGTH)

    # --- geometry at a configuration ------------------------------------------------------

    def _is_prismatic(self, joint_id: int) -> bool:
        name = self.mechanism.model.joints[joint_id].shortname()
        return name in ("JointModelPX", "JointModelPY", "JointModelPZ") or name.startswith("JointModelPrismatic")

    def _platform_local_points(self) -> list[np.ndarray]:
        """Closure frame origins in the platform joint frame."""
        model = self.mechanism.model
        return [np.array(model.frames[c.platform_frame_id].placement.translation) for c in self.mechanism.chains]

    def _points(self, q: np.ndarray) -> tuple[list[tuple[list[np.ndarray], list[np.ndarray], np.ndarray]], pin.SE3]:
        """Per chain: fixed-side joint origins ``A``, moving-side ``B`` and the closure frame
        origin; and :meth:`platform_placement` (one forward kinematics at ``q``)."""
        mech = self.mechanism
        model, data = mech.model, self.data
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        out = []
        for chain in mech.chains:
            A = [np.array((data.oMi[model.parents[j]] * model.jointPlacements[j]).translation) for j in chain.joint_ids]
            B = [np.array(data.oMi[j].translation) for j in chain.joint_ids]
            out.append((A, B, np.array(data.oMf[chain.chain_frame_id].translation)))
        return out, pin.SE3(data.oMi[mech.platform_joint_id])

    def platform_placement(self, q: np.ndarray) -> pin.SE3:
        """World placement of the platform joint frame at the tree configuration ``q``."""
        pin.forwardKinematics(self.mechanism.model, self.data, q)
        return pin.SE3(self.data.oMi[self.mechanism.platform_joint_id])

    def placements(self, q: np.ndarray) -> dict[str, tuple[np.ndarray, float | None]]:
        """World transform (4x4) of every moving element and, for a prismatic stroke, the
        scale of its length (current length / home length; ``None`` for rigid elements)."""
        points, platform_placement = self._points(q)
        out: dict[str, tuple[np.ndarray, float | None]] = {}

        def point(ci: int, key: tuple) -> np.ndarray:
            A, B, end = points[ci]
            return end if key[0] == "end" else (A if key[0] == "A" else B)[key[1]]

        for seg in self.segments:
            start, end = point(seg.chain, seg.start), point(seg.chain, seg.end)
            if seg.fixed_length is not None:
                direction = end - start
                norm = np.linalg.norm(direction)
                end = start + (direction / norm if norm > 0 else direction) * seg.fixed_length
            T, length = _cylinder_transform(start, end)
            out[seg.name] = (T, length / seg.home_length if seg.varies else None)
        for name, (ci, key) in self.joint_points:
            T = np.eye(4)
            T[:3, 3] = point(ci, key)
            out[name] = (T, None)
        platform = _se3_matrix(platform_placement)
        if not self.platform_has_geometry:
            disc = np.eye(4)
            disc[:3, :3] = tf.rotation_matrix(math.pi / 2, [1, 0, 0])[:3, :3]
            disc[:3, 3] = self.disc_centre
            out["platform/disc"] = (platform @ disc, None)
            if self._has_tool_rod:
                T, _ = _cylinder_transform(self.disc_centre, self.tool_point)
                out["platform/tool_rod"] = (platform @ T, None)
        for visual in self.visuals:
            out[visual.name] = (_se3_matrix(self.data.oMf[visual.frame_id]) @ visual.local, None)
        T = np.eye(4)
        T[:3, 3] = self.tool_point
        out["platform/tool"] = (platform @ T, None)
        return out

    def objects(self) -> dict[str, g.Object]:
        """The meshcat object of every element (cylinders at their home length)."""
        out: dict[str, g.Object] = {}
        for seg in self.segments:
            out[seg.name] = g.Mesh(g.Cylinder(seg.home_length, seg.radius), _phong(_COLOURS[seg.kind]))
        for name, _ in self.joint_points:
            out[name] = g.Mesh(g.Sphere(self.sphere_radius), _phong(_COLOURS["joint"]))
        if not self.platform_has_geometry:
            thickness = max(0.01, 0.08 * self.platform_radius)
            out["platform/disc"] = g.Mesh(g.Cylinder(thickness, self.platform_radius), _phong(_COLOURS["platform"]))
            if self._has_tool_rod:
                tool_length = float(np.linalg.norm(self.tool_point - self.disc_centre))
                out["platform/tool_rod"] = g.Mesh(g.Cylinder(tool_length, 0.8 * self.link_radius), _phong(_COLOURS["tool"]))
        for visual in self.visuals:
            out[visual.name] = g.Mesh(visual.geometry, _phong(visual.colour, visual.rgba[3]))
        out["platform/tool"] = g.Mesh(g.Sphere(0.7 * self.sphere_radius), _phong(_COLOURS["tool"]))
        return out

    def draw(self, vis: meshcat.Visualizer, q: np.ndarray) -> None:
        """Set every object, the base plate and their transforms at ``q`` under :data:`SCENE_ROOT`."""
        root = vis[SCENE_ROOT]
        for name, obj in self.objects().items():
            root[name].set_object(obj)
        for name, (T, stretch) in self.placements(q).items():
            root[name].set_transform(T)
            if stretch is not None:
                root[name].set_property("scale", [1.0, max(stretch, 1e-9), 1.0])
        if 0 not in self.bodies_with_geometry:  # the base has no geometry of its own
            thickness = 0.01
            plate = np.eye(4)
            plate[:3, :3] = tf.rotation_matrix(math.pi / 2, [1, 0, 0])[:3, :3]
            plate[:3, 3] = self.base_centre - [0.0, 0.0, thickness / 2 + self.sphere_radius]
            root["base/plate"].set_object(g.Mesh(g.Cylinder(thickness, self.base_radius), _phong(_COLOURS["base"], 0.6)))
            root["base/plate"].set_transform(plate)

    def bounding_box(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper corners of every drawn point at ``q`` (m)."""
        placements = self.placements(q)
        pts = [T[:3, 3] for T, _ in placements.values()]
        if 0 not in self.bodies_with_geometry:
            pts += [self.base_centre + self.base_radius * np.array(d) for d in ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0))]
        platform = self.platform_placement(q)
        if not self.platform_has_geometry:
            pts += [platform.act(self.disc_centre + self.platform_radius * np.array(d)) for d in ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0))]
        for visual in self.visuals:
            T = placements[visual.name][0]
            pts += list(visual.corners @ T[:3, :3].T + T[:3, 3])
        every = np.array(pts)
        return every.min(axis=0), every.max(axis=0)


# --- the mode animation ------------------------------------------------------------------------


@dataclass(frozen=True)
class ModeAnimation:
    """Frames of one mode's animation.

    Attributes:
        mode: 1-based mode index (ascending frequency).
        frequency_hz: its natural frequency.
        shape: platform mode shape ``phi`` (6, unit norm, platform coordinates in the robot axes).
        scale: ``s``: the frames move the platform by ``s sin(phase) * phi``.
        amplitude: the largest platform-point displacement at ``sin(phase) = 1`` (m).
        phases: phase of each frame (rad), ``0 .. 2 pi`` inclusive.
        q: tree configuration of each frame.
        com: platform mass centre of each frame (n_frames x 3, m).
        model_kind: one of :data:`MODEL_KINDS`.
        world_motion: ``phi`` in the world: ``[w; v_c]`` (angular velocity, mass-centre
            velocity, world axes) of the platform moving at ``q_dot = phi``.
        damping_ratio: the mode's damping ratio (exact damped modes).
        n_modes: how many modes the model has.
        robot: the robot's name.
    """

    mode: int
    frequency_hz: float
    shape: np.ndarray
    scale: float
    amplitude: float
    phases: np.ndarray
    q: tuple[np.ndarray, ...]
    com: np.ndarray
    model_kind: str
    world_motion: np.ndarray | None = None
    damping_ratio: float = float("nan")
    n_modes: int = 0
    robot: str = ""

    @property
    def caption(self) -> str:
        """One line: robot, model, mode, frequency, damping ratio, normalisation and amplitude."""
        return (
            f"{self.robot}: {self.model_kind} model, mode {self.mode} of {self.n_modes}: {self.frequency_hz:.4f} Hz, "
            f"damping ratio {self.damping_ratio:.6f}. Mode shape: platform motion of unit 2-norm "
            f"(rotations about x, y, z in rad; mass-centre translations in m; robot axes), drawn with a largest "
            f"platform-point displacement of {self.amplitude:.4g} m; the motion is slowed down."
        )


def _platform_point_displacement(sketch: RobotSketch, placement: pin.SE3, com: np.ndarray, world_motion: np.ndarray) -> float:
    """Largest displacement of a platform point per unit ``s`` along ``world_motion`` (``[w; v_c]``, world)."""
    w, v_c = world_motion[:3], world_motion[3:]
    points = np.array([placement.act(p) for p in sketch.platform_points_local])
    disp = v_c[None, :] + np.cross(w[None, :], points - com[None, :])
    return float(np.max(np.linalg.norm(disp, axis=1)))


def mode_animation(
    model: VibrationModel,
    mode: int = 1,
    amplitude: float | None = None,
    model_kind: ModelKind = "overall",
    n_frames: int = 48,
    sketch: RobotSketch | None = None,
) -> ModeAnimation:
    """Configurations of the animation of mode ``mode`` (1-based) of ``model``.

    The platform motion of the mode is ``structural.basis @ shapes[:, mode - 1]`` (the whole
    shape for the overall model; the platform rows for the ideal and compliant models),
    normalised to unit 2-norm. Its world motion comes from ``kinematics.tree_velocity`` (which
    converts the robot-axes coordinates), the chains following through the same tree velocity.

    Args:
        amplitude: largest platform-point displacement (m); default
            :data:`DEFAULT_AMPLITUDE_FRACTION` of the platform radius.
        model_kind: one of :data:`MODEL_KINDS` (``"overall"``: 6 modes; ``"ideal"``: one per
            DOF; ``"compliant"``: the virtual-joint model).
        n_frames: frames per period.

    Raises:
        InvalidArgumentError: a model kind not in :data:`MODEL_KINDS`, a mode index out of
            range, a non-positive amplitude, a mode that does not move the platform.
    """
    structural = model.structural(model_kind)
    modes = structural.modes(normalisation="unit")
    count = modes.omega.size
    if not isinstance(mode, (int, np.integer)) or not 1 <= mode <= count:
        raise InvalidArgumentError(f"mode must be an integer from 1 to {count} (the {model_kind} model has {count} modes), got {mode!r}")
    if amplitude is not None and not (np.isfinite(amplitude) and amplitude > 0):
        raise InvalidArgumentError(f"amplitude must be a positive length (m), got {amplitude!r}")
    if n_frames < 4:
        raise InvalidArgumentError(f"n_frames must be at least 4, got {n_frames}")
    mech, configuration = model.mechanism, model.configuration
    q_home = configuration.q
    sketch = sketch or RobotSketch(mech, q_home)
    shape = structural.basis @ modes.shapes[:, mode - 1]
    norm = float(np.linalg.norm(shape))
    if not norm > 1e-9:
        raise InvalidArgumentError(
            f"mode {mode} of the {model_kind} model of {mech.name} does not move the platform (a motion of the chains alone); the viewer animates platform motions"
        )
    shape = shape / norm
    kin = model.kinematics
    placement0 = kin.platform_placement
    com0 = np.array(kin.platform.com)
    v = kin.tree_velocity(shape)
    iv = mech.model.idx_vs[mech.platform_joint_id]
    # The platform's free-flyer velocity (LOCAL) in the world, about its mass centre: [w; v_c].
    at_com = pin.SE3(np.eye(3), com0).actInv(placement0.act(pin.Motion(v[iv : iv + 6])))
    world_motion = np.concatenate([at_com.angular, at_com.linear])
    per_unit = _platform_point_displacement(sketch, placement0, com0, world_motion)
    amplitude = float(amplitude) if amplitude is not None else DEFAULT_AMPLITUDE_FRACTION * sketch.platform_radius
    scale = amplitude / per_unit
    iq = mech.model.idx_qs[mech.platform_joint_id]
    home_frame = configuration.pose.placement  # the platform frame at home
    phases = np.linspace(0.0, 2.0 * np.pi, n_frames + 1)
    frames, coms = [], []
    for phase in phases:
        s = scale * math.sin(phase)
        q = pin.integrate(mech.model, q_home, s * v)
        # The platform exactly at home (+) s phi: rotation about world axes through the mass
        # centre, then mass-centre translation (a rigid displacement of the home platform frame).
        rotation = pin.exp3(s * world_motion[:3])
        com = com0 + s * world_motion[3:]
        displacement = pin.SE3(rotation, com - rotation @ com0)
        q[iq : iq + 7] = platform_configuration(mech, Pose.from_placement(displacement * home_frame))
        frames.append(q)
        coms.append(com)
    return ModeAnimation(
        mode=int(mode),
        frequency_hz=float(modes.frequencies_hz[mode - 1]),
        shape=shape,
        scale=float(scale),
        amplitude=amplitude,
        phases=phases,
        q=tuple(frames),
        com=np.array(coms),
        model_kind=model_kind,
        world_motion=world_motion,
        damping_ratio=float(structural.damped_modes().damping_ratio[mode - 1]),
        n_modes=int(count),
        robot=mech.name,
    )


def _arrow(vis: meshcat.Visualizer, origin: np.ndarray, direction: np.ndarray, length: float, radius: float, colour: int) -> None:
    d = direction / np.linalg.norm(direction)
    shaft_end = origin + 0.75 * length * d
    T, shaft = _cylinder_transform(origin, shaft_end)
    vis["shaft"].set_object(g.Mesh(g.Cylinder(shaft, radius), _phong(colour)))
    vis["shaft"].set_transform(T)
    T, head = _cylinder_transform(shaft_end, origin + length * d)
    vis["head"].set_object(g.Mesh(g.Cylinder(head, radiusTop=0.0, radiusBottom=2.5 * radius), _phong(colour)))
    vis["head"].set_transform(T)


def draw_mode(
    vis: meshcat.Visualizer, model: VibrationModel, animation: ModeAnimation, sketch: RobotSketch | None = None, fps: int = 24, camera: bool = True
) -> meshcat.animation.Animation:
    """Draw the robot at home, the mass-centre trace and mode arrow, and set the looping animation.

    The scene is shifted so that the robot's bounding box centre is at the meshcat origin (the
    camera's orbit centre), the grid is hidden (the base plate is the ground), the world axes sit at the world
    origin and the background is white.
    """
    mech, configuration = model.mechanism, model.configuration
    q_home = configuration.q
    sketch = sketch or RobotSketch(mech, q_home)
    lower, upper = sketch.bounding_box(q_home)
    centre = 0.5 * (lower + upper)
    size = float(np.max(upper - lower))
    vis[SCENE_ROOT].delete()
    sketch.draw(vis, q_home)
    vis[SCENE_ROOT].set_transform(tf.translation_matrix(-centre))
    vis["/Grid"].set_property("visible", False)
    vis["/Axes"].set_transform(tf.translation_matrix(-centre))  # the world frame, at its origin
    vis["/Background"].set_property("top_color", [1.0, 1.0, 1.0])
    vis["/Background"].set_property("bottom_color", [0.93, 0.95, 0.98])
    if camera:
        # meshcat's camera lives in a y-up frame: world (a, b, c) is (a, c, -b) there.
        eye = np.array([1.0, -1.35, 0.75])
        eye = eye / np.linalg.norm(eye) * 1.1 * size
        vis["/Cameras/default/rotated/<object>"].set_property("position", [float(eye[0]), float(eye[2]), float(-eye[1])])
    root = vis[SCENE_ROOT]
    # Trace of the platform mass centre, and the mode's direction.
    trace = animation.com
    if np.max(np.linalg.norm(trace - trace[0], axis=1)) > 1e-9:
        root["mode/trace"].set_object(g.Line(g.PointsGeometry(trace.T.astype(np.float32)), g.LineBasicMaterial(color=_COLOURS["trace"], linewidth=3)))
    assert animation.world_motion is not None, "mode_animation() sets the world motion"
    w, v_c = animation.world_motion[:3], animation.world_motion[3:]
    translational = np.linalg.norm(v_c) >= np.linalg.norm(w) * sketch.platform_radius
    direction = v_c if translational else w
    colour = _COLOURS["arrow_translation"] if translational else _COLOURS["arrow_rotation"]
    _arrow(root["mode/arrow"], animation.com[0], direction, 1.6 * sketch.platform_radius, 0.5 * sketch.link_radius, colour)
    root["mode/marker"].set_object(g.Mesh(g.Sphere(0.5 * sketch.sphere_radius), _phong(_COLOURS["marker"])))
    root["mode/marker"].set_transform(tf.translation_matrix(animation.com[0]))
    anim = meshcat.animation.Animation(default_framerate=fps)
    for frame, (q, com) in enumerate(zip(animation.q, animation.com)):
        with anim.at_frame(vis, frame) as f:
            for name, (T, stretch) in sketch.placements(q).items():
                f[SCENE_ROOT][name].set_transform(T)
                if stretch is not None:
                    f[SCENE_ROOT][name].set_property("scale", "vector3", [1.0, max(stretch, 1e-9), 1.0])
            f[SCENE_ROOT]["mode/marker"].set_transform(tf.translation_matrix(com))
    # repetitions=inf: three.js loops for ever (meshcat's 0 would play the clip once).
    vis.set_animation(anim, play=True, repetitions=float("inf"))
    return anim


class MeshcatSession:
    """A meshcat server (a subprocess) with a :class:`meshcat.Visualizer` connected to it.

    Use as a context manager, or call :meth:`close`: it terminates the server process.
    """

    def __init__(self) -> None:
        with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints the URL itself
            self.vis = meshcat.Visualizer()
        self._closed = False

    @property
    def url(self) -> str:
        return self.vis.url()

    @property
    def server_process(self) -> subprocess.Popen | None:
        return self.vis.window.server_proc

    def close(self) -> None:
        """Terminate the server and close the connection (idempotent)."""
        if self._closed:
            return
        self._closed = True
        with contextlib.suppress(Exception):
            self.vis.window.zmq_socket.close(linger=0)
        proc = self.server_process
        if proc is not None and proc.poll() is None:
            proc.terminate()
            try:
                proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        if proc is not None:
            for stream in (proc.stdout, proc.stderr):
                if stream is not None:
                    with contextlib.suppress(Exception):
                        stream.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


#: Path of the live page's caption: a child of meshcat's camera, so it stays in view.
HUD_CAPTION_PATH = "/Cameras/default/rotated/<object>/spm_vib_caption"


def _caption_png(caption: str, width_chars: int = 96) -> tuple[bytes, float]:
    """The caption drawn as a PNG (dark text on translucent white), and its height / width."""
    import textwrap

    from PIL import Image, ImageDraw, ImageFont

    try:
        font = ImageFont.load_default(size=22)
    except TypeError:  # Pillow < 10.1: the bitmap font only
        font = ImageFont.load_default()
    lines = textwrap.wrap(caption, width_chars)
    probe = ImageDraw.Draw(Image.new("RGBA", (1, 1)))
    boxes = [probe.textbbox((0, 0), line, font=font) for line in lines]
    line_height = max(b[3] for b in boxes) + 6
    width = max(b[2] for b in boxes) + 24
    height = line_height * len(lines) + 16
    image = Image.new("RGBA", (int(width), int(height)), (255, 255, 255, 215))  # (integers already: a bitmap's box)
    draw = ImageDraw.Draw(image)
    for k, line in enumerate(lines):
        draw.text((12, 8 + k * line_height), line, font=font, fill=(17, 17, 17, 255))
    buffer = io.BytesIO()
    image.save(buffer, format="PNG")
    return buffer.getvalue(), height / width


def _draw_caption_hud(vis: meshcat.Visualizer, caption: str) -> None:
    """The caption as a textured panel fixed in front of the live page's camera (bottom centre):
    meshcat's own page carries no HTML of ours."""
    png, ratio = _caption_png(caption)
    # meshcat's default camera has a 75 degree vertical field of view; at 1 m in front of it the
    # view is 2 tan(37.5 deg) = 1.53 m high.
    half_height = math.tan(math.radians(37.5))
    width = 1.2
    height = width * ratio
    panel = g.Mesh(
        g.Box([width, height, 1e-6]),
        g.MeshBasicMaterial(map=g.ImageTexture(g.PngImage(png)), transparent=True, side=0, depthTest=False, depthWrite=False),
    )
    vis[HUD_CAPTION_PATH].set_object(panel)
    vis[HUD_CAPTION_PATH].set_transform(tf.translation_matrix([0.0, -half_height + 0.5 * height + 0.03, -1.0]))


def show_mode(
    session: MeshcatSession, model: VibrationModel, mode: int = 1, amplitude: float | None = None, model_kind: ModelKind = "overall", visuals: bool = True
) -> ModeAnimation:
    """Draw mode ``mode`` of ``model`` into a live meshcat session; return its animation.

    ``visuals=False`` draws the simple shapes only, ignoring the URDF's visual geometry. The
    caption is a panel in front of the camera (:data:`HUD_CAPTION_PATH`; meshcat's own page
    carries no HTML of ours).
    """
    mech, configuration = model.mechanism, model.configuration
    sketch = RobotSketch(mech, configuration.q, visuals)
    animation = mode_animation(model, mode, amplitude, model_kind, sketch=sketch)
    draw_mode(session.vis, model, animation, sketch)
    _draw_caption_hud(session.vis, animation.caption)
    return animation


#: ``id`` of the caption element of the static page.
CAPTION_ID = "spm-vib-caption"
_CAPTION_STYLE = (
    "position:absolute;left:0;bottom:0;margin:8px;padding:6px 10px;max-width:70vw;"
    "font:13px/1.35 sans-serif;color:#111;background:rgba(255,255,255,0.85);border-radius:4px;pointer-events:none"
)


def _with_caption(html: str, caption: str) -> str:
    """``html`` with a caption box placed over the viewer (bottom left)."""
    element = f'<div id="{CAPTION_ID}" style="{_CAPTION_STYLE}">{escape(caption)}</div>'
    head, body, tail = html.partition("<body>")
    if not body:
        raise RuntimeError("meshcat's static HTML has no <body>")  # meshcat's own page changed
    return f"{head}{body}\n{element}{tail}"


def static_mode_html(
    model: VibrationModel, mode: int = 1, amplitude: float | None = None, model_kind: ModelKind = "overall", visuals: bool = True
) -> tuple[str, ModeAnimation]:
    """Self-contained HTML (meshcat's ``static_html``, meshes embedded) playing the animation of
    ``mode``, with the caption (:attr:`ModeAnimation.caption`) in the element :data:`CAPTION_ID`."""
    mech, configuration = model.mechanism, model.configuration
    sketch = RobotSketch(mech, configuration.q, visuals)
    animation = mode_animation(model, mode, amplitude, model_kind, sketch=sketch)
    with MeshcatSession() as session:
        draw_mode(session.vis, model, animation, sketch)
        html = session.vis.static_html()
    return _with_caption(html, animation.caption), animation


def write_static_html(
    path: str | Path, model: VibrationModel, mode: int = 1, amplitude: float | None = None, model_kind: ModelKind = "overall", visuals: bool = True
) -> ModeAnimation:
    """Write :func:`static_mode_html` to ``path``; return the animation drawn."""
    html, animation = static_mode_html(model, mode, amplitude, model_kind, visuals)
    Path(path).write_text(html, encoding="utf-8")
    return animation
