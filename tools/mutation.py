"""Mutation testing of the physics modules (issue 8): mutmut's mutants, run one by one.

mutmut 3 generates the mutants here (``mutmut.mutation.file_mutation.create_mutations``, the
operators of ``mutmut run``), but its runner is not used: it forks every mutant from a process
that has already run the tests, and the test suite caches robots, poses and kinematics in
``functools.lru_cache`` (tests/_helpers.py), so a mutant of ``kinematics.py`` would meet
kinematics computed before it existed, and mutmut's "which test calls this function" map
would credit each cached computation to the first test only. Instead, for each mutant:

- a fresh process is forked from a parent that has imported only third-party packages
  (pinocchio, numpy, scipy, pytest...), never ``spm_vib`` or the tests;
- an import hook serves the mutated source for the one mutated module (the mutant as a plain
  file: no trampolines), everything else is imported from the work tree;
- pytest runs the test files of :data:`SELECTION` for that module, ``-x`` (stop at the first
  failure), ``-k "not cli"`` (the CLI tests start subprocesses that would not see the hook);
- exit status 0 is a survivor, any failure (including a collection error) a kill, and a run
  longer than ``--timeout-factor`` times the clean run (plus 20 s) a timeout.

Usage (from the repository root, in the project's venv with ``mutmut`` installed)::

    python tools/mutation.py run --jobs 2 --out mutation-results.json      # every mutant
    python tools/mutation.py run --module spm_vib/numerics/screws.py --out r.json    # one module
    python tools/mutation.py run --module spm_vib/numerics/screws.py --only spm_vib.numerics.screws.x_cross__mutmut_3 --out r.json
    python tools/mutation.py report mutation-results.json                    # counts, survivors
    python tools/mutation.py show spm_vib.numerics.screws:12                          # the mutant's diff

A mutant's id is mutmut's name (``spm_vib.numerics.screws.x_cross__mutmut_3``) for mutants inside
functions, run through mutmut's trampolines, or ``<module>:<n>`` (``n`` its index in mutmut's
generation order) for module-level code, run as a mutated file; the report prints the line and
the changed code. Results of this branch's run: docs/mutation.md.
"""

from __future__ import annotations

import argparse
import ast
import difflib
import importlib.abc
import importlib.util
import json
import os
import signal
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: Test files run for each module's mutants, most specific first (``-x`` stops at the first failure).
SELECTION: dict[str, list[str]] = {
    "spm_vib/numerics/screws.py": ["tests/test_kinematics.py", "tests/test_dynamics.py", "tests/test_wrenches.py", "tests/test_vibration.py"],
    "spm_vib/base/conventions.py": [
        "tests/test_kinematics.py",
        "tests/test_dynamics.py",
        "tests/test_wrenches.py",
        "tests/test_vibration.py",
        "tests/test_compliant.py",
        "tests/test_one_kernel.py",
    ],
    "spm_vib/mechanism/kinematics.py": [
        "tests/test_kinematics.py",
        "tests/test_dynamics.py",
        "tests/test_wrenches.py",
        "tests/test_vibration.py",
        "tests/test_invariance.py",
        "tests/test_compliant.py",
        "tests/test_errors.py",
    ],
    "spm_vib/mechanism/wrench_system.py": [
        "tests/test_wrenches.py",
        "tests/test_vibration.py",
        "tests/test_compliant.py",
        "tests/test_invariance.py",
        "tests/test_one_kernel.py",
    ],
    "spm_vib/mechanism/dynamics.py": ["tests/test_dynamics.py", "tests/test_vibration.py", "tests/test_references.py"],
    "spm_vib/vibration/model.py": [
        "tests/test_vibration.py",
        "tests/test_references.py",
        "tests/test_compliant.py",
        "tests/test_errors.py",
        "tests/test_invariance.py",
        "tests/test_wrenches.py",
    ],
    "spm_vib/vibration/modes.py": ["tests/test_vibration.py", "tests/test_compliant.py", "tests/test_references.py", "tests/test_one_kernel.py"],
    "spm_vib/vibration/vri.py": ["tests/test_vibration.py", "tests/test_references.py", "tests/test_one_kernel.py"],
    "spm_vib/vibration/response.py": ["tests/test_vibration.py", "tests/test_references.py"],
    "spm_vib/vibration/compliant.py": ["tests/test_compliant.py", "tests/test_references.py", "tests/test_invariance.py"],
    "spm_vib/vibration/equivalent.py": ["tests/test_errors.py"],
}
PYTEST_ARGS = ["-x", "-q", "-p", "no:cacheprovider", "-k", "not cli", "-W", "ignore"]
PRELOAD = [
    "numpy",
    "scipy",
    "scipy.linalg",
    "scipy.optimize",
    "scipy.integrate",
    "pinocchio",
    "yaml",
    "pytest",
    "matplotlib",
    "matplotlib.pyplot",
    "yourdfpy",
    "meshcat",
]


