"""One physics implementation: a sweep (a stack of poses) is the per-pose API (a stack of one).

``sweep_poses`` must give, at every pose, what ``vibration_model`` gives for that pose when it
is started from the configuration the sweep documents (home, or for a pose unreachable from
home the nearest pose of the chunk that assembled): the same poses ok, the same reasons word for
word, the same frequencies, VRI and coordinates (1e-9 relative; VRI directions a model cannot
move, at round-off, to 1e-9 of the largest), for every bundled robot, every model and options,
and failing poses. Independently of the screw
path, the sweep's ideal-model frequencies equal those of Pinocchio's own closed-loop tree
(``G^T M_tree G`` and the actuated joint rates of ``G``, spm_vib.checks.pinocchio_reference) to 1e-9.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from _helpers import LOOP_ROBOT_NAMES, MORE_ROBOT_NAMES, ROBOT_NAMES, read_robot, robot, sample_targets

import spm_vib
from spm_vib.base.conventions import DIRECTION_NAMES
from spm_vib.base.errors import SpmVibError, UnreachablePoseError
from spm_vib.base.pose import COORDINATE_NAMES, Pose, pose_coordinates
from spm_vib.checks.pinocchio_reference import ClosedLoopTree
from spm_vib.description.builder import build_robot
from spm_vib.mechanism.assembly import assemble
from spm_vib.sweeps.sweep import CHUNK_SIZE, sweep_poses

TIGHT = 1e-9


def _key(mechanism, target) -> np.ndarray:
    names = mechanism.spec.independent_coordinates or COORDINATE_NAMES[:6]
    values = pose_coordinates(target, mechanism.spec.tool_point) if isinstance(target, Pose) else target
    return np.array([float(values[n]) for n in names])


def _starts(mechanism, targets) -> list:
    """The start of each target's assembly as the sweep documents: home for every pose of a
    chunk; a pose unreachable from home is retried, wave after wave, from the configuration of
    the nearest (requested coordinates) pose of the chunk assembled before the wave."""
    starts: list = [None] * len(targets)
    for first in range(0, len(targets), CHUNK_SIZE):
        chunk = range(first, min(first + CHUNK_SIZE, len(targets)))
        solved, retry = {}, []
        for i in chunk:
            try:
                solved[i] = assemble(mechanism, targets[i]).q
            except UnreachablePoseError:
                retry.append(i)
            except SpmVibError:
                pass
        while retry and solved:
            keys = {i: _key(mechanism, targets[i]) for i in solved}
            wave = {i: solved[min(keys, key=lambda j: float(np.sum((keys[j] - _key(mechanism, targets[i])) ** 2)))] for i in retry}
            closed = {}
            for i, start in wave.items():
                try:
                    closed[i] = assemble(mechanism, targets[i], initial_q=start).q
                    starts[i] = start
                except SpmVibError:
                    pass
            if not closed:
                break
            solved.update(closed)
            retry = [i for i in retry if i not in closed]
    return starts


def _per_pose(
    mechanism, targets, model="overall", rows="paper", metric="mechanism", normalisation="unit", gravity=True, clearance=True, offset="subtract", c1=1.0, c2=1.0
):
    """``vibration_model`` at each target, started as the sweep documents; per pose either
    ``(frequencies, vri, coordinates)`` or ``(error type, message)``."""
    out = []
    for target, start in zip(targets, _starts(mechanism, targets)):
        try:
            overall = spm_vib.vibration_model(mechanism, target, rows=rows, metric=metric, initial_q=start)
            structural = overall.structural(model)
            frequencies = structural.modes(normalisation=normalisation).frequencies_hz
            vri = structural.vri(c1=c1, c2=c2, gravity=gravity, clearance=clearance, offset=offset, normalisation=normalisation)
        except SpmVibError as error:
            out.append((type(error).__name__, str(error)))
            continue
        out.append((frequencies, np.array([vri[d] for d in DIRECTION_NAMES]), pose_coordinates(overall.configuration.pose, mechanism.spec.tool_point)))
    return out


def _compare(result, expected) -> None:
    assert result.n_poses == len(expected)
    for i, case in enumerate(expected):
        if isinstance(case[0], str):
            assert not result.ok[i], i
            assert (result.error_types[i], result.reasons[i]) == case, i
            assert np.all(np.isnan(result.frequencies_hz[i])) and np.all(np.isnan(result.vri[i]))
            continue
        assert result.ok[i] and result.reasons[i] == "" and result.error_types[i] == "", (i, result.reasons[i])
        np.testing.assert_allclose(result.frequencies_hz[i], case[0], rtol=TIGHT, atol=0)
        np.testing.assert_allclose(result.vri[i], case[1], rtol=TIGHT, atol=TIGHT * np.max(case[1]))  # directions a model cannot move: round-off
        for name, value in case[2].items():
            assert result.coordinates[name][i] == pytest.approx(value, rel=0, abs=TIGHT)


def _bad_targets(mechanism) -> list:
    """A pose outside the workspace and, for fewer-DOF robots, a full Pose it cannot reach."""
    spec = mechanism.spec
    name, (_, upper) = next(iter(spec.workspace.items()))
    if spec.independent_coordinates is None:
        return [Pose(spec.home_pose.position + np.array([0.0, 0.0, 1.0]))]
    inside = dict(sample_targets(mechanism, 1, 0)[0][1])
    outside = dict(inside, **{name: upper + 1.0})
    # off every fewer-DOF robot's motion: moved in y and z and turned about x and z at once
    unreachable = Pose(spec.home_pose.position + np.array([0.0, 0.003, 0.003]), np.array([0.02, 0.0, 0.02]))
    return [outside, unreachable]


OPTIONS = [
    {},
    {"normalisation": "mass", "offset": "add", "gravity": False, "c1": 0.5, "c2": 2.0},
    {"model": "ideal"},
    {"model": "compliant", "clearance": False},
    {"rows": "reciprocal", "metric": "world_origin"},
]


ALL_ROBOTS = ROBOT_NAMES + MORE_ROBOT_NAMES + LOOP_ROBOT_NAMES


@pytest.mark.parametrize("name", ALL_ROBOTS)
@pytest.mark.parametrize("options", OPTIONS, ids=lambda o: ",".join(f"{k}={v}" for k, v in o.items()) or "default")
def test_sweep_is_the_per_pose_api(name, options):
    mechanism = robot(name)
    good = [t for t, _ in sample_targets(mechanism, 8, seed=5)]
    bad = _bad_targets(mechanism)
    targets = good[:4] + bad[:1] + good[4:] + bad[1:]
    result = sweep_poses(mechanism, targets, progress=False, **options)
    assert result.ok.sum() == len(good) and not result.ok[4]
    _compare(result, _per_pose(mechanism, targets, **options))


def test_unreachable_and_singular_poses_keep_their_reasons():
    """A pose beyond a leg's stroke (spec without workspace) and an actuation-singular layout."""
    urdf, spec = read_robot("gough_stewart")
    del spec["workspace"]
    free = spm_vib.load_description(urdf, spec)
    targets = [Pose([0.0, 0.0, 0.8]), Pose([0.0, 0.0, 1.3]), Pose([0.01, 0.0, 0.8])]
    result = sweep_poses(free, targets, progress=False)
    assert result.error_types == ["", "UnreachablePoseError", ""]
    _compare(result, _per_pose(free, targets))
    singular = build_robot("rps2_ups2", platform_angles=[0, 90, 180, 270])
    mechanism = spm_vib.load_description(singular.urdf_xml, singular.spec)
    targets = [{"x": 0.0, "z": z, "roll": 0.0, "pitch": 0.0} for z in (0.68, 0.7)] + [{"x": 0.0, "z": 0.7, "roll": 0.05, "pitch": 0.0}]
    result = sweep_poses(mechanism, targets, progress=False)
    assert result.error_types[:2] == ["UnstableModelError"] * 2
    _compare(result, _per_pose(mechanism, targets))


