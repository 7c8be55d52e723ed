"""The meshcat viewer: the mode animation's geometry, the static HTML page in a real headless
Chromium (screenshots in ``tests/artifacts/``), and the live meshcat server.

Browser tests use the Debian Chromium and chromedriver through Selenium (:mod:`browser`); with
no browser they are skipped with the reason, never passed.
"""

from __future__ import annotations

import io
import time
import urllib.error
import urllib.request
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from browser import find_browser, launch

import spm_vib
from spm_vib.base.errors import InvalidArgumentError
from spm_vib.description.catalog import robot_spec_path
from spm_vib.display import viewer

pytestmark = pytest.mark.slow  # builds animations; some drive Chromium

ARTIFACTS = Path(__file__).parent / "artifacts"


@pytest.fixture(scope="module")
def gough():
    return spm_vib.vibration_model(spm_vib.load_robot("gough_stewart"))


@pytest.fixture(scope="module")
def tricept():
    return spm_vib.vibration_model(spm_vib.load_robot("tricept"))


@pytest.fixture(scope="module")
def browser():
    found, reason = find_browser()
    if found is None:
        pytest.skip(f"no headless browser: {reason}")
    return found


# --- geometry, no browser --------------------------------------------------------------------


def _platform_placement(model, q) -> pin.SE3:
    mech = model.mechanism
    data = mech.model.createData()
    pin.forwardKinematics(mech.model, data, q)
    pin.updateFramePlacements(mech.model, data)
    return data, data.oMi[mech.platform_joint_id]


@pytest.mark.parametrize("model_kind, mode", [("overall", 1), ("overall", 4), ("ideal", 2), ("compliant", 2)])
@pytest.mark.parametrize("robot", ["gough", "tricept"])
def test_frames_move_the_platform_along_the_mode_shape(request, robot, model_kind, mode):
    model = request.getfixturevalue(robot)
    animation = viewer.mode_animation(model, mode, model_kind=model_kind, n_frames=16)
    structural = model.structural(model_kind)
    expected_shape = structural.basis @ structural.modes().shapes[:, mode - 1]
    np.testing.assert_allclose(animation.shape, expected_shape / np.linalg.norm(expected_shape), atol=1e-12)
    assert animation.frequency_hz == pytest.approx(structural.modes().frequencies_hz[mode - 1], rel=1e-12)
    mech = model.mechanism
    lever = mech.model.inertias[mech.platform_joint_id].lever
    _, home = _platform_placement(model, model.configuration.q)
    sketch = viewer.RobotSketch(mech, model.configuration.q)
    quarter = 4  # phase pi/2 of 16 frames: the largest excursion, s = scale
    for k, phase in enumerate(animation.phases):
        data, placement = _platform_placement(model, animation.q[k])
        # The sketch places the platform from q alone (no earlier placements() call).
        np.testing.assert_allclose(sketch.platform_placement(animation.q[k]).homogeneous, placement.homogeneous, atol=1e-12)
        s = animation.scale * np.sin(phase)
        # Rotation about the robot axes (world ones here), then mass-centre translation: home (+) s phi.
        R0 = mech.robot_axes
        np.testing.assert_allclose(placement.rotation, pin.exp3(s * R0 @ animation.shape[:3]) @ home.rotation, atol=1e-12)
        np.testing.assert_allclose(placement.act(lever), home.act(lever) + s * R0 @ animation.shape[3:], atol=1e-12)
        np.testing.assert_allclose(animation.com[k], home.act(lever) + s * R0 @ animation.shape[3:], atol=1e-12)
        if k == quarter:
            points = sketch.platform_points_local
            moved = np.max(np.linalg.norm([placement.act(p) - home.act(p) for p in points], axis=1))
            # The largest platform-point displacement is the amplitude (to first order in s).
            assert moved == pytest.approx(animation.amplitude, rel=0.05)
            assert animation.amplitude == pytest.approx(viewer.DEFAULT_AMPLITUDE_FRACTION * sketch.platform_radius)
            # Chains follow the platform: closures stay closed to second order in the amplitude
            # (a mode of the overall model the chains cannot follow deforms the constraints).
            gaps = [np.linalg.norm(data.oMf[c.chain_frame_id].translation - data.oMf[c.platform_frame_id].translation) for c in mech.chains]
            followable = model_kind == "ideal" or mech.spec.independent_coordinates is None
            if followable:
                assert max(gaps) < 0.05 * animation.amplitude, gaps
    np.testing.assert_allclose(animation.q[0], animation.q[-1], atol=1e-12)  # a closed loop


