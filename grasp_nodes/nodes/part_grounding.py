"""part_grounding: service ground_parts (grasp_msgs/srv/GroundParts).

Subscribes to the colour image, the aligned depth and camera_info (sensor-data QoS) and pairs
them by stamp with a small approximate-time synchroniser (bounded queues, `sync_slop_s`). The
camera pose T_base_camera comes, first available first, from ``/tf_static`` (base -> camera
optical frame, chained through intermediate static frames: a hand-eye calibration published on
TF is used), else the latched TransformStamped topic ``topics.extrinsic`` (bags made before
/tf_static), else the `camera.T_base_camera_xyz/_xyzw` parameters (config/cell.yaml). The service grounds
the latest synchronised frame (grasp_nodes.grounding.Grounder) and returns the object cloud,
one cloud per region (base frame, stamped with the colour stamp), mono8 masks and a status.
"""
from __future__ import annotations

import threading
import time
from collections import deque
from dataclasses import dataclass

import numpy as np
from geometry_msgs.msg import Point, TransformStamped
from grasp_msgs.srv import GroundParts
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import CameraInfo, Image
from tf2_msgs.msg import TFMessage

from .. import conversions as cv
from ..checkpoints import weights_only_loads
from ..cellconfig import CameraConfig, CameraMount
from ..status import GraspNodesError, Status
from ..textcheck import text_error
from .common import LATCHED_QOS, SENSOR_QOS, SERVICE_QOS, ConfigError, NodeParameters, RequestError, guarded, run


MAX_NAME = 200              # characters of an object, colour, position, part or split name
MAX_REGIONS = 16
MAX_FRAME_AGE_S = 3600.0
# A tf2 listener's /tf_static QoS: latched, deep enough for every static broadcaster.
TF_STATIC_LISTENER_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                                    durability=DurabilityPolicy.TRANSIENT_LOCAL)
SOURCE_RANK = {"parameters": 0, "topic": 1, "tf_static": 2}   # a higher source is never overridden


class StaticFrames:
    """The static transform tree from /tf_static messages: child -> (parent, T_parent_child);
    the latest transform of a child wins. ``lookup(target, source)`` -> T_target_source (4,4)
    through the chain of parents, or None when they are not connected."""

    def __init__(self):
        self.parent: dict[str, tuple[str, np.ndarray]] = {}

    def add(self, msg: TFMessage) -> None:
        for tf in msg.transforms:
            self.parent[tf.child_frame_id] = (tf.header.frame_id, cv.transform_to_matrix(tf.transform))

    def _to_root(self, frame: str):
        """frame -> [(ancestor, T_ancestor_frame)], nearest first (cycle-safe)."""
        chain, T, seen = [(frame, np.eye(4))], np.eye(4), {frame}
        while frame in self.parent:
            frame, T_pf = self.parent[frame]
            if frame in seen:
                break
            seen.add(frame)
            T = T_pf @ T
            chain.append((frame, T))
        return chain

    def lookup(self, target: str, source: str) -> np.ndarray | None:
        up_s = dict(self._to_root(source))
        for frame, T_frame_target in self._to_root(target):
            if frame in up_s:
                return np.linalg.inv(T_frame_target) @ up_s[frame]
        return None


@dataclass(frozen=True)
class GroundingNodeConfig:
    checkpoint: str
    device: str
    base_frame: str
    sync_slop_s: float
    queue_size: int
    max_frame_age_s: float
    table_height_hint: float
    camera: CameraMount

    def validate(self) -> "GroundingNodeConfig":
        if self.device not in ("cpu", "cuda") and not self.device.startswith("cuda:"):
            raise ConfigError(f"device must be 'cpu' or 'cuda[:N]', got {self.device!r}")
        if not self.sync_slop_s >= 0:
            raise ConfigError(f"sync_slop_s must be >= 0, got {self.sync_slop_s}")
        if self.queue_size < 1:
            raise ConfigError(f"queue_size must be >= 1, got {self.queue_size}")
        if not self.max_frame_age_s >= 0:
            raise ConfigError(f"max_frame_age_s must be >= 0, got {self.max_frame_age_s}")
        if not np.isfinite(self.table_height_hint):
            raise ConfigError(f"table.height_m must be finite, got {self.table_height_hint}")
        return self


