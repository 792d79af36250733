"""Aligned text tables: the one column layout of every table netsim prints.

A base module beside `errors.py`: it imports nothing of netsim, so every floor (model's
result summary, analogies' comparison, the studies' reports, the CLI) lays out its
columns with it and all tables look alike: columns two spaces apart, the first `left`
columns flush left (names, units), the rest flush right (numbers), a rule of dashes
under the header row.
"""
from __future__ import annotations

GAP = "  "      # between two columns


def table_lines(rows, left: int = 1, rule: bool = True, indent: str = "",
                free_last: bool = False) -> list:
    """The lines of an aligned table.

    Parameters
    ----------
    rows : sequence of sequences of str
        The header row first, then the body; every row has the same number of cells.
    left : int
        How many leading columns are flush left; the others are flush right.
    rule : bool
        Put a line of dashes, as wide as each column, under the header row.
    indent : str
        Text put before every line, the rule's included.
    free_last : bool
        The last column is text of any length: written as it is, not padded, and not
        counted in the widths (a description after the numbers).

    Returns
    -------
    list of str
        One line per row (and the rule), no trailing newline.
    """
    rows = [list(r) for r in rows]
    if not rows:
        return []
    n = len(rows[0]) - (1 if free_last else 0)
    widths = [max(len(r[i]) for r in rows) for i in range(n)]

    def line(cells):
        out = [c.ljust(w) if i < left else c.rjust(w) for i, (c, w) in enumerate(zip(cells, widths))]
        return indent + GAP.join(out + list(cells[n:]))

    lines = [line(r) for r in rows]
    if rule:
        lines.insert(1, indent + GAP.join("-" * w for w in widths))
    return lines


def table_text(rows, left: int = 1, rule: bool = True, indent: str = "",
               free_last: bool = False) -> str:
    """`table_lines` joined by newlines (no newline at the end); same parameters."""
    return "\n".join(table_lines(rows, left, rule, indent, free_last))
