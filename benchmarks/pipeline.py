"""Benchmark of the one physics implementation: sweeps, the arithmetic floor, the stages of the
stacked pipeline, one-pose latency, two workers, memory.

In one run, printed with the machine and its load (the project's machine has 2 cores shared
with other engineers' work, so every timing is the median of ``--runs`` runs, and CPU-time
rates, less sensitive to other loads, are printed beside wall-clock ones):

- poses/s of ``sweep_poses`` (assembly, M, K, C, modes, VRI with gravity and clearance) for the
  Tricept over its 41 x 41 workspace grid and the Gough-Stewart at 1,000 random poses, overall
  and compliant models;
- the floor measured in the same run on the same poses: one ``computeJointJacobians`` per pose
  (Pinocchio's forward kinematics and joint Jacobians), ``J^T diag(k) J`` and the generalised
  6 x 6 eigenproblem ``K u = w^2 M u`` of all poses stacked (numpy's batched Cholesky and
  inverse, then a symmetric eigen-solver), and the ratio pipeline / floor, for two floors: with
  numpy's ``eigh`` (the floor as the issue defined it) and with the fastest eigen-solver at
  hand, the compiled Jacobi of :func:`spm_vib.numerics.stacked_linalg.symmetric_eigen` (about four times
  faster on 6 x 6 stacks, and what the pipeline now uses: the stricter ratio);
- the CPU time per pose of each stage of one chunk (assembly, model, modes, VRI);
- the latency of one ``vibration_model`` call (and of model + modes + VRI) at a pose off home;
- the two-worker speed-up (``workers=2`` against one worker, wall clock, on 20,000 and 100,000
  poses), on the pool a sweep keeps for the next (its workers warm) and on a new pool (the first
  sweep after ``spm_vib.close_workers()``, paying the workers' start), and
  the machine's own two-core scaling: two independent one-worker processes side by side
  against one alone (on a machine whose cores slow each other down, the ceiling of any
  two-worker speed-up);
- peak memory of a sweep at 10^2 .. 10^5 poses (each in a fresh process: max resident set
  size growth over the loaded robot; the poses go in chunks of ``spm_vib.sweeps.sweep.CHUNK_SIZE``).

    python benchmarks/pipeline.py [--runs 5] [--memory-max 100000] [--profile] [--markdown FILE]

``--markdown FILE`` also writes the printed report, with the date and the command, as the
Markdown file that the documentation site's benchmarks page includes
(``docs/_generated/benchmark_run.md``): the site shows the last run made, never one made by the
site's build (a run takes minutes and wants an idle machine).

Not a test: numbers depend on the machine.
"""

from __future__ import annotations

import os

for _variable in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS"):
    os.environ[_variable] = "1"  # one core per process: before numpy (and its BLAS) is imported

import argparse
import datetime
import io
import json
import platform
import resource
import statistics
import subprocess
import sys
import time
from collections.abc import Callable

import numpy as np
import pinocchio as pin
import scipy

import spm_vib
from spm_vib.base.pose import Pose
from spm_vib.mechanism.assembly import assemble_from_neighbours
from spm_vib.numerics.stacked_linalg import symmetric_eigen
from spm_vib.sweeps.allocator import keep_freed_memory
from spm_vib.sweeps.sweep import CHUNK_SIZE, sweep_poses, workspace_grid
from spm_vib.vibration.model import vibration_model_stack
from spm_vib.vibration.modes import undamped_modes_stack
from spm_vib.vibration.vri import VriOptions, free_vri_stack

#: The issue's targets (floors to aim at, not asserted).
TARGET_POSES_PER_SECOND = 20000.0
TARGET_FLOOR_RATIO = 10.0
TARGET_LATENCY_MS = 1.0
TARGET_SPEEDUP = 1.7
#: Poses of the two-worker comparison: 20,000 (about 0.8 s of one worker's work, of which a new
#: pool's start, 70-90 ms, is a fifth on two workers) and 100,000 (where it is a small part).
SPEEDUP_POSES = (20000, 100000)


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
        "cpu_count": f"{os.cpu_count()} (usable {affinity}); BLAS threads per process: 1",
        "shared": "yes: the cores are shared with other engineers' work; medians of several runs",
        "load": ", ".join(f"{x:.2f}" for x in os.getloadavg()) + " (1, 5, 15 min) at the start",
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "pinocchio": pin.__version__,
    }


def tricept_targets(mechanism, n: int = 41) -> list:
    return workspace_grid(mechanism, n)[0]


def gough_targets(mechanism, n: int = 1000, seed: int = 7) -> list:
    rng = np.random.default_rng(seed)
    bounds = np.array([mechanism.spec.workspace[k] for k in ("x", "y", "z", "roll", "pitch", "yaw")])
    return [Pose.from_vector(rng.uniform(bounds[:, 0], bounds[:, 1])) for _ in range(n)]


