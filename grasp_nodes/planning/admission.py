"""Bounded admission for plan requests, deadlines from arrival, free of ROS.

    queue = PlanQueue(capacity=10, expired=lambda job, where: timeout_result)
    job = Job(arrival=time.monotonic(), timeout_s=2.0, work=run_the_plan, on_done=send_the_answer)
    if not queue.submit(job):
        answer BUSY at once

One worker thread runs the jobs one at a time in arrival order (the plans share the graph's
generators and IK). A job's deadline is ``arrival + timeout_s``; a reaper thread answers, at
that deadline, every job that has not answered yet: a waiting one leaves the queue, a running one
is asked to stop (``job.cancelled()`` turns true, the planner polls it) and its late result is
dropped. So every submitted job is answered exactly once, and never later than its deadline plus
the reaper's ``grace_s`` plus scheduling latency, whatever a stage does.
"""
from __future__ import annotations

import threading
import time
from collections import deque
from typing import Any, Callable

QUEUED, RUNNING, DONE = "queued", "running", "done"


class Job:
    """One request. ``work(job)`` runs on the worker and returns the result; ``on_done(result)``
    is called once, with the work's result or the expiry result, from whichever thread ends it."""

    def __init__(self, arrival: float, timeout_s: float, work: Callable[["Job"], Any],
                 on_done: Callable[[Any], None], cancel_requested: Callable[[], bool] | None = None):
        self.arrival = float(arrival)                 # time.monotonic() at arrival
        self.deadline = self.arrival + float(timeout_s)
        self.work, self.on_done = work, on_done
        self._cancel_requested = cancel_requested
        self.state = QUEUED
        self.ahead = 0                                # jobs ahead of this one when it was queued
        self._lock = threading.Lock()
        self._expired = False

    def cancelled(self) -> bool:
        """The work should stop: its deadline was answered, or the client cancelled."""
        return self._expired or (self._cancel_requested is not None and bool(self._cancel_requested()))

    def finish(self, result) -> bool:
        """Answer the job (the first answer wins; later ones are dropped). True if this one won."""
        with self._lock:
            if self.state == DONE:
                return False
            self.state = DONE
        self.on_done(result)
        return True

    @property
    def done(self) -> bool:
        return self.state == DONE


class PlanQueue:
    """At most ``capacity`` jobs wait (the running one not counted); ``submit`` refuses the
    next. ``expired(job, where)`` makes the answer for a job whose deadline passed ``where`` =
    "queued" or "running"; the reaper gives a running job ``grace_s`` to answer on its own
    (its TIMEOUT names the stage) before answering for it."""

    def __init__(self, capacity: int, expired: Callable[[Job, str], Any], grace_s: float = 0.1):
        if capacity < 0:
            raise ValueError("capacity must be >= 0")
        self.capacity, self.expired, self.grace_s = int(capacity), expired, float(grace_s)
        self._waiting: deque[Job] = deque()
        self._running: Job | None = None
        self._cond = threading.Condition()
        self._closed = False
        self._threads = [threading.Thread(target=self._work, name="plan_worker", daemon=True),
                         threading.Thread(target=self._reap, name="plan_reaper", daemon=True)]
        for t in self._threads:
            t.start()

    # ------------------------------------------------------------------ callers
    def submit(self, job: Job) -> bool:
        """Queue ``job``; False (and nothing queued) when ``capacity`` jobs already wait."""
        with self._cond:
            if self._closed or len(self._waiting) >= self.capacity:
                return False
            job.ahead = len(self._waiting) + (self._running is not None)
            self._waiting.append(job)
            self._cond.notify_all()
        return True

    def withdraw(self, job: Job) -> bool:
        """Take a waiting job out of the queue (a cancelled goal); True if it was waiting."""
        with self._cond:
            if job in self._waiting:
                self._waiting.remove(job)
                return True
        return False

    @property
    def waiting(self) -> int:
        with self._cond:
            return len(self._waiting)

    def has_room(self) -> bool:
        with self._cond:
            return not self._closed and len(self._waiting) < self.capacity

    def close(self, result_for: Callable[[Job], Any] | None = None) -> None:
        """Stop the threads; waiting jobs are answered with ``result_for(job)`` if given."""
        with self._cond:
            self._closed = True
            left = list(self._waiting)
            self._waiting.clear()
            self._cond.notify_all()
        if result_for is not None:
            for j in left:
                j.finish(result_for(j))
        for t in self._threads:
            t.join(timeout=1.0)

    # ------------------------------------------------------------------ threads
    def _work(self) -> None:
        while True:
            with self._cond:
                while not self._waiting and not self._closed:
                    self._cond.wait()
                if self._closed:
                    return
                job = self._waiting.popleft()
                if job.done:                  # answered while it waited (reaped)
                    continue
                if job.deadline <= time.monotonic():
                    expired = job             # due now: answered as the reaper would, not started
                else:
                    expired = None
                    job.state = RUNNING
                    self._running = job
                    self._cond.notify_all()   # the reaper now watches it as running
            if expired is not None:
                expired._expired = True
                expired.finish(self.expired(expired, QUEUED))
                continue
            try:
                result = job.work(job)
            except BaseException as e:  # noqa: BLE001 - the worker must live on; the job still gets an answer
                result = e
            finally:
                with self._cond:
                    self._running = None
            job.finish(result)

    def _reap(self) -> None:
        while True:
            due: list[tuple[Job, str]] = []
            with self._cond:
                if self._closed:
                    return
                now = time.monotonic()
                for j in list(self._waiting):
                    if j.deadline <= now:
                        self._waiting.remove(j)
                        due.append((j, QUEUED))
                r = self._running
                if r is not None and not r.done and r.deadline + self.grace_s <= now:
                    r._expired = True
                    due.append((r, RUNNING))
                if not due:
                    times = [j.deadline for j in self._waiting]
                    if r is not None and not r.done:
                        times.append(r.deadline + self.grace_s)
                    self._cond.wait(timeout=max(0.0, min(times) - now) if times else None)
            for j, where in due:
                j._expired = True
                j.finish(self.expired(j, where))
