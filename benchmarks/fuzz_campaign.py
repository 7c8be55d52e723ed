"""A large hostile-input campaign (thousands of cases; not part of the test suite).

Draws CLI and API cases with the generators of ``tests/_fuzz.py`` (the same checks as
``tests/test_fuzz.py``, other seeds, many more cases), runs them and prints per class: cases,
passed, failed, and the first failures of each class. Exit status 1 if any case fails.

    python benchmarks/fuzz_campaign.py --seed 7 --cli 3000 --api 2000 --workers 2
"""

from __future__ import annotations

import argparse
import collections
import importlib
import sys
import tempfile
import time
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
_fuzz = importlib.import_module("_fuzz")  # the generators and checks of tests/test_fuzz.py


def _class(kind: str) -> str:
    return kind.split(" (")[0]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--cli", type=int, default=3000, help="CLI cases (run in worker processes)")
    parser.add_argument("--processes", type=int, default=48, help="CLI cases run as a process each")
    parser.add_argument("--api", type=int, default=2000, help="API cases")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--show", type=int, default=3, help="failures shown per class")
    args = parser.parse_args(argv)

    table: dict[str, list[int]] = collections.defaultdict(lambda: [0, 0])
    failures: dict[str, list[str]] = collections.defaultdict(list)
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="spm_vib_fuzz_") as folder:
        root = Path(folder)
        for label, count, runner in (("cli", args.cli, "batch"), ("process", args.processes, "process")):
            if not count:
                continue
            cases = _fuzz.generate_cli_cases(args.seed * 1000 + len(label), count, root / label / "files")
            if runner == "batch":
                runs = _fuzz.run_cli_batches(cases, root / label, workers=args.workers, timeout=3600)
            else:
                runs = _fuzz.run_cli_processes(cases, root / label, parallel=2 * args.workers)
            for case, run in zip(cases, runs):
                name = f"{label}: {_class(case.kind)}"
                problems = _fuzz.check_cli_result(case, run)
                table[name][0] += 1
                table[name][1] += not problems
                if problems:
                    failures[name].append(f"{case.kind} {case.argv}: {problems}; stderr {run.stderr[-300:]!r}")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            for case in _fuzz.generate_api_cases(args.seed, args.api):
                name = f"api: {case.kind}"
                problems = _fuzz.check_api_case(case)
                table[name][0] += 1
                table[name][1] += not problems
                if problems:
                    failures[name].append(f"{case.label}: {problems}")
    width = max(len(name) for name in table)
    print(f"{'class':<{width}}  {'cases':>6}  {'passed':>6}  {'failed':>6}")
    for name in sorted(table):
        cases, passed = table[name]
        print(f"{name:<{width}}  {cases:>6}  {passed:>6}  {cases - passed:>6}")
    total, passed = sum(v[0] for v in table.values()), sum(v[1] for v in table.values())
    print(f"{'total':<{width}}  {total:>6}  {passed:>6}  {total - passed:>6}   ({time.perf_counter() - start:.0f} s, seed {args.seed})")
    for name, lines in sorted(failures.items()):
        print(f"\n{name}: {len(lines)} failed")
        for line in lines[: args.show]:
            print("  " + line[:1000])
    return 1 if total != passed else 0


if __name__ == "__main__":
    raise SystemExit(main())
