"""Every example of the documentation runs, and shows what it prints.

The examples are collected from ``README.md`` and ``docs/**/*.md`` (every file, no list kept by
hand); each fenced block is one test case, named ``FILE:LINE`` of its opening fence. The rule,
also stated in ``docs/contributing.md``:

- A ``python`` block runs in a fresh interpreter per page, in a temporary directory of that
  page; the blocks of one page run in order in that one interpreter, so a block may use what
  an earlier block of its page defined. The block fails on an exception.
- A ``sh`` block runs in the page's temporary directory with ``bash -e -o pipefail``, the
  ``spm-vib`` and ``python`` of this environment first on ``PATH``; it fails on a non-zero
  exit status.
- A ``console`` block is commands (lines starting ``$ ``), each followed by the output it
  shows: each command runs as in a ``sh`` block, and its standard output and error, together,
  must match the output shown; its exit status must be 0, or 2 where the output shown is an
  error (a line starting ``spm-vib: error:``).
- A ``text`` block with the title ``output`` (```` ```text title="output" ````) right after a
  ``python`` or ``sh`` block is what that block prints, and is matched against it.
- Matching: line by line, trailing spaces ignored; a line ``...`` stands for any number of
  lines, and ``...`` inside a line for any text.
- Set-up lines, which create a virtual environment and install into it, cannot run in a test
  (no network; a nested test suite). A shell line that ``.ci/run`` runs verbatim is CI's own
  command and is not run again here: this test checks that it is there, so CI runs it. The
  other set-up line, ``python3 -m venv .venv && . .venv/bin/activate && pip install SPEC &&
  REST`` (the README's main job), must use ``.ci/run``'s own venv and activation, a SPEC of
  ``.`` or extras that ``pyproject.toml`` defines, and its REST runs here as a ``sh`` line.
- Every other fence language (``text``, ``yaml``, ``xml``, none) is not an example: synopses,
  templates for other machines and commands of hours are fenced ``text``. The fences
  ``bash``, ``shell``, ``py``, ``pycon`` and ``python3`` are refused, so that no example is
  skipped by being fenced under another name.
"""

from __future__ import annotations

import json
import os
import re
import shlex
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow  # runs every example of the docs

ROOT = Path(__file__).resolve().parents[1]
RUN = {"python", "sh", "console"}
REFUSED = {"bash", "shell", "py", "pycon", "python3", "zsh"}
FENCE = re.compile(r"^(?P<indent>\s*)(?P<fence>`{3,})(?P<info>[^`]*)$")
TIMEOUT = 300
ENV_BIN = str(Path(sys.executable).parent)


@dataclass
class Block:
    page: str  # path relative to the repository
    line: int  # 1-based line of the opening fence
    language: str
    title: str
    code: str
    output: str | None = None  # the text block titled "output" that follows, if any

    @property
    def name(self) -> str:
        return f"{self.page}:{self.line}"


def pages() -> list[Path]:
    return [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]


def blocks_of(path: Path, root: Path = ROOT) -> list[Block]:
    """The fenced blocks of a Markdown file, in order (indented fences, as in lists, too)."""
    lines = path.read_text(encoding="utf-8").split("\n")
    found: list[Block] = []
    i = 0
    while i < len(lines):
        match = FENCE.match(lines[i])
        if not match:
            i += 1
            continue
        indent, fence, info = match.group("indent"), match.group("fence"), match.group("info").strip()
        language = info.split()[0] if info else ""
        title = re.search(r'title="([^"]*)"', info)
        body: list[str] = []
        j = i + 1
        while j < len(lines) and lines[j].strip() != fence:
            body.append(lines[j][len(indent) :] if lines[j].startswith(indent) else lines[j].lstrip())
            j += 1
        found.append(Block(str(path.relative_to(root)), i + 1, language, title.group(1) if title else "", "\n".join(body) + "\n"))
        i = j + 1
    for before, after in zip(found, found[1:]):
        if after.language == "text" and after.title == "output":
            before.output = after.code
    return found


ALL = [block for path in pages() for block in blocks_of(path)]
EXAMPLES = [block for block in ALL if block.language in RUN]


