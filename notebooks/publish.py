"""Publish the tutorial notebooks: execute each percent-format script and write its ``.ipynb`` with outputs.

The sources are the plain-text scripts ``notebooks/NN_*.py`` (jupytext percent format: ``# %%``
code cells, ``# %% [markdown]`` text cells). Each opens with its question (markdown), ends with
its answer, and its last cell prints a JSON dict ``RESULTS`` on its last line
(``tests/test_notebooks.py`` executes every script and checks those numbers against an
independent recomputation).

The ``.ipynb`` next to each script is generated, never edited: it holds the same cells and the
outputs of one execution (every figure), so that a reader browsing the repository sees them.
``tests/test_notebooks.py`` checks that its cells equal the script's. After editing a script::

    python notebooks/publish.py                       # every notebook
    python notebooks/publish.py 05_tricept_designer   # one
    python notebooks/publish.py --check               # only check that the .ipynb files are in sync

Each notebook runs in a fresh temporary working directory, so nothing it writes lands in the
repository; cell ids are deterministic and execution times are not recorded, so a republished
notebook differs only where its outputs do.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import jupytext
import nbformat

HERE = Path(__file__).resolve().parent
KERNEL = {"name": "python3", "display_name": "Python 3", "language": "python"}


def scripts() -> list[Path]:
    """The notebook scripts ``NN_*.py``, in order."""
    return sorted(p for p in HERE.glob("[0-9][0-9]_*.py"))


def cells_of(notebook: nbformat.NotebookNode) -> list[tuple[str, str]]:
    """``(cell type, source)`` of every cell: what must agree between a script and its ``.ipynb``."""
    return [(cell.cell_type, cell.source) for cell in notebook.cells]


def read_script(path: Path) -> nbformat.NotebookNode:
    """The notebook of a percent-format script, without outputs, with deterministic cell ids."""
    notebook = jupytext.read(path, fmt="py:percent")
    for i, cell in enumerate(notebook.cells):
        cell.id = f"cell-{i:02d}"
        cell.metadata = {}
    notebook.metadata["kernelspec"] = dict(KERNEL)
    notebook.metadata["language_info"] = {"name": "python"}
    notebook.metadata["jupytext"] = {"formats": "ipynb,py:percent"}
    return notebook


def execute(notebook: nbformat.NotebookNode, timeout: int = 600) -> nbformat.NotebookNode:
    """Run ``notebook`` in place (Python 3 kernel, a fresh temporary working directory)."""
    from nbclient import NotebookClient

    with tempfile.TemporaryDirectory(prefix="spm_vib_notebook_") as workdir:
        NotebookClient(notebook, timeout=timeout, kernel_name=KERNEL["name"], record_timing=False, resources={"metadata": {"path": workdir}}).execute()
    return notebook


def stale(script: Path) -> str | None:
    """Why ``script``'s ``.ipynb`` is out of date (``None`` if it is in sync)."""
    published = script.with_suffix(".ipynb")
    if not published.is_file():
        return f"{published.name} is missing"
    if cells_of(nbformat.read(published, as_version=4)) != cells_of(read_script(script)):
        return f"{published.name} does not hold the cells of {script.name}"
    return None


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", help="notebooks to publish (default: all), e.g. 05_tricept_designer")
    parser.add_argument("--check", action="store_true", help="only check that every .ipynb holds its script's cells")
    args = parser.parse_args(argv)
    chosen = scripts()
    if args.names:
        wanted = {Path(n).stem for n in args.names}
        unknown = wanted - {p.stem for p in chosen}
        if unknown:
            parser.error(f"no notebook script {', '.join(sorted(unknown))}; scripts: {', '.join(p.stem for p in chosen)}")
        chosen = [p for p in chosen if p.stem in wanted]
    if args.check:
        problems = [reason for reason in map(stale, chosen) if reason]
        for reason in problems:
            print(reason, file=sys.stderr)
        return 1 if problems else 0
    for script in chosen:
        notebook = execute(read_script(script))
        nbformat.validate(notebook)
        nbformat.write(notebook, script.with_suffix(".ipynb"))
        print(script.with_suffix(".ipynb").relative_to(HERE.parent))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
