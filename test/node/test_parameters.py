"""Run-time parameters, through the parameter service `ros2 param set` uses: for every node a
read-only parameter is refused, a dynamic one is accepted and changes what the node does next,
and an invalid value is refused with a reason. Also: every key config/cell.yaml gives a node is
a parameter that node declares, with the file's value as its default (no dead keys, one source).
"""
from __future__ import annotations

import socket
from pathlib import Path

import numpy as np
import pytest
import rclpy
from grasp_msgs.msg import Arm
from grasp_msgs.srv import GenerateGrasps, ParseInstruction
from grounding_rig import CAM_FRAME, CELL, Rig
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.parameter import Parameter
from rosharness import InProcess, ros_domain_ids, wait_for

from grasp_nodes import conversions as cv
from grasp_nodes.cellconfig import load_cell_config, node_parameters, shared_parameters
from grasp_nodes.nodes.bag_player import BagPlayer
from grasp_nodes.nodes.common import NodeParameters
from grasp_nodes.nodes.grasp_generator import GraspGenerator
from grasp_nodes.nodes.instruction_parser import InstructionParser
from grasp_nodes.nodes.scene_recorder import SceneRecorder
from grasp_nodes.status import Status

from scene_fixtures import mug_scene  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
TABLE_Z = load_cell_config().table.height_m


def set_param(g: InProcess, node: str, name: str, value):
    return g.set_param(node, name, value)


def refused(r, *words):
    assert not r.successful, "the set was accepted"
    for w in words:
        assert w in r.reason, r.reason
    return True


def assert_yaml_keys_declared(node, name: str | None = None):
    """Every key of the node's block in cell.yaml is declared, with the file's value (no
    overrides in these tests); every shared key it declares has the /** value."""
    own = node_parameters(name or node.get_name())
    assert own, f"config/cell.yaml has no block for {node.get_name()}"
    for k, v in own.items():
        assert node.has_parameter(k), f"cell.yaml names {k} for {node.get_name()}, which it does not declare"
    for k, v in shared_parameters().items():
        if node.has_parameter(k) and k not in own:
            got = node.get_parameter(k).value
            assert list(got) == list(v) if isinstance(v, list) else got == v, (k, got, v)


# ------------------------------------------------------------------------ the helper itself
class Toy(rclpy.node.Node):
    def __init__(self, **kw):
        super().__init__("toy", **kw)
        self.applied = []
        p = NodeParameters(self, defaults={"fixed": 1, "gain": 0.5})
        self.fixed = p.read_only("fixed", "read once")
        self.gain = p.dynamic("gain", "must be a multiple of 0.25", apply=self.applied.append,
                              validate=self._check)

    @staticmethod
    def _check(v):
        if v % 0.25:
            raise ValueError(f"not a multiple of 0.25: {v}")


def test_helper_validates_then_applies():
    g = InProcess(lambda ctx: Toy(context=ctx))
    try:
        node = g.nodes[0]
        assert refused(set_param(g, "/toy", "fixed", 2), "read-only")
        assert node.get_parameter("fixed").value == 1
        assert refused(set_param(g, "/toy", "gain", 0.3), "gain", "multiple of 0.25")
        assert refused(set_param(g, "/toy", "gain", "high"), "type")
        assert node.applied == [] and node.get_parameter("gain").value == 0.5
        assert set_param(g, "/toy", "gain", 0.75).successful
        assert node.applied == [0.75] and node.get_parameter("gain").value == 0.75
        with pytest.raises(Exception, match="no default"):
            NodeParameters(node, defaults={}).read_only("missing", "not in the file")
        assert node.describe_parameter("fixed").read_only
        assert isinstance(node.describe_parameter("gain"), ParameterDescriptor)
    finally:
        g.close()


# ------------------------------------------------------------------------ instruction_parser
@pytest.fixture
def silent_server():
    """A TCP port that accepts connections and never answers: every VLM request times out."""
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    s.listen(16)
    yield f"http://127.0.0.1:{s.getsockname()[1]}/v1"
    s.close()


@pytest.fixture
def failing_server():
    """An endpoint that answers every POST with HTTP 503 at once (retried) and counts them."""
    from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
    import threading
    posts = []

    class Handler(BaseHTTPRequestHandler):
        def log_message(self, *a):
            pass

        def do_POST(self):
            self.rfile.read(int(self.headers.get("Content-Length", 0)))
            posts.append(1)
            self.send_response(503)
            self.send_header("Content-Length", "0")
            self.end_headers()
    httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    httpd.daemon_threads = True
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}/v1", posts
    httpd.shutdown()


