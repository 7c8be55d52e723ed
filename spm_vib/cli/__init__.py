"""The spm-vib command line.

The console script imports this package first (after ``spm_vib/__init__.py``, which imports
nothing of weight). While it loads, a Ctrl-C is held, then reported as
:func:`spm_vib.cli.app.main` reports one: one line on stderr, exit status 130. Raised where it
landed, it could end in a traceback from the import machinery, or be lost in one of its callbacks
(``Exception ignored in ... _get_module_lock``) and the command run on.
"""

from __future__ import annotations

TYPE_CHECKING = False  # as in spm_vib/__init__.py: typing is not imported for it
if TYPE_CHECKING:
    import signal as _signal  # typeshed has no stub for _signal; signal re-exports the getsignal, signal and SIGINT used here
    from collections.abc import Callable, Sequence
else:
    import _signal  # what the signal module wraps, loaded with the interpreter: importing signal would be a first millisecond unheld


def _import_main() -> Callable[[Sequence[str] | None], int]:
    """:func:`spm_vib.cli.app.main`, imported with SIGINT held (as :func:`spm_vib.base.interrupts.interrupt_held`
    holds it: in the main thread, and only where Python's handler or another callable one is in place)."""
    held: list[int] = []
    previous = _signal.getsignal(_signal.SIGINT)
    holding = callable(previous)
    if holding:
        try:
            _signal.signal(_signal.SIGINT, lambda signum, frame: held.append(signum))
        except ValueError:  # not the main thread, where no signal handler runs
            holding = False
    try:
        from .app import main
    finally:
        if holding:
            _signal.signal(_signal.SIGINT, previous)
    if held:
        import sys

        print("spm-vib: interrupted", file=sys.stderr)  # spm_vib.cli.app.main's line and status
        raise SystemExit(130)
    return main


main = _import_main()

__all__ = ["main"]
