"""Benchmark of the full pipeline: assembly, kinematics, M, J/K/C, modes, VRI.

Times ``spm_vib.sweep.sweep_poses`` (assembly, overall model, unit mode shapes, VRI with
gravity and clearance) by both methods, batched and per-pose reference, over the Tricept
workspace grid and over random Gough-Stewart poses in its workspace, on one core, and splits
the reference path's time by stage with a staged copy of it. Prints poses per second (median
of the runs), the stage split, the peak memory and the machine.

    python benchmarks/pipeline.py [--grid 21] [--poses 441] [--runs 5] [--profile]

Not a test: numbers depend on the machine.
"""

from __future__ import annotations

import os

for _variable in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS"):
    os.environ[_variable] = "1"  # single core: before numpy (and its BLAS) is imported

import argparse  # noqa: E402
import cProfile  # noqa: E402
import io  # noqa: E402
import platform  # noqa: E402
import pstats  # noqa: E402
import resource  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
import tracemalloc  # noqa: E402
from collections.abc import Callable  # noqa: E402

import numpy as np  # noqa: E402
import pinocchio as pin  # noqa: E402
import scipy  # noqa: E402

import spm_vib  # noqa: E402
from spm_vib.assembly import assemble  # noqa: E402
from spm_vib.dynamics import GRAVITY, gravity_vector, mass_matrix  # noqa: E402
from spm_vib.kinematics import mechanism_kinematics  # noqa: E402
from spm_vib.pose import Pose  # noqa: E402
from spm_vib.sweep import sweep_poses, workspace_grid  # noqa: E402
from spm_vib.vibration.modes import undamped_modes  # noqa: E402
from spm_vib.vibration.vri import free_vri  # noqa: E402
from spm_vib.wrench_system import deformation_jacobian  # noqa: E402

STAGES = ("assembly", "kinematics", "M", "J/K/C", "modes", "VRI")
TARGET_POSES_PER_SECOND = 2000.0


def machine() -> dict[str, str]:
    try:
        affinity = len(os.sched_getaffinity(0))
    except AttributeError:
        affinity = os.cpu_count()
    model_name = ""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as handle:
            model_name = next((line.split(":", 1)[1].strip() for line in handle if line.startswith("model name")), "")
    except OSError:
        pass
    return {
        "platform": platform.platform(),
        "cpu": model_name or platform.processor() or platform.machine(),
        "cpu_count": f"{os.cpu_count()} (usable {affinity}); benchmark threads: 1",
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "pinocchio": pin.__version__,
    }


def tricept_targets(mechanism, n: int) -> list:
    return workspace_grid(mechanism, n)[0]


def gough_targets(mechanism, n: int, seed: int = 7) -> list:
    rng = np.random.default_rng(seed)
    names = ("x", "y", "z", "roll", "pitch", "yaw")
    bounds = np.array([mechanism.spec.workspace[k] for k in names])
    return [Pose.from_vector(rng.uniform(bounds[:, 0], bounds[:, 1])) for _ in range(n)]


def staged(mechanism, targets) -> tuple[dict[str, float], np.ndarray]:
    """The pipeline of ``sweep_poses`` stage by stage; seconds per stage and the VRI."""
    clock = time.perf_counter
    totals = dict.fromkeys(STAGES, 0.0)
    specs = [w.spec for w in mechanism.wrenches]
    stiffness = np.array([s.stiffness for s in specs])
    damping = np.array([s.damping for s in specs])
    clearance = np.array([s.clearance for s in specs])
    q, out = None, []
    for target in targets:
        t0 = clock()
        configuration = assemble(mechanism, target, q)
        t1 = clock()
        kinematics = mechanism_kinematics(mechanism, configuration)
        t2 = clock()
        M = mass_matrix(kinematics)
        t3 = clock()
        J = deformation_jacobian(kinematics, "paper")
        np.linalg.svd(J, compute_uv=False)  # the model's rank check
        K, C = J.T @ np.diag(stiffness) @ J, J.T @ np.diag(damping) @ J
        static = gravity_vector(kinematics, GRAVITY) + J.T @ (stiffness * clearance)
        t4 = clock()
        modes = undamped_modes(M, K, C, "unit")
        t5 = clock()
        out.append(free_vri(modes, np.eye(6), 1.0, 1.0, static, "subtract"))
        t6 = clock()
        for stage, dt in zip(STAGES, (t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4, t6 - t5)):
            totals[stage] += dt
        q = configuration.q
    return totals, np.array(out)


def median_rate(run: Callable[[], object], n_poses: int, runs: int) -> tuple[float, float, list[float]]:
    """Poses per second from the median wall time and from the median CPU time of the process
    (less sensitive to other loads on the machine), and the wall times."""
    times, cpu = [], []
    for _ in range(runs):
        start, start_cpu = time.perf_counter(), time.process_time()
        run()
        times.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    return n_poses / statistics.median(times), n_poses / statistics.median(cpu), times