def test_instruction_parser_retries(failing_server):
    url, posts = failing_server
    over = [Parameter("backend", value="vlm"), Parameter("vlm.endpoint", value=url),
            Parameter("vlm.api_key_env", value=""), Parameter("vlm.retries", value=0)]
    g = InProcess(lambda ctx: InstructionParser(context=ctx, parameter_overrides=over))
    try:
        def attempts():
            before = len(posts)
            r = g.call(ParseInstruction, "parse_instruction", ParseInstruction.Request(text="pick up the mug"))
            assert r.status == Status.SUCCESS and "HTTP 503" in r.message, r.message    # fell back
            return len(posts) - before
        assert attempts() == 1
        assert set_param(g, "/instruction_parser", "vlm.retries", 2).successful
        assert attempts() == 3
        assert refused(set_param(g, "/instruction_parser", "vlm.proxy", "http://127.0.0.1:3128"), "read-only")
        assert refused(set_param(g, "/instruction_parser", "vlm.allow_insecure_http", True), "read-only")
    finally:
        g.close()


def test_instruction_parser(silent_server):
    over = [Parameter("backend", value="vlm"), Parameter("vlm.endpoint", value=silent_server),
            Parameter("vlm.api_key_env", value=""), Parameter("vlm.timeout_s", value=0.2),
            Parameter("vlm.retries", value=0)]
    g = InProcess(lambda ctx: InstructionParser(context=ctx, parameter_overrides=over))
    try:
        def parse():
            r = g.call(ParseInstruction, "parse_instruction", ParseInstruction.Request(text="pick up the mug"))
            assert r.status == Status.SUCCESS, r.message      # the embedded fallback
            return r.message
        assert "timeout after 0.2 s" in parse()
        assert refused(set_param(g, "/instruction_parser", "backend", "embedded"), "read-only")
        assert refused(set_param(g, "/instruction_parser", "vlm.timeout_s", 0.0))
        assert refused(set_param(g, "/instruction_parser", "vlm.retries", -1))
        assert set_param(g, "/instruction_parser", "vlm.timeout_s", 0.4).successful
        assert "timeout after 0.4 s" in parse()
        assert g.nodes[0].cfg.timeout_s == 0.4
    finally:
        g.close()
    g = InProcess(lambda ctx: InstructionParser(context=ctx))
    try:
        assert_yaml_keys_declared(g.nodes[0])
    finally:
        g.close()


# ------------------------------------------------------------------------ part_grounding
def test_part_grounding():
    rig = Rig(next(ros_domain_ids))
    try:
        node = rig.node
        assert_yaml_keys_declared(node)
        assert refused(set_param(rig.g, "/part_grounding", "queue_size", 7), "read-only")
        assert refused(set_param(rig.g, "/part_grounding", "table.height_m", 0.0), "read-only")
        assert refused(set_param(rig.g, "/part_grounding", "max_frame_age_s", -1.0))
        _, f = mug_scene()
        rig.publish(f.color, f.depth)
        assert rig.call("giraffe").status == Status.UNKNOWN_OBJECT       # the frame is fresh enough
        assert set_param(rig.g, "/part_grounding", "max_frame_age_s", 1e-6).successful
        r = rig.call("giraffe")
        assert r.status == Status.NO_DATA and "old" in r.message, r.message
        assert set_param(rig.g, "/part_grounding", "max_frame_age_s", 0.0).successful
        assert rig.call("giraffe").status == Status.UNKNOWN_OBJECT
        # sync_slop_s: a frame whose depth is stamped 30 ms after its colour pairs only once
        # the tolerance allows it
        c_ns = rig.g.client.get_clock().now().nanoseconds
        d_ns = c_ns + 30_000_000
        cam = CELL.camera
        msgs = [("color", cv.numpy_to_image(f.color, "rgb8", CAM_FRAME, c_ns)),
                ("depth", cv.numpy_to_image(f.depth.astype(np.float32), "32FC1", CAM_FRAME, d_ns)),
                ("info", cv.intrinsics_to_camera_info(cam, CAM_FRAME, c_ns))]

        def paired():
            for k, m in msgs:
                rig.pub[k].publish(m)
            got = node.sync.get()
            return got is not None and got[0] == c_ns
        with pytest.raises(TimeoutError):
            wait_for(paired, timeout=2.0, period=0.1, what="a pairing the 20 ms slop must refuse")
        assert set_param(rig.g, "/part_grounding", "sync_slop_s", 0.05).successful
        assert node.sync.slop_ns == 50_000_000
        wait_for(paired, timeout=15.0, period=0.1, what="the pairing a 50 ms slop allows")
    finally:
        rig.g.close()


