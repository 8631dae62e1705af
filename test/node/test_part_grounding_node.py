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
    assert len(r.region_confidence) == 1 and 0 < r.region_confidence[0] <= 1
    assert f"handle {r.region_confidence[0]:.2f}" in r.message
    pts = cv.cloud_to_numpy(r.region_clouds[0])
    assert len(pts) > 20 and r.region_clouds[0].header.frame_id == "base"
    obj = cv.cloud_to_numpy(r.object_cloud)
    mug_xy = sc.poses[0][:2, 3]
    assert np.linalg.norm(obj[:, :2].mean(0) - mug_xy) < 0.05      # the mug, in the base frame
    # seen from the camera's optical centre, the frame's extrinsic (the node's parameters here)
    eye = np.asarray(rig.node._T_base_camera)[:3, 3]
    assert np.allclose([r.viewpoint.x, r.viewpoint.y, r.viewpoint.z], eye) and np.linalg.norm(eye) > 0.3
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


def test_static_frames_chain_and_inverse():
    from tf2_msgs.msg import TFMessage

    from grasp_nodes.nodes.part_grounding import StaticFrames
    rng = np.random.default_rng(0)
    A, B = cell_pose(rng), cell_pose(rng)
    sf = StaticFrames()
    sf.add(TFMessage(transforms=[cv.matrix_to_transform_stamped(A, "base", "mount", 0),
                                 cv.matrix_to_transform_stamped(B, "mount", "cam", 0)]))
    np.testing.assert_allclose(sf.lookup("base", "cam"), A @ B, atol=1e-9)
    np.testing.assert_allclose(sf.lookup("cam", "base"), np.linalg.inv(A @ B), atol=1e-9)
    np.testing.assert_allclose(sf.lookup("mount", "cam"), B, atol=1e-9)
    assert sf.lookup("base", "elsewhere") is None


def cell_pose(rng):
    from scipy.spatial.transform import Rotation
    T = np.eye(4)
    T[:3, :3] = Rotation.from_rotvec(rng.normal(size=3)).as_matrix()
    T[:3, 3] = rng.normal(size=3)
    return T


def test_camera_pose_from_tf_static_wins_over_the_extrinsic_topic(rig, scene_frame):
    """A calibration published on /tf_static (through an intermediate frame) replaces the
    parameters, and the old extrinsic topic no longer overrides it; grounding uses it."""
    from geometry_msgs.msg import TransformStamped
    from tf2_msgs.msg import TFMessage

    from grasp_nodes.nodes.common import LATCHED_QOS
    from grasp_nodes.nodes.part_grounding import TF_STATIC_LISTENER_QOS
    from rosharness import wait_for
    sc, f = scene_frame
    c = rig.g.client
    T_param = rig.node.cfg.camera.T_base_camera
    assert rig.node._T_source == "parameters"
    shift = np.eye(4)
    shift[1, 3] = 0.10                     # the calibration puts the camera 10 cm further +y
    mount = np.eye(4)
    mount[:3, 3] = [0.1, 0.0, 0.5]
    T_tf = shift @ T_param
    pub = c.create_publisher(TFMessage, "/tf_static", TF_STATIC_LISTENER_QOS)
    pub.publish(TFMessage(transforms=[
        cv.matrix_to_transform_stamped(mount, "base", "torso_mount", 0),
        cv.matrix_to_transform_stamped(np.linalg.inv(mount) @ T_tf, "torso_mount", rig.node.cfg.camera.frame, 0)]))
    wait_for(lambda: rig.node._T_source == "tf_static", 10, what="the camera pose from /tf_static")
    np.testing.assert_allclose(rig.node._T_base_camera, T_tf, atol=1e-6)
    ext = c.create_publisher(TransformStamped, "camera/extrinsic", LATCHED_QOS)
    ext.publish(cv.matrix_to_transform_stamped(T_param, "base", rig.node.cfg.camera.frame, 0))
    rig.publish(f.color, f.depth)          # (the frame also gives the extrinsic time to arrive)
    r = rig.call("mug")
    assert r.status == Status.SUCCESS, r.message
    assert rig.node._T_source == "tf_static"
    obj = cv.cloud_to_numpy(r.object_cloud)
    # the cloud moved with the camera: the mug now appears 10 cm further +y in the base frame
    assert abs(obj[:, 1].mean() - (sc.poses[0][1, 3] + 0.10)) < 0.05


def test_a_stale_frame_waits_as_long_again_for_a_fresh_one():
    """The latest frame older than the limit: a frame that arrives within the limit is used
    (a replay or camera that paused while the cores were busy); none, and the answer is None
    (NO_DATA) after about the limit."""
    import time
    from types import SimpleNamespace

    class Sync:
        def __init__(self, fresh_after):
            self.t0, self.fresh_after = time.monotonic(), fresh_after

        def age_s(self):
            return 0.01 if time.monotonic() - self.t0 >= self.fresh_after else 5.0

        def get(self):
            return "the fresh frame"
    t = time.monotonic()
    assert PartGrounding._fresh_frame(SimpleNamespace(sync=Sync(0.2)), 0.5) == "the fresh frame"
    assert 0.19 <= time.monotonic() - t < 0.45
    t = time.monotonic()
    assert PartGrounding._fresh_frame(SimpleNamespace(sync=Sync(10.0)), 0.3) is None
    assert 0.29 <= time.monotonic() - t < 0.6
