"""Reliability across processes (the whole graph from the bundled single-arm bag): a peer killed
while the planner needs it, the planner itself killed under its client, a camera that stops
publishing, parameters set at run time (docs/reliability.md: what is promised, tested here)."""
from __future__ import annotations

import re
import signal
import time

from grasp_msgs.srv import GenerateGrasps
from rosharness import ROOT, wait_for

from grasp_nodes.demo import GraphSession
from grasp_nodes.nodes.grasp_planner import GONE_S
from grasp_nodes.planning.pipeline import PlannerConfig
from grasp_nodes.status import Status

BAG = ROOT / "bags" / "mug_handle"
INSTRUCTION = "pick up the mug by its handle"


def plan_until_success(s, tries=3):
    res = None
    for _ in range(tries):
        res = s.plan(INSTRUCTION, timeout_s=30.0)
        if res.status == Status.SUCCESS:
            break
    return res


# the DDS participant lease of config/dds/fastdds_localhost.xml: how long a killed node's
# services stay visible to its peers
LEASE_S = 2.0


def timed_plan(s, timeout_s):
    t = time.monotonic()
    res = s.plan(INSTRUCTION, timeout_s=timeout_s)
    return res, time.monotonic() - t


def test_killed_generators_then_restarted(domain_id, tmp_path):
    with GraphSession(BAG, tmp_path / "logs", domain_id=domain_id, timeout_s=120) as s:
        assert plan_until_success(s).status == Status.SUCCESS
        s.allow_dead = {"left_arm/grasp_generator", "right_arm/grasp_generator"}
        for key in s.allow_dead:
            s.graph.procs[key].send_signal(signal.SIGKILL)
        t_kill = time.monotonic()
        for key in s.allow_dead:
            s.graph.procs[key].wait(10)
        # a request racing the death: UNAVAILABLE once DDS drops the peers, not at its deadline
        res = s.plan(INSTRUCTION, timeout_s=20.0)
        dt = time.monotonic() - t_kill
        assert res.status == Status.UNAVAILABLE and "generate" in res.message, res.message
        assert dt < LEASE_S + GONE_S + 2.0, (res.message, dt)
        # the next one: the peer is known gone, its stage answers UNAVAILABLE within a second (the
        # parse and grounding before it take their usual time: seconds on a loaded 2-core machine)
        res, dt = timed_plan(s, 20.0)
        assert res.status == Status.UNAVAILABLE and "generate" in res.message, res.message
        gen = [t.duration_s for t in res.timings if t.stage.startswith("generate")]
        assert gen and max(gen) < 1.0, (res.message, gen, dt)
        # restart them: the planner plans again
        for ns in ("left_arm", "right_arm"):
            s.graph.start("grasp_generator", ns)
        for ns in ("left_arm", "right_arm"):
            cli = s.node.create_client(GenerateGrasps, f"{ns}/generate_grasps")
            wait_for(cli.service_is_ready, 60, what=f"{ns}/generate_grasps after restart")
        assert plan_until_success(s).status == Status.SUCCESS
    # the restarted generators replaced the killed ones: every process shuts down cleanly
    assert not s.unclean_exits(), s.unclean_exits()


def set_parameter(s, node: str, name: str, value):
    from rcl_interfaces.srv import SetParameters
    from rclpy.parameter import Parameter
    cli = s.node.create_client(SetParameters, f"{node}/set_parameters")
    assert cli.wait_for_service(timeout_sec=20)
    fut = cli.call_async(SetParameters.Request(parameters=[Parameter(name, value=value).to_parameter_msg()]))
    wait_for(fut.done, 20, what=f"{node}/set_parameters")
    s.node.destroy_client(cli)
    return fut.result().results[0]


