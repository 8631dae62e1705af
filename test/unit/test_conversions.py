"""conversions: round trips and clear errors on malformed messages."""
from __future__ import annotations

import numpy as np
import pytest
from geometry_msgs.msg import Pose
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import Image, PointCloud2, PointField

from grasp_nodes import conversions as cv
from grasp_nodes.conversions import ConversionError


def random_T(rng):
    T = np.eye(4)
    T[:3, :3] = Rotation.random(random_state=rng.integers(1 << 30)).as_matrix()
    T[:3, 3] = rng.normal(size=3)
    return T


def test_pose_round_trip():
    rng = np.random.default_rng(0)
    for _ in range(20):
        T = random_T(rng)
        np.testing.assert_allclose(cv.pose_to_matrix(cv.matrix_to_pose(T)), T, atol=1e-9)


def test_transform_round_trip():
    T = random_T(np.random.default_rng(1))
    msg = cv.matrix_to_transform_stamped(T, "base", "camera", 1_500_000_001)
    assert msg.header.stamp.sec == 1 and msg.header.stamp.nanosec == 500_000_001
    np.testing.assert_allclose(cv.transform_to_matrix(msg.transform), T, atol=1e-9)


@pytest.mark.parametrize("bad", [np.eye(3), np.full((4, 4), np.nan), np.diag([1.0, 1.0, -1.0, 1.0]),
                                 np.diag([2.0, 1.0, 1.0, 1.0])])
def test_bad_matrix_rejected(bad):
    with pytest.raises(ConversionError):
        cv.matrix_to_pose(bad)


def test_non_unit_quaternion_rejected():
    p = Pose()
    p.orientation.w = 0.5
    with pytest.raises(ConversionError, match="unit"):
        cv.pose_to_matrix(p)
    p.orientation.w = float("nan")
    with pytest.raises(ConversionError, match="NaN"):
        cv.pose_to_matrix(p)


@pytest.mark.parametrize("enc,dtype,shape", [("rgb8", np.uint8, (5, 7, 3)), ("bgr8", np.uint8, (5, 7, 3)),
                                             ("mono8", np.uint8, (5, 7)), ("16UC1", np.uint16, (5, 7)),
                                             ("16SC1", np.int16, (5, 7)), ("32FC1", np.float32, (5, 7))])
def test_image_round_trip(enc, dtype, shape):
    rng = np.random.default_rng(2)
    a = (rng.uniform(-100, 1000, size=shape)).astype(dtype)
    msg = cv.numpy_to_image(a, enc, "cam", 42)
    assert msg.header.frame_id == "cam" and msg.width == 7 and msg.height == 5
    np.testing.assert_array_equal(cv.image_to_numpy(msg), a)


def test_image_with_row_padding():
    a = np.arange(12, dtype=np.uint8).reshape(3, 4)
    msg = Image(height=3, width=4, encoding="mono8", step=6)
    msg.data = np.hstack([a, np.zeros((3, 2), np.uint8)]).tobytes()
    np.testing.assert_array_equal(cv.image_to_numpy(msg), a)


def test_malformed_images_rejected():
    good = cv.numpy_to_image(np.zeros((4, 4, 3), np.uint8), "rgb8", "c", 0)
    bad = Image(height=4, width=4, encoding="rgb8", step=12)
    bad.data = bytes(10)
    with pytest.raises(ConversionError, match="bytes"):
        cv.image_to_numpy(bad)
    odd = Image(height=4, width=4, encoding="yuv422", step=8, data=bytes(32))
    with pytest.raises(ConversionError, match="unsupported"):
        cv.image_to_numpy(odd)
    short_step = Image(height=4, width=4, encoding="rgb8", step=4, data=bytes(16))
    with pytest.raises(ConversionError, match="step"):
        cv.image_to_numpy(short_step)
    with pytest.raises(ConversionError, match="dtype"):
        cv.numpy_to_image(np.zeros((4, 4, 3), np.float32), "rgb8", "c", 0)
    with pytest.raises(ConversionError, match="shape"):
        cv.numpy_to_image(np.zeros((4, 4)), "rgb8", "c", 0)
    with pytest.raises(ConversionError, match="depth"):
        cv.depth_to_metres(good)