def test_amplitude_and_mode_arguments(gough):
    animation = viewer.mode_animation(gough, 3, amplitude=0.02, n_frames=8)
    assert animation.amplitude == 0.02 and animation.mode == 3
    for bad in (0, 7, 2.5):
        with pytest.raises(InvalidArgumentError, match="1 to 6"):
            viewer.mode_animation(gough, bad)
    with pytest.raises(InvalidArgumentError, match="amplitude"):
        viewer.mode_animation(gough, 1, amplitude=-1.0)
    with pytest.raises(InvalidArgumentError, match="model"):
        viewer.mode_animation(gough, 1, model_kind="rigid")


@pytest.mark.parametrize("name", ["a3_head", "gough_stewart", "rps2_ups2", "tricept"])
def test_sketch_draws_every_chain_between_joint_centres(name):
    mech = spm_vib.load_robot(name)
    q = mech.home.q
    sketch = viewer.RobotSketch(mech, q)
    placements = sketch.placements(q)
    objects = sketch.objects()
    assert set(placements) == set(objects)
    for chain in mech.chains:
        assert any(s.name.startswith(f"{chain.name}/") for s in sketch.segments), chain.name
    data = mech.model.createData()
    pin.forwardKinematics(mech.model, data, q)
    pin.updateFramePlacements(mech.model, data)
    for seg in sketch.segments:
        T, stretch = placements[seg.name]
        axis = T[:3, 1]  # the cylinder's axis (meshcat cylinders are along y)
        assert np.linalg.norm(axis) == pytest.approx(1.0)
        if seg.kind == "rod":  # a prismatic stroke: from the joint's fixed-side origin to its moving origin
            joint_id = mech.chains[seg.chain].joint_ids[seg.end[1]]
            start = (data.oMi[mech.model.parents[joint_id]] * mech.model.jointPlacements[joint_id]).translation
            end = data.oMi[joint_id].translation
            np.testing.assert_allclose(T[:3, 3], 0.5 * (start + end), atol=1e-12)
            np.testing.assert_allclose(abs(axis @ (end - start)), np.linalg.norm(end - start), rtol=1e-12)
            assert stretch == pytest.approx(1.0)
    # The closure points are joint spheres, at the platform's closure frames.
    for chain in mech.chains:
        closure = data.oMf[chain.platform_frame_id].translation
        assert min(np.linalg.norm(placements[n][0][:3, 3] - closure) for n, _ in sketch.joint_points) < 1e-9


# --- static HTML in a real browser -----------------------------------------------------------


def _wait_for_scene(driver, path: tuple[str, ...] = ("platform", "disc"), timeout: float = 60.0) -> None:
    """Until the animation is set and the object at ``spm_vib/PATH`` has arrived."""
    where = ", ".join(f"'{p}'" for p in ("meshcat", "spm_vib", *path))
    script = (
        "return typeof viewer !== 'undefined' && viewer.animator && viewer.animator.duration > 0 && "
        f"viewer.scene_tree.find([{where}]).object.children.length > 0"
    )
    deadline = time.monotonic() + timeout
    while not driver.execute_script(script):
        assert time.monotonic() < deadline, "the meshcat scene did not load"
        time.sleep(0.1)


def _robot_pixels(png: bytes) -> tuple[np.ndarray, int]:
    """The screenshot as an RGB array, and the number of saturated (robot-coloured) pixels: the
    background is white-grey and the grid is hidden, the robot is blue, orange and red."""
    from PIL import Image

    image = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)
    saturation = image.max(axis=2) - image.min(axis=2)
    return image, int(np.count_nonzero(saturation > 60))


