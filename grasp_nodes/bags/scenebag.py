"""Scene bags: the RGB-D topics of one camera plus ground truth and the instruction.

Adapter layer (knows ROS messages): numpy frames -> ROS messages -> CDR -> rosbag2 MCAP, and
back. Topic names come from config/cell.yaml (``topics``); they are written with a leading '/'.
The camera pose is recorded twice: on ``/tf_static`` (tf2_msgs/TFMessage, base -> camera
optical frame, what RViz, Foxglove and part_grounding read) and on the older latched extrinsic
topic (TransformStamped, for readers of bags made before /tf_static); readers prefer /tf_static.
"""
from __future__ import annotations

import importlib
from dataclasses import dataclass

import numpy as np
from rclpy.serialization import deserialize_message, serialize_message
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage

from .. import conversions as cv
from ..cellconfig import load_cell_config
from .rosbag2 import BagError, BagReader, BagWriter, sensor_qos_profile

IMAGE = "sensor_msgs/msg/Image"
CAMERA_INFO = "sensor_msgs/msg/CameraInfo"
TRANSFORM = "geometry_msgs/msg/TransformStamped"
GROUND_TRUTH = "grasp_msgs/msg/SceneGroundTruth"
STRING = "std_msgs/msg/String"
TF_MESSAGE = "tf2_msgs/msg/TFMessage"
TF_STATIC = "/tf_static"

_TYPES = {"color": IMAGE, "depth": IMAGE, "camera_info": CAMERA_INFO, "extrinsic": TRANSFORM,
          "ground_truth": GROUND_TRUTH, "instruction": STRING}


def msg_class(msg_type: str):
    """'pkg/msg/Name' -> the generated Python class (BagError if it is not installed)."""
    try:
        pkg, kind, name = msg_type.split("/")
        return getattr(importlib.import_module(f"{pkg}.{kind}"), name)
    except (ValueError, ImportError, AttributeError):
        raise BagError(f"unknown message type {msg_type!r} (is its interface package installed?)") from None


def _abs(topic: str) -> str:
    return topic if topic.startswith("/") else "/" + topic


@dataclass
class SceneFrame:
    """One RGB-D frame of a scene bag, as numpy (what the grounding core consumes)."""
    stamp_ns: int
    color: np.ndarray                      # (H,W,3) uint8 RGB
    depth: np.ndarray                      # (H,W) float32 metres, 0 = invalid
    intrinsics: cv.Intrinsics
    T_base_camera: np.ndarray              # (4,4)
    camera_frame: str = "camera_color_optical_frame"
    base_frame: str = "base"
    ground_truth: object | None = None     # grasp_msgs/SceneGroundTruth message, if recorded
    instruction: str | None = None


class SceneBagWriter:
    """Writes scene frames with the standard topics into a rosbag2 MCAP folder."""

    def __init__(self, path, topics: dict | None = None, camera_frame="camera_color_optical_frame",
                 base_frame="base"):
        self.topics = {k: _abs(v) for k, v in {**load_cell_config().topics.as_dict(), **(topics or {})}.items()}
        self.camera_frame, self.base_frame = camera_frame, base_frame
        self._w = BagWriter(path)
        sensor = [sensor_qos_profile("best_effort", 5)]
        latched = [sensor_qos_profile("reliable", 1) | {"durability": "transient_local"}]
        for key, typ in _TYPES.items():
            self._w.add_topic(self.topics[key], typ, latched if key in ("extrinsic", "instruction") else sensor)
        self._w.add_topic(TF_STATIC, TF_MESSAGE, latched)
        self._T_written = None

    def write_instruction(self, text: str, stamp_ns: int) -> None:
        self._w.write(self.topics["instruction"], serialize_message(String(data=text)), stamp_ns)

    def write_frame(self, stamp_ns: int, color: np.ndarray, depth: np.ndarray, intrinsics,
                    T_base_camera: np.ndarray, ground_truth=None) -> None:
        cf = self.camera_frame
        w = self._w
        tf = cv.matrix_to_transform_stamped(T_base_camera, self.base_frame, cf, stamp_ns)
        if self._T_written is None or not np.array_equal(self._T_written, T_base_camera):
            # static: written when it first appears and when it changes, as tf2's broadcaster does
            w.write(TF_STATIC, serialize_message(TFMessage(transforms=[tf])), stamp_ns)
            self._T_written = np.array(T_base_camera, copy=True)
        w.write(self.topics["extrinsic"], serialize_message(tf), stamp_ns)
        w.write(self.topics["camera_info"], serialize_message(cv.intrinsics_to_camera_info(intrinsics, cf, stamp_ns)),
                stamp_ns)
        w.write(self.topics["color"], serialize_message(cv.numpy_to_image(color, "rgb8", cf, stamp_ns)), stamp_ns)
        w.write(self.topics["depth"], serialize_message(
            cv.numpy_to_image(np.asarray(depth, np.float32), "32FC1", cf, stamp_ns)), stamp_ns)
        if ground_truth is not None:
            w.write(self.topics["ground_truth"], serialize_message(ground_truth), stamp_ns)

    def close(self) -> None:
        self._w.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def read_typed(path, topics: list[str] | None = None):
    """Yield (topic, log_time_ns, message) with messages deserialised into their ROS classes."""
    reader = BagReader(path)
    classes = {t: msg_class(info.type) for t, info in reader.topics.items()}
    for m in reader.messages(topics):
        yield m.topic, m.log_time_ns, deserialize_message(m.data, classes[m.topic])


