"""grasp_planner in-process with the real parser, pair selector and IK, and fake grounding and
generators (a box on the table): single and dual plans, and a status for every failure; the
plan_grasp action driven by the task-executive client of docs/ros_interfaces.md (its code block
is executed here, so the docs stay true): feedback, cancel, the bounded queue, the deadline."""
from __future__ import annotations

import threading
import time

import numpy as np
import pytest
import rclpy
from action_msgs.msg import GoalStatus
from grasp_msgs.action import PlanGrasp as PlanGraspAction
from grasp_msgs.msg import Arm, ParsedInstruction
from grasp_msgs.srv import GenerateGrasps, GroundParts, PlanGrasp
from rclpy.action import ActionClient
from rclpy.callback_groups import ReentrantCallbackGroup
from rosharness import InProcess, doc_client, wait_for
from visualization_msgs.msg import Marker, MarkerArray

from geometry_fixtures import box_cloud, top_grasp
from grasp_nodes.cellconfig import load_cell_config
from grasp_nodes import conversions as cv
from grasp_nodes.kinematics import forward_kinematics, load_cell_model
from grasp_nodes.nodes.arm_ik import ArmIK
from grasp_nodes.nodes.common import LATCHED_QOS, guarded
from grasp_nodes.nodes.grasp_planner import MAX_GOALS, GraspPlanner
from grasp_nodes.nodes.instruction_parser import InstructionParser
from grasp_nodes.nodes.pair_selector import PairSelector
from grasp_nodes.status import ARM_NAME, Status

TABLE_Z = load_cell_config().table.height_m


class FakeWorld:
    """What the fake peers see: one box-shaped object at `offset` (base frame); ``log`` records
    what the planner asked of each peer, ``gen_status`` scripts the generators' answer;
    ``ik_shift`` (m, base x) moves every IK target out of reach inside arm_ik (the planner's reach
    bound has passed them: a real IK failure)."""
    offset = np.array([0.7, 0.0, TABLE_Z])
    ik_shift = 0.0
    present = {"keyboard", "mug"}
    delay_s = 0.0
    gen_status = Status.SUCCESS
    log: list = []

    def cloud(self):
        return box_cloud() + self.offset


WORLD = FakeWorld()


def fake_grounding(ctx):
    node = rclpy.create_node("fake_grounding", context=ctx)

    def fill(req, res):
        WORLD.log.append(("ground", req.max_frame_age_s))
        if req.object not in WORLD.present:
            res.status, res.message = int(Status.UNKNOWN_OBJECT), f"no {req.object} in view"
            return
        cloud = WORLD.cloud()
        res.object_cloud = cv.numpy_to_cloud(cloud, "base", 1)
        regions = []
        for r in req.regions or [None]:
            if r is not None and r.split:
                keep = cloud[:, 1] > WORLD.offset[1] if r.split == "half_a" else cloud[:, 1] <= WORLD.offset[1]
                regions.append(cloud[keep])
            else:
                regions.append(cloud)
        res.region_clouds = [cv.numpy_to_cloud(c, "base", 1) for c in regions]
        res.category, res.status, res.message = req.object, int(Status.SUCCESS), "ok"
    node.create_service(GroundParts, "ground_parts", guarded(node, GroundParts.Response, fill))
    return node


def fake_generator(ns):
    def make(ctx):
        node = rclpy.create_node("fake_generator", namespace=ns, context=ctx)

        def fill(req, res):
            WORLD.log.append(("generate", ns, req.num_samples, req.num_returned, req.seed, req.within_reach,
                              round(req.pregrasp_offset_m, 6)))
            time.sleep(WORLD.delay_s)
            if WORLD.gen_status != Status.SUCCESS:
                res.status, res.message = int(WORLD.gen_status), "scripted"
                return
            region = cv.cloud_to_numpy(req.region_cloud)
            c = region.mean(0)
            ys = np.clip(c[1] + np.array([0.08, 0.04, 0.0, -0.04, -0.08]), region[:, 1].min() + 0.01,
                         region[:, 1].max() - 0.01)
            poses = np.array([top_grasp(y, z=WORLD.offset[2] + 0.08, x=WORLD.offset[0]) for y in ys])
            poses = poses[:req.num_returned or None]          # the best num_returned, as a generator cuts
            n = len(poses)
            res.grasps = cv.arrays_to_grasps(poses, np.full(n, 0.045), np.arange(n, dtype=float), np.zeros(n),
                                             np.ones(n), req.arm, "base", 1)
            res.status, res.message = int(Status.SUCCESS), "ok"
        node.create_service(GenerateGrasps, "generate_grasps", guarded(node, GenerateGrasps.Response, fill),
                            callback_group=ReentrantCallbackGroup())
        return node
    return make


