"""Sweeps on both cores and on a cluster give the single-process results, bit for bit.

The poses go in fixed chunks (spm_vib.sweeps.sweep.CHUNK_SIZE) whose assemblies start from home, so
the results cannot depend on where the chunks run: ``workers=2`` (a local process pool), a
``concurrent.futures`` executor and a ``dask.distributed`` ``LocalCluster`` of two worker
processes must equal one worker exactly (``np.array_equal``), in pose order, failures and
reasons included. No timing is asserted (performance lives in benchmarks/).
"""

from __future__ import annotations

import collections
import copy
import dataclasses
import enum
import io
import multiprocessing
import os
import pickle
import re
import signal
import threading
import time
import types
from concurrent.futures import Future, ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import pytest
from _helpers import robot, sample_targets

from spm_vib.base.errors import InvalidArgumentError, WorkerError
from spm_vib.base.pose import Pose
from spm_vib.cli.app import main
from spm_vib.sweeps import worker_pool
from spm_vib.sweeps.sweep import (
    CHUNK_SIZE,
    SweepResult,
    sweep_design,
    sweep_poses,
    workspace_grid,
)

pytestmark = pytest.mark.slow  # process pools, spawned interpreters, Dask clusters


def _same(a, b) -> None:
    assert np.array_equal(a.ok, b.ok)
    assert a.reasons == b.reasons and a.error_types == b.error_types
    assert np.array_equal(a.frequencies_hz, b.frequencies_hz, equal_nan=True)
    assert np.array_equal(a.vri, b.vri, equal_nan=True)
    for name in a.coordinates:
        assert np.array_equal(a.coordinates[name], b.coordinates[name], equal_nan=True)


@pytest.fixture(scope="module")
def targets():
    mechanism = robot("tricept")
    good = [t for t, _ in sample_targets(mechanism, 2 * CHUNK_SIZE + 10, seed=21)]
    good.insert(CHUNK_SIZE + 1, {"tool_x": 1.0, "tool_y": 0.0, "tool_z": 1.2})  # outside: kept with its reason
    return good


@pytest.fixture(scope="module")
def one_worker(targets):
    return sweep_poses(robot("tricept"), targets, progress=False)


def test_two_worker_processes_equal_one(targets, one_worker):
    assert one_worker.n_poses == 2 * CHUNK_SIZE + 11 and one_worker.error_types[CHUNK_SIZE + 1] == "PoseOutsideWorkspaceError"
    _same(sweep_poses(robot("tricept"), targets, progress=False, workers=2), one_worker)


def test_any_executor_with_submit(targets, one_worker):
    with ThreadPoolExecutor(max_workers=3) as executor:
        _same(sweep_poses(robot("tricept"), targets, progress=False, client=executor), one_worker)


@pytest.mark.dask
def test_dask_local_cluster_equals_one_process(targets, one_worker):
    import distributed  # a test dependency (pyproject [test]): missing, the test fails rather than skips

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        _same(sweep_poses(robot("tricept"), targets, progress=False, client=client), one_worker)
        design = sweep_design("tricept", "platform_radius", [0.125, 0.135], targets_fn=lambda m: workspace_grid(m, 3)[0], progress=False, client=client)
    local = sweep_design("tricept", "platform_radius", [0.125, 0.135], targets_fn=lambda m: workspace_grid(m, 3)[0], progress=False)
    for a, b in zip(design, local):
        _same(a, b)


@pytest.mark.dask
def test_a_dask_worker_killed_under_a_sweep_is_a_worker_error_and_a_closed_client_takes_no_work():
    import dask
    import distributed

    tricept = robot("tricept")
    targets = [t for t, _ in sample_targets(tricept, 20 * CHUNK_SIZE, seed=8)]
    with (
        dask.config.set({"distributed.scheduler.allowed-failures": 0}),  # the first death fails the task
        distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster,
        distributed.Client(cluster) as client,
    ):
        ((address, pid),) = client.run(os.getpid).items()

        def kill_when_busy():
            while not any(client.processing().values()):
                time.sleep(0.005)
            os.kill(pid, signal.SIGKILL)

        killer = threading.Thread(target=kill_when_busy, daemon=True)
        killer.start()
        with pytest.raises(WorkerError, match=rf"^worker {re.escape(address)} of the client \(Client\) ended before it returned its poses"):
            sweep_poses(tricept, targets, progress=False, client=client)
        killer.join()
    with pytest.raises(InvalidArgumentError, match=r"^the client \(Client\) takes no work: ClosedClientError"):
        sweep_poses(tricept, targets[:3], progress=False, client=client)  # closed with its cluster


