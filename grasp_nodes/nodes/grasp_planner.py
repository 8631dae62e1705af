"""grasp_planner: service plan_grasp (grasp_msgs/srv/PlanGrasp), the one a task executive calls.

parse_instruction -> ground_parts -> generate_grasps (left_arm/ and right_arm/, in parallel) ->
select_grasp_pair (DUAL) or the arm by reachability (SINGLE) -> solve_ik, falling through the
ranked candidates when IK fails. Every failure has its own status; the answer arrives within the
request's timeout (TIMEOUT, or UNAVAILABLE when a peer's service is not up). The chosen grasps
are published as a latched MarkerArray.
"""
from __future__ import annotations

import threading
import time
from dataclasses import dataclass

import numpy as np
from grasp_msgs.msg import Grasp, ParsedInstruction, RegionSpec, StageTiming
from grasp_msgs.srv import GenerateGrasps, GroundParts, ParseInstruction, PlanGrasp, SelectGraspPair, SolveIK
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.node import Node
from visualization_msgs.msg import Marker, MarkerArray

from .. import conversions as cv
from ..gripper import load_gripper
from ..planning.pairs import reachable_order
from ..planning.single import screen_tiers
from ..status import GraspNodesError, Status
from .common import ARM_NAMES, LATCHED_QOS, SERVICE_QOS, ConfigError, declare, guarded, run

@dataclass(frozen=True)
class PlannerConfig:
    num_samples: int
    num_returned: int
    max_ik_attempts: int
    pregrasp_offset_m: float
    service_wait_s: float
    seed: int
    gripper: str
    generate_retries: int
    screen_single: bool = True
    table_z: float = -0.18

    def validate(self) -> "PlannerConfig":
        if self.num_samples < 1 or self.num_returned < 1 or self.max_ik_attempts < 1:
            raise ConfigError("num_samples, num_returned and max_ik_attempts must be >= 1")
        if not 0 <= self.pregrasp_offset_m < 1 or not self.service_wait_s > 0:
            raise ConfigError("pregrasp_offset_m must be in [0, 1) and service_wait_s > 0")
        if not np.isfinite(self.table_z):
            raise ConfigError(f"table.height_m must be finite, got {self.table_z}")
        return self


def reachable_first(grasps: list) -> list:
    """The candidates in :func:`grasp_nodes.planning.pairs.reachable_order`."""
    if not grasps:
        return []
    order = reachable_order(np.stack([cv.pose_to_matrix(g.pose.pose) for g in grasps]))
    return [grasps[i] for i in order]


class Deadline:
    def __init__(self, timeout_s: float):
        self.t_end = time.monotonic() + timeout_s

    def left(self) -> float:
        return self.t_end - time.monotonic()