class RecordingPairSelector(PairSelector):
    def _select(self, request, response):
        WORLD.log.append(("select", request.collision_margin_m, len(request.left_candidates),
                          len(request.right_candidates)))
        super()._select(request, response)


class RecordingArmIK(ArmIK):
    def _solve(self, request, response):
        WORLD.log.append(("ik", request.pregrasp_offset_m))
        for t in request.targets:
            t.pose.position.x += WORLD.ik_shift
        super()._solve(request, response)


FULL = [lambda ctx: InstructionParser(context=ctx), fake_grounding, fake_generator("left_arm"),
        fake_generator("right_arm"), lambda ctx: RecordingPairSelector(context=ctx),
        lambda ctx: RecordingArmIK(context=ctx), lambda ctx: GraspPlanner(context=ctx)]


@pytest.fixture(scope="module")
def graph():
    g = InProcess(*FULL)
    yield g
    g.close()


@pytest.fixture(autouse=True)
def reset_world():
    WORLD.offset = np.array([0.7, 0.0, TABLE_Z])
    WORLD.delay_s = 0.0
    WORLD.ik_shift = 0.0
    WORLD.gen_status = Status.SUCCESS
    WORLD.log = []
    yield


def plan(graph, text, timeout=20.0):
    t = time.monotonic()
    r = graph.call(PlanGrasp, "plan_grasp", PlanGrasp.Request(instruction=text, timeout_s=float(timeout)),
                   timeout=timeout + 10)
    return r, time.monotonic() - t


def check_fk(r):
    cell = load_cell_model()
    data, _ = cell.data()
    for g, js in zip(r.grasps, r.grasp_joints):
        arm = "left" if g.arm == Arm.LEFT else "right"
        q = cell.q_neutral.copy()
        q[cell.arm_q_idx[arm]] = js.position
        T = forward_kinematics(cell, data, q, arm) @ cell.gripper.T_gripper_grasp
        np.testing.assert_allclose(T[:3, 3], cv.pose_to_matrix(g.pose.pose)[:3, 3], atol=2e-3)
    check_trajectories(r)


def check_trajectories(r):
    """One JointTrajectory per grasp: that arm's joints, from the pre-grasp (t = 0) to the grasp,
    times increasing, no joint faster than the URDF limit."""
    assert len(r.trajectories) == len(r.grasps)
    cell = load_cell_model()
    for g, traj, gj, pj in zip(r.grasps, r.trajectories, r.grasp_joints, r.pregrasp_joints):
        names, q, t = cv.trajectory_to_arrays(traj)
        assert names == list(gj.name) and all(n.startswith(ARM_NAME[g.arm]) for n in names)
        assert traj.header.frame_id == "base" and len(q) >= 2
        np.testing.assert_allclose(q[0], pj.position, atol=1e-9)
        np.testing.assert_allclose(q[-1], gj.position, atol=1e-9)
        assert t[0] == 0 and np.all(np.diff(t) > 0)
        v = np.abs(np.diff(q, axis=0)) / np.diff(t)[:, None]
        assert np.all(v <= cell.model.velocityLimit[cell.arm_v_idx[ARM_NAME[g.arm]]] + 1e-9)


