"""Capture what C and Python parsers print, at the file-descriptor level.

urdfdom (inside Pinocchio) writes its complaints straight to file descriptor 2, yourdfpy logs
through Python; either way the lines would land on the user's terminal before (or instead of)
our one-line message. :func:`captured_output` redirects descriptors 1 and 2 to a temporary
file for the duration of a ``with`` block; the text is then available to fold into a message.
"""

from __future__ import annotations

import contextlib
import os
import re
import sys
import tempfile
from collections.abc import Iterator

__all__ = ["CapturedOutput", "captured_output"]

#: Most characters of captured output kept in a message.
MAX_NOTE_CHARS = 200
_SOURCE_LOCATION = re.compile(r"^at line \d+ in \S+$")


class CapturedOutput:
    """The text printed inside :func:`captured_output` (``text`` is set when the block ends)."""

    def __init__(self) -> None:
        self.text = ""

    def note(self) -> str:
        """The captured lines joined on one line, at most :data:`MAX_NOTE_CHARS` characters
        (empty if nothing was printed)."""
        lines = [" ".join(line.split()) for line in self.text.splitlines()]
        lines = [line for line in lines if not _SOURCE_LOCATION.match(line)]  # "at line 12 in /src/joint.cpp"
        joined = " | ".join(line for line in lines if line)
        return joined if len(joined) <= MAX_NOTE_CHARS else joined[: MAX_NOTE_CHARS - 3] + "..."


def _flush() -> None:
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (AttributeError, ValueError, OSError):
            pass


@contextlib.contextmanager
def captured_output() -> Iterator[CapturedOutput]:
    """Redirect file descriptors 1 and 2 (and so ``sys.stdout``/``sys.stderr``) to a temporary
    file inside the block; yield a :class:`CapturedOutput` filled when the block exits."""
    captured = CapturedOutput()
    _flush()
    with tempfile.TemporaryFile(mode="w+b") as sink:
        saved = []
        try:
            for fd in (1, 2):
                saved.append((fd, os.dup(fd)))
                os.dup2(sink.fileno(), fd)
        except OSError:  # no such descriptor (an embedding without stdio): capture nothing
            for fd, copy in saved:
                os.dup2(copy, fd)
                os.close(copy)
            yield captured
            return
        try:
            yield captured
        finally:
            _flush()
            for fd, copy in saved:
                os.dup2(copy, fd)
                os.close(copy)
            sink.seek(0)
            captured.text = sink.read(100_000).decode("utf-8", "replace")