def module_name(path: str) -> str:
    return path.removesuffix(".py").replace("/", ".")


def _raise_lines(code: str) -> set[int]:
    lines: set[int] = set()
    for node in ast.walk(ast.parse(code)):
        if isinstance(node, ast.Raise):
            lines.update(range(node.lineno, node.end_lineno + 1))
    return lines


def _all_lines(code: str) -> set[int]:
    lines: set[int] = set()
    for node in ast.parse(code).body:
        if isinstance(node, ast.Assign) and any(isinstance(t, ast.Name) and t.id == "__all__" for t in node.targets):
            lines.update(range(node.lineno, node.end_lineno + 1))
    return lines


def generate(path: str) -> list[dict]:
    """Every mutmut mutant of ``path``: id, line, the changed lines, how it is run.

    ``how``: ``"trampoline"`` (mutmut's schema file, the mutant chosen at run time; its id is
    mutmut's name), ``"file"`` (module-level code or a decorated method: the mutated file is
    served instead of the module; id ``<module>:<n>``), or ``"skip"`` (a string literal in a
    ``raise`` statement, an error message, or any mutant of ``__all__``, the export list:
    non-numeric, not run).
    """
    os.chdir(ROOT)
    import libcst as cst
    from mutmut.mutation.file_mutation import (
        create_mutations,
        deep_replace,
        mutate_file_contents,
    )
    from mutmut.mutation.trampoline_templates import mangle_function_name

    code = (ROOT / path).read_text()
    trampolined = set(mutate_file_contents(path, code).mutant_names)
    module, mutations, _, _ = create_mutations(path, code)
    classes = {id(f): c.name.value for c in module.body if isinstance(c, cst.ClassDef) for f in c.body.body if isinstance(f, cst.FunctionDef)}
    skip_lines, export_lines = _raise_lines(code), _all_lines(code)
    counters: dict[str, int] = {}
    result = []
    for n, mutation in enumerate(mutations):
        mutated = deep_replace(module, mutation.original_node, mutation.mutated_node).code
        diff = [d for d in difflib.unified_diff(code.splitlines(), mutated.splitlines(), lineterm="", n=0) if d[:1] in "+-" and d[:3] not in ("+++", "---")]
        line = mutation.source_span.start_line if mutation.source_span else None
        function = mutation.contained_by_top_level_function
        function = function if isinstance(function, cst.FunctionDef) else None
        name = None
        if function is not None:
            mangled = mangle_function_name(name=function.name.value, class_name=classes.get(id(function)))
            counters[mangled] = counters.get(mangled, 0) + 1
            name = f"{mangled}__mutmut_{counters[mangled]}"
        is_string = isinstance(mutation.original_node, (cst.SimpleString, cst.FormattedString, cst.ConcatenatedString))
        if (is_string and line in skip_lines) or line in export_lines:
            how = "skip"
        elif name in trampolined:
            how = "trampoline"
        else:
            how = "file"
        entry = {
            "id": f"{module_name(path)}.{name}" if how == "trampoline" else f"{module_name(path)}:{n}",
            "path": path,
            "line": line,
            "function": function.name.value if function is not None else None,
            "diff": diff,
            "how": how,
        }
        if how == "file":
            entry["source"] = mutated
        result.append(entry)
    return result


def trampolined_source(path: str) -> str:
    from mutmut.mutation.file_mutation import mutate_file_contents

    return mutate_file_contents(path, (ROOT / path).read_text()).code