@pytest.mark.browser
def test_static_html_mode_shape_in_chromium(gough, browser, tmp_path):
    page = tmp_path / "gough_stewart_mode1.html"
    animation = viewer.write_static_html(page, gough, mode=1)
    text = page.read_text()
    assert "MeshCat.Viewer" in text and "handle_command_bytearray" in text
    ARTIFACTS.mkdir(exist_ok=True)
    with launch(browser) as driver:
        driver.get(page.as_uri())
        _wait_for_scene(driver)
        loaded = time.monotonic()
        assert driver.execute_script("return viewer.animator.playing") is True
        duration = driver.execute_script("return viewer.animator.duration")
        assert duration == pytest.approx((len(animation.phases) - 1) / 24)
        time.sleep(0.5)
        first = driver.get_screenshot_as_png()
        time.sleep(0.4)
        second = driver.get_screenshot_as_png()
        (ARTIFACTS / "mode_shape_a.png").write_bytes(first)
        (ARTIFACTS / "mode_shape_b.png").write_bytes(second)
        image_a, robot_a = _robot_pixels(first)
        image_b, robot_b = _robot_pixels(second)
        area = image_a.shape[0] * image_a.shape[1]
        assert min(robot_a, robot_b) > 0.02 * area, (robot_a, robot_b, area)  # the robot is drawn
        changed = int(np.count_nonzero(np.abs(image_a - image_b).sum(axis=2) > 30))
        assert changed > 200, changed  # and it moves
        # The animation loops for ever (not once): still playing after more than one period.
        time.sleep(max(0.0, duration + 0.3 - (time.monotonic() - loaded)))
        assert driver.execute_script("return viewer.animator.playing") is True
        errors = [entry for entry in driver.get_log("browser") if entry["level"] == "SEVERE"]
        assert not errors, errors


# --- live meshcat server ---------------------------------------------------------------------


def _get(url: str) -> str:
    with urllib.request.urlopen(url, timeout=10) as response:
        return response.read().decode()


def _assert_server_gone(session: viewer.MeshcatSession, url: str) -> None:
    proc = session.server_process
    assert proc is not None and proc.poll() is not None, "meshcat server process still running"
    with pytest.raises((urllib.error.URLError, ConnectionError)):
        _get(url)


def test_live_viewer_serves_the_scene(tricept):
    session = viewer.MeshcatSession()
    try:
        url = session.url
        assert url.startswith("http://127.0.0.1:")
        animation = viewer.show_mode(session, tricept, mode=2)
        assert animation.mode == 2
        page = _get(url)
        assert "MeshCat" in page and "main.min.js" in page
        # The server holds the drawn scene (what a browser that connects receives).
        html = session.vis.static_html()
        assert html.count("handle_command_bytearray") > 20
    finally:
        session.close()
    _assert_server_gone(session, url)
    session.close()  # idempotent


@pytest.mark.browser
def test_live_viewer_in_chromium(gough, browser):
    with viewer.MeshcatSession() as session:
        url = session.url
        animation = viewer.show_mode(session, gough, mode=3)
        with launch(browser) as driver:
            driver.get(url)
            _wait_for_scene(driver)  # the scene arrived through the websocket
            time.sleep(0.3)
            image, robot = _robot_pixels(driver.get_screenshot_as_png())
            assert robot > 0.02 * image.shape[0] * image.shape[1]
            # The caption: a textured panel that is a child of the camera (it stays in view).
            panel = "viewer.scene_tree.find(['Cameras', 'default', 'rotated', '<object>', 'spm_vib_caption', '<object>']).object"
            assert driver.execute_script(f"return {panel}.type") == "Mesh"
            assert driver.execute_script(f"return {panel}.parent.parent.isCamera") is True
            assert driver.execute_script(f"return {panel}.material.map.image.width") > 400

            # The caption's dark text in the bottom band of the page, gone when the panel is hidden.
            def dark_in_bottom_band(png: bytes) -> int:
                image, _ = _robot_pixels(png)
                bottom = image[int(0.85 * image.shape[0]) :, int(0.3 * image.shape[1]) : int(0.7 * image.shape[1])]
                return int(np.count_nonzero(bottom.max(axis=2) < 80))

            shown = dark_in_bottom_band(driver.get_screenshot_as_png())
            driver.execute_script(f"{panel}.visible = false; viewer.set_dirty();")
            time.sleep(0.3)
            hidden = dark_in_bottom_band(driver.get_screenshot_as_png())
            assert shown > 100 and hidden < 0.2 * shown, (shown, hidden)
    assert "111." in animation.caption and "mode 3 of 6" in animation.caption
    _assert_server_gone(session, url)


# --- a robot with URDF visual geometry (box, cylinder, STL and OBJ meshes) -------------------