def test_trajectory_conversion_rejects_bad_input():
    names = ["a", "b"]
    msg = cv.joint_trajectory(names, [[0, 0], [1, 2]], [0.0, 1.25], "base", 7)
    n, q, t = cv.trajectory_to_arrays(msg)
    assert n == names and q.tolist() == [[0, 0], [1, 2]] and t.tolist() == [0.0, 1.25]
    for pos, times in (([[0, 0, 0]], [0.0]), ([[0, 0], [1, 1]], [1.0, 0.5]), ([[0, np.nan]], [0.0]),
                       ([[0, 0]], [-1.0])):
        with pytest.raises(cv.ConversionError):
            cv.joint_trajectory(names, pos, times, "base", 0)


def test_dual_arm_plan(graph):
    r, _ = plan(graph, "hold the keyboard with both hands")
    assert r.status == Status.SUCCESS, r.message
    assert r.mode == ParsedInstruction.MODE_DUAL and len(r.grasps) == 2
    assert {g.arm for g in r.grasps} == {Arm.LEFT, Arm.RIGHT}
    left = next(g for g in r.grasps if g.arm == Arm.LEFT)
    assert left.pose.pose.position.y > 0
    check_fk(r)
    stages = [t.stage for t in r.timings]
    assert stages[:2] == ["parse", "ground"] and "select" in stages and "ik" in stages


def test_single_arm_plan_uses_the_near_arm(graph):
    WORLD.offset = np.array([0.7, -0.15, TABLE_Z])
    r, _ = plan(graph, "pick up the mug by its handle")
    assert r.status == Status.SUCCESS, r.message
    assert r.mode == ParsedInstruction.MODE_SINGLE and len(r.grasps) == 1 and r.grasps[0].arm == Arm.RIGHT
    check_fk(r)


def test_absent_object(graph):
    r, dt = plan(graph, "pick up the hammer by its handle", timeout=10)
    assert r.status == Status.UNKNOWN_OBJECT and "hammer" in r.message and dt < 10


def test_unreachable_object(graph):
    WORLD.offset = np.array([1.9, 0.0, TABLE_Z])
    r, dt = plan(graph, "hold the keyboard with both hands", timeout=20)
    assert r.status == Status.NO_IK, r.message
    assert "out of the arm's reach" in r.message and not any(e[0] == "ik" for e in WORLD.log)   # no IK spent
    assert dt < 20


def test_deadline_is_kept(graph):
    WORLD.delay_s = 3.0
    r, dt = plan(graph, "hold the keyboard with both hands", timeout=1.5)
    assert r.status == Status.TIMEOUT, r.message
    assert dt < 3.0


def test_bad_requests(graph):
    r, _ = plan(graph, "", timeout=5)
    assert r.status == Status.INVALID_REQUEST
    r = graph.call(PlanGrasp, "plan_grasp", PlanGrasp.Request(instruction="pick up the mug", timeout_s=-1.0))
    assert r.status == Status.INVALID_REQUEST


def test_service_burst_is_answered_by_each_deadline_or_busy_at_once(graph):
    """15 plan_grasp requests at once (each generation takes 1 s): the planner holds one running
    and max_queued waiting; the rest are BUSY at once. Every request is answered, none later
    than its deadline (counted from its arrival) plus OVERRUN_BOUND_S."""
    from grasp_nodes.nodes.common import SERVICE_QOS
    from grasp_nodes.nodes.grasp_planner import OVERRUN_BOUND_S
    WORLD.delay_s = 1.0
    node = graph.nodes[-1]
    cli = graph.client.create_client(PlanGrasp, "plan_grasp", qos_profile=SERVICE_QOS)
    assert cli.wait_for_service(timeout_sec=10)
    n, timeout = 15, 2.5
    lock, out = threading.Lock(), []
    sent = []
    for _ in range(n):
        t = time.monotonic()
        fut = cli.call_async(PlanGrasp.Request(instruction="hold the keyboard with both hands", timeout_s=timeout))
        fut.add_done_callback(lambda f, t=t: (lock.acquire(), out.append((f.result(), time.monotonic() - t)),
                                              lock.release()))
        sent.append(fut)
    wait_for(lambda: len(out) == n, timeout + 20, what="an answer to every request")
    graph.client.destroy_client(cli)
    statuses = [Status(r.status).name for r, _ in out]
    assert set(statuses) <= {"SUCCESS", "TIMEOUT", "BUSY"}, statuses
    busy = [dt for (r, dt) in out if r.status == Status.BUSY]
    # one running, max_queued waiting (the first may still count as waiting when the next arrives)
    assert n - 1 - node.cfg.max_queued <= len(busy) <= n - node.cfg.max_queued, statuses
    assert all(dt < 1.0 for dt in busy), busy                     # at once, not after a wait
    assert all("retry" in r.message for r, _ in out if r.status == Status.BUSY)
    late = [dt - timeout for _, dt in out]
    assert max(late) <= OVERRUN_BOUND_S, sorted(late)[-3:]
    assert statuses.count("SUCCESS") >= 1 and statuses.count("TIMEOUT") >= 1, statuses
    assert any("while queued" in r.message for r, _ in out if r.status == Status.TIMEOUT), [
        r.message for r, _ in out]