def test_depth_units():
    mm = cv.numpy_to_image(np.array([[0, 1500]], np.uint16), "16UC1", "c", 0)
    np.testing.assert_allclose(cv.depth_to_metres(mm), [[0.0, 1.5]])
    m = cv.numpy_to_image(np.array([[np.nan, -1.0, 0.7]], np.float32), "32FC1", "c", 0)
    np.testing.assert_allclose(cv.depth_to_metres(m), [[0.0, 0.0, 0.7]], rtol=1e-6)


def test_cloud_round_trip_and_empty():
    pts = np.random.default_rng(3).normal(size=(100, 3)).astype(np.float32)
    msg = cv.numpy_to_cloud(pts, "base", 7)
    np.testing.assert_array_equal(cv.cloud_to_numpy(msg), pts)
    empty = cv.numpy_to_cloud(np.zeros((0, 3)), "base", 7)
    assert cv.cloud_to_numpy(empty).shape == (0, 3)


def test_cloud_with_extra_fields_and_float64():
    n = 10
    dt = np.dtype([("x", "<f8"), ("y", "<f8"), ("z", "<f8"), ("rgb", "<u4")])
    rec = np.zeros(n, dt)
    rec["x"], rec["y"], rec["z"] = np.arange(n), -np.arange(n), 2.0
    fields = [PointField(name="x", offset=0, datatype=PointField.FLOAT64, count=1),
              PointField(name="y", offset=8, datatype=PointField.FLOAT64, count=1),
              PointField(name="z", offset=16, datatype=PointField.FLOAT64, count=1),
              PointField(name="rgb", offset=24, datatype=PointField.UINT32, count=1)]
    msg = PointCloud2(height=1, width=n, fields=fields, point_step=28, row_step=28 * n)
    msg.data = rec.tobytes()
    out = cv.cloud_to_numpy(msg)
    np.testing.assert_allclose(out[:, 0], np.arange(n))
    np.testing.assert_allclose(out[:, 2], 2.0)


def test_malformed_clouds_rejected():
    with pytest.raises(ConversionError, match=r"\(N,3\)"):
        cv.numpy_to_cloud(np.zeros((5, 2)), "b", 0)
    with pytest.raises(ConversionError, match="NaN"):
        cv.numpy_to_cloud(np.array([[np.nan, 0, 0]]), "b", 0)
    msg = cv.numpy_to_cloud(np.ones((4, 3)), "b", 0)
    msg.data = bytes(msg.data)[:-3]
    with pytest.raises(ConversionError, match="bytes"):
        cv.cloud_to_numpy(msg)
    no_z = PointCloud2(height=1, width=1, fields=[PointField(name="x", offset=0, datatype=7, count=1)],
                       point_step=4, row_step=4, data=bytes(4))
    with pytest.raises(ConversionError, match="'y'"):
        cv.cloud_to_numpy(no_z)
    big = cv.numpy_to_cloud(np.ones((11, 3)), "b", 0)
    with pytest.raises(ConversionError, match="limit"):
        cv.cloud_to_numpy(big, max_points=10)


def test_nan_points_dropped_or_rejected():
    pts = np.ones((3, 3), np.float32)
    msg = cv.numpy_to_cloud(pts, "b", 0)
    raw = np.frombuffer(bytes(msg.data), np.float32).copy()
    raw[0] = np.nan
    msg.data = raw.tobytes()
    assert cv.cloud_to_numpy(msg).shape == (2, 3)
    with pytest.raises(ConversionError, match="non-finite"):
        cv.cloud_to_numpy(msg, drop_invalid=False)


def test_camera_info_round_trip_and_validation():
    intr = cv.Intrinsics(640, 480, 615.0, 616.0, 320.5, 240.5)
    msg = cv.intrinsics_to_camera_info(intr, "cam", 0)
    assert cv.camera_info_to_intrinsics(msg) == intr
    msg.k[0] = -1.0
    with pytest.raises(ConversionError, match="focal"):
        cv.camera_info_to_intrinsics(msg)
    msg.width = 0
    with pytest.raises(ConversionError, match="size"):
        cv.camera_info_to_intrinsics(msg)


def test_frame_check():
    cv.check_frame("base", "base")
    with pytest.raises(ConversionError, match="expected 'base'"):
        cv.check_frame("camera", "base", "cloud")
