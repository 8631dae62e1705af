"""grasp_generator: service generate_grasps (grasp_msgs/srv/GenerateGrasps), one instance per arm.

Start it in a namespace per arm (left_arm/, right_arm/). Part-guided SE(3) diffusion on the
object cloud and the region cloud (an empty region cloud = unconstrained sampling), energy
threshold filtering, the part-contact filter and (parameter ``collision_filter``, default
on) the open-gripper collision filter against the observed cloud; candidates ranked by global
energy and re-ranked by the on-generator discriminator.
"""
from __future__ import annotations

import threading
from dataclasses import dataclass, replace

import torch
from grasp_msgs.srv import GenerateGrasps
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.node import Node

from .. import conversions as cv
from ..checkpoints import weights_only_loads
from ..diffusion.model import load_generator
from ..diffusion.sampler import SamplerConfig
from ..planning.local import generate_candidates
from ..paths import project_root
from ..status import ARM_ID, ARM_NAME, Status
from .common import SERVICE_QOS, ConfigError, NodeParameters, RequestError, guarded, run

MAX_REQUEST_POINTS = 2_000_000


@dataclass(frozen=True)
class GeneratorConfig:
    checkpoint: str
    device: str
    arm: str
    max_samples: int
    num_threads: int
    collision_filter: bool
    base_frame: str

    def validate(self) -> "GeneratorConfig":
        if self.device not in ("cpu", "cuda") and not self.device.startswith("cuda:"):
            raise ConfigError(f"device must be 'cpu' or 'cuda[:N]', got {self.device!r}")
        if self.device.startswith("cuda") and not torch.cuda.is_available():
            raise ConfigError(f"device {self.device!r} requested but CUDA is not available")
        if self.arm not in ("left", "right", ""):
            raise ConfigError(f"arm must be 'left', 'right' or '' (from the namespace), got {self.arm!r}")
        if self.max_samples < 1 or self.num_threads < 0:
            raise ConfigError("max_samples must be >= 1 and num_threads >= 0")
        return self


class GraspGenerator(Node):
    def __init__(self, **kwargs):
        super().__init__("grasp_generator", **kwargs)
        params = NodeParameters(self)
        self.cfg = GeneratorConfig(
            checkpoint=params.read_only("checkpoint", "energy model checkpoint (relative paths: from the "
                                        "package root)"),
            device=params.read_only("device", "torch device: cpu | cuda[:N]"),
            arm=params.read_only("arm", "left | right ('' = from the namespace)"),
            max_samples=params.dynamic("max_samples", "largest num_samples accepted", field="max_samples",
                                       int_range=(1, 65536)),
            num_threads=params.read_only("num_threads", "torch CPU threads (0 = torch default)",
                                         int_range=(0, 256)),
            collision_filter=params.dynamic("collision_filter", "drop grasps whose open gripper meets the "
                                            "object cloud", field="collision_filter",
                                            apply=self._set_collision_filter),
            base_frame=params.read_only("base_frame", "frame the clouds (and so the poses) must be in"),
        ).validate()
        self.sampler_cfg = SamplerConfig(cloud_collision_filter=bool(self.cfg.collision_filter))
        arm = self.cfg.arm or ("right" if "right" in self.get_namespace() else "left")
        self.arm_id = ARM_ID[arm]
        if self.cfg.num_threads:
            torch.set_num_threads(self.cfg.num_threads)
        path = project_root() / self.cfg.checkpoint if not self.cfg.checkpoint.startswith("/") else self.cfg.checkpoint
        try:
            with weights_only_loads():        # a replaced weights file cannot run code here
                self.model = load_generator(path, self.cfg.device)
        except (FileNotFoundError, ValueError) as e:
            raise ConfigError(str(e)) from None
        self._lock = threading.Lock()
        self.create_service(GenerateGrasps, "generate_grasps", guarded(self, GenerateGrasps.Response, self._generate),
                            callback_group=MutuallyExclusiveCallbackGroup(), qos_profile=SERVICE_QOS)
        self.get_logger().info(f"grasp_generator ready: {arm} arm, {path}, device {self.cfg.device}, "
                               f"discriminators {sorted(getattr(self.model, 'discriminators', {}))}")

    def _set_collision_filter(self, on: bool) -> None:
        # a generation already running keeps the config it read; the next one sees this
        self.sampler_cfg = replace(self.sampler_cfg, cloud_collision_filter=bool(on))

    def _generate(self, request, response) -> None:
        cfg = self.cfg
        if request.num_samples < 1 or request.num_samples > cfg.max_samples:
            raise RequestError(f"num_samples must be in 1..{cfg.max_samples}, got {request.num_samples}")
        if request.arm not in ARM_NAME:
            raise RequestError(f"arm must be Arm.LEFT or Arm.RIGHT, got {request.arm}")
        if request.arm != self.arm_id:
            raise RequestError(f"this generator serves the {ARM_NAME[self.arm_id]} arm, the request is for the "
                               f"{ARM_NAME[request.arm]} arm")
        if request.within_reach and not 0.0 <= request.pregrasp_offset_m <= 1.0:
            raise RequestError(f"pregrasp_offset_m must be in [0, 1] m, got {request.pregrasp_offset_m}")
        frame = request.object_cloud.header.frame_id
        cv.check_frame(frame, cfg.base_frame, "object cloud")
        obj = cv.cloud_to_numpy(request.object_cloud, drop_invalid=False, max_points=MAX_REQUEST_POINTS)
        part = None
        if request.region_cloud.width * request.region_cloud.height > 0:
            cv.check_frame(request.region_cloud.header.frame_id, frame, "region cloud")
            part = cv.cloud_to_numpy(request.region_cloud, drop_invalid=False, max_points=MAX_REQUEST_POINTS)
        with self._lock:
            # the sampling, filters and ranking the in-process stages run too (planning.local)
            cands = generate_candidates(self.model, obj, part, int(request.num_samples), int(request.num_returned),
                                        int(request.seed), self.sampler_cfg, self.cfg.device,
                                        within_reach=(ARM_NAME[self.arm_id], float(request.pregrasp_offset_m))
                                        if request.within_reach else None)
        stamp = cv.stamp_to_ns(request.object_cloud.header.stamp)
        response.grasps = cv.arrays_to_grasps(cands.poses, cands.widths, cands.global_energy, cands.part_energy,
                                              cands.score, int(request.arm), frame, stamp)
        info = cands.info
        response.sampling_time_s = float(info["sample_s"])
        response.status = int(Status.SUCCESS)
        response.message = (f"{len(response.grasps)} of {info['n_sampled']} sampled grasps "
                            f"({'part-guided' if part is not None else 'unconstrained'}) in {info['sample_s']:.2f} s"
                            + ("; too few met the global-energy threshold, the best quarter kept"
                               if info.get("energy_relaxed") else "")
                            + ("; none met the part-energy threshold, ranked by part energy" if info["relaxed"] else "")
                            + (f"; {info['within_reach']} within the {ARM_NAME[self.arm_id]} arm's reach"
                               + (" (none: the best of all returned)" if not info["within_reach"] else "")
                               if "within_reach" in info else ""))


def main(args=None):
    # no publisher of its own and nothing to hand over: exit without rclpy's destroy_node, where
    # Fast DDS has hung holding the GIL (nodes.common.run, skip_destroy)
    raise SystemExit(run(GraspGenerator, multithreaded=True, args=args, skip_destroy=True))


if __name__ == "__main__":
    main()
