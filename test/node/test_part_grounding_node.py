"""part_grounding in-process: synthetic rendered frames on the sensor topics, real
GroundParts requests; statuses for the bad-input cases and SUCCESS on a mug handle."""
from __future__ import annotations

import numpy as np
import pytest
import rclpy
from grounding_rig import Rig
from rosharness import InProcess

from grasp_nodes import conversions as cv
from grasp_nodes.nodes.common import ConfigError
from grasp_nodes.nodes.part_grounding import PartGrounding
from grasp_nodes.status import Status

from scene_fixtures import mug_scene  # noqa: E402


@pytest.fixture(scope="module")
def scene_frame():
    return mug_scene()


@pytest.fixture(scope="module")
def rig():
    from rosharness import ros_domain_ids     # the same id source as the domain_id fixture
    r = Rig(next(ros_domain_ids))
    yield r
    r.g.close()


def test_no_frame_yet_is_no_data(rig):
    assert rig.node.sync.get() is None
    r = rig.call("mug", [("handle", "")])
    assert r.status == Status.NO_DATA and "no synchronised" in r.message


def test_mug_handle_success(rig, scene_frame):
    sc, f = scene_frame
    st = rig.publish(f.color, f.depth)
    r = rig.call("mug", [("handle", "")])
    assert r.status == Status.SUCCESS, r.message
    assert r.category == "mug" and 0 < r.confidence <= 1
    assert r.header.frame_id == "base" and cv.stamp_to_ns(r.header.stamp) == st
    assert len(r.region_clouds) == 1 and len(r.region_masks) == 1
    pts = cv.cloud_to_numpy(r.region_clouds[0])
    assert len(pts) > 20 and r.region_clouds[0].header.frame_id == "base"
    obj = cv.cloud_to_numpy(r.object_cloud)
    mug_xy = sc.poses[0][:2, 3]
    assert np.linalg.norm(obj[:, :2].mean(0) - mug_xy) < 0.05      # the mug, in the base frame
    hm = cv.image_to_numpy(r.region_masks[0]) > 0
    on_handle = ((f.instance == 1) & (f.part == sc.objects[0].part_label("handle")) & hm).sum() / hm.sum()
    assert on_handle > 0.6
    # the same frame, bad requests
    assert rig.call("giraffe").status == Status.UNKNOWN_OBJECT
    present = {o.category for o in sc.objects}
    absent = next(c for c in ("laptop", "pot", "keyboard", "basin", "tray") if c not in present)
    r = rig.call(absent)
    assert r.status == Status.UNKNOWN_OBJECT and "present" in r.message
    r = rig.call("mug", [("spout", "")])
    assert r.status == Status.NO_PART
    r = rig.call("mug", [("handle", "")], max_frame_age_s=1e-6)
    assert r.status == Status.NO_DATA and "old" in r.message


def test_bad_frames(rig, scene_frame):
    _, f = scene_frame
    rig.publish(f.color, np.zeros_like(f.depth))
    r = rig.call("mug")
    assert r.status == Status.NO_DATA and "invalid" in r.message
    small = f.depth[::2, ::2].copy()
    rig.publish(f.color, small)
    r = rig.call("mug")
    assert r.status == Status.INVALID_REQUEST and "differ" in r.message


def test_missing_checkpoint_fails_fast(domain_id, tmp_path):
    with pytest.raises(ConfigError, match="train_grounding"):
        InProcess(lambda ctx: PartGrounding(context=ctx, parameter_overrides=[
            rclpy.parameter.Parameter("grounding.checkpoint", value=str(tmp_path / "none.pt"))]),
            domain_id=domain_id)
