"""MkDocs hooks of the documentation site (``mkdocs.yml``: ``hooks:``).

- The tutorial notebooks live in ``notebooks/`` (next to their percent-format scripts), outside
  ``docs/``: they are added to the site as ``notebooks/NN_*.ipynb`` before mkdocs-jupyter
  picks its files, and rendered with their stored outputs (never executed by the build).
- ``docs/api/index.md``'s marker ``<!-- public-api -->`` becomes the table of the public API,
  ``spm_vib.__all__``, each name linked to the page and anchor of the object it is (so a name
  added to ``__all__`` is listed without editing the page, and one whose object the API pages
  do not render fails the strict build).
- ``docs/options.md``'s marker ``<!-- options-table -->`` becomes the table of every option
  (``spm_vib.base.options.options_markdown()``), so the page cannot drift from the code.
"""

from __future__ import annotations

import importlib
import re
from pathlib import Path

import mkdocs.plugins
from mkdocs.structure.files import File, Files

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOKS = ROOT / "notebooks"
MARKER = "<!-- public-api -->"
OPTIONS_MARKER = "<!-- options-table -->"
ROLE = re.compile(r":[a-z]+:`~?\.?([^`]+)`")


@mkdocs.plugins.event_priority(100)  # before mkdocs-jupyter's on_files, which claims the .ipynb files
def on_files(files: Files, config) -> Files:
    for notebook in sorted(NOTEBOOKS.glob("[0-9][0-9]_*.ipynb")):
        files.append(File(f"notebooks/{notebook.name}", str(ROOT), config["site_dir"], config["use_directory_urls"]))
    return files


def _public_api_table() -> str:
    spm_vib = importlib.import_module("spm_vib")
    rows = ["| name | what it is |", "| --- | --- |"]
    for name in spm_vib.__all__:
        obj = getattr(spm_vib, name)
        module = getattr(obj, "__module__", None)
        qualname = getattr(obj, "__qualname__", name)
        doc = (getattr(obj, "__doc__", None) or "").strip().split("\n\n", 1)[0].replace("\n", " ")
        doc = ROLE.sub(lambda match: f"`{match.group(1)}`", doc).replace("``", "`")
        if module is None or not module.startswith("spm_vib") or not callable(obj):
            rows.append(f"| `{name}` | {doc.replace('|', '/')} |")
            continue
        first = doc.split(". ", 1)[0].rstrip(".")
        rows.append(f"| [`{name}`][{module}.{qualname}] | {first.replace('|', '/')} |")
    return "\n".join(rows)


def on_page_markdown(markdown: str, page, config, files) -> str:
    if MARKER in markdown:
        markdown = markdown.replace(MARKER, _public_api_table())
    if OPTIONS_MARKER in markdown:
        markdown = markdown.replace(OPTIONS_MARKER, importlib.import_module("spm_vib.base.options").options_markdown())
    return markdown