class _Override(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Serve ``sources[name]`` (path, code) instead of the module ``name``."""

    def __init__(self, sources: dict[str, tuple[Path, str]]):
        self.sources = sources

    def find_spec(self, fullname, path=None, target=None):
        if fullname in self.sources:
            return importlib.util.spec_from_file_location(fullname, self.sources[fullname][0], loader=self)
        return None

    def create_module(self, spec):
        return None

    def exec_module(self, module):
        path, code = self.sources[module.__name__]
        exec(compile(code, str(path), "exec"), module.__dict__)  # noqa: S102 - the mutant's code


def _clear_test_caches() -> None:
    """Empty every ``lru_cache`` of the test helpers, so robots, poses and kinematics are
    computed again under the active mutant."""
    for name, module in list(sys.modules.items()):
        if name in ("_helpers", "_handmade", "conftest") or name.startswith("test_"):
            for value in list(vars(module).values()):
                if callable(getattr(value, "cache_clear", None)):
                    value.cache_clear()


def _child(mutant: dict, log: Path) -> None:
    """In the forked process: activate the mutant and run its module's tests; never returns."""
    try:
        fd = os.open(log, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        os.dup2(fd, 1)
        os.dup2(fd, 2)
        if mutant["how"] == "file":
            sys.meta_path.insert(0, _Override({module_name(mutant["path"]): (ROOT / mutant["path"], mutant["source"])}))
        elif mutant["how"] == "trampoline":
            from mutmut.mutation.trampoline import set_mutant_under_test

            set_mutant_under_test(mutant["id"])
            _clear_test_caches()
        import pytest

        code = int(pytest.main([*SELECTION[mutant["path"]], *PYTEST_ARGS]))
    except BaseException as error:  # noqa: BLE001 - any crash of the child is a failing run
        print(f"child crashed: {error!r}")
        code = 99
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


def _start(mutant: dict, log: Path) -> int:
    pid = os.fork()
    if pid == 0:
        _child(mutant, log)
    return pid


def _warm_up(paths: list[str], log: Path) -> None:
    """Import the trampolined modules (mutmut's schemata, no mutant active) and every test
    module, so that a forked child only runs tests."""
    from mutmut.mutation.trampoline import set_mutant_under_test

    set_mutant_under_test("")
    sys.meta_path.insert(0, _Override({module_name(p): (ROOT / p, trampolined_source(p)) for p in SELECTION}))
    import pytest

    files = sorted({f for p in paths for f in SELECTION[p]})
    saved = os.dup(1), os.dup(2)
    fd = os.open(log, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
    os.dup2(fd, 1)
    os.dup2(fd, 2)
    try:
        code = pytest.main(["--collect-only", "-q", "-p", "no:cacheprovider", *files])
    finally:
        sys.stdout.flush()
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
    if code != 0:
        raise SystemExit(f"collecting the tests fails: see {log}")


def _run_batch(mutants: list[dict], args: argparse.Namespace, logs: Path, results: dict, out: Path) -> None:
    clean: dict[str, float] = {}
    for path in sorted({m["path"] for m in mutants}):
        start = time.monotonic()
        pid = _start({"path": path, "how": "clean", "id": "clean"}, logs / f"clean_{module_name(path)}.log")
        _, status = os.waitpid(pid, 0)
        clean[path] = time.monotonic() - start
        if os.waitstatus_to_exitcode(status) != 0:
            raise SystemExit(f"the clean run of the tests for {path} fails: see {logs}")
        print(f"clean run for {path}: {clean[path]:.1f} s", flush=True)
    queue = list(mutants)
    running: dict[int, tuple[dict, float]] = {}
    t0 = time.monotonic()
    while queue or running:
        while queue and len(running) < args.jobs:
            m = queue.pop(0)
            running[_start(m, logs / f"{m['id']}.log")] = (m, time.monotonic())
        time.sleep(0.01)
        for pid, (m, started) in list(running.items()):
            done, status = os.waitpid(pid, os.WNOHANG)
            elapsed = time.monotonic() - started
            if done == 0:
                if elapsed > args.timeout_factor * clean[m["path"]] + 20.0:
                    os.kill(pid, signal.SIGKILL)
                    os.waitpid(pid, 0)
                    outcome = "timeout"
                else:
                    continue
            else:
                code = os.waitstatus_to_exitcode(status)
                outcome = "survived" if code == 0 else "killed" if code in (1, 2, 3, 4, 99) else f"error {code}"
            del running[pid]
            if outcome == "killed" and not args.keep_logs:
                (logs / f"{m['id']}.log").unlink(missing_ok=True)
            results[m["id"]] = {k: m[k] for k in ("path", "line", "function", "diff", "how")} | {"outcome": outcome, "seconds": round(elapsed, 2)}
            if outcome != "killed":
                print(f"{m['id']} {outcome} ({elapsed:.1f} s) line {m['line']}: {' | '.join(m['diff'])}", flush=True)
            if len(results) % 25 == 0:
                out.write_text(json.dumps(results, indent=1))
                print(f"... {len(results)} done, {len(queue)} queued, {time.monotonic() - t0:.0f} s", flush=True)
    out.write_text(json.dumps(results, indent=1))


def run(args: argparse.Namespace) -> None:
    os.chdir(ROOT)
    sys.path.insert(0, str(ROOT / "tests"))
    sys.dont_write_bytecode = False  # let the children share compiled test modules
    paths = [args.module] if args.module else list(SELECTION)
    only = set(args.only.split(",")) if args.only else None
    out = Path(args.out)
    results = json.loads(out.read_text()) if args.resume and out.exists() else {}
    mutants = [m for path in paths for m in generate(path) if (only is None or m["id"] in only) and m["id"] not in results]
    for m in mutants:
        if m["how"] == "skip":
            results[m["id"]] = {k: m[k] for k in ("path", "line", "function", "diff", "how")} | {"outcome": "skipped", "seconds": 0.0}
    for name in PRELOAD:
        importlib.import_module(name)
    assert not any(k == "spm_vib" or k.startswith("spm_vib.") for k in sys.modules), "the parent must not import spm_vib"
    logs = Path(args.logs)
    logs.mkdir(parents=True, exist_ok=True)
    files = [m for m in mutants if m["how"] == "file"]
    if files:  # forked from the cold parent: the mutated file is imported fresh
        _run_batch(files, args, logs, results, out)
    schemata = [m for m in mutants if m["how"] == "trampoline"]
    if schemata:
        _warm_up(sorted({m["path"] for m in schemata}), logs / "warm_up.log")
        _run_batch(schemata, args, logs, results, out)
    out.write_text(json.dumps(results, indent=1))
    report_results(results)


def report_results(results: dict) -> None:
    by_path: dict[str, dict[str, int]] = {}
    for r in results.values():
        counts = by_path.setdefault(r["path"], {"mutants": 0, "skipped": 0, "killed": 0, "survived": 0, "timeout": 0, "other": 0})
        counts["mutants"] += 1
        counts[r["outcome"] if r["outcome"] in counts else "other"] += 1
    print(f"{'module':34} mutants skipped killed survived timeout other  score (killed + timeout) / run")
    for path, c in sorted(by_path.items()):
        score = (c["killed"] + c["timeout"]) / max(1, c["mutants"] - c["skipped"])
        print(f"{path:34} {c['mutants']:7} {c['skipped']:7} {c['killed']:6} {c['survived']:8} {c['timeout']:7} {c['other']:5} {score:6.1%}")
    for key, r in sorted(results.items(), key=lambda kv: (kv[1]["path"], kv[1]["line"] or 0, kv[0])):
        if r["outcome"] not in ("killed", "skipped"):
            print(f"{key} [{r['outcome']}] line {r['line']} ({r['function']}): {' | '.join(r['diff'])}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("run")
    p.add_argument("--module", choices=list(SELECTION))
    p.add_argument("--only", help="comma-separated mutant ids")
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--out", default="mutation-results.json")
    p.add_argument("--logs", default="/tmp/spm_vib_mutation_logs")
    p.add_argument("--keep-logs", action="store_true")
    p.add_argument("--resume", action="store_true", help="skip mutants already in --out")
    p.add_argument("--timeout-factor", type=float, default=3.0)
    r = sub.add_parser("report")
    r.add_argument("results")
    s = sub.add_parser("show")
    s.add_argument("id")
    args = parser.parse_args()
    if args.command == "run":
        run(args)
    elif args.command == "report":
        report_results(json.loads(Path(args.results).read_text()))
    else:
        path = args.id.rsplit(":", 1)[0].replace(".", "/") + ".py"
        m = next(m for m in generate(path) if m["id"] == args.id)
        print(f"{m['id']} line {m['line']} ({m['function']})")
        print("\n".join(m["diff"]))


if __name__ == "__main__":
    main()
