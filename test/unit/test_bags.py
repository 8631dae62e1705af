"""Scene bags: standard rosbag2 MCAP, read back by rosbags (an independent reader); clear errors."""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from mcap.writer import Writer
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rclpy.serialization import deserialize_message, serialize_message
from std_msgs.msg import String

from grasp_nodes.bags import BagError, BagReader, BagWriter, message_definition
from grasp_nodes.bags.scenebag import SceneBagWriter, read_scene_frames, read_typed
from grasp_nodes.conversions import Intrinsics

INTR = Intrinsics(64, 48, 60.0, 60.0, 32.0, 24.0)


def write_small_scene_bag(path: Path, n: int = 3) -> None:
    rng = np.random.default_rng(0)
    with SceneBagWriter(path) as w:
        w.write_instruction("pick up the mug by its handle", 1_000_000_000)
        for i in range(n):
            color = rng.integers(0, 255, size=(48, 64, 3), dtype=np.uint8)
            depth = rng.uniform(0.3, 1.2, size=(48, 64)).astype(np.float32)
            T = np.eye(4)
            T[:3, 3] = [0.1, 0.0, 0.6]
            w.write_frame(1_000_000_000 + i * 100_000_000, color, depth, INTR, T)


def typestore_with_grasp_msgs():
    ts = get_typestore(Stores.ROS2_JAZZY)
    share = Path(__import__("sys").prefix) / "share" / "grasp_msgs" / "msg"
    types = {}
    for f in share.glob("*.msg"):
        types.update(get_types_from_msg(f.read_text(), f"grasp_msgs/msg/{f.stem}"))
    ts.register(types)
    return ts


def test_round_trip_frames(tmp_path):
    write_small_scene_bag(tmp_path / "b")
    frames = read_scene_frames(tmp_path / "b")
    assert len(frames) == 3
    assert frames[0].instruction == "pick up the mug by its handle"
    assert [f.stamp_ns for f in frames] == [1_000_000_000 + i * 100_000_000 for i in range(3)]
    assert frames[2].color.shape == (48, 64, 3) and frames[2].depth.dtype == np.float32
    np.testing.assert_allclose(frames[1].T_base_camera[:3, 3], [0.1, 0.0, 0.6])
    assert frames[0].intrinsics == INTR


def test_rosbags_reads_our_bags(tmp_path):
    write_small_scene_bag(tmp_path / "b")
    ts = typestore_with_grasp_msgs()
    counts = {}
    with Reader(tmp_path / "b") as r:
        for conn, t, raw in r.messages():
            msg = ts.deserialize_cdr(raw, conn.msgtype)
            counts[conn.topic] = counts.get(conn.topic, 0) + 1
            if conn.topic == "/camera/color/image_raw":
                assert (msg.width, msg.height, msg.encoding) == (64, 48, "rgb8")
                assert msg.header.stamp.sec == 1
            if conn.topic == "/instruction":
                assert msg.data == "pick up the mug by its handle"
            if conn.topic == "/tf_static":        # the Jazzy store's own tf2_msgs/TFMessage
                assert conn.msgtype == "tf2_msgs/msg/TFMessage"
                (tf,) = msg.transforms
                assert (tf.header.frame_id, tf.child_frame_id) == ("base", "camera_color_optical_frame")
                assert tf.transform.translation.z == pytest.approx(0.6)
    # /tf_static is static: written once (the camera did not move), the old topic every frame
    assert counts == {"/camera/color/image_raw": 3, "/camera/aligned_depth_to_color/image_raw": 3,
                      "/camera/color/camera_info": 3, "/camera/extrinsic": 3, "/instruction": 1,
                      "/tf_static": 1}


def test_reader_takes_the_camera_pose_from_tf_static(tmp_path):
    """A bag whose /tf_static and extrinsic topic disagree: the frames carry the /tf_static pose."""
    rng = np.random.default_rng(1)
    T_tf, T_old = np.eye(4), np.eye(4)
    T_tf[:3, 3], T_old[:3, 3] = [0.1, 0.2, 0.6], [9.0, 9.0, 9.0]
    from grasp_nodes import conversions as cv
    from tf2_msgs.msg import TFMessage
    with SceneBagWriter(tmp_path / "b") as w:
        w._w.write("/tf_static", serialize_message(TFMessage(transforms=[
            cv.matrix_to_transform_stamped(T_tf, "base", "camera_color_optical_frame", 1)])), 1)
        w._T_written = T_old                  # keep the writer from writing its own /tf_static
        w.write_frame(1_000_000_000, rng.integers(0, 255, size=(48, 64, 3), dtype=np.uint8),
                      np.full((48, 64), 0.8, np.float32), INTR, T_old)
    (f,) = read_scene_frames(tmp_path / "b")
    np.testing.assert_allclose(f.T_base_camera, T_tf)


def test_ground_truth_message_in_bag(tmp_path):
    from grasp_msgs.msg import SceneGroundTruth
    gt = SceneGroundTruth(categories=["mug", "bowl"], colours=["red", "blue"], object_seeds=[3, 4],
                          base_frame="base", part_names=["body,handle", "body,rim"])
    with BagWriter(tmp_path / "g") as w:
        w.add_topic("/scene/ground_truth", "grasp_msgs/msg/SceneGroundTruth")
        w.write("/scene/ground_truth", serialize_message(gt), 5)
    (_, t, msg), = list(read_typed(tmp_path / "g"))
    assert t == 5 and list(msg.categories) == ["mug", "bowl"] and list(msg.object_seeds) == [3, 4]
    ts = typestore_with_grasp_msgs()
    with Reader(tmp_path / "g") as r:
        (conn, _, raw), = list(r.messages())
        assert list(ts.deserialize_cdr(raw, conn.msgtype).colours) == ["red", "blue"]


