"""The plan queue (planning.admission): one job at a time in arrival order, a bounded wait,
every job answered exactly once and by its deadline (plus the reaper's grace), whatever the
running job does."""
from __future__ import annotations

import threading
import time

from rosharness import wait_for

from grasp_nodes.planning.admission import QUEUED, RUNNING, Job, PlanQueue

# generous: the bound under test is the queue's own (grace 0.05 s); the rest is a loaded machine
LATE_S = 0.5


class Recorder:
    def __init__(self):
        self.lock = threading.Lock()
        self.answers: dict[str, list] = {}
        self.t: dict[str, float] = {}

    def on_done(self, name):
        def cb(result):
            with self.lock:
                self.answers.setdefault(name, []).append(result)
                self.t.setdefault(name, time.monotonic())
        return cb


def expired(job, where):
    return f"timeout {where}"


def sleeper(seconds, log=None, name=""):
    def work(job):
        if log is not None:
            log.append(name)
        end = time.monotonic() + seconds
        while time.monotonic() < end and not job.cancelled():
            time.sleep(0.005)
        return "cancelled" if job.cancelled() else f"done {name}"
    return work


def test_one_at_a_time_in_arrival_order_each_answered_once():
    rec, order = Recorder(), []
    q = PlanQueue(5, expired, grace_s=0.05)
    try:
        now = time.monotonic()
        for k in range(4):
            assert q.submit(Job(now, 30.0, sleeper(0.05, order, str(k)), rec.on_done(str(k))))
        wait_for(lambda: len(rec.answers) == 4, 10, what="four answers")
        assert order == ["0", "1", "2", "3"]
        assert rec.answers == {str(k): [f"done {k}"] for k in range(4)}
    finally:
        q.close()


def test_full_queue_refuses_at_once():
    rec = Recorder()
    q = PlanQueue(2, expired, grace_s=0.05)
    try:
        now = time.monotonic()
        assert q.submit(Job(now, 30.0, sleeper(1.0), rec.on_done("running")))
        wait_for(lambda: q.waiting == 0, 5, what="the first job to start")
        assert q.submit(Job(now, 30.0, sleeper(0.0), rec.on_done("a")))
        assert q.submit(Job(now, 30.0, sleeper(0.0), rec.on_done("b")))
        assert not q.has_room()
        assert not q.submit(Job(now, 30.0, sleeper(0.0), rec.on_done("c")))
        assert q.waiting == 2
    finally:
        q.close()
    assert "c" not in rec.answers


def test_waiting_job_is_answered_at_its_deadline_not_when_the_worker_frees():
    rec = Recorder()
    q = PlanQueue(5, expired, grace_s=0.05)
    try:
        now = time.monotonic()
        q.submit(Job(now, 30.0, sleeper(3.0), rec.on_done("long")))
        waiting = Job(now, 0.3, sleeper(0.0), rec.on_done("short"))
        q.submit(waiting)
        wait_for(lambda: "short" in rec.answers, 5, what="the waiting job's answer")
        assert rec.answers["short"] == [f"timeout {QUEUED}"]
        assert rec.t["short"] - waiting.deadline < LATE_S
        assert "long" not in rec.answers            # the running job was not disturbed
    finally:
        q.close()


def test_running_job_past_its_deadline_is_answered_and_stopped_its_late_result_dropped():
    rec = Recorder()
    q = PlanQueue(5, expired, grace_s=0.05)
    stopped = threading.Event()

    def stubborn(job):
        # a stage that does not look at the deadline for a while, then sees the stop
        time.sleep(0.6)
        if job.cancelled():
            stopped.set()
        return "late success"
    try:
        job = Job(time.monotonic(), 0.2, stubborn, rec.on_done("x"))
        q.submit(job)
        wait_for(lambda: "x" in rec.answers, 5, what="the running job's answer")
        assert rec.answers["x"] == [f"timeout {RUNNING}"]
        assert rec.t["x"] - job.deadline < LATE_S
        wait_for(stopped.is_set, 5, what="the job to see it was stopped")
        # the next job still runs once the stubborn one returns; the late result went nowhere
        q.submit(Job(time.monotonic(), 10.0, sleeper(0.0, name="next"), rec.on_done("next")))
        wait_for(lambda: "next" in rec.answers, 5, what="the next job")
        assert rec.answers["x"] == [f"timeout {RUNNING}"] and rec.answers["next"] == ["done next"]
    finally:
        q.close()


def test_withdraw_and_close_answer_what_waits():
    rec = Recorder()
    q = PlanQueue(5, expired, grace_s=0.05)
    now = time.monotonic()
    q.submit(Job(now, 30.0, sleeper(1.0), rec.on_done("running")))
    wait_for(lambda: q.waiting == 0, 5, what="the first job to start")
    a = Job(now, 30.0, sleeper(0.0), rec.on_done("a"))
    b = Job(now, 30.0, sleeper(0.0), rec.on_done("b"))
    q.submit(a)
    q.submit(b)
    assert q.withdraw(a) and not q.withdraw(a)
    a.finish("withdrawn")
    q.close(lambda job: "shut down")
    assert rec.answers["a"] == ["withdrawn"] and rec.answers["b"] == ["shut down"]


def test_a_failing_job_is_still_answered():
    rec = Recorder()
    q = PlanQueue(5, expired, grace_s=0.05)

    def boom(job):
        raise RuntimeError("bug")
    try:
        q.submit(Job(time.monotonic(), 10.0, boom, rec.on_done("x")))
        wait_for(lambda: "x" in rec.answers, 5, what="an answer")
        assert isinstance(rec.answers["x"][0], RuntimeError)
        q.submit(Job(time.monotonic(), 10.0, sleeper(0.0, name="y"), rec.on_done("y")))
        wait_for(lambda: "y" in rec.answers, 5, what="the worker to live on")
    finally:
        q.close()
