"""Importers: robots from the formats people already use, written as an spm_vib robot folder.

``import_robot(FORMAT, SOURCE, OUT)`` reads the source into a mechanism graph (one module per
format), lays it out in spm_vib's topology (:mod:`.graph`) and writes the URDF and spec
(:mod:`.writer`), with stiffness and damping as marked placeholders. Formats:

- ``gepetto``: a folder of Gepetto's example-parallel-robots (``robot.urdf`` + ``robot.yaml``),
  docs/import_gepetto.md;
- ``mjcf``: a MuJoCo MJCF file with ``<equality><connect|weld>``, docs/import_mjcf.md.
"""

from __future__ import annotations

from pathlib import Path

from ..base.errors import check_choice
from .writer import ImportReport

__all__ = ["FORMATS", "ImportReport", "import_robot"]

FORMATS = ("gepetto", "mjcf")


def import_robot(fmt: str, source: str | Path, out: str | Path, platform: str | None = None, name: str | None = None) -> ImportReport:
    """Import ``source`` (format ``fmt``, one of :data:`FORMATS`) into the robot folder ``out``.

    Args:
        platform: the link to make the platform (default: chosen by rule, docs/import_gepetto.md).
        name: the robot name (default: the name of ``out``).

    Returns:
        the report: files written, what was decided, what the user must fill in.

    Raises:
        DescriptionError: naming the source file and field at fault; AssemblyError: the source
            cannot be closed near its reference configuration.
    """
    from .writer import write_robot

    check_choice("format", fmt, FORMATS)
    if fmt == "gepetto":
        from .gepetto import read_gepetto

        graph = read_gepetto(source)
    else:
        from .mjcf import read_mjcf

        graph = read_mjcf(source)
    out = Path(out)
    name = name or out.name
    layout = graph.layout(platform)
    return write_robot(layout, out, name, str(source))