# ------------------------------------------------------------------------ grasp_generator
def test_grasp_generator():
    g = InProcess(lambda ctx: GraspGenerator(context=ctx, namespace="left_arm"))
    fqn = "/left_arm/grasp_generator"
    try:
        node = g.nodes[0]
        assert_yaml_keys_declared(node, "grasp_generator")
        assert refused(set_param(g, fqn, "checkpoint", "other.pt"), "read-only")
        assert refused(set_param(g, fqn, "device", "cuda"), "read-only")
        assert refused(set_param(g, fqn, "max_samples", 0))
        cloud = cv.numpy_to_cloud(np.random.default_rng(0).normal(size=(500, 3)) * 0.03 + [0.7, 0, -0.1],
                                  "base", 1)

        def gen(n):
            return g.call(GenerateGrasps, "left_arm/generate_grasps", GenerateGrasps.Request(
                object_cloud=cloud, num_samples=n, num_returned=4, seed=1, arm=Arm.LEFT), timeout=120.0)
        assert set_param(g, fqn, "max_samples", 32).successful
        r = gen(64)
        assert r.status == Status.INVALID_REQUEST and "1..32" in r.message, r.message
        assert gen(32).status in (Status.SUCCESS, Status.NO_GRASP)
        def survivors():          # every survivor (num_returned 0) of one seeded sampling
            r = g.call(GenerateGrasps, "left_arm/generate_grasps", GenerateGrasps.Request(
                object_cloud=cloud, num_samples=32, num_returned=0, seed=1, arm=Arm.LEFT), timeout=120.0)
            assert r.status == Status.SUCCESS, r.message
            return len(r.grasps)
        with_filter = survivors()
        assert set_param(g, fqn, "collision_filter", False).successful
        assert node.sampler_cfg.cloud_collision_filter is False and node.cfg.collision_filter is False
        # the same samples, and the open-gripper collisions with the cloud now kept
        assert survivors() > with_filter
        assert refused(set_param(g, fqn, "base_frame", "world"), "read-only")
    finally:
        g.close()


# ------------------------------------------------------------------------ bag_player
def test_bag_player():
    bag = ROOT / "bags" / "mug_handle"
    over = [Parameter("bag_path", value=str(bag)), Parameter("rate", value=0.01),
            Parameter("exit_when_done", value=False)]
    g = InProcess(lambda ctx: BagPlayer(context=ctx, parameter_overrides=over))
    node = g.nodes[0]
    try:
        assert_yaml_keys_declared(node)
        total = node.reader.message_count
        assert total > 3
        wait_for(lambda: node.played >= 1, timeout=10.0, what="the first message")
        # at rate 0.01 the bag's 0.2 s take 20 s; after the set the rest plays at once
        assert node.played < total
        assert refused(set_param(g, "/bag_player", "bag_path", "/elsewhere"), "read-only")
        assert refused(set_param(g, "/bag_player", "rate", 0.0))
        assert set_param(g, "/bag_player", "rate", 100.0).successful
        wait_for(lambda: node.played == total, timeout=5.0, what="the rest of the bag at the new rate")
        # exit_when_done was false: the bag ended and the node stays up
        wait_for(lambda: not node._thread.is_alive(), timeout=5.0, what="playback to end")
        assert g.ctx.ok()
    finally:
        node.close()
        g.close()


def test_bag_player_loop_and_exit_when_done():
    bag = ROOT / "bags" / "mug_handle"
    over = [Parameter("bag_path", value=str(bag)), Parameter("rate", value=0.01)]     # exit_when_done: true
    g = InProcess(lambda ctx: BagPlayer(context=ctx, parameter_overrides=over))
    node = g.nodes[0]
    try:
        total = node.reader.message_count
        wait_for(lambda: node.played >= 1, timeout=10.0, what="the first message")
        # loop on while playing: the bag plays past its end, once more at least
        assert set_param(g, "/bag_player", "loop", True).successful
        assert set_param(g, "/bag_player", "rate", 100.0).successful
        wait_for(lambda: node.played > total + 1, timeout=10.0, what="a second pass")
        # loop off and exit_when_done still true: it ends at the end of this pass and shuts down
        assert set_param(g, "/bag_player", "loop", False).successful
        at_off = node.played               # the pass it was in when loop went off ends, no more
        wait_for(lambda: not g.ctx.ok(), timeout=10.0, what="the player to shut down at the end")
        assert node.played <= at_off + total
    finally:
        node.close()
        g.close()