def test_camera_killed_no_data_within_the_freshness_limit_then_recovery(domain_id, tmp_path):
    """plan_grasp with its default deadline and freshness: the camera (bag_player) killed, every
    plan sent once the last frame is older than max_frame_age_s answers NO_DATA with the frame's
    age, never SUCCESS on the old frame; the camera restarted, it plans again. Then parameters at
    run time: a writable one changes the next plan, a read-only one is refused."""
    limit = PlannerConfig.from_cell().max_frame_age_s
    assert limit > 0
    with GraphSession(BAG, tmp_path / "logs", domain_id=domain_id, timeout_s=120) as s:
        assert plan_until_success(s).status == Status.SUCCESS
        player = s.graph.procs["bag_player"]
        s.allow_dead = {"bag_player"}
        player.send_signal(signal.SIGKILL)
        t_kill = time.monotonic()
        player.wait(10)
        # the time under test passing: the last frame arrived before t_kill
        wait_for(lambda: time.monotonic() >= t_kill + limit, limit + 1, what="the freshness limit to pass")
        for _ in range(3):
            res, dt = timed_plan(s, 30.0)
            assert res.status == Status.NO_DATA, res.message
            age = float(re.search(r"latest frame is ([0-9.]+) s old", res.message).group(1))
            assert age >= limit and f"max_frame_age_s {limit:.2f}" in res.message, res.message
            assert [t.stage for t in res.timings] == ["parse", "ground"], res.timings
        # the camera comes back
        s.graph.start("bag_player", "", "-p", f"bag_path:={BAG}", "-p", "loop:=true", "-p", "exit_when_done:=false")
        wait_for(lambda: s.plan(INSTRUCTION, timeout_s=30.0).status == Status.SUCCESS, 90, period=0.2,
                 what="plans to recover")
        # a writable parameter changes the next plan: no frame is a microsecond old
        assert set_parameter(s, "/grasp_planner", "max_frame_age_s", 1e-6).successful
        res = s.plan(INSTRUCTION, timeout_s=30.0)
        assert res.status == Status.NO_DATA and "max_frame_age_s 0.00" in res.message, res.message
        assert set_parameter(s, "/grasp_planner", "max_frame_age_s", limit).successful
        assert plan_until_success(s).status == Status.SUCCESS
        # a read-only one is refused, and nothing changed
        r = set_parameter(s, "/grasp_planner", "base_frame", "world")
        assert not r.successful and "read-only" in r.reason, r.reason
        r = set_parameter(s, "/part_grounding", "grounding.checkpoint", "/tmp/other.pt")
        assert not r.successful and "read-only" in r.reason, r.reason
        assert plan_until_success(s).status == Status.SUCCESS
    assert not s.unclean_exits(), s.unclean_exits()


def test_planner_killed_under_its_client_then_restarted(domain_id, tmp_path):
    """The task executive of docs/ros_interfaces.md: its goal's answer is lost when the planner
    is SIGKILLed mid-plan; it sees the server go (DDS lease), waits for the restarted one and
    sends the goal again, which plans."""
    import threading

    from rosharness import doc_client
    with GraphSession(BAG, tmp_path / "logs", domain_id=domain_id, timeout_s=120) as s:
        assert plan_until_success(s).status == Status.SUCCESS
        executive = doc_client()["TaskExecutive"](s.node)
        s.allow_dead = {"grasp_planner"}
        stages, restarted = [], threading.Event()

        def on_feedback(fb):
            stages.append(fb.stage)
            if fb.stage == "ground" and not restarted.is_set():       # mid-plan
                restarted.set()
                s.graph.procs["grasp_planner"].send_signal(signal.SIGKILL)
                s.graph.procs["grasp_planner"].wait(10)
                s.graph.start("grasp_planner")
        ok, res = executive.plan(INSTRUCTION, 30.0, on_feedback=on_feedback, retries=5, backoff_s=1.0)
        assert restarted.is_set(), stages
        assert ok and res is not None and res.status == Status.SUCCESS, res
        assert stages.count("parse") >= 2, stages              # the goal ran again, from the start
    assert s.exit_codes["grasp_planner"] == 0, s.exit_codes


def degraded_bag(src, dst):
    """A copy of ``src`` with a dropped depth image, duplicated messages and frames whose log
    times run backwards against their stamps."""
    from grasp_nodes.bags import BagReader, BagWriter
    reader = BagReader(src)
    msgs = list(reader.messages())
    depth = "/camera/aligned_depth_to_color/image_raw"
    first_depth = next(i for i, m in enumerate(msgs) if m.topic == depth)
    kept = [m for i, m in enumerate(msgs) if i != first_depth]                  # dropped
    kept += [m for m in kept if m.topic in ("/camera/color/image_raw", depth)]    # duplicated
    t0 = min(m.log_time_ns for m in kept)
    t1 = max(m.log_time_ns for m in kept)
    with BagWriter(dst) as w:
        for m in kept:
            w.add_topic(m.topic, reader.topics[m.topic].type)
            w.write(m.topic, m.data, t0 + t1 - m.log_time_ns)                       # out of order
    return len(msgs), len(kept)


def test_degraded_bag_still_plans(domain_id, tmp_path):
    n_src, n_dst = degraded_bag(BAG, tmp_path / "bad")
    assert n_dst > n_src
    with GraphSession(tmp_path / "bad", tmp_path / "logs", domain_id=domain_id, timeout_s=120) as s:
        res = plan_until_success(s)
        assert res.status == Status.SUCCESS, res.message
    assert not s.unclean_exits(), s.unclean_exits()
