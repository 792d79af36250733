"""netsim.cli.progress: the one progress line of `netsim run` (simulated time) and `netsim sweep` (points)."""
import io

from netsim.cli import progress as pg


class Clock:
    """time.monotonic, moved by hand."""

    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


class Tty(io.StringIO):
    def isatty(self):
        return True


def test_a_sweep_off_a_terminal_writes_a_line_per_tenth(monkeypatch):
    clock = Clock()
    monkeypatch.setattr(pg.time, "monotonic", clock)
    out = io.StringIO()
    p = pg.sweep_progress(20, stream=out)
    for done in range(1, 21):
        clock.now += 1.0
        p(done, 1 if done > 10 else 0)
    lines = out.getvalue().splitlines()
    assert len(lines) == 11        # the tenths 0 .. 10: 1, 2, 4, ... 20 points
    assert lines[0] == "sweep: 1/20 points, 1 s, ~19 s left"
    assert lines[-1] == "sweep: 20/20 points, 1 failed, 20 s"


def test_a_sweep_on_a_terminal_rewrites_one_padded_line_and_ends_it():
    out = Tty()
    p = pg.sweep_progress(2, stream=out)
    p(1, 0)
    p(2, 0)
    text = out.getvalue()
    assert text.startswith("\rsweep: 1/2 points, 0 s, ~") and text.endswith(" \n")
    assert [len(s) for s in text.rstrip("\n").split("\r")[1:]] == [70, 70]


def test_quiet_counts_and_writes_nothing():
    out = Tty()
    p = pg.sweep_progress(3, enabled=False, stream=out)
    p(1, 0)
    assert out.getvalue() == "" and p.done == 1


def test_a_simulation_shows_after_two_seconds_on_a_terminal_and_is_wiped(monkeypatch):
    clock = Clock()
    monkeypatch.setattr(pg.time, "monotonic", clock)
    out = Tty()
    p = pg.Progress(4.0, pg.simulating, True, out, delay=2.0)
    p(1.0)
    assert out.getvalue() == ""                     # a short run shows nothing
    clock.now += 2.5
    p(2.0)
    p.clear()
    assert out.getvalue() == "\rsimulating: t = 2 s of 4 s ( 50%)" + "\r" + " " * 60 + "\r"