# ------------------------------------------------------------------------ scene_recorder
def test_scene_recorder(tmp_path):
    over = [Parameter("output_path", value=str(tmp_path / "bag")), Parameter("topics", value=["/chatter"])]
    g = InProcess(lambda ctx: SceneRecorder(context=ctx, parameter_overrides=over))
    node = g.nodes[0]
    try:
        assert_yaml_keys_declared(node)
        assert refused(set_param(g, "/scene_recorder", "output_path", str(tmp_path / "x")), "read-only")
        assert refused(set_param(g, "/scene_recorder", "reliability", "reliable"), "read-only")
        assert refused(set_param(g, "/scene_recorder", "max_duration_s", -1.0))
        assert g.ctx.ok()
        assert set_param(g, "/scene_recorder", "max_duration_s", 0.01).successful
        wait_for(lambda: not g.ctx.ok(), timeout=5.0, what="the recorder to stop at max_duration_s")
    finally:
        node.close()
        g.close()
    assert (tmp_path / "bag" / "metadata.yaml").exists()


# ------------------------------------------------------------------------ arm_ik
def test_arm_ik():
    from grasp_msgs.srv import SolveIK

    from grasp_nodes.nodes.arm_ik import ArmIK
    g = InProcess(lambda ctx: ArmIK(context=ctx))
    try:
        node = g.nodes[0]
        assert_yaml_keys_declared(node)
        assert refused(set_param(g, "/arm_ik", "gripper", "other"), "read-only")
        assert refused(set_param(g, "/arm_ik", "table.height_m", 0.0), "read-only")
        assert refused(set_param(g, "/arm_ik", "ik.damping", -1.0))
        T = np.eye(4)
        T[:3, :3] = np.diag([1.0, -1.0, -1.0])
        T[:3, 3] = (0.7, 0.15, -0.1)
        req = SolveIK.Request(targets=[cv.matrix_to_pose_stamped(T, "base", 1)], arms=[Arm.LEFT])
        assert g.call(SolveIK, "solve_ik", req).status == Status.SUCCESS
        # one iteration per seed cannot converge: the next request sees the new setting
        assert set_param(g, "/arm_ik", "ik.max_iters", 1).successful
        assert node.cfg.ik.max_iters == 1
        r = g.call(SolveIK, "solve_ik", req)
        assert r.status == Status.NO_IK and r.results[0].failure == "unreachable", r.message

        def solve(target=req):
            r = g.call(SolveIK, "solve_ik", target)
            return Status(r.status).name, (r.results[0].failure if r.results else "")
        # three iterations converge only to loose tolerances: both must be loosened
        assert set_param(g, "/arm_ik", "ik.max_iters", 3).successful
        assert solve() == ("NO_IK", "unreachable")
        assert set_param(g, "/arm_ik", "ik.rot_tol_rad", 0.5).successful
        assert solve() == ("NO_IK", "unreachable")
        assert set_param(g, "/arm_ik", "ik.pos_tol_m", 0.05).successful
        assert solve() == ("SUCCESS", "")
        assert set_param(g, "/arm_ik", "ik.rot_tol_rad", 0.01).successful
        assert solve() == ("NO_IK", "unreachable")
        assert set_param(g, "/arm_ik", "ik.rot_tol_rad", 0.5).successful
        assert set_param(g, "/arm_ik", "ik.pos_tol_m", 0.001).successful
        assert solve() == ("NO_IK", "unreachable")
        # five iterations: the eight seeds converge, two do not
        for k, v in (("ik.pos_tol_m", 0.001), ("ik.rot_tol_rad", 0.01), ("ik.max_iters", 5)):
            assert set_param(g, "/arm_ik", k, v).successful
        assert solve() == ("SUCCESS", "")
        assert set_param(g, "/arm_ik", "ik.num_seeds", 2).successful
        assert solve() == ("NO_IK", "unreachable")
        assert set_param(g, "/arm_ik", "ik.num_seeds", 8).successful
        # heavy damping slows every step: 150 iterations no longer reach the target
        assert set_param(g, "/arm_ik", "ik.max_iters", 150).successful
        assert solve() == ("SUCCESS", "")
        assert set_param(g, "/arm_ik", "ik.damping", 10.0).successful
        assert solve() == ("NO_IK", "unreachable")
        assert set_param(g, "/arm_ik", "ik.damping", 0.001).successful
        # a grasp at the table top: a collision, unless collisions are not checked
        T[2, 3] = TABLE_Z
        low = SolveIK.Request(targets=[cv.matrix_to_pose_stamped(T, "base", 1)], arms=[Arm.LEFT])
        assert solve(low) == ("NO_IK", "collision")
        assert set_param(g, "/arm_ik", "ik.check_collisions", False).successful
        assert solve(low) == ("SUCCESS", "")
    finally:
        g.close()