def test_every_writable_parameter_changes_the_next_plan(graph):
    """Each dynamic parameter of grasp_planner, set as `ros2 param set` sets it, shows in what
    the next plan asks of its peers or does; a read-only one is refused."""
    def set_(name, value):
        r = graph.set_param("/grasp_planner", name, value)
        assert r.successful, (name, r.reason)

    def asked(kind):
        return [e[1:] for e in WORLD.log if e[0] == kind]

    def stages(r):
        return [t.stage for t in r.timings]
    for name, value in (("num_samples", 64), ("num_returned", 3), ("seed", 5), ("max_frame_age_s", 0.3),
                        ("collision_margin_m", 0.02), ("pregrasp_offset_m", 0.05)):
        set_(name, value)
    r, _ = plan(graph, "hold the keyboard with both hands")
    assert r.status == Status.SUCCESS, r.message
    # the generators are asked to cut to num_returned within their arm's reach for the
    # planner's pre-grasp (the reach bound runs before the cut, where the survivors are)
    assert sorted(asked("generate")) == [("left_arm", 64, 3, 5, True, 0.05), ("right_arm", 64, 3, 5, True, 0.05)]
    assert asked("ground") == [(pytest.approx(0.3),)]
    assert asked("select") == [(pytest.approx(0.02), 3, 3)] and asked("ik") == [(pytest.approx(0.05),)]
    # max_ik_attempts: pairs tried where every IK fails
    WORLD.ik_shift = 1.2
    set_("max_ik_attempts", 2)
    r, _ = plan(graph, "hold the keyboard with both hands")
    assert r.status == Status.NO_IK and stages(r).count("ik") == 2, stages(r)
    set_("max_ik_attempts", 3)
    r, _ = plan(graph, "hold the keyboard with both hands")
    assert stages(r).count("ik") == 3, stages(r)
    # generate_retries: new seeds while nothing survives (seed + attempt)
    WORLD.offset, WORLD.gen_status, WORLD.log = np.array([0.7, 0.15, TABLE_Z]), Status.NO_GRASP, []
    WORLD.ik_shift = 0.0
    for retries in (0, 2):
        set_("generate_retries", retries)
        WORLD.log = []
        r, _ = plan(graph, "pick up the mug with your left hand")
        assert r.status == Status.NO_GRASP, r.message
        assert [e[3] for e in asked("generate")] == [5 + k for k in range(1 + retries)]
    # screen_single: the single-arm screen runs only when on
    WORLD.gen_status = Status.SUCCESS
    for on in (True, False):
        set_("screen_single", on)
        r, _ = plan(graph, "pick up the mug with your left hand")
        assert r.status == Status.SUCCESS and ("screen" in stages(r)) == on, stages(r)
    # freshness 0: any age is asked for
    set_("max_frame_age_s", 0.0)
    WORLD.log = []
    plan(graph, "pick up the mug with your left hand")
    assert asked("ground") == [(0.0,)]
    refused = graph.set_param("/grasp_planner", "max_queued", 3)
    assert not refused.successful and "read-only" in refused.reason
    for name, value in (("num_samples", 256), ("num_returned", 32), ("seed", 0), ("max_frame_age_s", 1.0),
                        ("collision_margin_m", 0.01), ("pregrasp_offset_m", 0.10), ("max_ik_attempts", 16),
                        ("generate_retries", 2), ("screen_single", True)):
        set_(name, value)


