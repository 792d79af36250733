"""The playground's requests as jobs: stale ones cancelled, each held to its wall time.

A page sends a request per edit; while the student types, a newer edit of the same tab
(`client`) to the same endpoint makes the older one worthless. `Jobs.start` registers each
request under (client, endpoint) and sets the cancel flag of the one it replaces; the older
request stops at its next check and answers 409 "superseded". The checks are cooperative:
`Job.check` is called between the stages of a request and, through `Job.progress` (the
`progress` callback that `netsim.engine.transient.simulate_transient` accepts and calls with
the simulated time reached), inside a running integrator; it raises `Superseded` or
`TooLong` (both `BaseException`s, so no ``except Exception`` on the way swallows them). The
same check enforces the wall-time limit. Heavy work also takes one of `workers` slots
(`Jobs.slot`): the machine has few cores and Python one GIL, so more runs at once only make
each slower; a request that waits longer than its wall time for a slot is refused.

Cancellation is only as prompt as the callback is called: the integrators call it every few
hundred steps once a run has taken a second, the exponential integrator of small linear
networks not at all (its work is bounded, and the server's point limit keeps it well within
the wall time).
"""
from __future__ import annotations

import contextlib
import threading
import time
from collections import OrderedDict, deque

KEYS = 10_000        # (client, endpoint) pairs whose newest seq is remembered


class Superseded(BaseException):
    """A newer request of the same client and endpoint arrived: this one's answer is stale."""


class TooLong(BaseException):
    """The request ran past its wall-time limit (`seconds`)."""

    def __init__(self, seconds: float):
        super().__init__(f"took longer than {seconds:g} s")
        self.seconds = seconds


class Job:
    """One request's cancel flag and deadline.

    Parameters
    ----------
    key : tuple
        (client, endpoint), or None for a request that nothing supersedes.
    seq : int
        The request's sequence number in its client (larger is newer).
    limit : float
        Its wall-time limit (s), counted from its start.
    """

    def __init__(self, key, seq: int, limit: float):
        self.key, self.seq, self.limit = key, seq, limit
        self.t0 = time.monotonic()
        self.deadline = self.t0 + limit
        self.cancelled = threading.Event()

    def check(self) -> None:
        """Raise `Superseded` if a newer request replaced this one, `TooLong` past the deadline."""
        if self.cancelled.is_set():
            raise Superseded()
        if time.monotonic() > self.deadline:
            raise TooLong(self.limit)

    def progress(self, *_args) -> None:
        """The `progress` callback of a simulation: called with the time reached; checks."""
        self.check()

    @property
    def elapsed_ms(self) -> float:
        """Milliseconds since the job began."""
        return (time.monotonic() - self.t0) * 1e3


class Jobs:
    """The running jobs, one per (client, endpoint), and the slots for heavy work.

    Parameters
    ----------
    limit : float
        Every job's wall-time limit (s).
    workers : int
        Heavy computations at once (the others wait for a slot).
    """

    def __init__(self, limit: float = 10.0, workers: int = 2):
        self.limit = limit
        self._lock = threading.Lock()
        self._latest: dict = {}          # (client, endpoint) -> its newest running Job
        self._seq: OrderedDict = OrderedDict()   # (client, endpoint) -> the newest seq seen
        self._slots = Slots(workers)

    def start(self, client, endpoint: str, seq) -> Job:
        """A new job; the older one of the same client and endpoint is cancelled.

        A request older (smaller `seq`) than one already started is cancelled at once.
        Without a `client` nothing is superseded."""
        if not isinstance(client, str) or not client:
            return Job(None, 0, self.limit)
        key = (client[:100], endpoint)
        seq = seq if isinstance(seq, int) and not isinstance(seq, bool) else 0
        job = Job(key, seq, self.limit)
        with self._lock:
            if self._seq.get(key, -1) > seq:
                job.cancelled.set()          # it arrived after a newer one: stale already
                return job
            self._seq[key] = seq
            self._seq.move_to_end(key)
            while len(self._seq) > KEYS:
                self._seq.popitem(last=False)
            old = self._latest.get(key)
            if old is not None:
                old.cancelled.set()
            self._latest[key] = job
        return job

    def finish(self, job: Job) -> None:
        """Forget `job` if it is still its client's newest (so the table stays small)."""
        if job.key is None:
            return
        with self._lock:
            if self._latest.get(job.key) is job:
                del self._latest[job.key]

    def __len__(self) -> int:
        with self._lock:
            return len(self._latest)

    @contextlib.contextmanager
    def slot(self, job: Job):
        """Hold one heavy-work slot for `job`; waiting is checked as the job itself is (a
        superseded job stops waiting, one whose deadline passes while waiting is TooLong)."""
        self._slots.acquire(job)
        try:
            job.check()
            yield
        finally:
            self._slots.release()


class Slots:
    """`n` slots handed out first come, first served (a semaphore's waiters are woken in no
    order, and under load one request could wait for ever); a waiting job is checked every
    20 ms, so a superseded or overdue one leaves the queue."""

    def __init__(self, n: int):
        self.free = n
        self.cond = threading.Condition()
        self.queue: deque = deque()

    def acquire(self, job) -> None:
        """Wait for a slot in arrival order (raises what `job.check` raises)."""
        me = object()
        with self.cond:
            self.queue.append(me)
            try:
                while not (self.free > 0 and self.queue[0] is me):
                    self.cond.wait(0.02)
                    job.check()
                self.free -= 1
            finally:
                self.queue.remove(me)
                self.cond.notify_all()

    def release(self) -> None:
        with self.cond:
            self.free += 1
            self.cond.notify_all()