def matches(expected: str, actual: str) -> bool:
    """Whether ``actual`` is ``expected`` with its ``...`` filled in (see the module docstring)."""
    pattern = []
    for line in expected.rstrip("\n").split("\n"):
        if line.strip() == "...":
            pattern.append(r"(?:[^\n]*\n)*?")
        else:
            pattern.append(".*".join(re.escape(part) for part in line.rstrip().split("...")) + r"\n")
    actual = "\n".join(line.rstrip() for line in actual.rstrip("\n").split("\n")) + "\n"
    return re.fullmatch("".join(pattern), actual) is not None


def ci_lines() -> list[str]:
    text = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    return [line.strip() for line in text.split("\n") if line.strip() and not line.lstrip().startswith("#")]


def venv_prefix() -> str:
    """``.ci/run``'s venv creation and activation, as its set-up line starts."""
    line = next(line for line in ci_lines() if line.startswith("python3 -m venv"))
    return line.split(" && pip install ", 1)[0]


def extras() -> set[str]:
    """The extras of the installed spm_vib (those of ``pyproject.toml``'s optional-dependencies)."""
    return set(metadata.metadata("spm_vib").get_all("Provides-Extra") or [])


def setup_remainder(line: str) -> str | None:
    """For a set-up line (see the module docstring): what is left to run here (None: nothing).

    Fails the test if the line is neither one of ``.ci/run``'s lines nor a set-up line of the
    allowed form.
    """
    if line in ci_lines():
        return None
    prefix = venv_prefix() + " && pip install "
    assert line.startswith(prefix), f"set-up line {line!r} does not start as .ci/run's does: {prefix!r}"
    spec, _, rest = line[len(prefix) :].partition(" && ")
    spec = shlex.split(spec)
    assert len(spec) == 1, f"set-up line {line!r}: one install spec expected"
    found = re.fullmatch(r"\.(?:\[([a-z0-9_,-]+)\])?", spec[0])
    assert found, f"set-up line {line!r}: installs {spec[0]!r}, not this package"
    unknown = set((found.group(1) or "").split(",")) - {""} - extras()
    assert not unknown, f"set-up line {line!r}: extras {sorted(unknown)} are not in pyproject.toml"
    assert rest, f"set-up line {line!r} runs nothing after the install"
    return rest


def is_setup(line: str) -> bool:
    return line.startswith("python3 -m venv") or line.startswith("pip install") or line in ci_lines()


def environment() -> dict[str, str]:
    env = dict(os.environ)
    env["PATH"] = ENV_BIN + os.pathsep + env.get("PATH", "")
    env["MPLBACKEND"] = "Agg"
    env.pop("PYTHONSTARTUP", None)
    return env


def shell(command: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        ["bash", "-e", "-o", "pipefail", "-c", command],
        cwd=cwd,
        env=environment(),
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        timeout=TIMEOUT,
        stdin=subprocess.DEVNULL,
    )


WORKER = r"""
import contextlib, io, json, sys, traceback
token, out = sys.argv[1], sys.stdout
namespace = {"__name__": "__main__"}
for request in sys.stdin:
    code = json.loads(request)
    printed = io.StringIO()
    try:
        with contextlib.redirect_stdout(printed):
            exec(compile(code["source"], code["name"], "exec"), namespace)
        reply = {"ok": True, "stdout": printed.getvalue()}
    except BaseException:
        reply = {"ok": False, "stdout": printed.getvalue(), "error": traceback.format_exc()}
    out.write(token + json.dumps(reply) + "\n")
    out.flush()
"""


class Page:
    """One page's temporary directory and, once a python block needs it, its interpreter."""

    token = "@@spm_vib_docs_reply@@"

    def __init__(self, page: str) -> None:
        self.directory = Path(tempfile.mkdtemp(prefix="spm_vib_docs_"))
        self.process: subprocess.Popen | None = None
        self.failed: str | None = None

    def run_python(self, block: Block) -> str:
        if self.process is None:
            self.process = subprocess.Popen(
                [sys.executable, "-u", "-c", WORKER, self.token],
                cwd=self.directory,
                env=environment(),
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                text=True,
            )
        source = "\n" * (block.line) + block.code  # tracebacks give the page's line numbers
        self.process.stdin.write(json.dumps({"source": source, "name": block.page}) + "\n")
        self.process.stdin.flush()
        for line in self.process.stdout:
            if line.startswith(self.token):
                reply = json.loads(line[len(self.token) :])
                break
        else:
            raise AssertionError(f"{block.name}: the interpreter ended (exit status {self.process.wait()})")
        if not reply["ok"]:
            raise AssertionError(f"{block.name} raised:\n{reply['error']}\nprinted:\n{reply['stdout']}")
        return reply["stdout"]

    def close(self) -> None:
        if self.process is not None:
            self.process.stdin.close()
            self.process.wait(timeout=60)