def test_missing_node_is_unavailable():
    g = InProcess(lambda ctx: InstructionParser(context=ctx), fake_grounding,
                  lambda ctx: GraspPlanner(context=ctx, parameter_overrides=[
                      rclpy.parameter.Parameter("service_wait_s", value=0.5)]))
    try:
        r = g.call(PlanGrasp, "plan_grasp", PlanGrasp.Request(instruction="hold the keyboard with both hands",
                                                              timeout_s=5.0), timeout=15)
        assert r.status == Status.UNAVAILABLE and "generate" in r.message
        # service_wait_s is how long a call waits for the absent peer to appear
        assert g.set_param("/grasp_planner", "service_wait_s", 1.5).successful
        t = time.monotonic()
        r = g.call(PlanGrasp, "plan_grasp", PlanGrasp.Request(instruction="hold the keyboard with both hands",
                                                              timeout_s=5.0), timeout=15)
        assert r.status == Status.UNAVAILABLE and time.monotonic() - t >= 1.5, r.message
    finally:
        g.close()


# ------------------------------------------------------------------ the plan_grasp action


@pytest.fixture(scope="module")
def executive(graph):
    """The docs' task executive on the test's client node, and every MarkerArray it sees."""
    graph.markers = []
    graph.client.create_subscription(MarkerArray, "grasp_markers", graph.markers.append, LATCHED_QOS)
    return doc_client()["TaskExecutive"](graph.client)


def test_goal_feedback_result(graph, executive):
    seen = []
    accepted, r = executive.plan("hold the keyboard with both hands", 20.0, on_feedback=seen.append)
    assert accepted and r.status == Status.SUCCESS, r.message
    stages = [f.stage for f in seen]
    for s in ("parse", "ground", "select", "ik"):
        assert s in stages, stages
    assert {"generate_left", "generate_right"} & set(stages), stages
    assert stages.index("parse") < stages.index("ground") < stages.index("ik")
    assert all(f.elapsed_s >= f.stage_elapsed_s >= 0 for f in seen)
    assert len(r.grasps) == 2 and len(r.grasp_joints) == 2 and len(r.pregrasp_joints) == 2
    check_fk(r)                            # trajectories included
    assert [t.stage for t in r.timings][:2] == ["parse", "ground"]
    # the same planner behind the service gives a result of the same shape
    s = graph.call(PlanGrasp, "plan_grasp", PlanGrasp.Request(instruction="hold the keyboard with both hands",
                                                                    timeout_s=20.0), timeout=30)
    assert s.status == Status.SUCCESS and len(s.grasps) == 2


def test_cancel_mid_generation_ends_canceled_within_half_a_second(graph, executive):
    WORLD.delay_s = 5.0
    t_cancel = {}

    def cancel_when(fb):
        if fb.stage.startswith("generate") and not t_cancel:
            t_cancel["t"] = time.monotonic()
            return True
        return False
    accepted, r = executive.plan("hold the keyboard with both hands", 20.0, cancel_when=cancel_when)
    t_end = time.monotonic()
    assert accepted and t_cancel, "no generate feedback seen"
    assert r.status == Status.CANCELED, r.message
    assert t_end - t_cancel["t"] < 0.5, f"result {t_end - t_cancel['t']:.2f} s after the cancel"


def test_markers_cleared_before_each_plan_and_on_failure(graph, executive):
    ok, r = executive.plan("pick up the mug by its handle", 20.0)
    assert ok and r.status == Status.SUCCESS, r.message
    wait_for(lambda: graph.markers and len(graph.markers[-1].markers) > 1, 5, what="markers of the plan")
    n = len(graph.markers)
    WORLD.delay_s = 1.0
    ok, r = executive.plan("pick up the hammer by its handle", 10.0)
    assert r.status == Status.UNKNOWN_OBJECT
    wait_for(lambda: len(graph.markers) >= n + 2, 5, what="two marker arrays")
    # the first array after the good plan is published as the new plan starts: DELETEALL only
    for arr in graph.markers[n:]:
        assert [m.action for m in arr.markers] == [Marker.DELETEALL]