def test_message_definition_contains_dependencies():
    text = message_definition("sensor_msgs/msg/Image")
    assert "MSG: std_msgs/Header" in text and "MSG: builtin_interfaces/Time" in text
    with pytest.raises(BagError, match="no message definition"):
        message_definition("nope_msgs/msg/Nothing")


def test_missing_bag_and_metadata(tmp_path):
    with pytest.raises(BagError, match="does not exist"):
        BagReader(tmp_path / "absent")
    (tmp_path / "empty").mkdir()
    with pytest.raises(BagError, match="metadata.yaml"):
        BagReader(tmp_path / "empty")


def test_missing_data_file(tmp_path):
    write_small_scene_bag(tmp_path / "b")
    next((tmp_path / "b").glob("*.mcap")).unlink()
    with pytest.raises(BagError, match="missing"):
        BagReader(tmp_path / "b")


def test_corrupt_mcap(tmp_path):
    write_small_scene_bag(tmp_path / "b")
    f = next((tmp_path / "b").glob("*.mcap"))
    f.write_bytes(b"this is not an mcap file at all" * 10)
    with pytest.raises(BagError, match="not a readable MCAP|corrupt"):
        list(BagReader(tmp_path / "b").messages())


def test_errors_quote_no_file_content(tmp_path):
    """A bag path may name any file: what the error says reaches logs and /rosout."""
    secret = "SECRET_TOKEN=hunter2"
    (tmp_path / "plain").write_text(secret * 20)
    write_small_scene_bag(tmp_path / "b")
    next((tmp_path / "b").glob("*.mcap")).write_text(secret * 20)
    (tmp_path / "y").mkdir()
    (tmp_path / "y" / "metadata.yaml").write_text(f"rosbag2_bagfile_information: [{secret}\n  : {{")
    (tmp_path / "s").mkdir()
    (tmp_path / "s" / "metadata.yaml").write_text(f"rosbag2_bagfile_information: {{storage_identifier: {secret}}}")
    for path in ("plain", "b", "y", "s"):
        with pytest.raises(BagError) as e:
            list(BagReader(tmp_path / path).messages())
        msg = str(e.value)
        assert str(tmp_path / path) in msg
        assert "hunter2" not in msg and "SECRET" not in msg and "83, 69, 67" not in msg, msg


def test_truncated_mcap_reads_up_to_last_chunk(tmp_path):
    path = tmp_path / "t"
    with BagWriter(path, chunk_size=1) as w:  # one chunk per message
        w.add_topic("/chatter", "std_msgs/msg/String")
        for i in range(50):
            w.write("/chatter", serialize_message(String(data=f"m{i}")), 1000 + i)
    f = next(path.glob("*.mcap"))
    data = f.read_bytes()
    f.write_bytes(data[: len(data) // 2])
    msgs = list(BagReader(path).messages())
    assert 5 < len(msgs) < 50
    got = [deserialize_message(m.data, String).data for m in msgs]
    assert got == [f"m{i}" for i in range(len(got))]


def test_missing_topic(tmp_path):
    write_small_scene_bag(tmp_path / "b")
    with pytest.raises(BagError, match="no topic"):
        list(BagReader(tmp_path / "b").messages(["/not/there"]))
    with pytest.raises(BagError, match="lacks the color topic"):
        read_scene_frames(tmp_path / "b", topics={"color": "other/image"})


def test_unknown_schema(tmp_path):
    path = tmp_path / "j"
    path.mkdir()
    f = path / "j_0.mcap"
    with open(f, "wb") as fh:
        w = Writer(fh)
        w.start()
        sid = w.register_schema("Foo", "jsonschema", b"{}")
        cid = w.register_channel("/foo", "json", sid)
        w.add_message(cid, 1, b"{}", 1)
        w.finish()
    (path / "metadata.yaml").write_text(
        "rosbag2_bagfile_information:\n  version: 9\n  storage_identifier: mcap\n  relative_file_paths: [j_0.mcap]\n")
    with pytest.raises(BagError, match="not cdr|unknown schema"):
        BagReader(path)


def test_writer_refuses_existing_folder_and_unknown_topic(tmp_path):
    (tmp_path / "x").mkdir()
    with pytest.raises(BagError, match="exists"):
        BagWriter(tmp_path / "x")
    with BagWriter(tmp_path / "y") as w:
        with pytest.raises(BagError, match="not added"):
            w.write("/nope", b"", 0)


def test_repair_truncated_bag(tmp_path):
    path = tmp_path / "t"
    with BagWriter(path, chunk_size=1) as w:
        w.add_topic("/chatter", "std_msgs/msg/String")
        for i in range(40):
            w.write("/chatter", serialize_message(String(data=f"m{i}")), 1000 + i)
    f = next(path.glob("*.mcap"))
    f.write_bytes(f.read_bytes()[: f.stat().st_size // 3])
    with pytest.raises(Exception):
        with Reader(path) as r:
            list(r.messages())
    from grasp_nodes.bags import repair_bag
    n = repair_bag(path)
    assert 10 < n < 40
    with Reader(path) as r:
        got = [deserialize_message(raw, String).data for _, _, raw in r.messages()]
    assert got == [f"m{i}" for i in range(n)]
    assert repair_bag(path) == n      # a complete bag is left alone
