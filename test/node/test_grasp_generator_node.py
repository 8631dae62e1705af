"""grasp_generator in-process with the committed weights: ranked part grasps, bad-input statuses."""
from __future__ import annotations

import numpy as np
import pytest
import rclpy
import trimesh
from grasp_msgs.msg import Arm
from grasp_msgs.srv import GenerateGrasps
from rosharness import InProcess
from sensor_msgs.msg import PointCloud2

from grasp_nodes import conversions as cv
from grasp_nodes.cellconfig import load_cell_config
from grasp_nodes.nodes.common import ConfigError
from grasp_nodes.nodes.grasp_generator import GraspGenerator
from grasp_nodes.objects import make_object
from grasp_nodes.status import Status

OFFSET = np.array([0.65, 0.1, load_cell_config().table.height_m])   # the mug stands on the table


@pytest.fixture(scope="module")
def graph():
    g = InProcess(lambda ctx: GraspGenerator(context=ctx, namespace="left_arm"))
    yield g
    g.close()


@pytest.fixture(scope="module")
def mug_clouds():
    obj = make_object("mug", 7)
    mesh = trimesh.Trimesh(obj.vertices, obj.faces, process=False)
    pts, face = trimesh.sample.sample_surface(mesh, 3000, seed=0)
    handle = obj.face_part[face] == obj.part_names.index("handle")
    return pts + OFFSET, pts[handle] + OFFSET


def request(obj, part, n=64, seed=3, arm=Arm.LEFT):
    return GenerateGrasps.Request(object_cloud=cv.numpy_to_cloud(obj, "base", 9),
                                  region_cloud=cv.numpy_to_cloud(part, "base", 9) if part is not None
                                  else PointCloud2(), num_samples=n, num_returned=16, seed=seed, arm=arm)


def test_part_guided_candidates(graph, mug_clouds):
    obj, part = mug_clouds
    r = graph.call(GenerateGrasps, "left_arm/generate_grasps", request(obj, part))
    assert r.status == Status.SUCCESS, r.message
    assert 0 < len(r.grasps) <= 16 and r.sampling_time_s > 0
    scores = [g.score for g in r.grasps]
    assert scores == sorted(scores, reverse=True)
    for g in r.grasps:
        assert g.pose.header.frame_id == "base" and g.arm == Arm.LEFT
        assert 0.004 <= g.width <= 0.0457
        T = cv.pose_to_matrix(g.pose.pose)
        # the grasp centre lies near the handle it was guided to
        assert np.min(np.linalg.norm(part - T[:3, 3], axis=1)) < 0.05


def test_seeded_requests_repeat(graph, mug_clouds):
    obj, part = mug_clouds
    a = graph.call(GenerateGrasps, "left_arm/generate_grasps", request(obj, part, seed=5))
    b = graph.call(GenerateGrasps, "left_arm/generate_grasps", request(obj, part, seed=5))
    assert [g.pose.pose.position.x for g in a.grasps] == [g.pose.pose.position.x for g in b.grasps]


def test_unconstrained_when_no_region(graph, mug_clouds):
    r = graph.call(GenerateGrasps, "left_arm/generate_grasps", request(mug_clouds[0], None))
    assert r.status == Status.SUCCESS and "unconstrained" in r.message


def test_bad_input(graph, mug_clouds):
    obj, part = mug_clouds
    call = lambda req: graph.call(GenerateGrasps, "left_arm/generate_grasps", req)  # noqa: E731
    assert call(request(obj[:10], None)).status == Status.NO_DATA
    assert call(request(obj, part + [2.0, 0, 0])).status == Status.NO_PART
    assert call(request(obj, part, n=0)).status == Status.INVALID_REQUEST
    assert call(request(obj, part, arm=9)).status == Status.INVALID_REQUEST
    nan = request(obj, part)
    raw = np.frombuffer(bytes(nan.object_cloud.data), np.float32).copy()
    raw[5] = np.nan
    nan.object_cloud.data = raw.tobytes()
    assert call(nan).status == Status.INVALID_REQUEST
    huge = np.random.default_rng(0).normal(size=(1_000_000, 3)) * 0.05 + OFFSET
    r = call(request(huge, None, n=16))
    assert r.status in (Status.SUCCESS, Status.NO_GRASP), r.message


def test_cut_within_the_arms_reach(graph, mug_clouds):
    """within_reach: the best num_returned of the survivors in the arm's reach bound, in the
    generator's order: the same as cutting every survivor of the same seed after the bound."""
    from grasp_nodes.kinematics.reach import default_reach_bound
    bound = default_reach_bound()
    obj, part = mug_clouds
    call = lambda req: graph.call(GenerateGrasps, "left_arm/generate_grasps", req)  # noqa: E731

    def poses(r):
        return np.array([cv.pose_to_matrix(g.pose.pose) for g in r.grasps])
    # the mug 0.65 m out (nearly every survivor in reach), 0.8 m (half: fewer than 16 come back),
    # 0.9 m (none: the best 16 of all)
    for shift, offset in ((0.0, 0.1), (0.15, 0.1), (0.25, 0.1)):
        o, p = obj + [shift, 0, 0], part + [shift, 0, 0]
        every = call(replace_req(request(o, p, n=128, seed=4), num_returned=0))
        cut = call(replace_req(request(o, p, n=128, seed=4), within_reach=True, pregrasp_offset_m=offset))
        assert every.status == cut.status == Status.SUCCESS, (every.message, cut.message)
        P = poses(every)
        inside = P[bound.within("left", P, offset)]
        expect = inside[:16] if len(inside) else P[:16]
        assert np.allclose(poses(cut), expect, atol=1e-6) and f"{len(inside)} within the left arm's reach" in cut.message
        assert ("none: the best of all returned" in cut.message) == (len(inside) == 0)
    bad = replace_req(request(obj, part), within_reach=True, pregrasp_offset_m=-0.1)
    assert call(bad).status == Status.INVALID_REQUEST


def replace_req(req, **fields):
    for k, v in fields.items():
        setattr(req, k, v)
    return req


def test_missing_checkpoint_fails_fast(tmp_path):
    with pytest.raises(ConfigError, match="not found"):
        InProcess(lambda ctx: GraspGenerator(context=ctx, parameter_overrides=[
            rclpy.parameter.Parameter("checkpoint", value=str(tmp_path / "none.pt"))]))
