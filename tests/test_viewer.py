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
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import spm_vib
from browser import find_browser, launch
from spm_vib import viewer
from spm_vib.errors import InvalidArgumentError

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


@pytest.mark.parametrize("model_kind, mode", [("overall", 1), ("overall", 4), ("ideal", 2)])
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
        # Rotation about world axes, then mass-centre translation: home (+) s phi.
        np.testing.assert_allclose(placement.rotation, pin.exp3(s * animation.shape[:3]) @ home.rotation, atol=1e-12)
        np.testing.assert_allclose(placement.act(lever), home.act(lever) + s * animation.shape[3:], atol=1e-12)
        np.testing.assert_allclose(animation.com[k], home.act(lever) + s * animation.shape[3:], atol=1e-12)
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


def _wait_for_scene(driver, timeout: float = 60.0) -> None:
    script = (
        "return typeof viewer !== 'undefined' && viewer.animator && viewer.animator.duration > 0 && "
        "viewer.scene_tree.find(['meshcat', 'spm_vib', 'platform', 'disc']).object.children.length > 0"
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


def test_live_viewer_in_chromium(gough, browser):
    with viewer.MeshcatSession() as session:
        url = session.url
        viewer.show_mode(session, gough, mode=3)
        with launch(browser) as driver:
            driver.get(url)
            _wait_for_scene(driver)  # the scene arrived through the websocket
            time.sleep(0.3)
            image, robot = _robot_pixels(driver.get_screenshot_as_png())
            assert robot > 0.02 * image.shape[0] * image.shape[1]
    _assert_server_gone(session, url)
