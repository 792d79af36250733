"""Flush subnormal numbers to zero while a large transient runs (x86-64 with glibc only).

Ahead of a wave front an implicit step spreads a tail of values decaying through 1e-300
into the subnormal range (below 2.2e-308), and the processor handles each subnormal
operand about a hundred times slower: on a 10⁴-mass chain most of every solve's time went
there. Setting the SSE control register's FTZ and DAZ bits (flush-to-zero,
denormals-are-zero) for the duration of the run treats them as the zeros they are for any
tolerance; the previous floating-point environment is restored afterwards. Elsewhere this
is a no-op (the stepper also flushes negligible states itself, which covers most of it).
"""
from __future__ import annotations

import contextlib
import functools
import platform
import struct
import sys

_FTZ_DAZ = 0x8040     # MXCSR bits 15 (flush to zero) and 6 (denormals are zero)
_MXCSR_OFFSET = 28    # glibc's x86-64 fenv_t: x87 part (28 bytes), then __mxcsr


@functools.cache
def _libm():
    """glibc's libm through ctypes, or None where the trick does not apply."""
    lib = None
    if sys.platform.startswith("linux") and platform.machine() in ("x86_64", "AMD64"):
        try:
            import ctypes
            import ctypes.util

            lib = ctypes.CDLL(ctypes.util.find_library("m") or "libm.so.6")
            lib.fegetenv, lib.fesetenv  # noqa: B018 - both must exist
        except (OSError, AttributeError):
            lib = None
    return lib


@contextlib.contextmanager
def flush_subnormals():
    """Within the block, subnormal results and operands count as zero (this thread)."""
    lib = _libm()
    if lib is None:
        yield False
        return
    import ctypes

    saved = ctypes.create_string_buffer(64)
    if lib.fegetenv(saved) != 0:
        yield False
        return
    env = ctypes.create_string_buffer(saved.raw, 64)
    mxcsr = struct.unpack_from("<I", env.raw, _MXCSR_OFFSET)[0]
    struct.pack_into("<I", env, _MXCSR_OFFSET, mxcsr | _FTZ_DAZ)
    ok = lib.fesetenv(env) == 0
    try:
        yield ok
    finally:
        lib.fesetenv(saved)
