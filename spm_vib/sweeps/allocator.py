"""How the process's C allocator treats the large, short-lived arrays of a sweep.

Every chunk of a sweep (:mod:`spm_vib.sweeps.sweep`) allocates and frees the same few hundred arrays,
many of them larger than 128 KiB (a chunk of 256 poses of 11 body twist maps is 0.8 MiB). By
default glibc's ``malloc`` serves such blocks by ``mmap`` and returns them to the kernel when
they are freed, or trims the heap back once its free top exceeds a threshold, so each chunk
page-faults all of its memory in again: measured on the Tricept, about half of the vibration
model's time (40 us of arithmetic became 21 us per pose without it).

:func:`keep_freed_memory` asks glibc (``mallopt``) to serve blocks up to
:data:`MMAP_THRESHOLD` from the heap and to keep up to :data:`TRIM_THRESHOLD` of freed memory
for reuse. It changes no result, only where memory comes from, and holds at most
:data:`TRIM_THRESHOLD` more than the sweep's largest chunk needs. Elsewhere (no glibc) it does
nothing.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import platform

__all__ = ["MMAP_THRESHOLD", "TRIM_THRESHOLD", "keep_freed_memory"]

#: Blocks up to this size (bytes) come from the heap, not from ``mmap`` (glibc's largest value, 32 MiB).
MMAP_THRESHOLD = 32 * 2**20
#: Free memory (bytes) the heap may keep at its top before it is returned to the kernel.
TRIM_THRESHOLD = 64 * 2**20
#: glibc's ``mallopt`` parameters (malloc.h).
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3

_applied: bool | None = None


def keep_freed_memory() -> bool:
    """Set the thresholds of the module docstring for this process, once; later calls do
    nothing. Returns whether glibc accepted them (False without glibc)."""
    global _applied
    if _applied is None:
        _applied = False
        if platform.libc_ver()[0] == "glibc":
            libc = ctypes.CDLL(ctypes.util.find_library("c"))
            _applied = bool(libc.mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD)) and bool(libc.mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD))
    return _applied
