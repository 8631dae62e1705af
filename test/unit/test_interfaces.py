"""grasp_msgs: importable without sourcing, status constants equal grasp_nodes.status."""
from __future__ import annotations

import importlib

import pytest

from grasp_nodes.status import Status

SERVICES = ["ParseInstruction", "GroundParts", "GenerateGrasps", "SelectGraspPair", "SolveIK", "PlanGrasp"]


@pytest.mark.parametrize("name", SERVICES)
def test_status_constants_match(name):
    srv = getattr(importlib.import_module("grasp_msgs.srv"), name)
    for s in Status:
        assert getattr(srv.Response, s.name) == int(s), f"{name}.{s.name}"
    r = srv.Response()
    assert hasattr(r, "status") and hasattr(r, "message")


def test_defaults_and_constants():
    from grasp_msgs.msg import Grasp, ParsedInstruction, RegionSpec
    from grasp_msgs.srv import GenerateGrasps, PlanGrasp
    assert GenerateGrasps.Request().num_samples == 128
    assert PlanGrasp.Request().timeout_s == 10.0
    assert RegionSpec().part_instance == -1
    assert (Grasp.LEFT, Grasp.RIGHT) == (0, 1)
    assert (ParsedInstruction.MODE_SINGLE, ParsedInstruction.MODE_DUAL) == (0, 1)


def test_arm_names_match_grasp_constants():
    from grasp_msgs.msg import Grasp

    from grasp_nodes.nodes.common import ARM_NAMES
    assert ARM_NAMES == {Grasp.LEFT: "left", Grasp.RIGHT: "right"}
