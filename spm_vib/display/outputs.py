"""All-or-nothing output files for a command.

A command that writes several files (``map --out s.npz --png s.png``) must leave none of them
if it fails. :class:`OutputFiles` does this in three steps:

1. :meth:`OutputFiles.request` checks each path before any computation: its suffix, its
   directory exists and accepts a new file (probed by creating and removing one), it is not a
   directory, and no path is requested twice;
2. :meth:`OutputFiles.stage` gives a temporary file in the target's own directory (same suffix,
   so writers that pick a format by suffix still work) for the writer to fill;
3. :meth:`OutputFiles.commit` moves every staged file onto its target with :func:`os.replace`
   (atomic on one file system); leaving the ``with`` block without a commit removes them all.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from types import TracebackType

from ..base.errors import OutputPathError

__all__ = ["FIGURE_SUFFIXES", "OutputFiles"]

#: Suffixes of the figure files the commands write (matplotlib picks the format by suffix).
FIGURE_SUFFIXES: tuple[str, ...] = (".png", ".svg")


class OutputFiles:
    """The output files of one command (use as a context manager)."""

    def __init__(self) -> None:
        self._requested: dict[Path, str] = {}
        self._staged: list[tuple[Path, Path]] = []

    def request(self, option: str, path: str | os.PathLike, suffixes: tuple[str, ...] | None = None) -> Path:
        """Check that ``path`` (given as ``option``) can be written; return it as a Path.

        Args:
            suffixes: allowed suffixes, lower case with the dot (``None``: any).

        Raises:
            OutputPathError: naming the option and the path.
        """
        text = os.fspath(path)
        shown = text if len(text) <= 120 else text[:117] + "..."
        if not text or "\x00" in text:
            raise OutputPathError(f"{option} {shown!r}: not a usable file name")
        target = Path(text)
        if suffixes is not None and target.suffix.lower() not in suffixes:
            raise OutputPathError(f"{option} must end in {' or '.join(suffixes)}, got {shown!r}")
        directory = target.parent
        try:
            if target.is_dir():
                raise OutputPathError(f"{option} {shown!r}: is a directory, not a file")
            if not directory.is_dir():
                what = "is not a directory" if directory.exists() else "does not exist"
                raise OutputPathError(f"{option} {shown!r}: the directory {str(directory)!r} {what}")
            resolved = target.resolve()
        except OSError as error:
            raise OutputPathError(f"{option} {shown!r}: {error.strerror or error}") from None
        if resolved in self._requested:
            raise OutputPathError(f"{option} {shown!r}: the same file as {self._requested[resolved]}")
        try:
            handle, probe = tempfile.mkstemp(dir=directory, prefix=f".{target.name[:50]}.", suffix=".probe")
            os.close(handle)
            os.unlink(probe)
        except OSError as error:
            raise OutputPathError(f"{option} {shown!r}: cannot create a file in {str(directory)!r} ({error.strerror or error})") from None
        self._requested[resolved] = option
        return target

    def stage(self, target: Path) -> Path:
        """A new empty temporary file next to ``target`` (same suffix), removed unless committed."""
        handle, temporary = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name[:50]}.", suffix=target.suffix)
        os.close(handle)
        self._staged.append((Path(temporary), target))
        return Path(temporary)

    def commit(self) -> list[Path]:
        """Move every staged file onto its target; return the targets."""
        done = []
        for temporary, target in self._staged:
            os.replace(temporary, target)
            done.append(target)
        self._staged = []
        return done

    def discard(self) -> None:
        """Remove every staged file that was not committed."""
        for temporary, _ in self._staged:
            try:
                temporary.unlink()
            except FileNotFoundError:
                pass
        self._staged = []

    def __enter__(self) -> OutputFiles:
        return self

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None, trace: TracebackType | None) -> None:
        self.discard()
