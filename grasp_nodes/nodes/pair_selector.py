"""pair_selector: service select_grasp_pair (grasp_msgs/srv/SelectGraspPair).

Energy thresholds, inter-gripper collision (FCL, real gripper boxes, safety margin), 4-contact
force closure on the object cloud, then the pair with the largest spacing on the surface.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from grasp_msgs.srv import SelectGraspPair
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.node import Node

from .. import conversions as cv
from ..gripper import load_gripper
from ..planning import Candidates, PairConfig, select_pair
from ..planning.local import pair_config_for
from ..status import Arm, GraspNodesError, Status
from .common import SERVICE_QOS, ConfigError, NodeParameters, RequestError, guarded, run


@dataclass(frozen=True)
class SelectorConfig:
    gripper: str
    pair: PairConfig

    def validate(self) -> "SelectorConfig":
        try:
            self.pair.validate()
        except ValueError as e:
            raise ConfigError(str(e)) from None
        return self


class PairSelector(Node):
    def __init__(self, **kwargs):
        super().__init__("pair_selector", **kwargs)
        params = NodeParameters(self)
        self.cfg = SelectorConfig(
            gripper=params.read_only("gripper", "gripper model name"),
            pair=PairConfig(
                max_global_energy=params.dynamic("max_global_energy", "default global energy threshold",
                                                 field="pair.max_global_energy"),
                max_part_energy=params.dynamic("max_part_energy", "default part energy threshold",
                                               field="pair.max_part_energy"),
                friction=params.dynamic("friction", "friction coefficient of the finger pads", field="pair.friction",
                                        float_range=(0.01, 3.0)),
                max_pairs=params.dynamic("max_pairs", "most pairs examined", field="pair.max_pairs",
                                         int_range=(1, 1_000_000)),
                min_load_factor=params.dynamic("min_load_factor", "times its weight a pair must carry (with a "
                                               "mass in the request)", field="pair.min_load_factor",
                                               float_range=(0.01, 100.0)),
                fallback_load_factor=params.dynamic("fallback_load_factor", "when no pair carries min_load_factor: "
                                                    "the pairs that carry this many times the weight (>= "
                                                    "min_load_factor: none)", field="pair.fallback_load_factor",
                                                    float_range=(0.01, 100.0)),
            ),
        ).validate()
        try:
            self.gripper = load_gripper(self.cfg.gripper)
        except (OSError, ValueError) as e:
            raise ConfigError(f"cannot load gripper: {e}") from None
        self.create_service(SelectGraspPair, "select_grasp_pair",
                            guarded(self, SelectGraspPair.Response, self._select),
                            callback_group=MutuallyExclusiveCallbackGroup(), qos_profile=SERVICE_QOS)
        self.get_logger().info(f"pair_selector ready: gripper {self.gripper.name}, "
                               f"friction {self.cfg.pair.friction}")

    def _select(self, request, response) -> None:
        left = cv.grasps_to_arrays(request.left_candidates)
        right = cv.grasps_to_arrays(request.right_candidates)
        cloud = cv.cloud_to_numpy(request.object_cloud, drop_invalid=False)
        frame = request.object_cloud.header.frame_id
        for name, side, arm in (("left", left, Arm.LEFT), ("right", right, Arm.RIGHT)):
            if side["frame_id"] and side["frame_id"] != frame:
                raise GraspNodesError(Status.INVALID_REQUEST,
                                      f"candidates in frame {side['frame_id']!r}, cloud in {frame!r}")
            wrong = int(np.count_nonzero(side["arm"] != arm))
            if wrong:
                raise RequestError(f"{wrong} of the {name}_candidates are not for the {name} arm (Grasp.arm)")
        if not 0 <= request.object_mass_kg < 100:
            raise RequestError(f"object_mass_kg must be in [0, 100) kg, got {request.object_mass_kg}")
        if not 1 <= request.max_results <= 1000:
            raise RequestError(f"max_results must be in 1..1000, got {request.max_results}")
        cfg = pair_config_for(self.cfg.pair, request.collision_margin_m, request.max_global_energy,
                              request.max_part_energy, request.object_mass_kg, request.max_results)
        res = select_pair(Candidates(left["poses"], left["widths"], left["global_energy"], left["part_energy"]),
                          Candidates(right["poses"], right["widths"], right["global_energy"], right["part_energy"]),
                          cloud, self.gripper, cfg)
        response.left_index, response.right_index = int(res.left), int(res.right)
        response.left_indices = [int(a) for a, _ in res.ranked]
        response.right_indices = [int(b) for _, b in res.ranked]
        response.left = request.left_candidates[res.left]
        response.right = request.right_candidates[res.right]
        response.left.arm, response.right.arm = Arm.LEFT, Arm.RIGHT
        response.spacing_m = res.spacing_m
        response.pairs_considered = res.pairs_considered
        response.rejected_energy = res.rejected_energy
        response.rejected_collision = res.rejected_collision
        response.rejected_force_closure = res.rejected_force_closure
        response.rejected_load = res.rejected_load
        response.load_factor = float(res.load_factor)
        response.status = int(Status.SUCCESS)
        response.message = (f"pair ({res.left}, {res.right}) spacing {res.spacing_m:.3f} m, "
                            f"epsilon {res.epsilon:.4f}"
                            + (f"; no pair carries {cfg.min_load_factor:g} x the weight, this one "
                               f"{res.load_factor:.2f} x" if res.load_fallback else ""))


def main(args=None):
    raise SystemExit(run(PairSelector, multithreaded=True, args=args))


if __name__ == "__main__":
    main()
