"""Confined file paths: the files a netlist names, resolved inside the folder it may read.

For a server that runs netlists it did not write (`load(..., confine=DIR)`): a file named in
the netlist must lie inside DIR, symbolic links followed.
"""
from __future__ import annotations

import os

from ..errors import InputError, Pos
from ..read.yamlpos import LMap


def check_table_files(wave, base_dir: str, confine):
    """With a `confine` folder, a table waveform's `file:` must lie inside it (an error at
    `file:`). Everything else about the file (missing, a device, a NUL in its name, its
    contents) is for the table's reader (sources, waveforms, csvio) to say."""
    if confine is None or not isinstance(wave, LMap) or wave.get("shape") != "table" \
            or "file" not in wave:
        return
    name = wave["file"]
    if not isinstance(name, (str, int)) or isinstance(name, bool):
        return                      # not a name: build_waveform says so
    file_path(str(name), base_dir, confine, wave.where("file"), "table file")


def file_path(name: str, base_dir: str, confine, pos: Pos, what: str = "file") -> str:
    """`name` relative to `base_dir`, resolved inside `confine` when there is one."""
    path = os.path.join(base_dir, name)
    if confine is None or "\0" in name:   # (a name with a NUL opens nothing: its reader says so)
        return path
    return confined_path(path, confine, pos, what, shown=name)


def confined_path(path, root, pos: Pos | None, what: str = "file", shown=None) -> str:
    """`path` with every symbolic link resolved (`os.path.realpath`), if that lies inside the
    folder `root` (itself resolved); else an InputError at `pos` that shows the path only as
    written, or as `shown` (never where its links lead)."""
    from ..errors import excerpt

    path = os.fspath(path)
    top = os.path.realpath(os.fspath(root))
    try:
        real = os.path.realpath(path)
        inside = os.path.commonpath([real, top]) == top
    except (ValueError, OSError):   # a NUL, another drive, a link loop
        inside = False
    if not inside:
        raise InputError(f"{what} '{excerpt(path if shown is None else shown, 200)}' is outside"
                         " the folder this netlist may"
                         " read", pos, "name a file in the netlist's own folder")
    return real
