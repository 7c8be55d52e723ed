"""The URDF's visual geometry of a mechanism, ready for meshcat.

Every ``<visual>`` of every URDF link becomes a :class:`Visual`: a meshcat geometry with its
material colour (``<material>`` inline, or by name from the robot's top-level materials; a
default grey without one) and its placement in the link frame (``<origin>``). Boxes, spheres and
cylinders map onto meshcat's primitives (a URDF cylinder is along its z axis, meshcat's along
y: the placement includes the turn). Meshes are read by trimesh (STL, OBJ, DAE, PLY, ...; one
mesh per file, its parts merged), scaled by the URDF's ``scale`` and embedded as triangles, so
a static HTML page of the scene needs no other file.

Mesh filenames are resolved as follows (:func:`resolve_mesh_path`):

- ``package://PKG/path``: ``PKG/path`` searched upwards from the URDF's folder (the folder
  itself if it is named ``PKG``, else a folder ``PKG`` in it or in any folder above it), then
  in every folder of ``ROS_PACKAGE_PATH``;
- ``file://path`` and absolute paths: as they are;
- relative paths: relative to the URDF's folder.

A mesh that cannot be found or read is an error, :class:`~spm_vib.base.errors.DescriptionError`
naming the URDF, the link and the filename: a robot drawn without a part it declares would be
drawn wrong without a word. Draw without the URDF's geometry (``visuals=False`` in
:mod:`spm_vib.display.viewer`, ``spm-vib show --simple-shapes``) to view such a robot anyway.
"""

from __future__ import annotations

import io
import math
import os
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any
from urllib.parse import unquote, urlparse

import numpy as np
import pinocchio as pin

from ..base.errors import DescriptionError
from ..base.extras import require_extra
from ..base.interrupts import interrupt_held
from ..description.mechanism import Mechanism

__all__ = ["DEFAULT_COLOUR", "Visual", "mechanism_visuals", "resolve_mesh_path"]

#: Colour (RGBA) of a visual without a material colour.
DEFAULT_COLOUR = (0.7, 0.7, 0.7, 1.0)

# meshcat's cylinder is along y; the URDF's along z: the turn about x by +90 degrees maps y to z.
_Y_TO_Z = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class Visual:
    """One URDF ``<visual>``.

    Attributes:
        link: URDF link name.
        index: position among the link's visuals.
        frame_id: Pinocchio frame of the link (its world placement is ``data.oMf[frame_id]``).
        joint_id: the Pinocchio joint whose body carries the link (0: the base).
        kind: ``"box"``, ``"cylinder"``, ``"sphere"`` or ``"mesh"``.
        local: 4x4 placement of the meshcat geometry in the link frame (the visual origin, with
            the cylinder axis turn).
        rgba: the material colour (red, green, blue, alpha in 0..1).
        geometry: the meshcat geometry (meshes scaled, as triangles).
        corners: (8, 3) corners of the geometry's bounding box in its own frame (m; ``local``
            places them in the link frame).
        filename: the mesh filename as written in the URDF, and ``path`` the file it was read
            from (``None`` for primitives).
    """

    link: str
    index: int
    frame_id: int
    joint_id: int
    kind: str
    local: np.ndarray
    rgba: tuple[float, float, float, float]
    geometry: object
    corners: np.ndarray
    filename: str | None = None
    path: Path | None = None

    @property
    def name(self) -> str:
        """Its node name in the scene (``visual/LINK/INDEX``)."""
        return f"visual/{self.link}/{self.index}"

    @property
    def colour(self) -> int:
        """The colour as ``0xRRGGBB``."""
        r, g, b = (round(255 * min(max(c, 0.0), 1.0)) for c in self.rgba[:3])
        return (r << 16) | (g << 8) | b


def urdf_file(mechanism: Mechanism) -> Path | None:
    """The URDF file the mechanism came from, or ``None`` for a description given as text."""
    try:
        path = mechanism.spec.urdf_path
    except (TypeError, ValueError):
        return None
    return path if path.is_file() else None


