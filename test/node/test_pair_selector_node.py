"""pair_selector in-process: a real box scene, the widest valid pair, statuses for bad input."""
from __future__ import annotations

import numpy as np
import pytest
from grasp_msgs.srv import SelectGraspPair
from rosharness import InProcess

from grasp_nodes import conversions as cv
from grasp_nodes.nodes.pair_selector import PairSelector
from grasp_nodes.status import Status

from geometry_fixtures import box_cloud, top_grasp


@pytest.fixture(scope="module")
def graph():
    g = InProcess(lambda ctx: PairSelector(context=ctx))
    yield g
    g.close()


def grasps(ys, arm, frame="base", energy=0.0):
    poses = np.array([top_grasp(y) for y in ys]).reshape(-1, 4, 4)
    n = len(ys)
    return cv.arrays_to_grasps(poses, np.full(n, 0.045), np.full(n, energy), np.full(n, energy), np.ones(n), arm,
                               frame, 3)


def request(left, right, cloud=None, frame="base"):
    cloud = box_cloud() if cloud is None else cloud
    return SelectGraspPair.Request(left_candidates=left, right_candidates=right,
                                   object_cloud=cv.numpy_to_cloud(cloud, frame, 3), collision_margin_m=0.01)


def test_selects_widest_pair(graph):
    r = graph.call(SelectGraspPair, "select_grasp_pair",
                   request(grasps([0.13, 0.02], 0), grasps([-0.13, -0.02], 1)))
    assert r.status == Status.SUCCESS, r.message
    assert r.left.pose.pose.position.y == pytest.approx(0.13) and r.right.pose.pose.position.y == pytest.approx(-0.13)
    assert r.spacing_m == pytest.approx(0.26, abs=0.01)


@pytest.mark.parametrize("make,status", [
    (lambda: request([], grasps([-0.1], 1)), Status.NO_GRASP),
    (lambda: request(grasps([0.02], 0), grasps([0.0], 1)), Status.NO_GRASP),
    (lambda: request(grasps([0.1], 0, frame="camera"), grasps([-0.1], 1)), Status.INVALID_REQUEST),
    (lambda: request(grasps([0.1], 0), grasps([-0.1], 1), cloud=np.zeros((0, 3))), Status.INVALID_REQUEST),
    (lambda: request(grasps([0.1], 0, energy=float("nan")), grasps([-0.1], 1)), Status.INVALID_REQUEST),
])
def test_bad_requests(graph, make, status):
    r = graph.call(SelectGraspPair, "select_grasp_pair", make())
    assert r.status == status, r.message
    assert r.message
