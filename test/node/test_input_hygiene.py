"""Requests the nodes must refuse with INVALID_REQUEST and a message (never INTERNAL, never a
silent reading): control characters in text fields, absurd deadlines, negative or NaN frame
ages, clouds in an unknown frame, a request for the other arm. And the one thing no server can
refuse, a NUL, which the sender's rosidl conversion cuts off before the request leaves."""
from __future__ import annotations

import math

import numpy as np
import pytest
import rclpy
from grasp_msgs.msg import Arm, RegionSpec
from grasp_msgs.srv import GenerateGrasps, GroundParts, ParseInstruction, PlanGrasp
from grounding_rig import Rig
from rosharness import ros_domain_ids

from grasp_nodes import conversions as cv
from grasp_nodes.nodes.grasp_generator import GraspGenerator
from grasp_nodes.nodes.grasp_planner import GraspPlanner
from grasp_nodes.nodes.instruction_parser import InstructionParser
from grasp_nodes.status import Status

from scene_fixtures import mug_scene  # noqa: E402


@pytest.fixture(scope="module")
def rig():
    r = Rig(next(ros_domain_ids),
            lambda ctx: GraspGenerator(context=ctx, namespace="left_arm"),
            lambda ctx: InstructionParser(context=ctx),
            lambda ctx: GraspPlanner(context=ctx, parameter_overrides=[
                rclpy.parameter.Parameter("service_wait_s", value=0.2)]))
    _, f = mug_scene()
    r.publish(f.color, f.depth)
    yield r
    r.g.close()


def invalid(r, *words):
    assert r.status == Status.INVALID_REQUEST, (Status(r.status).name, r.message)
    for w in words:
        assert w in r.message, r.message
    return True


@pytest.mark.parametrize("timeout", [1e10, math.inf, -math.inf, math.nan, -1.0, 0.0, 1e-9, 3600.5])
def test_plan_grasp_absurd_deadlines(rig, timeout):
    r = rig.g.call(PlanGrasp, "plan_grasp", PlanGrasp.Request(instruction="pick up the mug", timeout_s=timeout))
    assert invalid(r, "timeout_s")
    assert not r.timings                      # refused before anything ran or queued


@pytest.mark.parametrize("text", ["pick up the mug\x1b[31m", "pick up\x07 the mug", "mug\x7f", "a" * 4097])
def test_plan_grasp_bad_instructions(rig, text):
    r = rig.g.call(PlanGrasp, "plan_grasp", PlanGrasp.Request(instruction=text, timeout_s=5.0))
    assert invalid(r, "instruction") and not r.timings


@pytest.mark.parametrize("age", [-1.0, -1e-9, math.nan, math.inf, 1e9])
def test_ground_parts_bad_frame_age(rig, age):
    assert invalid(rig.call("mug", max_frame_age_s=age), "max_frame_age_s")


@pytest.mark.parametrize("field, value", [("object", "mu\x1bg"), ("colour", "red\n"), ("position", "left\t"),
                                          ("object", "m" * 201)])
def test_ground_parts_bad_names(rig, field, value):
    req = GroundParts.Request(**{"object": "mug", field: value})
    assert invalid(rig.g.call(GroundParts, "ground_parts", req), field)
    req = GroundParts.Request(object="mug", regions=[RegionSpec(part="han\x01dle")])
    assert invalid(rig.g.call(GroundParts, "ground_parts", req), "regions[0].part")


def generate(rig, frame="base", arm=Arm.LEFT):
    pts = np.random.default_rng(0).normal(size=(300, 3)) * 0.03 + [0.7, 0.1, -0.1]
    req = GenerateGrasps.Request(object_cloud=cv.numpy_to_cloud(pts, frame, 1), num_samples=16, num_returned=4,
                                 seed=1, arm=arm)
    return rig.g.call(GenerateGrasps, "left_arm/generate_grasps", req, timeout=120.0)


@pytest.mark.parametrize("frame", ["", "camera_color_optical_frame", "world"])
def test_generate_grasps_unknown_frame(rig, frame):
    assert invalid(generate(rig, frame=frame), "frame", "base")


def test_generate_grasps_for_the_other_arm(rig):
    assert invalid(generate(rig, arm=Arm.RIGHT), "left arm", "right arm")
    assert generate(rig).status in (Status.SUCCESS, Status.NO_GRASP)      # its own arm, its frame


def test_a_nul_never_reaches_the_server(rig):
    """rosidl's C conversion ends the string at the NUL in the sender: the server parses the
    text before it. Why the client helpers refuse a NUL before sending (docs/reliability.md)."""
    r = rig.g.call(ParseInstruction, "parse_instruction",
                   ParseInstruction.Request(text="pick up the mug\x00 with both hands by the rim"))
    assert r.status == Status.SUCCESS and r.result.mode == r.result.MODE_SINGLE, r.message
    from grasp_nodes.textcheck import text_error
    assert "control character" in text_error("pick up the mug\x00", "instruction", 100, whitespace=True)
