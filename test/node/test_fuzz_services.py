"""Every service fuzzed with malformed requests: no node crashes, every answer has a status."""
from __future__ import annotations

import numpy as np
import pytest
from geometry_msgs.msg import PoseStamped
from grasp_msgs.msg import Grasp
from grasp_msgs.srv import ParseInstruction, SelectGraspPair, SolveIK
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from rosharness import InProcess
from sensor_msgs.msg import PointCloud2, PointField

from grasp_nodes.nodes.arm_ik import ArmIK
from grasp_nodes.nodes.instruction_parser import InstructionParser
from grasp_nodes.nodes.pair_selector import PairSelector
from grasp_nodes.status import Status

STATUSES = {int(s) for s in Status}
FUZZ = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                        HealthCheck.too_slow])
floats = st.one_of(st.floats(allow_nan=True, allow_infinity=True, width=64),
                   st.floats(-2.0, 2.0), st.sampled_from([0.0, 1e300, -1e300]))
frames = st.sampled_from(["base", "", "camera", "base\x00", "x" * 300])


@pytest.fixture(scope="module")
def graph():
    g = InProcess(lambda ctx: InstructionParser(context=ctx), lambda ctx: PairSelector(context=ctx),
                  lambda ctx: ArmIK(context=ctx))
    yield g
    g.close()


@st.composite
def pose_stamped(draw):
    p = PoseStamped()
    p.header.frame_id = draw(frames)
    p.pose.position.x, p.pose.position.y, p.pose.position.z = (draw(floats) for _ in range(3))
    q = [draw(floats) for _ in range(4)]
    p.pose.orientation.x, p.pose.orientation.y, p.pose.orientation.z, p.pose.orientation.w = q
    return p


@st.composite
def grasp(draw):
    return Grasp(pose=draw(pose_stamped()), width=draw(floats), arm=draw(st.integers(0, 255)),
                 global_energy=draw(floats), part_energy=draw(floats), score=draw(floats))


@st.composite
def cloud(draw):
    n = draw(st.integers(0, 40))
    msg = PointCloud2(height=draw(st.integers(0, 3)), width=n)
    msg.header.frame_id = draw(frames)
    kinds = draw(st.sampled_from(["xyz", "xy", "bad_type", "ok"]))
    names = "xy" if kinds == "xy" else "xyz"
    dtype = PointField.UINT8 if kinds == "bad_type" else PointField.FLOAT32
    msg.fields = [PointField(name=c, offset=4 * i, datatype=dtype, count=1) for i, c in enumerate(names)]
    msg.point_step = draw(st.sampled_from([0, 4, 12, 16]))
    msg.row_step = draw(st.sampled_from([0, msg.point_step * n, 7]))
    data = draw(st.sampled_from(["right", "short", "random"]))
    size = msg.row_step * max(msg.height, 1) if data == "right" else draw(st.integers(0, 300))
    vals = np.frombuffer(np.random.default_rng(size).normal(size=(size // 4 + 1)).astype(np.float32).tobytes(),
                         np.uint8)[:size]
    msg.data = vals.tobytes()
    return msg


def check(r):
    assert r.status in STATUSES
    if r.status != Status.SUCCESS:
        assert r.message


@FUZZ
@given(text=st.one_of(st.text(max_size=300), st.text(alphabet=st.characters(max_codepoint=0x1f), max_size=50),
                      st.just("x" * 5000)))
def test_parse_instruction_fuzz(graph, text):
    check(graph.call(ParseInstruction, "parse_instruction", ParseInstruction.Request(text=text)))


@FUZZ
@given(left=st.lists(grasp(), max_size=3), right=st.lists(grasp(), max_size=3), c=cloud(),
       margin=floats, ge=floats)
def test_select_grasp_pair_fuzz(graph, left, right, c, margin, ge):
    req = SelectGraspPair.Request(left_candidates=left, right_candidates=right, object_cloud=c,
                                  collision_margin_m=margin, max_global_energy=ge)
    check(graph.call(SelectGraspPair, "select_grasp_pair", req))


@FUZZ
@given(targets=st.lists(pose_stamped(), max_size=3), arms=st.lists(st.integers(0, 255), max_size=3),
       offset=floats, names=st.lists(st.sampled_from(["left_s0", "nope", ""]), max_size=3),
       pos=st.lists(floats, max_size=3))
def test_solve_ik_fuzz(graph, targets, arms, offset, names, pos):
    req = SolveIK.Request(targets=targets, arms=arms, pregrasp_offset_m=offset)
    req.seed.name, req.seed.position = names, pos
    check(graph.call(SolveIK, "solve_ik", req))


def test_nodes_still_answer_after_fuzzing(graph):
    r = graph.call(ParseInstruction, "parse_instruction", ParseInstruction.Request(text="pick up the mug"))
    assert r.status == Status.SUCCESS