# ------------------------------------------------------------------------ pair_selector
def test_pair_selector():
    from grasp_nodes.nodes.pair_selector import PairSelector
    g = InProcess(lambda ctx: PairSelector(context=ctx))
    try:
        node = g.nodes[0]
        assert_yaml_keys_declared(node)
        assert refused(set_param(g, "/pair_selector", "gripper", "other"), "read-only")
        assert refused(set_param(g, "/pair_selector", "max_pairs", 0))
        assert set_param(g, "/pair_selector", "friction", 0.5).successful
        assert node.cfg.pair.friction == 0.5
        assert not node.has_parameter("collision_margin_m")      # the request's margin is the one used
        from grasp_msgs.srv import SelectGraspPair

        from geometry_fixtures import box_cloud, top_grasp

        def side(ys, arm):
            poses = np.array([top_grasp(y) for y in ys])
            n = len(ys)
            return cv.arrays_to_grasps(poses, np.full(n, 0.045), np.full(n, 0.5), np.full(n, 0.5), np.ones(n), arm,
                                       "base", 3)
        req = SelectGraspPair.Request(left_candidates=side([0.13, 0.10], Arm.LEFT),
                                      right_candidates=side([-0.13, -0.10], Arm.RIGHT),
                                      object_cloud=cv.numpy_to_cloud(box_cloud(), "base", 3), collision_margin_m=0.01,
                                      max_results=4)

        def select():
            return g.call(SelectGraspPair, "select_grasp_pair", req)
        r = select()
        assert r.status == Status.SUCCESS and len(r.left_indices) == 4, r.message      # all 2 x 2 valid
        assert set_param(g, "/pair_selector", "max_pairs", 1).successful                 # 1 x 1 examined
        assert len(select().left_indices) == 1
        assert set_param(g, "/pair_selector", "max_pairs", 4096).successful
        for name in ("max_global_energy", "max_part_energy"):       # the candidates' energies are 0.5
            assert set_param(g, "/pair_selector", name, 0.1).successful
            r = select()
            assert r.status == Status.NO_GRASP and "energy rejected 4" in r.message, (name, r.message)
            assert set_param(g, "/pair_selector", name, 1e9).successful
            assert select().status == Status.SUCCESS
        assert select().rejected_force_closure == 0
        assert set_param(g, "/pair_selector", "friction", 0.01).successful     # slippery pads
        assert select().rejected_force_closure > 0
    finally:
        g.close()


# ------------------------------------------------------------------------ grasp_planner
def test_grasp_planner():
    from grasp_nodes.nodes.grasp_planner import GraspPlanner
    g = InProcess(lambda ctx: GraspPlanner(context=ctx))
    try:
        node = g.nodes[0]
        assert_yaml_keys_declared(node)
        assert refused(set_param(g, "/grasp_planner", "table.height_m", 0.0), "read-only")
        assert refused(set_param(g, "/grasp_planner", "base_frame", "world"), "read-only")
        assert refused(set_param(g, "/grasp_planner", "num_samples", 0))
        before = node.planner
        assert set_param(g, "/grasp_planner", "num_samples", 64).successful
        assert set_param(g, "/grasp_planner", "seed", 5).successful
        # the next plan runs a Planner with the new policy
        assert node.planner is not before and node.planner.cfg.num_samples == 64 and node.planner.cfg.seed == 5
        assert node.planner.stages is before.stages
    finally:
        g.close()
