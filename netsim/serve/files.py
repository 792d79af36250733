"""The files the playground may touch: the examples it lists, the folders a netlist may read
from, and the atomic save.

A request names the file its text came from (`path`); the server loads the text as if it
were that file (its tables relative to the file's folder) and confines every file the
netlist names to that folder. A client could name any folder to widen that confinement, so
the path itself must lie in one of the server's `roots` (the served netlist's folder and the
examples folder, `netlists/`), symbolic links resolved; anything else is refused (403), as is
saving outside them. Saving goes through `netsim.model.results.atomic_write` (a temporary
file beside the target, then a rename): a crash never leaves half a netlist.
"""
from __future__ import annotations

import os
import re

from ..errors import InputError

SUFFIXES = (".yaml", ".yml")
_TITLE = re.compile(r"^title:\s*(.+?)\s*$", re.M)


class Refused(Exception):
    """A request the server will not serve (its HTTP status and message)."""

    def __init__(self, status: int, message: str):
        super().__init__(message)
        self.status, self.message = status, message


def shown(path: str) -> str:
    """A path as the page shows and sends it back: relative to the working directory when
    inside it, else absolute."""
    rel = os.path.relpath(path)
    return path if rel.startswith("..") else rel


def inside(path: str, root: str) -> bool:
    """`path` lies in the folder `root` once both are resolved (links followed)."""
    try:
        real, top = os.path.realpath(path), os.path.realpath(root)
        return os.path.commonpath([real, top]) == top
    except (ValueError, OSError):
        return False


class Files:
    """The served netlist, the roots a request's path must lie in, and the example list.

    Parameters
    ----------
    netlist : str, optional
        The file given on the command line (its folder is a root).
    examples : str, optional
        The folder of example netlists (listed, with its subfolders one level down; a root);
        when there is none, the served netlist's folder is listed.
    """

    def __init__(self, netlist=None, examples=None):
        self.netlist = os.path.abspath(netlist) if netlist else None
        self.examples = os.path.abspath(examples) if examples and os.path.isdir(examples) else None
        if self.examples is None and self.netlist:      # no netlists/ here: the netlist's folder
            self.examples = os.path.dirname(self.netlist)
        roots = []
        if self.netlist:
            roots.append(os.path.dirname(self.netlist))
        if self.examples and self.examples not in roots:
            roots.append(self.examples)
        self.roots = roots or [os.getcwd()]

    def default_folder(self) -> str:
        """Where a new netlist (path null) is taken to be: the first root."""
        return self.roots[0]

    def folder_of(self, path) -> str:
        """The folder a request's netlist text is loaded from: its file's folder (which must
        lie in a root: else `Refused` 403), or the default folder for a new netlist."""
        if path is None or path == "":
            return self.default_folder()
        if not isinstance(path, str) or "\x00" in path or len(path) > 4096:
            raise Refused(400, "path must be a file name or null")
        folder = self._folder_in_roots(path)
        if folder is None:
            raise Refused(403, f"path {path!r} is outside the folders this server serves"
                               f" ({', '.join(shown(r) for r in self.roots)})")
        return folder

    def _folder_in_roots(self, path: str):
        """The folder of the file `path` (links resolved) if it lies in a root, else None (a
        folder itself is no file: None, or its parent would widen the confinement)."""
        real = os.path.realpath(os.path.abspath(path))
        if os.path.isdir(real):
            return None
        folder = os.path.dirname(real)
        return folder if any(inside(folder, r) for r in self.roots) else None

    def session_netlist(self):
        """{"path", "text"} of the served netlist, or None."""
        if not self.netlist:
            return None
        return {"path": shown(self.netlist), "text": self.read(self.netlist)}

    def read(self, path: str) -> str:
        """The text of a netlist file under a root (`Refused` 404 if it cannot be read)."""
        from ..read.yamlpos import read_file

        try:
            return read_file(path)
        except InputError as exc:
            raise Refused(404, f"cannot read {path!r}: {exc.message}") from None

    def examples_list(self) -> list:
        """Every netlist in the examples folder and its subfolders (one level), with its
        title (its `title:` line, else the file name) and its group (the folder)."""
        if not self.examples:
            return []
        out = []
        walk = []
        for folder, dirs, names in os.walk(self.examples):
            rel = os.path.relpath(folder, self.examples)
            dirs[:] = [] if rel != "." else [d for d in dirs if not d.startswith((".", "__"))]
            walk.append((folder, names))
        for folder, names in sorted(walk):
            group = os.path.relpath(folder, os.path.dirname(self.examples))
            for name in sorted(names):
                if not name.endswith(SUFFIXES):
                    continue
                full = os.path.join(folder, name)
                out.append({"path": shown(full), "title": self._title(full, name), "group": group})
        return out

    @staticmethod
    def _title(path: str, name: str) -> str:
        try:
            with open(path, encoding="utf-8", errors="replace") as fh:
                head = fh.read(20000)
        except OSError:
            return name
        m = _TITLE.search(head)
        return m.group(1).strip("'\"") if m else os.path.splitext(name)[0]

    def example(self, path) -> dict:
        """{"path", "text"} of one listed example (else `Refused` 404)."""
        listed = {e["path"] for e in self.examples_list()}
        if self.netlist:
            listed.add(shown(self.netlist))
        if path not in listed:
            raise Refused(404, f"no example {path!r}")
        return {"path": path, "text": self.read(path)}

    def save(self, path, text) -> str:
        """Write `text` to `path` atomically; the path must be a .yaml/.yml file in a root
        (else `Refused` 403) and its folder must exist. Returns the path as shown."""
        from ..model.results import atomic_write

        if not isinstance(path, str) or not path or "\x00" in path:
            raise Refused(400, "save needs a path (a .yaml file)")
        if not isinstance(text, str):
            raise Refused(400, "save needs the text")
        full = os.path.abspath(path)
        if not full.endswith(SUFFIXES):
            raise Refused(403, f"save writes .yaml files only, not {path!r}")
        if self._folder_in_roots(full) is None:
            raise Refused(403, f"save: {path!r} is outside the folders this server may write"
                               f" ({', '.join(shown(r) for r in self.roots)})")
        if not os.path.isdir(os.path.dirname(os.path.realpath(full))):
            raise Refused(403, f"save: the folder of {path!r} does not exist")
        try:
            atomic_write(os.path.realpath(full), lambda fh: fh.write(text), what="the netlist")
        except InputError as exc:
            raise Refused(403, f"save: {exc.message}") from None
        return shown(full)
