"""Seeded fuzzing of every boundary: spec and URDF files, command-line options, output paths
and API arguments (issue 11, "hostile input").

The inputs are mutations of the bundled robots drawn by :mod:`_fuzz` from fixed seeds. Every CLI
case must exit with the required status, print no traceback and no NaN/inf, name its culprit
(file, field or option) in one ``spm-vib: error:`` line of bounded length, and leave no partial
or temporary file. The bulk of the CLI cases runs in two worker processes that call
``spm_vib.cli.main`` per case with file descriptors redirected (see :mod:`_fuzz`); one case of
every class also runs as a process of its own (``python -m spm_vib.cli``). API cases are direct
calls that must raise the required :class:`~spm_vib.base.errors.SpmVibError` naming the argument, or
return finite numbers.

The larger campaign (thousands of cases, not run in CI) is ``benchmarks/fuzz_campaign.py``.
"""

from __future__ import annotations

import _fuzz
import pytest

SEED = 20261215
N_BATCH_CASES = 320
N_API_CASES = 240


@pytest.fixture(scope="module")
def batch_runs(tmp_path_factory) -> list[tuple[_fuzz.CliCase, _fuzz.CliRun]]:
    root = tmp_path_factory.mktemp("fuzz_cli")
    cases = _fuzz.generate_cli_cases(SEED, N_BATCH_CASES, root / "files")
    return list(zip(cases, _fuzz.run_cli_batches(cases, root, workers=2)))


@pytest.fixture(scope="module")
def process_runs(tmp_path_factory) -> list[tuple[_fuzz.CliCase, _fuzz.CliRun]]:
    """One case of every class, each its own ``python -m spm_vib.cli`` process."""
    root = tmp_path_factory.mktemp("fuzz_processes")
    cases = _fuzz.generate_cli_cases(SEED + 1, len(_fuzz.CLI_GENERATORS), root / "files")
    return list(zip(cases, _fuzz.run_cli_processes(cases, root, parallel=4)))


@pytest.mark.slow
@pytest.mark.parametrize("index", range(N_BATCH_CASES))
def test_cli_case(batch_runs, index):
    case, run = batch_runs[index]
    problems = _fuzz.check_cli_result(case, run)
    assert not problems, (case.kind, case.argv, problems, run.stderr[-600:])


@pytest.mark.slow
@pytest.mark.parametrize("index", range(len(_fuzz.CLI_GENERATORS)))
def test_cli_case_as_its_own_process(process_runs, index):
    case, run = process_runs[index]
    problems = _fuzz.check_cli_result(case, run)
    assert not problems, (case.kind, case.argv, problems, run.stderr[-600:])
    assert run.status >= 0, f"killed by signal {-run.status}"


@pytest.mark.slow
def test_every_class_is_drawn(batch_runs):
    drawn = {case.kind.split(" (")[0].split(" --")[0] for case, _ in batch_runs}
    for name in _fuzz.CLI_GENERATORS:
        assert any(kind.startswith(name) for kind in drawn), name


_API_CASES = _fuzz.generate_api_cases(SEED, N_API_CASES)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")  # numpy overflow warnings of the huge inputs
@pytest.mark.parametrize("index", range(N_API_CASES), ids=[f"{i}-{c.kind.replace(' ', '_')}" for i, c in enumerate(_API_CASES)])
def test_api_case(index):
    case = _API_CASES[index]
    problems = _fuzz.check_api_case(case)
    assert not problems, (case.label, problems)