def resolve_mesh_path(filename: str, urdf_path: Path | None) -> tuple[Path | None, list[str]]:
    """The file a URDF mesh filename names (module docstring), or ``None``; and the places tried."""
    tried: list[str] = []
    base = urdf_path.resolve().parent if urdf_path is not None else None
    if filename.startswith("package://"):
        rest = filename[len("package://") :]
        package, _, inner = rest.partition("/")
        roots: list[Path] = []
        if base is not None:
            for folder in (base, *base.parents):
                if folder.name == package:
                    roots.append(folder)
                roots.append(folder / package)
        roots += [Path(p) / package for p in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
        for root in roots:
            candidate = root / inner
            tried.append(str(candidate))
            if candidate.is_file():
                return candidate, tried
        return None, tried
    if filename.startswith("file://"):
        candidate = Path(unquote(urlparse(filename).path))
    else:
        candidate = Path(filename)
        if not candidate.is_absolute():
            if base is None:
                return None, ["(a relative filename needs the URDF's folder: the URDF was given as text, not as a file)"]
            candidate = base / candidate
    tried.append(str(candidate))
    return (candidate if candidate.is_file() else None), tried


def _meshcat_geometry() -> ModuleType:
    import warnings

    require_extra("viewer", "the meshcat viewer")
    with warnings.catch_warnings():  # meshcat's server module imports the deprecated zmq.eventloop.ioloop
        warnings.simplefilter("ignore", DeprecationWarning)
        import meshcat.geometry

    return meshcat.geometry


def _box_corners(lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    return np.array([[x, y, z] for x in (lower[0], upper[0]) for y in (lower[1], upper[1]) for z in (lower[2], upper[2])])


def _load_mesh(path: Path, scale: np.ndarray, source: str, field: str, filename: str) -> tuple[Any, np.ndarray, tuple[float, ...] | None]:
    """The meshcat geometry of a mesh file (scaled), its bounding box's corners and its own colour (if any)."""
    with interrupt_held():  # trimesh would swallow a Ctrl-C in its own imports
        import trimesh

    g = _meshcat_geometry()
    try:
        loaded = trimesh.load(str(path), force="mesh")
    except Exception as error:  # noqa: BLE001 -- trimesh's readers raise ValueError, KeyError, ImportError, struct.error, ...
        detail = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
        raise DescriptionError(source, field, f"cannot read the mesh {filename!r} ({path}): {detail}") from None
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise DescriptionError(source, field, f"cannot read the mesh {filename!r} ({path}): no triangles in it")
    vertices = np.asarray(loaded.vertices, dtype=float) * scale[None, :]
    colour = None
    visual = getattr(loaded, "visual", None)
    if visual is not None and getattr(visual, "kind", None) is not None:
        main = getattr(visual, "main_color", None)
        if main is None and getattr(visual, "material", None) is not None:
            main = getattr(visual.material, "main_color", None)
        if main is not None:
            colour = tuple(float(c) / 255.0 for c in np.asarray(main, dtype=float)[:4])
    geometry = g.TriangularMeshGeometry(vertices, np.asarray(loaded.faces, dtype=np.uint32))
    return geometry, _box_corners(vertices.min(axis=0), vertices.max(axis=0)), colour


def _material_colour(material: Any, materials: dict[str, Any], default: tuple[float, ...] | None) -> tuple[float, ...] | None:
    """The rgba of a yourdfpy material (or of the robot's material of its name), else ``default``."""
    if material is None:
        return default
    if material.color is not None:
        return tuple(float(c) for c in material.color.rgba)
    named = materials.get(material.name)
    if named is not None and named.color is not None:
        return tuple(float(c) for c in named.color.rgba)
    return default


def mechanism_visuals(mechanism: Mechanism) -> tuple[Visual, ...]:
    """Every URDF visual of ``mechanism``, meshes read (module docstring).

    Raises:
        DescriptionError: a mesh that cannot be found or read, a geometry without a shape.
    """
    with interrupt_held():  # trimesh, which it imports, would swallow a Ctrl-C
        import yourdfpy

    g = _meshcat_geometry()
    path = urdf_file(mechanism)
    source = str(path) if path is not None else f"{mechanism.spec.source} (URDF)"
    urdf = yourdfpy.URDF.load(io.BytesIO(mechanism.urdf_xml.encode()), build_scene_graph=False, load_meshes=False)
    materials = {m.name: m for m in urdf.robot.materials if m.name}
    model = mechanism.model
    out: list[Visual] = []
    for link in urdf.robot.links:
        if not link.visuals:
            continue
        frame_id = model.getFrameId(link.name, pin.BODY)
        if frame_id >= len(model.frames):
            continue  # not in the model (cannot happen for a URDF Pinocchio parsed)
        joint_id = int(model.frames[frame_id].parentJoint)
        for index, visual in enumerate(link.visuals):
            field = f"links[{link.name}].visual[{index}].geometry"
            origin = np.eye(4) if visual.origin is None else np.asarray(visual.origin, dtype=float)
            geo = visual.geometry
            rgba = _material_colour(visual.material, materials, None)
            filename = resolved = None
            if geo.box is not None:
                size = np.asarray(geo.box.size, dtype=float)
                kind, geometry, local = "box", g.Box(size.tolist()), origin
                corners = _box_corners(-size / 2, size / 2)
            elif geo.sphere is not None:
                r = float(geo.sphere.radius)
                kind, geometry, local = "sphere", g.Sphere(r), origin
                corners = _box_corners(-np.full(3, r), np.full(3, r))
            elif geo.cylinder is not None:
                r, length = float(geo.cylinder.radius), float(geo.cylinder.length)
                kind, geometry, local = "cylinder", g.Cylinder(length, r), origin @ _Y_TO_Z
                corners = _box_corners(np.array([-r, -length / 2, -r]), np.array([r, length / 2, r]))
            elif geo.mesh is not None:
                filename = geo.mesh.filename
                resolved, tried = resolve_mesh_path(filename, path)
                if resolved is None:
                    raise DescriptionError(source, field, f"mesh file {filename!r} not found (looked for: {'; '.join(tried)})")
                scale = np.broadcast_to(np.asarray(1.0 if geo.mesh.scale is None else geo.mesh.scale, dtype=float), (3,))
                geometry, corners, own = _load_mesh(resolved, scale, source, field, filename)
                kind, local = "mesh", origin
                rgba = rgba if rgba is not None else own
            else:
                raise DescriptionError(source, field, "a visual without a box, cylinder, sphere or mesh")
            if rgba is None:
                rgba = DEFAULT_COLOUR
            padded = tuple(rgba) + (1.0,) * (4 - len(rgba))  # (at most four: an rgba, or a mesh's colour[:4])
            colour = (padded[0], padded[1], padded[2], padded[3])
            if not all(math.isfinite(c) for c in colour):
                colour = DEFAULT_COLOUR
            out.append(Visual(link.name, index, frame_id, joint_id, kind, local, colour, geometry, corners, filename, resolved))
    return tuple(out)