class ApproxSync:
    """Approximate-time pairing of colour, depth and camera_info by header stamp.

    Each stream keeps a bounded queue; a new message triggers a search for the newest colour
    stamp with a depth and an info within `slop_ns`; the match becomes the latest frame and
    everything older is dropped. Thread-safe."""

    KEYS = ("color", "depth", "info")

    def __init__(self, slop_ns: int, queue_size: int):
        self.slop_ns = int(slop_ns)
        self.q = {k: deque(maxlen=queue_size) for k in self.KEYS}
        self.latest = None          # (stamp_ns, color_msg, depth_msg, info_msg)
        self.received = None        # steady-clock time the latest frame was completed
        self.lock = threading.Lock()

    def add(self, key: str, msg) -> None:
        st = cv.stamp_to_ns(msg.header.stamp)
        with self.lock:
            self.q[key].append((st, msg))
            self._match()

    def _match(self) -> None:
        for st, c in sorted(self.q["color"], key=lambda x: -x[0]):
            d = min(self.q["depth"], key=lambda x: abs(x[0] - st), default=None)
            i = min(self.q["info"], key=lambda x: abs(x[0] - st), default=None)
            if d is None or i is None or abs(d[0] - st) > self.slop_ns or abs(i[0] - st) > self.slop_ns:
                continue
            # the newest match wins; a stamp jump backwards (a bag replay looping, a sensor
            # restart) is accepted too, since everything older was dropped at the last match
            self.latest = (st, c, d[1], i[1])
            self.received = time.monotonic()
            for k, lim in (("color", st), ("depth", d[0]), ("info", i[0])):
                while self.q[k] and self.q[k][0][0] <= lim:
                    self.q[k].popleft()
            return

    def get(self):
        with self.lock:
            return self.latest

    def age_s(self) -> float:
        """Seconds since the latest frame was completed (inf when none): a stalled camera."""
        with self.lock:
            return float("inf") if self.received is None else time.monotonic() - self.received