def timed(run: Callable[[], object], runs: int) -> tuple[float, float]:
    """Median wall and median CPU time (s) of ``runs`` runs."""
    wall, cpu = [], []
    for _ in range(runs):
        start, start_cpu = time.perf_counter(), time.process_time()
        run()
        wall.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    return statistics.median(wall), statistics.median(cpu)


def floor(mechanism, targets, runs: int, eigen: Callable[[np.ndarray], object]) -> tuple[float, float]:
    """The arithmetic floor per pose (median wall, CPU; s): one computeJointJacobians per
    pose, and J^T diag(k) J and the generalised eigenproblem of all poses stacked, its
    symmetric part solved by ``eigen``."""
    models = [spm_vib.vibration_model(mechanism, t) for t in targets[:: max(1, len(targets) // 64)]]
    reps = -(-len(targets) // len(models))
    J = np.tile(np.array([m.J for m in models]), (reps, 1, 1))[: len(targets)]
    M = np.tile(np.array([m.M for m in models]), (reps, 1, 1))[: len(targets)]
    k = models[0].stiffness
    qs = [m.configuration.q for m in models] * reps
    model, data = mechanism.model, mechanism.model.createData()

    def run() -> None:
        for q in qs[: len(targets)]:
            pin.computeJointJacobians(model, data, q)
        K = J.transpose(0, 2, 1) @ (k[:, None] * J)
        L = np.linalg.cholesky(M)
        Linv = np.linalg.inv(L)
        eigen(Linv @ K @ Linv.transpose(0, 2, 1))

    wall, cpu = timed(run, runs)
    return wall / len(targets), cpu / len(targets)


def stages(mechanism, targets, runs: int) -> dict[str, float]:
    """CPU seconds per pose of each stage of one chunk of the stacked pipeline (the first
    ``CHUNK_SIZE`` targets): assembly, model (kinematics, J, M, K, C), modes, VRI."""
    chunk = targets[:CHUNK_SIZE]
    assembly = assemble_from_neighbours(mechanism, chunk)
    models = vibration_model_stack(mechanism, assembly)
    overall = models.structural("overall")
    modes = undamped_modes_stack(overall.M, overall.K, overall.C, "unit", overall.basis)
    runs_of = {
        "assembly": lambda: assemble_from_neighbours(mechanism, chunk),
        "model": lambda: vibration_model_stack(mechanism, assembly),
        "modes": lambda: undamped_modes_stack(overall.M, overall.K, overall.C, "unit", overall.basis),
        "vri": lambda: free_vri_stack(modes, overall.basis, overall.static_force(True, True), VriOptions()),
    }
    return {stage: timed(run, runs)[1] / len(chunk) for stage, run in runs_of.items()}


def latency(mechanism, target, runs: int) -> dict[str, float]:
    """Median seconds of one vibration_model call (assembly from home) and of model + modes + VRI."""

    def best(fn: Callable[[], object], n: int = 50) -> float:
        return statistics.median(timed(fn, 1)[0] for _ in range(n * runs))

    return {
        "vibration_model": best(lambda: spm_vib.vibration_model(mechanism, target)),
        "model+modes+vri": best(lambda: spm_vib.vibration_model(mechanism, target).vri()),
    }


def memory_child(name: str, n: int) -> None:
    """In a fresh process: max RSS growth (MiB) of a sweep of ``n`` poses, printed as JSON."""
    mechanism = spm_vib.load_robot(name)
    base = tricept_targets(mechanism, 41) if name == "tricept" else gough_targets(mechanism, 1000)
    targets = (base * (-(-n // len(base))))[:n]
    sweep_poses(mechanism, targets[:10], progress=False)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    result = sweep_poses(mechanism, targets, progress=False)
    after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    arrays = result.frequencies_hz.nbytes + result.vri.nbytes + sum(v.nbytes for v in result.coordinates.values())
    print(json.dumps({"n": n, "rss_growth_mib": (after - before) / 1024, "result_arrays_mib": arrays / 2**20, "rss_mib": after / 1024, "ok": int(result.n_ok)}))


def scaling_child(name: str, delay: float) -> None:
    """In a fresh process: wall seconds of a one-worker sweep of 20,000 poses of ``name``,
    timed after ``delay`` s (so that two such processes start timing together), printed."""
    mechanism = spm_vib.load_robot(name)
    base = tricept_targets(mechanism) if name == "tricept" else gough_targets(mechanism)
    targets = (base * (-(-SPEEDUP_POSES[0] // len(base))))[: SPEEDUP_POSES[0]]
    sweep_poses(mechanism, base, progress=False)
    time.sleep(max(0.0, delay - time.time()))
    start = time.perf_counter()
    sweep_poses(mechanism, targets, progress=False)
    print(time.perf_counter() - start)


def machine_scaling(name: str) -> float:
    """The machine's own two-core scaling: twice the work of one process over the time two
    independent one-worker processes take side by side (the most two workers can reach)."""

    def run(copies: int) -> float:
        at = time.time() + 10.0  # both past their start-up (imports, compiled kernels) by then
        children = [subprocess.Popen([sys.executable, __file__, "--scaling-child", name, str(at)], stdout=subprocess.PIPE, text=True) for _ in range(copies)]
        return max(float(child.communicate()[0].strip().splitlines()[-1]) for child in children)

    return 2.0 * run(1) / run(2)


def two_workers(mechanism, targets, runs: int) -> tuple[float, float, float]:
    """Median wall seconds of a sweep on one worker, on two of the kept pool and on two of a new
    pool, the three taken in turn in every run, so that a change of the host's load falls on all
    three alike."""

    def wall(run: Callable[[], object]) -> float:
        start = time.perf_counter()
        run()
        return time.perf_counter() - start

    sweep_poses(mechanism, targets[: CHUNK_SIZE * 2], progress=False, workers=2)  # the kept pool's workers warm
    times = []
    for _ in range(runs):
        sweep_poses(mechanism, targets[:CHUNK_SIZE], progress=False)  # this process's copy-on-write after a fork, off the one-worker run
        one = wall(lambda: sweep_poses(mechanism, targets, progress=False))
        kept = wall(lambda: sweep_poses(mechanism, targets, progress=False, workers=2))
        spm_vib.close_workers()
        new = wall(lambda: sweep_poses(mechanism, targets, progress=False, workers=2))
        times.append((one, kept, new))
    return tuple(statistics.median(column) for column in zip(*times))


def memory(name: str, sizes: list[int]) -> list[dict]:
    rows = []
    for n in sizes:
        out = subprocess.run([sys.executable, __file__, "--memory-child", name, str(n)], capture_output=True, text=True, check=True)
        rows.append(json.loads(out.stdout.strip().splitlines()[-1]))
    return rows


class _Tee(io.TextIOBase):
    """Standard output that is also kept, for ``--markdown``."""

    def __init__(self, stream) -> None:
        self.stream, self.kept = stream, io.StringIO()

    def write(self, text: str) -> int:
        self.kept.write(text)
        return self.stream.write(text)

    def flush(self) -> None:
        self.stream.flush()


def write_markdown(path: str, report: str, argv: list[str]) -> None:
    """The report as the Markdown file the benchmarks page includes."""
    when = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    command = " ".join(["python", "benchmarks/pipeline.py", *argv])
    text = (
        f"<!-- written by {command}; do not edit: run it again -->\n"
        f"Run of {when}, `{command}`, on the machine its first lines describe:\n\n"
        f"```text\n{report.rstrip()}\n```\n"
    )
    with open(path, "w", encoding="utf-8") as handle:
        handle.write(text)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5, help="timed runs; medians are reported (default 5)")
    parser.add_argument("--memory-max", type=int, default=100000, help="largest sweep of the memory table (default 1e5)")
    parser.add_argument("--profile", action="store_true", help="print a pyinstrument profile of one Tricept sweep")
    parser.add_argument("--markdown", metavar="FILE", help="also write the report as Markdown (the site's docs/_generated/benchmark_run.md)")
    parser.add_argument("--memory-child", nargs=2, help=argparse.SUPPRESS)
    parser.add_argument("--scaling-child", nargs=2, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.memory_child:
        memory_child(args.memory_child[0], int(args.memory_child[1]))
        return
    if args.scaling_child:
        scaling_child(args.scaling_child[0], float(args.scaling_child[1]))
        return
    if args.runs < 1:
        parser.error("--runs must be >= 1")
    if args.markdown:
        sys.stdout = _Tee(sys.stdout)
    print("machine:")
    for key, value in machine().items():
        print(f"  {key:10s} {value}")
    keep_freed_memory()  # as every sweep does, so that the stages and the floor run as in a sweep
    robots = {"tricept": spm_vib.load_robot("tricept"), "gough_stewart": spm_vib.load_robot("gough_stewart")}
    cases = {
        "tricept": ("Tricept, 41 x 41 workspace grid", tricept_targets(robots["tricept"])),
        "gough_stewart": ("Gough-Stewart, 1,000 random poses", gough_targets(robots["gough_stewart"])),
    }
    print("\nfloor: numpy's eigh (the issue's) / the compiled Jacobi (the fastest here); ratio = pipeline CPU / floor, against each")
    print(f"{'case':36s} {'model':9s} {'poses/s wall':>13s} {'poses/s CPU':>12s} {'us/pose CPU':>12s} {'floor us/pose':>14s} {'ratio':>11s}")
    summary = {}
    for name, (label, targets) in cases.items():
        mechanism = robots[name]
        _, floor_numpy = floor(mechanism, targets, args.runs, np.linalg.eigh)
        _, floor_cpu = floor(mechanism, targets, args.runs, symmetric_eigen)
        for model in ("overall", "compliant"):
            result = sweep_poses(mechanism, targets, model=model, progress=False)  # warm-up
            assert result.ok.all(), result.failures()[:3]
            wall, cpu = timed(lambda m=mechanism, t=targets, k=model: sweep_poses(m, t, model=k, progress=False), args.runs)
            n = len(targets)
            summary[name, model] = (n / wall, n / cpu, cpu / n / floor_numpy, cpu / n / floor_cpu)
            floors, ratios = f"{1e6 * floor_numpy:.2f} / {1e6 * floor_cpu:.2f}", f"{cpu / n / floor_numpy:.1f} / {cpu / n / floor_cpu:.1f}"
            print(f"{label:36s} {model:9s} {n / wall:13.0f} {n / cpu:12.0f} {1e6 * cpu / n:12.1f} {floors:>14s} {ratios:>11s}")
    print(f"\nstages of one chunk of {CHUNK_SIZE} poses (CPU us/pose, overall model):")
    for name, (label, targets) in cases.items():
        parts = stages(robots[name], targets, args.runs)
        print(f"  {label:36s} " + ", ".join(f"{stage} {1e6 * seconds:.1f}" for stage, seconds in parts.items()))
    print("\none pose (median wall time, off home, assembly from home):")
    for name, (label, targets) in cases.items():
        for what, seconds in latency(robots[name], targets[len(targets) // 3], args.runs).items():
            print(f"  {label:36s} {what:18s} {1e3 * seconds:7.3f} ms")
    print(f"\ntwo workers (processes) against one, wall clock, each case repeated to {' and '.join(f'{n:,}' for n in SPEEDUP_POSES)} poses:")
    print("  (kept pool: the pool the last sweep kept, workers warm; new pool: the first sweep after close_workers())")
    for name, (label, targets) in cases.items():
        for n in SPEEDUP_POSES:
            many = (targets * (-(-n // len(targets))))[:n]
            one, kept, new = two_workers(robots[name], many, args.runs)
            print(
                f"  {label:36s} {n:7,d} poses: 1 worker {one:6.3f} s; 2 workers, kept pool {kept:6.3f} s: {one / kept:.2f} x, new pool {new:6.3f} s: {one / new:.2f} x"
            )
    print(f"  (load average now {', '.join(f'{x:.2f}' for x in os.getloadavg())}: a speed-up needs a second idle core)")
    print("  the machine's own scaling: two independent one-worker sweeps side by side against one alone (the most two workers can reach):")
    for name, (label, _) in cases.items():
        print(f"  {label:36s} {machine_scaling(name):.2f} x")
    sizes = [n for n in (100, 1000, 10000, 100000) if n <= args.memory_max]
    print(f"\npeak memory of a Tricept overall sweep (fresh process per size; chunks of {CHUNK_SIZE} poses):")
    print(f"  {'poses':>7s} {'max RSS growth MiB':>19s} {'result arrays MiB':>18s} {'process max RSS MiB':>20s}")
    for row in memory("tricept", sizes):
        print(f"  {row['n']:7d} {row['rss_growth_mib']:19.1f} {row['result_arrays_mib']:18.2f} {row['rss_mib']:20.1f}")
    print("\nagainst the issue's targets (floors to aim at):")
    for (name, model), (_wall_rate, cpu_rate, ratio_numpy, ratio) in summary.items():
        print(
            f"  {name:14s} {model:9s} {cpu_rate:8.0f} poses/s/core (CPU) vs {TARGET_POSES_PER_SECOND:.0f}; "
            f"{ratio_numpy:.1f} x the issue's floor, {ratio:.1f} x the fastest, vs < {TARGET_FLOOR_RATIO:.0f} x"
        )
    print(f"  one-pose target <= {TARGET_LATENCY_MS} ms; two-worker target >= {TARGET_SPEEDUP} x")
    if args.profile:
        from pyinstrument import Profiler

        profiler = Profiler(interval=0.0005)
        profiler.start()
        sweep_poses(robots["tricept"], cases["tricept"][1], progress=False)
        profiler.stop()
        print(profiler.output_text(unicode=False, color=False))
    sys.stdout.flush()
    if args.markdown:
        write_markdown(args.markdown, sys.stdout.kept.getvalue(), sys.argv[1:] if argv is None else argv)
        sys.stdout = sys.stdout.stream


if __name__ == "__main__":
    main()
