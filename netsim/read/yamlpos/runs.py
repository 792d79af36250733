"""Runs of the fast reader: consecutive key lines of one block mapping, built a column at a time.

The lines of a run are grouped by shape; each group's pieces are cut into columns (one
`split` for the whole group), checked and resolved a column at a time, and the values made
with one call per line. `_Runs` is the part of the fast reader (`fast._Reader`) that does it.
"""
from __future__ import annotations

from itertools import repeat as _repeat
from operator import itemgetter

from .scalars import _NUMBER_START, _WORD_SET, _Scalars
from .scanner import _KEY_LINE, _scan
from .shapes import _OPS, _Duplicate
from .source import _MAX_KEY, _Unsupported


_CHUNK = 2048


_NOTHING = object()       # a key with nothing after its ':' (yet)


def _resolve_column(col: list, R: _Scalars, memo: dict, key) -> list:
    """The values of a column of scalar texts, through the document's scalars (so that
    equal texts share one object). A column of many different texts (node names) looks up
    only what could be other than a name -- what starts like a number, null, true, false:
    the rest are their own value. `memo[key]` remembers which kind the column was."""
    if len(col) > 64:
        many = memo.get(key)
        if many is None:
            many = memo[key] = 4 * len(set(col)) > len(col)
        if many:
            from itertools import compress

            special = set(compress(col, map(_NUMBER_START.__contains__, map(_first, col))))
            special.update(_WORD_SET.intersection(col))
            for text in special:
                R[text]
            return list(map(R.get, col, col))
    return list(map(R.__getitem__, col))


_first = itemgetter(slice(0, 1))           # a text's first character, or ''


class _Runs:
    """The run building of `fast._Reader`: it uses the reader's pieces, flagged lines,
    scalars, stack and `build`; the run is `self.run` (op -> lines), for `self.run_map`."""

    def extend_run(self, shapes: list, i: int, hot: set) -> int:
        """Add line i and the lines after it whose shapes are in `hot` to the run, a few
        thousand lines at a time; the first line after them."""
        from itertools import compress, takewhile

        run, ops = self.run, _OPS
        while True:
            seg = list(takewhile(hot.__contains__, shapes[i:i + _CHUNK]))
            j = i + len(seg)
            kinds = set(seg)
            for shape in kinds:
                group = run.get(ops[shape])
                if group is None:
                    group = run[ops[shape]] = []
                if len(kinds) == 1:
                    group.extend(range(i, j))
                else:
                    group.extend(compress(range(i, j), map(shape.__eq__, seg)))
            if len(seg) < _CHUNK:
                return j
            i = j

    def flush(self):
        """Build the current run and put its keys into its mapping, in line order."""
        run = self.run
        m = self.run_map
        built = [(idx, *self.build_group(op, idx)) for op, idx in run.items()]
        run.clear()
        if len(built) == 1 and not built[0][3]:
            lines, keys, values, _ = built[0]
        else:
            first = min(b[0][0] for b in built)
            span = max(b[0][-1] for b in built) - first + 1
            keys, values = [_NOTHING] * span, [None] * span
            for idx, ks, vs, bad in built:
                for r in bad:               # lines that only looked the part: read properly
                    line = _scan(self.src, idx[r])
                    if line.last != line.line or line.kind != _KEY_LINE or line.value is None \
                            or line.ind != self.stack[-1][0]:
                        raise _Unsupported
                    ks[r] = self.R[line.key[2]]
                    vs[r], nodes = self.build(line.value)
                    self.count += nodes + 1
                for i, k, v in zip(idx, ks, vs):
                    keys[i - first] = k
                    values[i - first] = v
            lines = [first + j for j, k in enumerate(keys) if k is not _NOTHING]
            if len(lines) != span:
                values = [v for k, v in zip(keys, values) if k is not _NOTHING]
                keys = [k for k in keys if k is not _NOTHING]
        if len(keys) != sum(len(b[0]) for b in built):    # a line whose key went missing
            raise _Unsupported                             # (the full reader reads it)
        before = len(m)
        m.update(zip(keys, values))
        if len(m) != before + len(keys):    # a repeated key
            raise _Unsupported
        m._k.lines.extend(lines)

    def build_group(self, op, idx):
        """Keys and values of the lines `idx`, all of shape `op`, as a run of the innermost
        block mapping; and the rows that do not fit (to be read by `_scan`). Done a few
        thousand lines at a time (the columns stay in the CPU's caches)."""
        if len(idx) > _CHUNK:
            keys, values, bad = [], [], []
            for c in range(0, len(idx), _CHUNK):
                k, v, b = self.build_group(op, idx[c:c + _CHUNK])
                keys += k
                values += v
                bad += [c + r for r in b]
            return keys, values, bad
        ind, pre, vkind, build, nodes, npieces, t_cols, e_cols, key_plain, make = op
        from operator import methodcaller

        rows = itemgetter(*idx)(self.pieces) if len(idx) > 1 else (self.pieces[idx[0]],)
        n = len(idx)
        bad = set()
        if not self.flagged.isdisjoint(idx):
            bad.update(r for r, i in enumerate(idx) if i in self.flagged)
        if max(map(len, rows)) > _MAX_KEY:
            bad.update(r for r, x in enumerate(rows) if len(x) > _MAX_KEY)
        flat = "\x01".join(rows).split("\x01")
        if len(flat) != n * npieces:
            raise _Unsupported
        for j, expect in e_cols:
            col = flat[j::npieces]
            if col.count(expect) != n:
                bad.update(r for r, x in enumerate(col) if x != expect)
        cols = []
        R = self.R
        for j, strip, required in t_cols:
            col = flat[j::npieces]
            if strip:
                col = list(map(str.strip, col))
            if required and not all(col):
                bad.update(r for r, x in enumerate(col) if not x)
            cols.append(_resolve_column(col, R, self.memo, (op, j)))
        col = flat[0::npieces]
        if not all(map(methodcaller("startswith", pre), col)):
            raise _Unsupported              # not the indentation it seemed: not this mapping's
        col = list(map(itemgetter(slice(ind, None)), col))
        if not all(col):
            raise _Unsupported
        keys = _resolve_column(col, R, self.memo, (op, 0))
        codes = idx
        src = self.src
        # the lines' scalars, row by row (a value without scalars, `{}` or `[]`: empty rows,
        # one per line: zip() of no columns would give no rows at all)
        table = list(zip(*cols)) if cols else [()] * n
        try:
            if not bad:
                values = list(map(make, table, codes, _repeat(src)))
            else:
                values = [None if r in bad else make(row, code, src)
                          for r, (row, code) in enumerate(zip(table, codes))]
        except _Duplicate:
            values = []
            for r, (row, code) in enumerate(zip(table, idx)):
                try:
                    values.append(None if r in bad else make(row, code, src))
                except _Duplicate:
                    bad.add(r)
                    values.append(None)
        self.count += n * nodes
        return keys, values, sorted(bad)
