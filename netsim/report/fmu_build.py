"""Compile an FMU's C with the system C compiler and zip it (`netsim fmu`).

The archive holds ``modelDescription.xml``, ``binaries/<platform>/<id>.so`` (``.dylib`` on
macOS), ``sources/<id>.c`` with the FMI 2.0 headers it includes (vendored in
``netsim/report/fmi2``, 2-clause BSD, so the FMU can be rebuilt elsewhere), and is written
atomically: a temporary file beside the target, renamed at the end; nothing is left when
compiling or writing fails.
"""
from __future__ import annotations

import os
import platform
import shutil
import subprocess
import sys
import tempfile
import zipfile

from ..errors import InputError, MissingDependency

HEADERS = ("fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h")
HEADER_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "fmi2")
# -ffp-contract=off: no fused multiply-adds, so the waveforms round as netsim's Python does
CFLAGS = ("-shared", "-fPIC", "-O2", "-std=c99", "-ffp-contract=off", "-Wall",
          "-Wno-unused-function")


def fmi_platform() -> tuple:
    """(FMI platform folder, shared library suffix) of this machine; InputError elsewhere."""
    bits = "64" if sys.maxsize > 2 ** 32 else "32"
    if sys.platform.startswith("linux"):
        return f"linux{bits}", ".so"
    if sys.platform == "darwin":
        return f"darwin{bits}", ".dylib"
    raise InputError(f"fmu: building on {platform.system() or sys.platform} is not supported"
                     " (Linux and macOS are)")


def find_compiler(cc: str | None = None) -> str:
    """The C compiler: `cc`, else $CC, else cc/gcc/clang on the PATH; MissingDependency
    (exit 2) naming what to install when there is none."""
    for name in ([cc] if cc else []) + ([os.environ["CC"]] if os.environ.get("CC") else []) \
            + ["cc", "gcc", "clang"]:
        path = shutil.which(name)
        if path:
            return path
        if cc and name == cc:
            raise MissingDependency(f"fmu: the C compiler {cc!r} is not found", None,
                                    "install a C compiler (Debian/Ubuntu: apt-get install gcc)")
    raise MissingDependency("fmu: an FMU is compiled with the system C compiler, and none was"
                            " found (cc, gcc or clang on the PATH, or $CC)", None,
                            "install one (Debian/Ubuntu: apt-get install gcc; macOS:"
                            " xcode-select --install)")


def compile_c(source: str, identifier: str, workdir: str, cc: str | None = None) -> str:
    """Write `source` as <workdir>/sources/<identifier>.c (with the FMI headers) and compile
    it to <workdir>/binaries/<platform>/<identifier><suffix>; returns the library path.

    Raises
    ------
    InputError
        The compiler failed (its first lines of output in the message).
    """
    compiler = find_compiler(cc)
    folder, suffix = fmi_platform()
    src_dir = os.path.join(workdir, "sources")
    bin_dir = os.path.join(workdir, "binaries", folder)
    os.makedirs(src_dir, exist_ok=True)
    os.makedirs(bin_dir, exist_ok=True)
    c_path = os.path.join(src_dir, identifier + ".c")
    with open(c_path, "w", encoding="utf-8") as fh:
        fh.write(source)
    for h in HEADERS:
        shutil.copyfile(os.path.join(HEADER_DIR, h), os.path.join(src_dir, h))
    lib = os.path.join(bin_dir, identifier + suffix)
    cmd = [compiler, *CFLAGS, "-I", src_dir, "-o", lib, c_path, "-lm"]
    try:
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise InputError(f"fmu: the C compiler {compiler} could not be run: {exc}") from None
    if done.returncode != 0:
        lines = (done.stderr or done.stdout).strip().splitlines()[:12]
        raise InputError(f"fmu: compiling the FMU's C failed ({compiler}, exit"
                         f" {done.returncode}):\n  " + "\n  ".join(lines))
    return lib


def write_fmu(path: str, xml: str, source: str, identifier: str, cc: str | None = None) -> dict:
    """Compile and zip an FMU to `path` atomically; returns {"compiler", "library"}."""
    from ..model.results import atomic_write, check_writable

    check_writable(path, what="the FMU")
    with tempfile.TemporaryDirectory(prefix="netsim-fmu-") as work:
        lib = compile_c(source, identifier, work, cc)
        with open(os.path.join(work, "modelDescription.xml"), "w", encoding="utf-8") as fh:
            fh.write(xml)
        members = ["modelDescription.xml", os.path.relpath(lib, work)] + \
            [f"sources/{n}" for n in (identifier + ".c",) + HEADERS]

        def zip_to(fh):
            with zipfile.ZipFile(fh, "w", zipfile.ZIP_DEFLATED) as z:
                for m in members:
                    z.write(os.path.join(work, m), m.replace(os.sep, "/"))

        atomic_write(path, zip_to, mode="wb", what="the FMU")
        return {"compiler": find_compiler(cc), "library": members[1].replace(os.sep, "/")}