def read_scene_frames(path, topics: dict | None = None) -> list[SceneFrame]:
    """All complete frames of a scene bag (colour, depth and camera_info with equal stamps)."""
    cell = load_cell_config()
    tp = {k: _abs(v) for k, v in {**cell.topics.as_dict(), **(topics or {})}.items()}
    reader = BagReader(path)
    for key in ("color", "depth", "camera_info"):
        if tp[key] not in reader.topics:
            raise BagError(f"bag {path} lacks the {key} topic {tp[key]}; it has {', '.join(sorted(reader.topics))}")
    by_stamp: dict[int, dict] = {}
    T_last, instruction = None, None
    tf_static: dict[str, np.ndarray] = {}     # child frame -> T_base_child from /tf_static
    for topic, _, msg in read_typed(path):
        if topic == TF_STATIC:
            tf_static.update({tf.child_frame_id: cv.transform_to_matrix(tf.transform) for tf in msg.transforms
                              if tf.header.frame_id == cell.base_frame})
            continue
        if topic == tp["extrinsic"]:
            T_last = cv.transform_to_matrix(msg.transform)
            continue
        if topic == tp["instruction"]:
            instruction = msg.data
            continue
        key = next((k for k, v in tp.items() if v == topic), None)
        if key is None:
            continue
        st = cv.stamp_to_ns(msg.header.stamp)
        slot = by_stamp.setdefault(st, {})
        slot[key] = msg
        T_tf = tf_static.get(msg.header.frame_id) if hasattr(msg, "header") else None
        if T_tf is not None:
            slot.setdefault("T", T_tf)
        elif T_last is not None:
            slot.setdefault("T", T_last)
    frames = []
    for st in sorted(by_stamp):
        s = by_stamp[st]
        if not all(k in s for k in ("color", "depth", "camera_info")):
            continue
        frames.append(SceneFrame(
            stamp_ns=st, color=cv.image_to_numpy(s["color"]), depth=cv.depth_to_metres(s["depth"]),
            intrinsics=cv.camera_info_to_intrinsics(s["camera_info"]),
            T_base_camera=s.get("T", T_last if T_last is not None else np.eye(4)),
            camera_frame=s["color"].header.frame_id, ground_truth=s.get("ground_truth"),
            instruction=instruction))
    return frames


def ground_truth_msg(scene, frame, stamp_ns: int, camera_frame: str, base_frame: str):
    """A grasp_msgs/SceneGroundTruth for one rendered frame of a synthetic scene."""
    from grasp_msgs.msg import SceneGroundTruth
    return SceneGroundTruth(
        header=cv.make_header(camera_frame, stamp_ns),
        instance=cv.numpy_to_image(frame.instance.astype(np.uint16), "mono16", camera_frame, stamp_ns),
        part=cv.numpy_to_image(frame.part.astype(np.int16), "16SC1", camera_frame, stamp_ns),
        part_instance=cv.numpy_to_image(frame.part_instance.astype(np.int16), "16SC1", camera_frame, stamp_ns),
        categories=[o.category for o in scene.objects],
        colours=list(scene.colours),
        object_seeds=[int(o.seed) for o in scene.objects],
        object_poses=[cv.matrix_to_pose(T) for T in scene.poses],
        base_frame=base_frame,
        part_names=[",".join(o.part_names) for o in scene.objects])


def write_synthetic_scene_bag(path, seed: int, target: str, instruction: str, n_frames: int = 3,
                              period_s: float = 0.1, n_objects=(2, 4), start_ns: int = 1_700_000_000_000_000_000,
                              cell=None) -> dict:
    """Compose a tabletop scene around ``target`` and write it as a scene bag
    (:func:`write_scene_bag`). Returns a summary (objects, frames)."""
    from ..scenes import compose_scene
    cell = cell or load_cell_config()
    scene = compose_scene(seed, target=target, n_objects=n_objects, cell=cell)
    return write_scene_bag(path, scene, instruction, n_frames=n_frames, period_s=period_s, start_ns=start_ns,
                           cell=cell)


def write_scene_bag(path, scene, instruction: str, n_frames: int = 3, period_s: float = 0.1,
                    start_ns: int = 1_700_000_000_000_000_000, cell=None) -> dict:
    """Render ``n_frames`` noisy RGB-D frames of a composed scene (static scene, fresh sensor
    noise each frame, the noise seeded by the scene's seed) and write them with ground truth and
    the instruction as a scene bag. Returns a summary (objects, frames)."""
    from ..scenes import render_frame
    cell = cell or load_cell_config()
    rng = np.random.default_rng(scene.seed)
    cam = cell.camera
    with SceneBagWriter(path, camera_frame=cell.camera_frame, base_frame=cell.base_frame) as w:
        w.write_instruction(instruction, start_ns)
        for i in range(n_frames):
            st = start_ns + int(i * period_s * 1e9)
            fr = render_frame(scene, cam, rng=rng, noise=True)
            w.write_frame(st, fr.color, fr.depth, cam, cam.T_base_camera,
                          ground_truth_msg(scene, fr, st, cell.camera_frame, cell.base_frame))
    return {"path": str(path), "seed": scene.seed, "frames": n_frames, "instruction": instruction,
            "objects": [f"{c} {o.category}" for c, o in zip(scene.colours, scene.objects)]}