def test_bounded_queue_rejects_the_goal_beyond_it(graph, executive):
    WORLD.delay_s = 1.5
    cli = ActionClient(graph.client, PlanGraspAction, "plan_grasp")
    assert cli.wait_for_server(timeout_sec=10)
    ns = doc_client()
    handles = []
    goal = PlanGraspAction.Goal(instruction="hold the keyboard with both hands", timeout_s=30.0)
    for _ in range(MAX_GOALS):
        handles.append(ns["wait"](cli.send_goal_async(goal), 10))
    assert all(h.accepted for h in handles)
    extra = ns["wait"](cli.send_goal_async(goal), 10)
    assert not extra.accepted, f"goal {MAX_GOALS + 1} was accepted"
    # the waiting goals: cancel the last, let the second's deadline pass while it waits
    first = ns["wait"](handles[0].get_result_async(), 40)
    assert first.status == GoalStatus.STATUS_SUCCEEDED and first.result.status == Status.SUCCESS
    for h in handles[1:]:
        ns["wait"](h.cancel_goal_async(), 10)
    rest = [ns["wait"](h.get_result_async(), 10) for h in handles[1:]]
    assert all(x.status == GoalStatus.STATUS_CANCELED and x.result.status == Status.CANCELED for x in rest)
    cli.destroy()


def test_executive_retries_a_rejected_goal_and_refuses_a_nul(graph, executive):
    """The docs' client sends a rejected goal again after a back-off: with the goals full, its
    first try is rejected and a later one plans."""
    WORLD.delay_s = 0.5
    cli = ActionClient(graph.client, PlanGraspAction, "plan_grasp")
    assert cli.wait_for_server(timeout_sec=10)
    ns = doc_client()
    goal = PlanGraspAction.Goal(instruction="hold the keyboard with both hands", timeout_s=30.0)
    handles = [ns["wait"](cli.send_goal_async(goal), 10) for _ in range(MAX_GOALS)]
    assert all(h.accepted for h in handles)
    assert not ns["wait"](cli.send_goal_async(goal), 10).accepted           # full now
    ok, r = executive.plan("hold the keyboard with both hands", 30.0, retries=6, backoff_s=0.3)
    assert ok and r.status == Status.SUCCESS, r
    for h in handles:
        assert ns["wait"](h.get_result_async(), 30).result.status == Status.SUCCESS
    with pytest.raises(ValueError, match="NUL"):
        executive.plan("pick up the mug\x00 by its rim")
    cli.destroy()


def test_deadline_counts_from_arrival(graph, executive):
    """A goal sent behind a long one times out while it waits: its clock started at arrival."""
    WORLD.delay_s = 2.0
    out = {}

    def first():
        out["a"] = executive.plan("hold the keyboard with both hands", 20.0)
    t = threading.Thread(target=first)
    t.start()
    time.sleep(0.3)  # let the first goal arrive first (ordering, not a timing assertion)
    seen = []
    ok, r = executive.plan("hold the keyboard with both hands", 1.0, on_feedback=seen.append)
    t.join(30)
    assert ok and r.status == Status.TIMEOUT, r.message
    assert "queued" in [f.stage for f in seen]
    assert out["a"][1].status == Status.SUCCESS


def test_bad_goal_is_invalid(graph, executive):
    ok, r = executive.plan("", 5.0)
    assert ok and r.status == Status.INVALID_REQUEST
    cli = ActionClient(graph.client, PlanGraspAction, "plan_grasp")
    ns = doc_client()
    h = ns["wait"](cli.send_goal_async(PlanGraspAction.Goal(instruction="pick up the mug", timeout_s=-1.0)), 10)
    res = ns["wait"](h.get_result_async(), 10)
    assert res.status == GoalStatus.STATUS_ABORTED and res.result.status == Status.INVALID_REQUEST
    cli.destroy()