@pytest.mark.slow
def test_chunks_start_from_home():
    """Across a chunk boundary the sweep equals the per-pose API started as documented."""
    mechanism = robot("tricept")
    targets = [t for t, _ in sample_targets(mechanism, CHUNK_SIZE + 3, seed=11)]
    _compare(sweep_poses(mechanism, targets, progress=False), _per_pose(mechanism, targets))


def _pinocchio_ideal_frequencies(mechanism, q) -> np.ndarray:
    """Ideal-model frequencies (Hz) from Pinocchio's closed-loop tree alone: ``T^T G^T M_tree G T``
    and the springs of the locked actuators on the actuated joint rates ``G[act] T``."""
    tree = ClosedLoopTree(mechanism)
    T, M_ref = tree.constrained_mass_matrix(q)
    _, G = tree.velocity_basis(q)
    rates = G[list(mechanism.actuated_v_indices)] @ T
    stiffness = np.array(
        [
            w.spec.stiffness
            for c in mechanism.chains
            for j in c.spec.actuated
            for w in mechanism.wrenches
            if w.spec.kind == "actuation" and w.spec.chain == c.name and w.spec.joint == j
        ]
    )
    K = rates.T @ np.diag(stiffness) @ rates
    return np.sqrt(scipy.linalg.eigvalsh(K, T.T @ M_ref @ T)) / (2 * np.pi)


@pytest.mark.parametrize("name", ALL_ROBOTS)
def test_sweep_equals_pinocchio_references(name):
    mechanism = robot(name)
    targets = [t for t, _ in sample_targets(mechanism, 4, seed=3)]
    result = sweep_poses(mechanism, targets, model="ideal", progress=False)
    assert result.ok.all()
    for target, frequencies in zip(targets, result.frequencies_hz):
        reference = _pinocchio_ideal_frequencies(mechanism, assemble(mechanism, target).q)
        np.testing.assert_allclose(frequencies, reference, rtol=TIGHT)
