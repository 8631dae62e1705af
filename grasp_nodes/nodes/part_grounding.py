"""part_grounding: service ground_parts (grasp_msgs/srv/GroundParts).

Subscribes to the colour image, the aligned depth and camera_info (sensor-data QoS) and pairs
them by stamp with a small approximate-time synchroniser (bounded queues, `sync_slop_s`); the
camera extrinsic comes from the latched TransformStamped topic when one is published, else
from the `camera.T_base_camera_xyz/_xyzw` parameters (config/cell.yaml). The service grounds
the latest synchronised frame (grasp_nodes.grounding.Grounder) and returns the object cloud,
one cloud per region (base frame, stamped with the colour stamp), mono8 masks and a status.
"""
from __future__ import annotations

import threading
import time
from collections import deque
from dataclasses import dataclass, replace

import numpy as np
from geometry_msgs.msg import TransformStamped
from grasp_msgs.srv import GroundParts
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.node import Node
from sensor_msgs.msg import CameraInfo, Image

from .. import conversions as cv
from ..cellconfig import CameraConfig
from ..status import GraspNodesError, Status
from .common import LATCHED_QOS, SENSOR_QOS, SERVICE_QOS, ConfigError, declare, guarded, run


@dataclass(frozen=True)
class GroundingNodeConfig:
    checkpoint: str
    device: str
    base_frame: str
    camera_frame: str
    sync_slop_s: float
    queue_size: int
    max_frame_age_s: float
    table_height_hint: float
    T_base_camera_xyz: tuple
    T_base_camera_xyzw: tuple

    def validate(self) -> "GroundingNodeConfig":
        if self.device not in ("cpu", "cuda") and not self.device.startswith("cuda:"):
            raise ConfigError(f"device must be 'cpu' or 'cuda[:N]', got {self.device!r}")
        if not self.sync_slop_s >= 0:
            raise ConfigError(f"sync_slop_s must be >= 0, got {self.sync_slop_s}")
        if self.queue_size < 1:
            raise ConfigError(f"queue_size must be >= 1, got {self.queue_size}")
        if not self.max_frame_age_s >= 0:
            raise ConfigError(f"max_frame_age_s must be >= 0, got {self.max_frame_age_s}")
        try:
            CameraConfig(T_base_camera_xyz=tuple(self.T_base_camera_xyz),
                         T_base_camera_xyzw=tuple(self.T_base_camera_xyzw)).validate()
        except ValueError as e:
            raise ConfigError(str(e)) from None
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
        self.cfg = GroundingNodeConfig(
            checkpoint=declare(self, "grounding.checkpoint", "weights/grounding/model.pt",
                               "grounding network weights (relative to the project root)", read_only=True),
            device=declare(self, "device", "cpu", "torch device: cpu | cuda", read_only=True),
            base_frame=declare(self, "base_frame", "base", "frame of the output clouds", read_only=True),
            camera_frame=declare(self, "camera_frame", "camera_color_optical_frame",
                                 "frame of the colour camera", read_only=True),
            sync_slop_s=declare(self, "sync_slop_s", 0.02, "max stamp difference colour/depth/info, s",
                                float_range=(0.0, 1.0)),
            queue_size=declare(self, "queue_size", 5, "per-stream synchroniser queue", int_range=(1, 100)),
            max_frame_age_s=declare(self, "max_frame_age_s", 0.0,
                                    "refuse frames older than this (0 = any; a request may ask less)",
                                    float_range=(0.0, 3600.0)),
            table_height_hint=declare(self, "table.height_m", -0.18,
                                      "table height that seeds the plane search (base z, m)"),
            T_base_camera_xyz=tuple(declare(self, "camera.T_base_camera_xyz", [0.12, 0.0, 0.62],
                                            "camera position in the base frame (used until an "
                                            "extrinsic message arrives), m")),
            T_base_camera_xyzw=tuple(declare(self, "camera.T_base_camera_xyzw",
                                             [0.67082, -0.67082, 0.223607, -0.223607],
                                             "camera orientation quaternion xyzw in the base frame")),
        ).validate()
        topics = {k: declare(self, f"topics.{k}", d, f"{k} topic", read_only=True) for k, d in (
            ("color", "camera/color/image_raw"), ("depth", "camera/aligned_depth_to_color/image_raw"),
            ("camera_info", "camera/color/camera_info"), ("extrinsic", "camera/extrinsic"))}
        cam = CameraConfig(T_base_camera_xyz=self.cfg.T_base_camera_xyz,
                           T_base_camera_xyzw=self.cfg.T_base_camera_xyzw)
        self._T_base_camera = cam.T_base_camera
        self._T_source = "parameters"
        try:
            from ..grounding import Grounder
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
        self.create_service(GroundParts, "ground_parts", guarded(self, GroundParts.Response, self._ground),
                            callback_group=MutuallyExclusiveCallbackGroup(), qos_profile=SERVICE_QOS)
        self.get_logger().info(
            f"part_grounding ready: checkpoint {self.grounder.predictor.path}, device {self.cfg.device}, "
            f"slop {self.cfg.sync_slop_s} s, queue {self.cfg.queue_size}, frames {self.cfg.base_frame} <- "
            f"{self.cfg.camera_frame}, extrinsic from parameters until {topics['extrinsic']} arrives")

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
        self._T_base_camera = T
        self._T_source = "topic"

    def _ground(self, request, response) -> None:
        frame = self.sync.get()
        if frame is None:
            raise GraspNodesError(Status.NO_DATA, "no synchronised colour/depth/camera_info frame received yet")
        stamp_ns, cmsg, dmsg, imsg = frame
        # age by arrival on the steady clock: replayed bags carry old stamps, and a stalled
        # camera is one whose frames stopped arriving
        age = self.sync.age_s()
        limits = [x for x in (float(request.max_frame_age_s), self.cfg.max_frame_age_s) if x > 0]
        if limits and age > min(limits):
            raise GraspNodesError(Status.NO_DATA, f"latest frame is {age:.2f} s old (no frame since), older than "
                                  f"max_frame_age_s {min(limits):.2f}")
        color = cv.image_to_numpy(cmsg)
        if color.ndim != 3:
            raise GraspNodesError(Status.INVALID_REQUEST, f"colour image must be rgb8/bgr8, got {cmsg.encoding}")
        depth = cv.depth_to_metres(dmsg)
        intr = cv.camera_info_to_intrinsics(imsg)
        cam = replace(CameraConfig(), width=intr.width, height=intr.height, fx=intr.fx, fy=intr.fy,
                      cx=intr.cx, cy=intr.cy)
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
        f = self.cfg.base_frame
        response.object_cloud = cv.numpy_to_cloud(res.object_points, f, stamp_ns)
        response.region_clouds = [cv.numpy_to_cloud(p, f, stamp_ns) for p in res.region_points]
        cf = cmsg.header.frame_id or self.cfg.camera_frame
        response.object_mask = cv.numpy_to_image(res.object_mask.astype(np.uint8) * 255, "mono8", cf, stamp_ns)
        response.region_masks = [cv.numpy_to_image(m.astype(np.uint8) * 255, "mono8", cf, stamp_ns)
                                 for m in res.region_masks]
        self.get_logger().info(f"ground_parts '{request.object}': {res.message} "
                               f"({res.timings_ms.get('total', 0):.0f} ms, extrinsic from {self._T_source})")


def main(args=None):
    raise SystemExit(run(PartGrounding, multithreaded=True, args=args))


if __name__ == "__main__":
    main()