# The a3_head (3RPS) with visuals: the platform a box, the base a cylinder, leg1_lower an STL
# mesh found through package://, leg2_upper an OBJ mesh by a relative path; leg3 has none.
BOX = {"size": (0.30, 0.24, 0.02), "xyz": (0.0, 0.0, 0.015), "rpy": (0.0, 0.0, 0.3), "rgba": (0.1, 0.75, 0.2, 1.0)}
COLUMN = {"radius": 0.03, "length": 0.2, "xyz": (0.0, 0.0, -0.1), "rpy": (0.0, 0.0, 0.0), "rgba": (0.2, 0.2, 0.8, 1.0)}
STL = {"extents": (40.0, 40.0, 300.0), "lift": 150.0, "scale": 0.001, "xyz": (0.0, 0.0, 0.01), "rpy": (0.0, 0.0, 0.5), "rgba": (0.85, 0.1, 0.7, 1.0)}
OBJ = {"xyz": (0.0, 0.0, -0.05), "rpy": (0.2, 0.0, 0.0), "rgba": (0.9, 0.6, 0.0, 1.0)}
OBJ_TEXT = "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0 0 0.12\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n"


def _numbers(values) -> str:
    return " ".join(repr(float(v)) for v in values)


def _add_visual(root: ET.Element, link: str, spec: dict, geometry: ET.Element, material: str) -> None:
    element = root.find(f"link[@name='{link}']")
    visual = ET.SubElement(element, "visual")
    ET.SubElement(visual, "origin", xyz=_numbers(spec["xyz"]), rpy=_numbers(spec["rpy"]))
    holder = ET.SubElement(visual, "geometry")
    holder.append(geometry)
    ET.SubElement(visual, "material", name=material)
    # the colour by name, from a top-level material
    ET.SubElement(ET.SubElement(root, "material", name=material), "color", rgba=_numbers(spec["rgba"]))


def _write_mesh_robot(folder: Path, stl: bytes | None = None, stl_name: str = "leg.stl") -> Path:
    """``folder/meshy/urdf/a3_head.{urdf,yaml}`` and the meshes in ``folder/meshy/meshes``; the spec path."""
    import trimesh

    package = folder / "meshy"
    (package / "urdf").mkdir(parents=True)
    (package / "meshes").mkdir()
    if stl is None:
        mesh = trimesh.creation.box(extents=STL["extents"])
        mesh.apply_translation([0.0, 0.0, STL["lift"]])
        stl = mesh.export(file_type="stl")
    (package / "meshes" / stl_name).write_bytes(stl)
    (package / "meshes" / "tip.obj").write_text(OBJ_TEXT)
    bundled = robot_spec_path("a3_head").parent
    root = ET.fromstring((bundled / "a3_head.urdf").read_text())
    _add_visual(root, "platform", BOX, ET.Element("box", size=_numbers(BOX["size"])), "plate_green")
    _add_visual(root, "base", COLUMN, ET.Element("cylinder", radius=repr(COLUMN["radius"]), length=repr(COLUMN["length"])), "column_blue")
    scale = _numbers([STL["scale"]] * 3)
    _add_visual(root, "leg1_lower", STL, ET.Element("mesh", filename=f"package://meshy/meshes/{stl_name}", scale=scale), "leg_magenta")
    _add_visual(root, "leg2_upper", OBJ, ET.Element("mesh", filename="../meshes/tip.obj"), "tip_orange")
    (package / "urdf" / "a3_head.urdf").write_text(ET.tostring(root, encoding="unicode"))
    spec = package / "urdf" / "a3_head.yaml"
    spec.write_text((bundled / "a3_head.yaml").read_text())
    return spec


@pytest.fixture(scope="module")
def mesh_robot(tmp_path_factory):
    return _write_mesh_robot(tmp_path_factory.mktemp("mesh_robot"))


def _scene_commands(html: str) -> tuple[dict, dict]:
    """The static page's set_object and set_transform commands by path (the last of each)."""
    import base64
    import re

    import umsgpack

    objects, transforms = {}, {}
    for blob in re.findall(r'data:application/octet-binary;base64,([A-Za-z0-9+/=]+)"', html):
        command = umsgpack.unpackb(base64.b64decode(blob))
        if command["type"] == "set_object":
            objects[command["path"]] = command["object"]
        elif command["type"] == "set_transform":
            transforms[command["path"]] = np.array(command["matrix"], dtype=float).reshape(4, 4).T  # column-major
    return objects, transforms


def _colour(rgba) -> int:
    r, g, b = (round(255 * c) for c in rgba[:3])
    return (r << 16) | (g << 8) | b