def peak_memory(run: Callable[[], object]) -> float:
    """Peak Python heap (MiB, tracemalloc) of one run."""
    tracemalloc.start()
    run()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return peak / 2**20


def profile(run: Callable[[], object], lines: int = 25) -> str:
    profiler = cProfile.Profile()
    profiler.enable()
    run()
    profiler.disable()
    stream = io.StringIO()
    stats = pstats.Stats(profiler, stream=stream)
    stats.sort_stats("tottime").print_stats(lines)
    stats.sort_stats("cumulative").print_stats(lines)
    return stream.getvalue()


def bench(label: str, mechanism, targets, runs: int, with_profile: bool) -> dict[str, float]:
    n = len(targets)
    sweep = lambda: sweep_poses(mechanism, targets, progress=False, method="reference")  # noqa: E731
    batched = lambda: sweep_poses(mechanism, targets, progress=False, method="batched")  # noqa: E731
    result = sweep()  # warm-up, and the reference
    assert result.ok.all(), result.failures()[:3]
    rate, cpu_rate, times = median_rate(sweep, n, runs)
    stage_runs = [staged(mechanism, targets) for _ in range(runs)]
    np.testing.assert_allclose(stage_runs[0][1], result.vri, rtol=1e-12)
    stages = {s: statistics.median(r[0][s] for r in stage_runs) for s in STAGES}
    total = sum(stages.values())
    memory = peak_memory(sweep)
    fast = batched()  # warm-up; same poses ok and same frequencies (tests/test_batched.py checks the rest)
    assert np.array_equal(fast.ok, result.ok)
    np.testing.assert_allclose(fast.frequencies_hz, result.frequencies_hz, rtol=1e-9)
    fast_rate, fast_cpu_rate, fast_times = median_rate(batched, n, runs)
    fast_memory = peak_memory(batched)
    print(f"\n== {label}: {n} poses, {runs} runs ==")
    print(f"sweep_poses, batched:        {fast_rate:8.1f} poses/s wall, {fast_cpu_rate:.1f} poses/s CPU time ({1e3 / fast_rate:.3f} ms/pose; runs {', '.join(f'{t:.3f}' for t in fast_times)} s)")
    print(f"sweep_poses, reference:      {rate:8.1f} poses/s wall, {cpu_rate:.1f} poses/s CPU time ({1e3 / rate:.3f} ms/pose; runs {', '.join(f'{t:.3f}' for t in times)} s)")
    print(f"staged copy:                 {n / total:8.1f} poses/s")
    for stage in STAGES:
        print(f"  {stage:11s} {1e6 * stages[stage] / n:8.1f} us/pose  {100 * stages[stage] / total:5.1f} %")
    print(f"peak Python heap during one sweep (tracemalloc): reference {memory:.2f} MiB, batched {fast_memory:.2f} MiB")
    if with_profile:
        print(profile(sweep))
        print(profile(batched))
    return {"poses_per_second": fast_rate, "reference_poses_per_second": rate, "poses_per_cpu_second": fast_cpu_rate, **{f"us_{s}": 1e6 * stages[s] / n for s in STAGES}, "peak_mib": memory}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grid", type=int, default=21, help="Tricept grid points per axis (default 21)")
    parser.add_argument("--poses", type=int, default=441, help="random Gough-Stewart poses (default 441)")
    parser.add_argument("--runs", type=int, default=5, help="timed runs; the median is reported (default 5)")
    parser.add_argument("--profile", action="store_true", help="print a cProfile of one sweep of each robot")
    args = parser.parse_args(argv)
    if args.runs < 1:
        parser.error("--runs must be >= 1")

    print("machine:")
    for key, value in machine().items():
        print(f"  {key:10s} {value}")
    tricept = spm_vib.load_robot("tricept")
    gough = spm_vib.load_robot("gough_stewart")
    results = {
        "tricept": bench(f"tricept, {args.grid} x {args.grid} workspace grid", tricept, tricept_targets(tricept, args.grid), args.runs, args.profile),
        "gough_stewart": bench("gough_stewart, random poses in the workspace", gough, gough_targets(gough, args.poses), args.runs, args.profile),
    }
    print(f"\nmax resident set size of the process: {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.1f} MiB")
    print(f"load average at the end: {', '.join(f'{x:.2f}' for x in os.getloadavg())} (timings are only meaningful on an idle machine)")
    rate = results["tricept"]["poses_per_second"]
    print(f"tricept full pipeline (batched): {rate:.0f} poses/s against a target of {TARGET_POSES_PER_SECOND:.0f} ({rate / TARGET_POSES_PER_SECOND:.2f} x)")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