def test_design_sweep_with_two_workers():
    """Three values' sweeps (a 2 m platform radius gives no robot) of one chunk each go to the
    two workers together; each equals that value's one-worker sweep."""

    def grid(mechanism):
        return workspace_grid(mechanism, 5)[0]

    values = [0.125, 2.0, 0.13, 0.135]
    two = sweep_design("tricept", "platform_radius", values, targets_fn=grid, progress=False, workers=2, model="ideal")
    one = sweep_design("tricept", "platform_radius", values, targets_fn=grid, progress=False, model="ideal")
    assert two.results[1] is None and type(two.failures[1]) is type(one.failures[1]) and str(two.failures[1]) == str(one.failures[1])
    for k in (0, 2, 3):
        assert two[k].model == "ideal" and two[k].n_poses == 25 and two[k].ok.all()
        _same(two[k], one[k])
    assert len({float(two[k].first_frequency_hz[0]) for k in (0, 2, 3)}) == 3  # three robots, not one swept thrice


def test_chunks_go_out_in_even_runs_of_one_robot_each():
    """Every chunk of every job goes out once, in order, in runs of one job's consecutive chunks,
    as many runs as asked for shared in proportion to the jobs' chunks, a job's runs within one
    chunk of each other's length; a client gets one run per chunk."""
    from types import SimpleNamespace

    from spm_vib.sweeps.sweep import _runs_of_chunks

    jobs = [SimpleNamespace(starts=range(0, n * CHUNK_SIZE, CHUNK_SIZE)) for n in (20, 0, 1, 7)]
    for n_runs in (None, 1, 4, 16, 100):
        runs = _runs_of_chunks(jobs, n_runs)
        for job in jobs:
            mine = [run for owner, run in runs if owner is job]
            assert [s for run in mine for s in run] == list(job.starts)
            assert all(len(run) for run in mine) and max(map(len, mine), default=0) - min(map(len, mine), default=0) <= 1
        if n_runs is None:
            assert len(runs) == 28
    assert [len([r for o, r in _runs_of_chunks(jobs, 16) if o is job]) for job in jobs] == [
        11,
        0,
        1,
        4,
    ]  # 16 x 20/28, 16 x 1/28, 16 x 7/28, rounded (at least 1)


def test_map_workers(tmp_path, capsys):
    assert main(["map", "gough_stewart", "--grid", "17", "--workers", "2", "--out", str(tmp_path / "two.npz")]) == 0
    assert main(["map", "gough_stewart", "--grid", "17", "--out", str(tmp_path / "one.npz")]) == 0
    capsys.readouterr()
    _same(SweepResult.load_npz(tmp_path / "two.npz"), SweepResult.load_npz(tmp_path / "one.npz"))


