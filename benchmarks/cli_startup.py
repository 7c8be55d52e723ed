"""Benchmark of the command line's start: how long ``spm-vib --help``, a usage error and
``import spm_vib`` take, against the floor of the same machine in the same run, an empty
``python -c pass``.

Each case is a new process, run ``--runs`` times in turns (one run of every case, then the next
round), so a change of the machine's load falls on every case alike; the median wall-clock time
of each is printed with its ratio to the floor's median. The command line is the installed
console script next to this Python (what pip generated; it imports ``spm_vib.cli``, which runs
``spm_vib/__init__.py`` first), else ``python -m spm_vib.cli``. The package measured is the one
the running Python imports: to measure an older commit, install its worktree in a venv of its
own and run this script with that venv's Python. Every case runs in an empty temporary folder,
so that no checkout in the current folder shadows the installed package.

    python benchmarks/cli_startup.py [--runs 21]

Not a test: numbers depend on the machine. Issue 25 asks that ``--help`` and a usage error
answer in under 0.3 s (a floor, not a target).

Results, median of 21 runs (ms, and x the floor of the same run), on a Linux VM with 2 AMD EPYC
cores shared with other engineers' work (load average 7-9 during the runs, so the floor itself
moved between runs: the ratios are the figures to compare), Python 3.11.7:

    case                                       before (5936dc9)     after           after, rerun
    python -c pass (floor)                       89.7  1.00 x       100.0  1.00 x    36.1  1.00 x
    spm-vib --help                             3574.9 39.86 x       201.8  2.02 x    68.1  1.89 x
    spm-vib no-such-command (usage error)      3893.8 43.42 x       184.0  1.84 x    68.9  1.91 x
    spm-vib map tricept --grid x (usage error) 3063.3 34.16 x       187.8  1.88 x    67.1  1.86 x
    import spm_vib                             3256.4 36.31 x       111.3  1.11 x    36.0  1.00 x

"before" is the package at 5936dc9 installed in a venv of its own; "after" ran just before it
and "after, rerun" just after, on this branch before its rebase onto 1d0344f. Rebased, a later
run (floor 39.3 ms) gave 86.3 ms (2.20 x) for --help, 76.6-92.9 ms (1.95-2.37 x) for the usage
errors and 38.6 ms (0.98 x) for import spm_vib.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: Issue 25's bound on ``--help`` and a usage error (s).
LIMIT_S = 0.3


def machine() -> dict[str, str]:
    """Where the figures were measured: platform, CPU model, cores, load, Python."""
    model_name = ""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as handle:
            model_name = next((line.split(":", 1)[1].strip() for line in handle if line.startswith("model name")), "")
    except OSError:
        pass
    try:
        usable = len(os.sched_getaffinity(0))
    except AttributeError:
        usable = os.cpu_count()
    return {
        "platform": platform.platform(),
        "cpu": model_name or platform.processor() or platform.machine(),
        "cores": f"{os.cpu_count()} (usable {usable})",
        "load": ", ".join(f"{x:.2f}" for x in os.getloadavg()) + " (1, 5, 15 min) at the start",
        "python": f"{platform.python_version()} ({sys.executable})",
    }


def cases() -> dict[str, list[str]]:
    """Each case's command, the floor first."""
    script = Path(sys.executable).with_name("spm-vib")
    command = [str(script)] if script.is_file() else [sys.executable, "-m", "spm_vib.cli"]
    return {
        "python -c pass (floor)": [sys.executable, "-c", "pass"],
        "spm-vib --help": [*command, "--help"],
        "spm-vib no-such-command (usage error)": [*command, "no-such-command"],
        "spm-vib map tricept --grid x (usage error)": [*command, "map", "tricept", "--grid", "x"],
        "import spm_vib": [sys.executable, "-c", "import spm_vib"],
    }


def run_once(command: list[str], cwd: str) -> float:
    """Wall-clock seconds of one run of ``command`` in ``cwd`` (its output discarded)."""
    start = time.perf_counter()
    subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=cwd, check=False)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=21, help="runs of every case (default 21)")
    options = parser.parse_args()
    commands = cases()
    for key, value in machine().items():
        print(f"{key:>9}: {value}")
    with tempfile.TemporaryDirectory() as cwd:
        where = subprocess.run([sys.executable, "-c", "import spm_vib; print(spm_vib.__file__)"], capture_output=True, text=True, cwd=cwd, check=True)
        print(f"{'package':>9}: {where.stdout.strip()}")
        for command in commands.values():  # warm the file cache and the bytecode caches
            run_once(command, cwd)
        times: dict[str, list[float]] = {name: [] for name in commands}
        for _ in range(options.runs):
            for name, command in commands.items():
                times[name].append(run_once(command, cwd))
    floor = statistics.median(next(iter(times.values())))
    print(f"\nmedian of {options.runs} runs (wall clock):")
    for name, values in times.items():
        median = statistics.median(values)
        print(f"  {name:<44} {1000 * median:8.1f} ms  {median / floor:6.2f} x floor  (min {1000 * min(values):.1f} ms)")
    print(f"\nissue 25: --help and a usage error under {LIMIT_S} s")


if __name__ == "__main__":
    main()