def _expected_placement(model, link: str, spec: dict) -> np.ndarray:
    """World placement of a visual at home: the link frame (forward kinematics) times the URDF origin."""
    mech = model.mechanism
    data = mech.model.createData()
    pin.forwardKinematics(mech.model, data, model.configuration.q)
    pin.updateFramePlacements(mech.model, data)
    origin = pin.SE3(pin.rpy.rpyToMatrix(np.array(spec["rpy"])), np.array(spec["xyz"]))
    return (data.oMf[mech.model.getFrameId(link, pin.BODY)] * origin).homogeneous


def test_sketch_keeps_simple_shapes_only_where_links_have_no_geometry(mesh_robot):
    mech = spm_vib.load_robot(mesh_robot)
    sketch = viewer.RobotSketch(mech, mech.home.q)
    names = set(sketch.objects())
    assert {"visual/platform/0", "visual/base/0", "visual/leg1_lower/0", "visual/leg2_upper/0"} <= names
    assert "platform/disc" not in names and "platform/tool" in names  # the platform drawn from its box
    assert not any(n.startswith("leg1/barrel") for n in names)  # the barrel moves with leg1_lower (a mesh)
    assert any(n.startswith("leg1/stroke") for n in names)  # leg1_upper has no geometry
    assert not any(n.startswith("leg2/stroke") for n in names)  # leg2_upper has its mesh
    assert any(n.startswith("leg3/") and "stroke" in n for n in names) and any(n.startswith("leg3/barrel") for n in names)
    assert set(sketch.placements(mech.home.q)) == names
    plain = viewer.RobotSketch(mech, mech.home.q, visuals=False)
    assert "platform/disc" in plain.objects() and not plain.visuals


@pytest.mark.browser
def test_static_html_with_meshes_in_chromium(mesh_robot, browser, tmp_path):
    mech = spm_vib.load_robot(mesh_robot)
    model = spm_vib.vibration_model(mech)
    page = tmp_path / "meshy.html"
    mode, kind = 2, "compliant"
    animation = viewer.write_static_html(page, model, mode=mode, model_kind=kind)
    html = page.read_text()
    assert "meshes" not in html.replace("package://meshy/meshes", "")  # nothing refers to a file
    objects, transforms = _scene_commands(html)
    root = "/meshcat/spm_vib"
    assert not np.any(transforms[root][:3, :3] - np.eye(3))  # the scene root only shifts
    # The box: its size, colour and placement.
    box = objects[f"{root}/visual/platform/0"]
    (geometry,) = box["geometries"]
    assert geometry["type"] == "BoxGeometry"
    assert (geometry["width"], geometry["height"], geometry["depth"]) == pytest.approx(BOX["size"])
    assert box["materials"][0]["color"] == _colour(BOX["rgba"])
    np.testing.assert_allclose(transforms[f"{root}/visual/platform/0"], _expected_placement(model, "platform", BOX), atol=1e-9)
    # The base column: meshcat's cylinder axis (y) along the URDF cylinder's z.
    column = objects[f"{root}/visual/base/0"]
    assert column["geometries"][0]["type"] == "CylinderGeometry"
    assert column["geometries"][0]["height"] == pytest.approx(COLUMN["length"])
    assert column["materials"][0]["color"] == _colour(COLUMN["rgba"])
    T, expected = transforms[f"{root}/visual/base/0"], _expected_placement(model, "base", COLUMN)
    np.testing.assert_allclose(T[:3, 3], expected[:3, 3], atol=1e-12)
    np.testing.assert_allclose(T[:3, 1], expected[:3, 2], atol=1e-12)
    # The STL mesh, embedded: the box's vertices, scaled, lifted, in the URDF's placement.
    stl = objects[f"{root}/visual/leg1_lower/0"]
    vertices = np.frombuffer(stl["geometries"][0]["data"]["attributes"]["position"]["array"].data, dtype=np.float32).reshape(-1, 3)
    half = 0.5 * np.array(STL["extents"]) * STL["scale"]
    lift = np.array([0.0, 0.0, STL["lift"] * STL["scale"]])
    np.testing.assert_allclose(vertices.min(axis=0), lift - half, atol=1e-6)
    np.testing.assert_allclose(vertices.max(axis=0), lift + half, atol=1e-6)
    assert stl["materials"][0]["color"] == _colour(STL["rgba"])
    np.testing.assert_allclose(transforms[f"{root}/visual/leg1_lower/0"], _expected_placement(model, "leg1_lower", STL), atol=1e-9)
    # The OBJ mesh (relative filename), written by hand: its four vertices.
    obj = objects[f"{root}/visual/leg2_upper/0"]
    vertices = np.frombuffer(obj["geometries"][0]["data"]["attributes"]["position"]["array"].data, dtype=np.float32).reshape(-1, 3)
    expected_vertices = np.array([[float(v) for v in line.split()[1:]] for line in OBJ_TEXT.splitlines() if line.startswith("v ")])

    def rows(a):
        return a[np.lexsort(a.T[::-1])]

    np.testing.assert_allclose(rows(vertices.astype(float)), rows(expected_vertices), atol=1e-7)
    assert obj["materials"][0]["color"] == _colour(OBJ["rgba"])
    np.testing.assert_allclose(transforms[f"{root}/visual/leg2_upper/0"], _expected_placement(model, "leg2_upper", OBJ), atol=1e-9)
    # The caption shows the model under display.
    frequency = spm_vib.vibration_model(mech).structural(kind).modes().frequencies_hz[mode - 1]
    damping = spm_vib.vibration_model(mech).structural(kind).damped_modes().damping_ratio[mode - 1]
    with launch(browser) as driver:
        driver.get(page.as_uri())
        _wait_for_scene(driver, ["visual", "leg1_lower", "0"])
        caption = driver.execute_script(f"return document.getElementById('{viewer.CAPTION_ID}').innerText")
        assert caption == animation.caption
        assert f"{frequency:.4f} Hz" in caption and f"damping ratio {damping:.6f}" in caption, caption
        assert f"{mech.name}: {kind} model, mode {mode} of 6" in caption
        assert "unit 2-norm" in caption and f"{animation.amplitude:.4g} m" in caption
        time.sleep(0.5)
        png = driver.get_screenshot_as_png()
        ARTIFACTS.mkdir(exist_ok=True)
        (ARTIFACTS / "mesh_robot.png").write_bytes(png)
        image, robot = _robot_pixels(png)
        assert robot > 0.01 * image.shape[0] * image.shape[1], robot  # the robot is drawn
        # the box's green and the STL's magenta are among the drawn colours
        green = np.count_nonzero((image[..., 1] > image[..., 0] + 60) & (image[..., 1] > image[..., 2] + 60))
        magenta = np.count_nonzero((image[..., 0] > image[..., 1] + 60) & (image[..., 2] > image[..., 1] + 60))
        assert green > 300 and magenta > 100, (green, magenta)
        errors = [entry for entry in driver.get_log("browser") if entry["level"] == "SEVERE"]
        assert not errors, errors