class GraspPlanner(Node):
    def __init__(self, **kwargs):
        super().__init__("grasp_planner", **kwargs)
        self.cfg = PlannerConfig(
            num_samples=declare(self, "num_samples", 256, "grasps sampled per arm", int_range=(1, 4096)),
            num_returned=declare(self, "num_returned", 32, "ranked candidates kept per arm", int_range=(1, 4096)),
            max_ik_attempts=declare(self, "max_ik_attempts", 16, "candidates (or pairs) tried for IK",
                                    int_range=(1, 1000)),
            pregrasp_offset_m=declare(self, "pregrasp_offset_m", 0.10, "pre-grasp back-off, m",
                                      float_range=(0.0, 0.99)),
            service_wait_s=declare(self, "service_wait_s", 2.0, "how long to wait for a peer service to appear",
                                   float_range=(0.01, 60.0)),
            seed=declare(self, "seed", 0, "sampling seed given to the generators (0 = random)",
                         int_range=(0, 2**31 - 1)),
            gripper=declare(self, "gripper", "baxter_electric", "gripper model for the markers", read_only=True),
            generate_retries=declare(self, "generate_retries", 2, "new-seed retries when no grasp survives",
                                     int_range=(0, 10)),
            screen_single=declare(self, "screen_single", True, "single-arm: try candidates that are "
                                  "collision-free and force-closed on the object cloud first"),
            table_z=declare(self, "table.height_m", -0.18, "table top (base z, m) for the single-arm screen"),
        ).validate()
        try:
            self.gripper = load_gripper(self.cfg.gripper)
        except (OSError, ValueError) as e:
            raise ConfigError(f"cannot load gripper: {e}") from None
        self.base_frame = declare(self, "base_frame", "base", "frame of the plan", read_only=True)
        clients = ReentrantCallbackGroup()
        self.parse_cli = self.create_client(ParseInstruction, "parse_instruction", callback_group=clients)
        self.ground_cli = self.create_client(GroundParts, "ground_parts", callback_group=clients)
        self.gen_cli = {Grasp.LEFT: self.create_client(GenerateGrasps, "left_arm/generate_grasps",
                                                       callback_group=clients),
                        Grasp.RIGHT: self.create_client(GenerateGrasps, "right_arm/generate_grasps",
                                                        callback_group=clients)}
        self.pair_cli = self.create_client(SelectGraspPair, "select_grasp_pair", callback_group=clients)
        self.ik_cli = self.create_client(SolveIK, "solve_ik", callback_group=clients)
        self.markers = self.create_publisher(MarkerArray, "grasp_markers", LATCHED_QOS)
        self.create_service(PlanGrasp, "plan_grasp", guarded(self, PlanGrasp.Response, self._plan),
                            callback_group=MutuallyExclusiveCallbackGroup(), qos_profile=SERVICE_QOS)
        self.get_logger().info(f"grasp_planner ready: {self.cfg.num_samples} samples/arm, "
                               f"{self.cfg.max_ik_attempts} IK attempts")

    # ------------------------------------------------------------------ plumbing
    def _call(self, cli, request, deadline: Deadline, stage: str):
        """call_async + wait within the deadline; UNAVAILABLE/TIMEOUT/peer status -> GraspNodesError."""
        wait = min(self.cfg.service_wait_s, max(deadline.left(), 0.0))
        if not cli.wait_for_service(timeout_sec=wait):
            if deadline.left() <= 0:
                raise GraspNodesError(Status.TIMEOUT, f"{stage}: deadline passed")
            raise GraspNodesError(Status.UNAVAILABLE, f"{stage}: service {cli.srv_name} is not available")
        fut = cli.call_async(request)
        done = threading.Event()
        fut.add_done_callback(lambda _: done.set())
        if not done.wait(max(deadline.left(), 0.0)):
            cli.remove_pending_request(fut)
            raise GraspNodesError(Status.TIMEOUT, f"{stage}: no answer from {cli.srv_name} within the deadline")
        res = fut.result()
        if res is None:
            raise GraspNodesError(Status.UNAVAILABLE, f"{stage}: {cli.srv_name} failed")
        return res

    def _ok(self, res, stage: str):
        if res.status != Status.SUCCESS:
            raise GraspNodesError(Status(res.status), f"{stage}: {res.message}")
        return res

    # ------------------------------------------------------------------ the pipeline
    def _plan(self, request, response) -> None:
        # (a Python int assigned to the float64 field arrives as a denormal: rejected here too)
        if not 1e-3 <= request.timeout_s < np.inf:
            raise GraspNodesError(Status.INVALID_REQUEST, f"timeout_s must be >= 0.001 s, got {request.timeout_s}")
        dl = Deadline(request.timeout_s)
        timings = []

        def stage(name, fn):
            t = time.monotonic()
            try:
                return fn()
            finally:
                timings.append(StageTiming(stage=name, duration_s=time.monotonic() - t))
                response.timings = list(timings)

        parsed = stage("parse", lambda: self._ok(self._call(
            self.parse_cli, ParseInstruction.Request(text=request.instruction), dl, "parse"), "parse")).result
        response.parsed = parsed
        response.mode = parsed.mode
        regions = list(parsed.regions) or [RegionSpec()]
        ground = stage("ground", lambda: self._ok(self._call(self.ground_cli, GroundParts.Request(
            object=parsed.object, colour=parsed.colour, position=parsed.position, regions=regions), dl, "ground"),
            "ground"))
        if len(ground.region_clouds) != len(regions):
            raise GraspNodesError(Status.INTERNAL, f"ground: {len(ground.region_clouds)} region clouds for "
                                                   f"{len(regions)} regions")
        if parsed.mode == ParsedInstruction.MODE_DUAL:
            grasps, joints = self._plan_dual(ground, dl, stage)
        else:
            grasps, joints = self._plan_single(parsed, ground, dl, stage)
        response.grasps = grasps
        response.grasp_joints = [g for g, _ in joints]
        response.pregrasp_joints = [p for _, p in joints]
        response.timings = timings
        response.status = int(Status.SUCCESS)
        response.message = (f"{'dual' if parsed.mode else 'single'}-arm plan for {parsed.object} "
                            f"({', '.join(ARM_NAMES[g.arm] for g in grasps)}) in "
                            f"{sum(t.duration_s for t in timings):.2f} s")
        self._publish_markers(grasps)

    def _generate(self, arms_regions, ground, dl, stage) -> dict:
        """Call the per-arm generators concurrently; returns arm -> Grasp[] (best first)."""
        out, errors = {}, {}

        def work(arm, region_cloud):
            what = f"generate ({ARM_NAMES[arm]} arm)"
            for attempt in range(1 + self.cfg.generate_retries):
                # a retry (nothing survived the filters) samples again with another seed
                seed = (self.cfg.seed + attempt) if self.cfg.seed else 0
                req = GenerateGrasps.Request(object_cloud=ground.object_cloud, region_cloud=region_cloud,
                                             num_samples=self.cfg.num_samples,
                                             num_returned=self.cfg.num_returned, seed=seed, arm=arm)
                try:
                    res = stage(f"generate_{ARM_NAMES[arm]}", lambda: self._call(self.gen_cli[arm], req, dl, what))
                except GraspNodesError as e:
                    errors[arm] = e
                    return
                if res.status == Status.NO_GRASP and attempt < self.cfg.generate_retries:
                    continue
                try:
                    out[arm] = reachable_first(self._ok(res, what).grasps)
                    errors.pop(arm, None)
                except GraspNodesError as e:
                    errors[arm] = e
                return
        threads = [threading.Thread(target=work, args=ar) for ar in arms_regions]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        if errors:
            raise next(iter(errors.values()))
        return out

    def _ik(self, grasps: list, dl, stage):
        req = SolveIK.Request(targets=[g.pose for g in grasps], arms=[g.arm for g in grasps],
                              pregrasp_offset_m=self.cfg.pregrasp_offset_m)
        return stage("ik", lambda: self._call(self.ik_cli, req, dl, "ik"))

    def _plan_single(self, parsed, ground, dl, stage):
        centroid = cv.cloud_to_numpy(ground.region_clouds[0]).mean(0) if ground.region_clouds[0].width else \
            cv.cloud_to_numpy(ground.object_cloud).mean(0)
        if parsed.arm == ParsedInstruction.ARM_LEFT:
            order = [Grasp.LEFT]
        elif parsed.arm == ParsedInstruction.ARM_RIGHT:
            order = [Grasp.RIGHT]
        else:  # the arm on the object's side first, then the other
            order = [Grasp.LEFT, Grasp.RIGHT] if centroid[1] >= 0 else [Grasp.RIGHT, Grasp.LEFT]
        last = None
        for arm in order:
            cands = self._generate([(arm, ground.region_clouds[0])], ground, dl, stage)[arm]
            if not cands:
                last = GraspNodesError(Status.NO_GRASP, f"no grasp candidates for the {ARM_NAMES[arm]} arm")
                continue
            if self.cfg.screen_single:
                cands = stage("screen", lambda: self._screen(cands, ground))
            for g in cands[: self.cfg.max_ik_attempts]:
                g.arm = arm
                res = self._ik([g], dl, stage)
                if res.status == Status.SUCCESS:
                    return [g], [(res.grasp_joints[0], res.pregrasp_joints[0])]
                if res.status != Status.NO_IK:
                    raise GraspNodesError(Status(res.status), f"ik: {res.message}")
                last = GraspNodesError(Status.NO_IK, f"ik: {res.message}")
        raise last or GraspNodesError(Status.NO_GRASP, "no candidates")

    def _screen(self, cands: list, ground) -> list:
        """Candidates re-ordered by the single-arm screen's tiers (planning.single)."""
        cloud = cv.cloud_to_numpy(ground.object_cloud)
        if len(cloud) < 10:
            return cands
        poses = np.stack([cv.pose_to_matrix(g.pose.pose) for g in cands])
        tiers = screen_tiers(poses, [g.width for g in cands], cloud, self.gripper, self.cfg.table_z)
        return [cands[i] for i in reachable_order(poses, tiers)]

    def _plan_dual(self, ground, dl, stage):
        # the region further to +y (the robot's left) goes to the left arm
        ys = [cv.cloud_to_numpy(c).mean(0)[1] if c.width else 0.0 for c in ground.region_clouds]
        if len(ys) != 2:
            raise GraspNodesError(Status.INTERNAL, f"dual-arm plan needs two regions, got {len(ys)}")
        li, ri = (0, 1) if ys[0] >= ys[1] else (1, 0)
        cands = self._generate([(Grasp.LEFT, ground.region_clouds[li]), (Grasp.RIGHT, ground.region_clouds[ri])],
                               ground, dl, stage)
        left, right = list(cands[Grasp.LEFT]), list(cands[Grasp.RIGHT])
        last = None
        for _ in range(self.cfg.max_ik_attempts):
            sel = stage("select", lambda: self._call(self.pair_cli, SelectGraspPair.Request(
                left_candidates=left, right_candidates=right, object_cloud=ground.object_cloud,
                collision_margin_m=0.01), dl, "select"))
            if sel.status != Status.SUCCESS:
                raise GraspNodesError(Status(sel.status), f"select: {sel.message}")
            pair = [sel.left, sel.right]
            res = self._ik(pair, dl, stage)
            if res.status == Status.SUCCESS:
                return pair, list(zip(res.grasp_joints, res.pregrasp_joints))
            if res.status != Status.NO_IK:
                raise GraspNodesError(Status(res.status), f"ik: {res.message}")
            last = GraspNodesError(Status.NO_IK, f"ik: {res.message}")
            # drop the grasp of the arm that failed (both if unclear) and select again
            failed = [a for a in ("left", "right") if a in res.message] or ["left", "right"]
            if "left" in failed:
                left = [g for g in left if g.pose != sel.left.pose]
            if "right" in failed:
                right = [g for g in right if g.pose != sel.right.pose]
            if not left or not right:
                break
        raise last or GraspNodesError(Status.NO_IK, "no reachable pair")

    def _publish_markers(self, grasps) -> None:
        arr = MarkerArray()
        for k, g in enumerate(grasps):
            T = cv.pose_to_matrix(g.pose.pose)
            for b, (ext, Tb) in enumerate(self.gripper.collision_boxes(g.width)):
                m = Marker(type=Marker.CUBE, action=Marker.ADD, ns=f"grasp_{ARM_NAMES.get(g.arm, 'arm')}", id=10 * k + b)
                m.header = g.pose.header
                m.pose = cv.matrix_to_pose(T @ Tb)
                m.scale.x, m.scale.y, m.scale.z = (float(v) for v in ext)
                m.color.r, m.color.g, m.color.b, m.color.a = (0.1, 0.8, 0.2, 0.8) if g.arm == Grasp.LEFT else \
                    (0.2, 0.4, 1.0, 0.8)
                arr.markers.append(m)
        self.markers.publish(arr)


def main(args=None):
    raise SystemExit(run(GraspPlanner, multithreaded=True, args=args))


if __name__ == "__main__":
    main()
