"""The ``spm-vib`` command line: modes, responses, workspace maps, the meshcat viewer and checks.

::

    spm-vib modes ROBOT [--pose x=0.01,z=0.8] [--model overall|ideal|compliant] [--metric mechanism|world_origin] [--rows paper|reciprocal]
                        [--normalisation unit|mass] [--json]
    spm-vib response ROBOT [--pose ...] (--free X0 | --force F --frequency HZ)
                           [--duration S] [--samples N] [--csv FILE] [--png FILE]
    spm-vib map ROBOT [--grid N] [--workers N] [--allow-long] [--out FILE.npz|FILE.csv] [--png FILE]
    spm-vib show ROBOT [--mode K] [--amplitude A] [--model KIND] [--html FILE] [--simple-shapes] [--pose ...]
    spm-vib check ROBOT
    spm-vib import gepetto|mjcf SOURCE --out DIR [--platform LINK]

ROBOT is a bundled robot name or the path of a spec file. Platform coordinates are
``q = [rotation about x, y, z (rad); mass-centre translation along x, y, z (m)]``, in the robot
axes (the platform frame's axes at the home pose; the world axes for every bundled robot).
A user error (unknown robot, bad pose, unreachable pose, bad spec file, bad option, a result
that is not finite, an output file that cannot be written) prints one line
``spm-vib: error: ...`` on stderr and exits with status 2; ``check`` exits with 1 if a check
fails. Output files are checked before any computation and written atomically
(:mod:`spm_vib.display.outputs`): a failing command leaves none of them.
"""

from __future__ import annotations

import importlib
import os
import sys
import warnings
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

from ..base.errors import SpmVibError
from ..base.interrupts import interrupt_held
from .parser import PROG, CommandFunction, build_parser

if TYPE_CHECKING:
    from .common import parse_pose, pose_target

__all__ = ["build_parser", "main", "parse_pose", "pose_target"]

#: Longest error message printed (characters).
MAX_MESSAGE_CHARS = 500


def __getattr__(name: str) -> object:
    """:func:`~spm_vib.cli.common.parse_pose` and :func:`~spm_vib.cli.common.pose_target`, which
    need the numerics: imported from :mod:`spm_vib.cli.common` when first asked for."""
    if name in ("parse_pose", "pose_target"):
        from . import common

        return getattr(common, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _command(run: CommandFunction) -> Callable[..., int]:
    """The function that runs a command, imported now (with the numerics it needs).

    A Ctrl-C meanwhile is raised once the imports are done (up to a second later): landing in
    the initialisation of a compiled module it becomes an ``ImportError``, which a library's
    optional import would take for a missing module and go on.
    """
    with interrupt_held():
        module = importlib.import_module(f"{__package__}.{run.module}")
    return getattr(module, run.function)


def _caused_by_interrupt(error: BaseException) -> bool:
    """Whether a ``KeyboardInterrupt`` is in the causes or contexts of ``error`` (e.g. the
    ``ImportError`` of a compiled module whose initialisation a Ctrl-C stopped)."""
    seen: set[int] = set()
    pending: list[BaseException | None] = [error]
    while pending:
        current = pending.pop()
        if current is None or id(current) in seen:
            continue
        if isinstance(current, KeyboardInterrupt):
            return True
        seen.add(id(current))
        pending += [current.__cause__, current.__context__]
    return False


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``spm-vib`` with ``argv`` (default ``sys.argv[1:]``); return the exit status.

    The command line is parsed before the command's modules (and the numerics) are imported, so
    a usage error is reported at once; a Ctrl-C at any point is one line and status 130.
    """
    try:
        args = build_parser().parse_args(list(sys.argv[1:] if argv is None else argv))
        run = _command(args.run)
        with warnings.catch_warnings():  # overflow warnings: every result is checked finite instead
            warnings.simplefilter("ignore", RuntimeWarning)
            return int(run(args))
    except SystemExit as stop:  # --help, --version
        return stop.code if isinstance(stop.code, int) else 0
    except SpmVibError as error:
        message = " ".join(str(error).split()) or type(error).__name__
        if len(message) > MAX_MESSAGE_CHARS:  # a safety net: messages abridge the values they quote
            message = message[: MAX_MESSAGE_CHARS - 3] + "..."
        print(f"{PROG}: error: {message}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # e.g. `spm-vib modes ... | head`
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1
    except OSError as error:
        where = f" {str(error.filename)[:200]}" if error.filename else ""
        print(f"{PROG}: error: cannot use{where}: {error.strerror or error}", file=sys.stderr)
        return 2
    except (MemoryError, RecursionError) as error:  # a safety net: the input limits should prevent these
        print(f"{PROG}: error: the input is too large to process ({type(error).__name__})", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return _interrupted()
    except Exception as error:
        if not _caused_by_interrupt(error):
            raise
        return _interrupted()


def _interrupted() -> int:
    """Report a Ctrl-C (one line on stderr); the exit status of a command it ended, 128 + SIGINT."""
    print(f"{PROG}: interrupted", file=sys.stderr)
    return 130


if __name__ == "__main__":
    raise SystemExit(main())