def test_a_missing_or_unreadable_mesh_is_one_clear_error(tmp_path, capsys):
    from spm_vib.base.errors import DescriptionError
    from spm_vib.cli.app import main

    spec = _write_mesh_robot(tmp_path / "missing")
    (spec.parent.parent / "meshes" / "leg.stl").unlink()
    mech = spm_vib.load_robot(spec)  # the robot itself loads: its geometry is the viewer's business
    with pytest.raises(DescriptionError, match=r"a3_head\.urdf.*package://meshy/meshes/leg\.stl.*not found"):
        viewer.RobotSketch(mech, mech.home.q)
    assert main(["show", str(spec), "--html", str(tmp_path / "page.html")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("spm-vib: error: ") and "a3_head.urdf" in err and "package://meshy/meshes/leg.stl" in err
    assert err.count("\n") == 1 and "Traceback" not in err
    # --simple-shapes draws it anyway
    assert main(["show", str(spec), "--html", str(tmp_path / "page.html"), "--simple-shapes"]) == 0
    assert "platform/disc" in {p.rsplit("/spm_vib/", 1)[-1] for p in _scene_commands((tmp_path / "page.html").read_text())[0]}

    spec = _write_mesh_robot(tmp_path / "garbage", stl=b"not a mesh at all")
    mech = spm_vib.load_robot(spec)
    with pytest.raises(DescriptionError, match=r"a3_head\.urdf.*cannot read the mesh 'package://meshy/meshes/leg\.stl'"):
        viewer.RobotSketch(mech, mech.home.q)


def test_mesh_filenames_resolve_relative_to_the_urdf_and_upwards_for_packages(tmp_path, monkeypatch):
    from spm_vib.display.urdf_visuals import resolve_mesh_path

    urdf = tmp_path / "ws" / "pkg" / "urdf" / "r.urdf"
    (tmp_path / "ws" / "pkg" / "meshes").mkdir(parents=True)
    (tmp_path / "ws" / "other" / "m").mkdir(parents=True)
    urdf.parent.mkdir()
    urdf.write_text("<robot name='r'/>")
    for f in (tmp_path / "ws" / "pkg" / "meshes" / "a.stl", tmp_path / "ws" / "other" / "m" / "b.stl", urdf.parent / "c.stl"):
        f.write_bytes(b"")
    assert resolve_mesh_path("package://pkg/meshes/a.stl", urdf)[0] == tmp_path / "ws" / "pkg" / "meshes" / "a.stl"  # the URDF is in pkg
    assert resolve_mesh_path("package://other/m/b.stl", urdf)[0] == tmp_path / "ws" / "other" / "m" / "b.stl"  # a sibling package
    assert resolve_mesh_path("c.stl", urdf)[0] == urdf.parent / "c.stl"
    assert resolve_mesh_path("../meshes/a.stl", urdf)[0].resolve() == tmp_path / "ws" / "pkg" / "meshes" / "a.stl"
    assert resolve_mesh_path(f"file://{urdf.parent / 'c.stl'}", urdf)[0] == urdf.parent / "c.stl"
    path, tried = resolve_mesh_path("package://nowhere/x.stl", urdf)
    assert path is None and any("nowhere" in t for t in tried)
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp_path / "ws"))
    assert resolve_mesh_path("package://other/m/b.stl", None)[0] == tmp_path / "ws" / "other" / "m" / "b.stl"
    assert resolve_mesh_path("c.stl", None)[0] is None  # a relative name needs the URDF's folder


