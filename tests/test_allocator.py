"""The sweep's allocator settings (spm_vib.sweeps.allocator): accepted by glibc, set once per process."""

from __future__ import annotations

import platform

import pytest

from spm_vib.sweeps import allocator


@pytest.mark.skipif(platform.libc_ver()[0] != "glibc", reason="mallopt is glibc's")
def test_glibc_accepts_the_thresholds():
    # mallopt returns 0 for a value out of its range (an mmap threshold above 32 MiB, say)
    assert allocator.keep_freed_memory() is True
    assert allocator.keep_freed_memory() is True  # a second call changes nothing