class PartGrounding(Node):
    def __init__(self, **kwargs):
        super().__init__("part_grounding", **kwargs)
        params = NodeParameters(self)
        self.cfg = GroundingNodeConfig(
            checkpoint=params.read_only("grounding.checkpoint",
                                        "grounding network weights (relative to the project root)"),
            device=params.read_only("device", "torch device: cpu | cuda[:N]"),
            base_frame=params.read_only("base_frame", "frame of the output clouds"),
            sync_slop_s=params.dynamic("sync_slop_s", "max stamp difference colour/depth/info, s",
                                       field="sync_slop_s", apply=self._set_slop, float_range=(0.0, 1.0)),
            queue_size=params.read_only("queue_size", "per-stream synchroniser queue", int_range=(1, 100)),
            max_frame_age_s=params.dynamic("max_frame_age_s",
                                           "refuse frames older than this (0 = any; a request may ask less)",
                                           field="max_frame_age_s", float_range=(0.0, 3600.0)),
            table_height_hint=params.read_only("table.height_m",
                                               "table height that seeds the plane search (base z, m)"),
            camera=params.camera_mount(),
        ).validate()
        topics = {k: params.read_only(f"topics.{k}", f"{k} topic")
                  for k in ("color", "depth", "camera_info", "extrinsic")}
        self._T_base_camera = self.cfg.camera.T_base_camera
        self._T_source = "parameters"
        try:
            from ..grounding import Grounder
            with weights_only_loads():        # a replaced weights file cannot run code here
                self.grounder = Grounder(checkpoint=self.cfg.checkpoint, device=self.cfg.device,
                                         table_height_hint=self.cfg.table_height_hint)
        except (FileNotFoundError, ValueError) as e:
            raise ConfigError(str(e)) from None
        self.grounder.matcher.parser.warm_up()
        self.sync = ApproxSync(int(self.cfg.sync_slop_s * 1e9), self.cfg.queue_size)
        sensors = MutuallyExclusiveCallbackGroup()
        self.create_subscription(Image, topics["color"], lambda m: self.sync.add("color", m), SENSOR_QOS,
                                 callback_group=sensors)
        self.create_subscription(Image, topics["depth"], lambda m: self.sync.add("depth", m), SENSOR_QOS,
                                 callback_group=sensors)
        self.create_subscription(CameraInfo, topics["camera_info"], lambda m: self.sync.add("info", m),
                                 SENSOR_QOS, callback_group=sensors)
        self.create_subscription(TransformStamped, topics["extrinsic"], self._on_extrinsic, LATCHED_QOS,
                                 callback_group=sensors)
        self.static_frames = StaticFrames()
        self.create_subscription(TFMessage, "/tf_static", self._on_tf_static, TF_STATIC_LISTENER_QOS,
                                 callback_group=sensors)
        self.create_service(GroundParts, "ground_parts", guarded(self, GroundParts.Response, self._ground),
                            callback_group=MutuallyExclusiveCallbackGroup(), qos_profile=SERVICE_QOS)
        self.get_logger().info(
            f"part_grounding ready: checkpoint {self.grounder.predictor.path}, device {self.cfg.device}, "
            f"slop {self.cfg.sync_slop_s} s, queue {self.cfg.queue_size}, frames {self.cfg.base_frame} <- "
            f"{self.cfg.camera.frame}, camera pose from parameters until /tf_static or {topics['extrinsic']} "
            f"gives one")

    def _set_slop(self, slop_s: float) -> None:
        with self.sync.lock:
            self.sync.slop_ns = int(slop_s * 1e9)

    def _on_extrinsic(self, msg: TransformStamped) -> None:
        try:
            T = cv.transform_to_matrix(msg.transform)
        except ValueError as e:
            self.get_logger().warning(f"ignoring bad camera extrinsic: {e}")
            return
        if msg.header.frame_id and msg.header.frame_id != self.cfg.base_frame:
            self.get_logger().warning(f"ignoring camera extrinsic in frame '{msg.header.frame_id}', "
                                      f"expected '{self.cfg.base_frame}'")
            return
        self._set_camera_pose(T, "topic")

    def _on_tf_static(self, msg: TFMessage) -> None:
        try:
            self.static_frames.add(msg)
            T = self.static_frames.lookup(self.cfg.base_frame, self.cfg.camera.frame)
        except ValueError as e:
            self.get_logger().warning(f"ignoring a bad /tf_static message: {e}")
            return
        if T is not None:
            self._set_camera_pose(T, "tf_static")

    def _set_camera_pose(self, T: np.ndarray, source: str) -> None:
        """Use T_base_camera from ``source`` unless a better-ranked source already gave one."""
        if SOURCE_RANK[source] < SOURCE_RANK[self._T_source]:
            return
        if source != self._T_source:
            self.get_logger().info(f"camera pose {self.cfg.base_frame} <- {self.cfg.camera.frame} from {source}")
        self._T_base_camera, self._T_source = T, source

    @staticmethod
    def _check_request(request) -> None:
        """INVALID_REQUEST for a name with control characters or over MAX_NAME characters, or a
        frame age that is negative, NaN or infinite (0 = any age)."""
        names = [("object", request.object), ("colour", request.colour), ("position", request.position)]
        for k, r in enumerate(request.regions):
            names += [(f"regions[{k}].part", r.part), (f"regions[{k}].split", r.split)]
        for field, value in names:
            why = text_error(value, field, MAX_NAME)
            if why is not None:
                raise RequestError(why)
        if len(request.regions) > MAX_REGIONS:
            raise RequestError(f"{len(request.regions)} regions, more than {MAX_REGIONS}")
        if not 0.0 <= request.max_frame_age_s <= MAX_FRAME_AGE_S:
            raise RequestError(f"max_frame_age_s must be in [0, {MAX_FRAME_AGE_S:g}] s (0 = any age), "
                               f"got {request.max_frame_age_s}")

    def _fresh_frame(self, max_age_s: float, poll_s: float = 0.02):
        """The latest frame once it is at most ``max_age_s`` old, waiting at most ``max_age_s``
        for one (the sensor subscriptions run in their own callback group); None when none came."""
        t_end = time.monotonic() + max_age_s
        while self.sync.age_s() > max_age_s:
            if time.monotonic() >= t_end:
                return None
            time.sleep(poll_s)
        return self.sync.get()

    def _ground(self, request, response) -> None:
        self._check_request(request)
        frame = self.sync.get()
        if frame is None:
            raise GraspNodesError(Status.NO_DATA, "no synchronised colour/depth/camera_info frame received yet")
        # age by arrival on the steady clock: replayed bags carry old stamps, and a stalled
        # camera is one whose frames stopped arriving
        limits = [x for x in (float(request.max_frame_age_s), self.cfg.max_frame_age_s) if x > 0]
        if limits and self.sync.age_s() > min(limits):
            # a camera (or a replay) that paused while the cores were busy with the last plan's
            # generation: wait as long again for a fresh frame before answering NO_DATA
            frame = self._fresh_frame(min(limits)) or frame
        age = self.sync.age_s()
        if limits and age > min(limits):
            raise GraspNodesError(Status.NO_DATA, f"latest frame is {age:.2f} s old (no frame since, waited "
                                  f"{min(limits):.2f} s more), older than max_frame_age_s {min(limits):.2f}")
        stamp_ns, cmsg, dmsg, imsg = frame
        color = cv.image_to_numpy(cmsg)
        if color.ndim != 3:
            raise RequestError(f"colour image must be rgb8/bgr8, got {cmsg.encoding}")
        depth = cv.depth_to_metres(dmsg)
        intr = cv.camera_info_to_intrinsics(imsg)
        cam = CameraConfig(width=intr.width, height=intr.height, fx=intr.fx, fy=intr.fy, cx=intr.cx, cy=intr.cy)
        from ..grounding import RegionRequest
        regions = [RegionRequest(r.part, r.split, int(r.part_instance)) for r in request.regions]
        res = self.grounder.ground(color, depth, cam, self._T_base_camera, request.object,
                                   request.colour, request.position, regions)
        response.status = int(res.status)
        response.message = res.message
        response.header = cv.make_header(self.cfg.base_frame, stamp_ns)
        if not res.ok:
            return
        response.category = res.category
        response.confidence = float(res.confidence)
        response.region_confidence = [float(x) for x in res.region_confidence]
        f = self.cfg.base_frame
        response.object_cloud = cv.numpy_to_cloud(res.object_points, f, stamp_ns)
        response.region_clouds = [cv.numpy_to_cloud(p, f, stamp_ns) for p in res.region_points]
        eye = np.asarray(self._T_base_camera, float)[:3, 3]
        response.viewpoint = Point(x=float(eye[0]), y=float(eye[1]), z=float(eye[2]))
        cf = cmsg.header.frame_id or self.cfg.camera.frame
        response.object_mask = cv.numpy_to_image(res.object_mask.astype(np.uint8) * 255, "mono8", cf, stamp_ns)
        response.region_masks = [cv.numpy_to_image(m.astype(np.uint8) * 255, "mono8", cf, stamp_ns)
                                 for m in res.region_masks]
        self.get_logger().info(f"ground_parts '{request.object}': {res.message} "
                               f"({res.timings_ms.get('total', 0):.0f} ms, extrinsic from {self._T_source})")


def main(args=None):
    raise SystemExit(run(PartGrounding, multithreaded=True, args=args))


if __name__ == "__main__":
    main()