def test_animation_of_a_turned_robot_is_the_turned_animation(tricept):
    """The platform coordinates are in the robot axes: turning the whole robot turns its animation."""
    from spm_vib.description.relocation import moved_mechanism

    placement = pin.SE3(pin.rpy.rpyToMatrix(0.4, -0.7, 1.1), np.array([0.3, -0.2, 0.5]))
    moved = spm_vib.vibration_model(moved_mechanism(tricept.mechanism, placement))
    assert np.linalg.norm(moved.mechanism.robot_axes - np.eye(3)) > 0.5
    for kind in ("overall", "compliant"):
        a = viewer.mode_animation(tricept, 1, model_kind=kind, n_frames=8)
        b = viewer.mode_animation(moved, 1, model_kind=kind, n_frames=8)
        np.testing.assert_allclose(b.shape, a.shape, atol=1e-8)  # the same robot-axes mode shape
        np.testing.assert_allclose(b.world_motion[:3], placement.rotation @ a.world_motion[:3], atol=1e-8)
        np.testing.assert_allclose(b.world_motion[3:], placement.rotation @ a.world_motion[3:], atol=1e-8)
        assert b.amplitude == pytest.approx(a.amplitude) and b.scale == pytest.approx(a.scale)
        for qa, qb in zip(a.q, b.q):
            _, pa = _platform_placement(tricept, qa)
            _, pb = _platform_placement(moved, qb)
            np.testing.assert_allclose(pb.homogeneous, (placement * pa).homogeneous, atol=1e-8)
        np.testing.assert_allclose(b.com, a.com @ placement.rotation.T + placement.translation, atol=1e-9)


def test_a_collada_mesh_is_read(tmp_path):
    import trimesh

    from spm_vib.display.urdf_visuals import mechanism_visuals

    mesh = trimesh.creation.box(extents=STL["extents"])
    mesh.apply_translation([0.0, 0.0, STL["lift"]])
    spec = _write_mesh_robot(tmp_path, stl=trimesh.exchange.dae.export_collada(mesh), stl_name="leg.dae")
    mech = spm_vib.load_robot(spec)
    (leg,) = [v for v in mechanism_visuals(mech) if v.link == "leg1_lower"]
    assert leg.kind == "mesh" and leg.path.name == "leg.dae" and leg.colour == _colour(STL["rgba"])
    half = 0.5 * np.array(STL["extents"]) * STL["scale"]
    lift = np.array([0.0, 0.0, STL["lift"] * STL["scale"]])
    np.testing.assert_allclose(leg.geometry.vertices.min(axis=0), lift - half, atol=1e-6)
    np.testing.assert_allclose(leg.geometry.vertices.max(axis=0), lift + half, atol=1e-6)