_pages: dict[str, Page] = {}


@pytest.fixture(scope="module", autouse=True)
def _close_pages():
    yield
    for page in _pages.values():
        page.close()
    _pages.clear()


def run_shell_block(block: Block, page: Page) -> str:
    printed = []
    for line in block.code.strip("\n").split("\n"):
        command = line.strip()
        if not command or command.startswith("#"):
            continue
        if is_setup(command):
            command = setup_remainder(command)
            if command is None:
                continue
        done = shell(command, page.directory)
        assert done.returncode == 0, f"{block.name}: `{command}` exited {done.returncode}:\n{done.stdout}"
        printed.append(done.stdout)
    return "".join(printed)


def run_console_block(block: Block, page: Page) -> None:
    commands: list[tuple[str, list[str]]] = []
    for line in block.code.rstrip("\n").split("\n"):
        if line.startswith("$ "):
            commands.append((line[2:].strip(), []))
        else:
            assert commands, f"{block.name}: output before the first `$ ` command"
            commands[-1][1].append(line)
    assert commands, f"{block.name}: a console block with no `$ ` command"
    for command, shown in commands:
        assert not is_setup(command), f"{block.name}: set-up lines belong in sh blocks"
        done = shell(command, page.directory)
        expected = "\n".join(shown) + "\n"
        status = 2 if any(line.startswith("spm-vib: error:") for line in shown) else 0
        assert done.returncode == status, f"{block.name}: `{command}` exited {done.returncode}, not {status}:\n{done.stdout}"
        assert matches(expected, done.stdout), f"{block.name}: `{command}` printed\n{done.stdout}\nnot what the page shows:\n{expected}"


@pytest.mark.parametrize("block", EXAMPLES, ids=[block.name for block in EXAMPLES])
def test_example(block: Block) -> None:
    page = _pages.setdefault(block.page, Page(block.page))
    if page.failed is not None:
        pytest.fail(f"{block.name} builds on {page.failed} of its page, which failed")
    try:
        if block.language == "python":
            printed = page.run_python(block)
        elif block.language == "sh":
            printed = run_shell_block(block, page)
        else:
            run_console_block(block, page)
            printed = None
        if block.output is not None:
            assert printed is not None, f"{block.name}: an output block after a console block"
            assert matches(block.output, printed), f"{block.name} printed\n{printed}\nnot the output the page shows:\n{block.output}"
    except BaseException:
        page.failed = block.name
        raise


def test_no_example_is_fenced_under_another_name() -> None:
    refused = [f"{block.name} ({block.language})" for block in ALL if block.language in REFUSED]
    assert not refused, f"fence these as python, sh or console (run) or text (not run): {refused}"


def test_readme_test_command_is_the_one_ci_runs() -> None:
    readme = [block for block in ALL if block.page == "README.md" and block.language == "sh"]
    commands = [line.strip() for block in readme for line in block.code.split("\n") if line.strip().endswith("&& pytest")]
    assert commands, "the README shows no test command"
    for command in commands:
        assert command in ci_lines(), f"README's test command {command!r} is not the one .ci/run runs"


def test_the_collection_finds_the_examples() -> None:
    # The collection itself, on a page written here: fences, indented fences, titles, outputs.
    page = Path(tempfile.mkdtemp()) / "page.md"
    page.write_text('# t\n\n```python\nprint(1)\n```\n\n```text title="output"\n1\n```\n\n- item\n\n  ```sh\n  echo a\n  ```\n\n```yaml\na: 1\n```\n')
    found = blocks_of(page, root=page.parent)
    assert [(b.language, b.line) for b in found] == [("python", 3), ("text", 7), ("sh", 13), ("yaml", 17)]
    assert found[0].output == "1\n" and found[2].code == "echo a\n"
    assert matches("a\n...\nd\n", "a\nb\nc\nd\n") and matches("x = ...\n", "x = 12\n")
    assert not matches("a\nd\n", "a\nb\nd\n") and not matches("x = 1\n", "x = 12\n")