def test_map_refuses_bad_workers_before_loading_the_robot(tmp_path, capsys):
    missing = str(tmp_path / "no_such_robot.yaml")  # the robot would be a second error: it is never read
    assert main(["map", missing, "--grid", "400", "--workers", "0", "--out", str(tmp_path / "m.npz")]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.strip().endswith(": --workers (processes) must be a positive integer, got 0")
    assert not (tmp_path / "m.npz").exists()
    cores = len(os.sched_getaffinity(0))
    assert main(["map", missing, "--grid", "400", "--workers", str(99999999999999999999), "--out", str(tmp_path / "m.npz")]) == 2
    assert (
        capsys.readouterr()
        .err.strip()
        .endswith(
            f": --workers (processes)=99999999999999999999 is more processes than the {cores} cores this process may use (at most {max(2, cores)}); "
            "for more, run the sweep on a cluster (client=, README 'Sweeps on a cluster')"
        )
    )


def test_more_workers_than_cores_are_refused():
    """Two workers are allowed anywhere; more than the cores this process may use are refused,
    before any process is started (the results would be the same, the memory not)."""
    cores = len(os.sched_getaffinity(0))
    mechanism = robot("tricept")
    with pytest.raises(InvalidArgumentError, match=f"^workers={max(2, cores) + 1} is more processes than the {cores} cores"):
        sweep_poses(mechanism, [{"tool_x": 0.0, "tool_y": 0.0, "tool_z": 1.2}] * 3, workers=max(2, cores) + 1)
    with pytest.raises(InvalidArgumentError, match="^workers=64 is more"):
        sweep_design("tricept", "platform_radius", [0.125, 0.135], workers=64)
    assert worker_pool._kept is None or worker_pool._kept.workers <= max(2, cores)


def test_bad_parallel_arguments():
    mechanism = robot("tricept")
    for workers in (0, -1, 1.5, True):
        with pytest.raises(InvalidArgumentError, match="workers"):
            sweep_poses(mechanism, [], workers=workers)
    with pytest.raises(InvalidArgumentError, match="submit"):
        sweep_poses(mechanism, [], client=object())
    with ThreadPoolExecutor(1) as executor, pytest.raises(InvalidArgumentError, match="not both"):
        sweep_poses(mechanism, [], client=executor, workers=2)
    targets = [{"tool_x": 0.0, "tool_y": 0.0, "tool_z": 1.2}]
    finished = ThreadPoolExecutor(1)
    finished.shutdown()
    with pytest.raises(
        InvalidArgumentError, match=r"^the client \(ThreadPoolExecutor\) takes no work: RuntimeError: cannot schedule new futures after shutdown$"
    ):
        sweep_poses(mechanism, targets, client=finished)

    class NoFutures:
        def submit(self, fn, *args):
            return 3

    with pytest.raises(InvalidArgumentError, match=r"^the client's submit must return a future \(with result\(\) and cancel\(\)\), got int$"):
        sweep_poses(mechanism, targets, client=NoFutures())


def test_poses_travel_to_workers_unchanged():
    """A pickled Pose (as a pool sends targets) has the same values, bit for bit, and stays read-only."""
    from spm_vib.base.pose import Pose

    rng = np.random.default_rng(11)
    for values in rng.uniform(-3.0, 3.0, size=(20, 6)):
        pose = Pose.from_vector(values)
        back = pickle.loads(pickle.dumps(pose))
        assert type(back) is Pose and repr(back) == repr(pose)
        assert np.array_equal(back.vector(), values)
        with pytest.raises(ValueError, match="read-only"):
            back.position[0] = 0.0


class _Recording:
    """A client that runs each task in this process, from the pickle it would send, and keeps
    the classes that pickle names."""

    def __init__(self) -> None:
        self.classes: set[str] = set()

    def submit(self, fn, *args):
        blob = pickle.dumps((fn, args))
        recording = self

        class Classes(pickle.Unpickler):
            def find_class(self, module, name):
                recording.classes.add(f"{module}.{name}")
                return super().find_class(module, name)

        fn, args = Classes(io.BytesIO(blob)).load()
        future = Future()
        future.set_result(fn(*args))
        return future


def test_workers_receive_plain_numbers_and_the_robots_description():
    """What a sweep sends is numpy arrays, bytes, strings and spm_vib's own records: no target
    object, none of a user's classes, no Pinocchio model; and it gives the one-worker result."""
    tricept = robot("tricept")
    targets = [t for t, _ in sample_targets(tricept, CHUNK_SIZE + 20, seed=5)]
    targets[3:3] = _odd_targets()
    client = _Recording()
    _same(sweep_poses(tricept, targets, progress=False, client=client), sweep_poses(tricept, targets, progress=False))
    roots = {name.split(".")[0] for name in client.classes}
    assert roots <= {"spm_vib", "numpy", "builtins", "copyreg", "_codecs"}, roots
    assert {"spm_vib.mechanism.assembly.CheckedTargets", "spm_vib.sweeps.transport.RobotDescription"} <= client.classes
    assert not any(name.startswith(("spm_vib.base.pose", "spm_vib.description")) for name in client.classes)


class _Axis(str, enum.Enum):
    tool_x = "tool_x"
    tool_y = "tool_y"
    tool_z = "tool_z"


class _Millimetres(dict):
    def __getitem__(self, key):
        return dict.__getitem__(self, key) / 1000.0


class _Reading(float):
    def __repr__(self) -> str:
        return f"Reading({float.__repr__(self)})"


class _Count(int):
    def __repr__(self) -> str:
        return "Count(...)"


class _Float64(np.float64):
    def __repr__(self) -> str:
        return "F64!"


@dataclasses.dataclass(frozen=True)
class _LabelledPose(Pose):
    label: str = ""


def _local_float() -> type:
    class LocalFloat(float):
        pass

    return LocalFloat


def _odd_targets() -> list:
    """Targets a user may pass that do not pickle as they are, or are not targets at all."""
    return [
        types.MappingProxyType({"tool_x": 0.0, "tool_y": 0.0, "tool_z": 1.2}),  # a mapping of another type: evaluated
        collections.defaultdict(lambda: 0.0, {"tool_x": 0.01, "tool_y": 0.0, "tool_z": 1.2}),  # its factory does not pickle
        {"tool_x": lambda: 0.0, "tool_y": 0.0, "tool_z": 1.2},  # a value that is no number and does not pickle
        {"tool_x": "0.01", "tool_y": np.True_, "tool_z": 1.2},
        {"tool_x": 10**400, "tool_y": 0.0, "tool_z": 1.2},
        {np.str_("tool_x"): 0.01, 2: 0.0, "tool_z": 1.2},
        {_Axis.tool_x: 0.0, _Axis.tool_y: 0.01, _Axis.tool_z: 1.2},  # str enum keys: equal to the names, printed otherwise
        {_Axis.tool_x: 0.0, _Axis.tool_y: 0.01},
        _Millimetres({"tool_x": 10.0, "tool_y": -10.0, "tool_z": 1200.0}),  # read through its __getitem__
        {"tool_x": _local_float()(0.01), "tool_y": 0.0, "tool_z": 1.2},  # a float of a class that cannot travel
        {"tool_x": 10**5000, "tool_y": 0.0, "tool_z": 1.2},  # an int too long for repr
        {"tool_x": _Reading("nan"), "tool_y": _Count(10**400), "tool_z": 1.2},  # number subclasses printed their own way
        {"tool_x": _Reading(0.01), "tool_y": _Count(0), "tool_z": _Float64(1.2)},
        _LabelledPose(np.array([0.0, 0.0, 0.888]), np.array([0.0, 0.0, 1e-3]), label="not reachable"),  # a Pose printed its own way
        threading.Lock(),
        lambda: None,
        [0.0, 0.0, 1.2, lambda: 0.0],
        "tool_x=0",
        None,
    ]


def test_targets_that_do_not_pickle_give_on_workers_what_they_give_here():
    """Each odd target is evaluated, or fails with the same reason and the same requested
    coordinates, on two workers and on a process-pool client as in this process, on both sides
    of a chunk boundary; the sweep goes on past them."""
    tricept = robot("tricept")
    targets = [t for t, _ in sample_targets(tricept, CHUNK_SIZE + 20, seed=4)]
    odd = len(_odd_targets())
    for place in (CHUNK_SIZE - 5, len(targets)):
        targets[place:place] = _odd_targets()
    here = sweep_poses(tricept, targets, progress=False)
    first = CHUNK_SIZE - 5
    evaluated = [0, 1, 6, 8, 9, 12]  # the odd targets that are poses (above: proxy, defaultdict, enum keys, mm, local float, subclasses)
    assert [i for i in range(odd) if here.ok[first + i]] == evaluated and here.ok.sum() == len(targets) - 2 * (odd - len(evaluated))
    assert "tool_x=an int of 16610 bits is not a finite number" in here.reasons[first + 10]
    assert "'_Axis.tool_x', '_Axis.tool_y' is none of them" in here.reasons[first + 7]
    assert "tool_x=Reading(nan) is not a finite number" in here.reasons[first + 11]
    assert "the requested pose Pose(x=0, y=0, z=0.888, roll=0, pitch=0, yaw=0.001) is not reachable" in here.reasons[first + 13]
    assert "tool_x=<function" in here.reasons[first + 2] and here.coordinates["tool_x"][first + 3] == 0.01
    _same(sweep_poses(tricept, targets, progress=False, workers=2), here)
    with ProcessPoolExecutor(max_workers=2, mp_context=multiprocessing.get_context("spawn")) as executor:
        _same(sweep_poses(tricept, targets, progress=False, client=executor), here)


def _robots_from(blobs: list[bytes], answer) -> None:
    """In a forked child: the ids of the robots these pickles give (descriptions turned into robots)."""
    from spm_vib.sweeps.transport import RobotDescription

    loaded = [pickle.loads(blob) for blob in blobs]
    answer.send([id(item.mechanism() if isinstance(item, RobotDescription) else item) for item in loaded])


def _in_forked_child(blobs: list[bytes]) -> list[int]:
    context = multiprocessing.get_context("fork")
    receive, send = context.Pipe(duplex=False)
    child = context.Process(target=_robots_from, args=(blobs, send))
    child.start()
    assert receive.poll(60)
    ids = receive.recv()
    child.join(60)
    return ids


def test_a_described_robot_is_what_a_forked_worker_takes_and_copies_are_new():
    """A worker forked after a sweep described its robot (as a local pool's are) takes the very
    robot (its tables built) for each copy of the description; one forked from a process that
    never had the robot builds it once. A pickled or deep-copied robot is a new one (same spec
    and home, its own Pinocchio model), here, and in a forked child too."""
    from spm_vib.mechanism.loading import load_robot
    from spm_vib.sweeps import transport

    shared, other = load_robot("tricept"), load_robot("gough_stewart")
    description = pickle.dumps(transport.RobotDescription.of(shared))
    robot_itself = pickle.dumps(shared)
    first, second, plain, plain_again = _in_forked_child([description, description, robot_itself, robot_itself])
    assert first == second == id(shared) and len({plain, plain_again, id(shared)}) == 3
    other_description = transport.RobotDescription.of(other)
    del transport._KNOWN[other_description.key]  # as in a process that never swept it
    first, second = _in_forked_child([pickle.dumps(other_description)] * 2)
    assert first == second != id(other)  # built once in the child, from its spec and URDF
    for original in (shared, other):
        for duplicate in (pickle.loads(pickle.dumps(original)), copy.deepcopy(original)):
            assert duplicate is not original and duplicate.model is not original.model
            assert pickle.dumps(duplicate.spec) == pickle.dumps(original.spec) and duplicate.urdf_xml == original.urdf_xml
            assert np.array_equal(duplicate.home.q, original.home.q)


def test_a_robot_whose_model_was_edited_is_refused_by_a_sweep():
    """Workers rebuild a robot from its spec and URDF, so an edit to its Pinocchio model, spec or
    URDF would reach one worker count and not another: every sweep refuses it, naming what to
    change."""
    tricept = robot("tricept")
    targets = [t for t, _ in sample_targets(tricept, 3, seed=9)]
    edited = copy.deepcopy(tricept)
    body = next(i for i in range(1, edited.model.njoints) if edited.model.inertias[i].mass > 0)
    inertia = edited.model.inertias[body]
    inertia.mass *= 10.0
    edited.model.inertias[body] = inertia
    assert tricept.model.inertias[body].mass == pytest.approx(inertia.mass / 10.0, rel=1e-15)  # the copy is its own
    for workers in (1, 2):
        with pytest.raises(InvalidArgumentError, match=r"^tricept: its Pinocchio model, spec or URDF was changed after it was built; .*spm_vib.build_robot"):
            sweep_poses(edited, targets, progress=False, workers=workers)
    moved = copy.deepcopy(tricept)
    moved.model.jointPlacements[1] = moved.model.jointPlacements[1] * moved.model.jointPlacements[1]
    narrowed = copy.deepcopy(tricept)
    narrowed.spec.workspace["tool_z"] = (1.15, 1.19)  # the spec's mappings and arrays can be written to
    tool = copy.deepcopy(tricept)
    tool.spec.tool_point[2] += 0.01
    heavier = copy.deepcopy(tricept)
    heavier.urdf_xml = heavier.urdf_xml.replace('mass value="', 'mass value="2', 1)
    for changed in (moved, narrowed, tool, heavier):
        with pytest.raises(InvalidArgumentError, match="model, spec or URDF was changed"):
            sweep_poses(changed, targets, progress=False)
    assert sweep_poses(copy.deepcopy(tricept), targets, progress=False).ok.all()


def test_an_empty_sweep_on_a_client_or_workers_is_empty():
    """No targets: an empty result, whatever runs the chunks (no task is sent)."""
    mechanism = robot("tricept")
    with ThreadPoolExecutor(1) as executor:
        assert len(sweep_poses(mechanism, [], client=executor, progress=False).ok) == 0
    assert len(sweep_poses(mechanism, [], workers=2, progress=False).ok) == 0
