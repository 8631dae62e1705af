"""grasp_planner: service plan_grasp (grasp_msgs/srv/PlanGrasp), the one a task executive calls.

A thin adapter: the policy is :class:`grasp_nodes.planning.pipeline.Planner` (the same object
the CLI and every benchmark run); this node gives it stages that call the graph's services
(parse_instruction, ground_parts, left_arm/ and right_arm/generate_grasps in parallel,
select_grasp_pair, solve_ik). Every failure has its own status. The chosen grasps are
published as a latched MarkerArray (cleared as each plan starts and when it fails).

Two front ends on the one Planner and one bounded queue (:class:`PlanQueue`): plans run one at a
time in arrival order (they share the graph's services), at most ``max_queued`` wait behind the
running one. Every request is stamped on arrival and its deadline (``timeout_s``) counts from
then, waiting included; it is answered by that deadline plus OVERRUN_BOUND_S (TIMEOUT if the plan
is not done: a waiting request leaves the queue, a running plan is stopped), never dropped.

* service ``plan_grasp`` (grasp_msgs/srv/PlanGrasp): the callback is a coroutine, so the
  executor takes every request at once; one that finds the queue full is answered BUSY at once.
* action ``plan_grasp`` (grasp_msgs/action/PlanGrasp): feedback names the running stage and its
  elapsed time; a cancel is honoured while queued, between stages and while a stage waits on a
  peer (the planner stops waiting and answers CANCELED within about FEEDBACK_PERIOD_S). At most
  MAX_GOALS goals are held and a goal that finds them (or the queue) full is rejected at once.

A peer never seen up gets ``service_wait_s`` to appear (it may be starting), then UNAVAILABLE;
one seen before and unseen for GONE_S (DDS drops a dead participant after its 2 s lease,
config/dds/) answers UNAVAILABLE, at once for the next request, not at the deadline.
"""
from __future__ import annotations

import threading
import time
from dataclasses import dataclass

import numpy as np
from grasp_msgs.msg import Grasp, ParsedInstruction, RegionSpec, StageTiming
from grasp_msgs.action import PlanGrasp as PlanGraspAction
from grasp_msgs.srv import GenerateGrasps, GroundParts, ParseInstruction, PlanGrasp, SelectGraspPair, SolveIK
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.node import Node
from rclpy.task import Future
from sensor_msgs.msg import JointState
from visualization_msgs.msg import Marker, MarkerArray

from .. import conversions as cv
from ..gripper import load_gripper
from ..kinematics import load_cell_model
from ..kinematics.ik import TargetSolution
from ..planning.admission import QUEUED, Job, PlanQueue
from ..planning.pipeline import ArmCandidates, Deadline, Grounded, PairChoice, PlanResult, Planner, PlannerConfig
from ..status import ARM_ID, ARM_NAME, GraspNodesError, Status
from ..textcheck import text_error
from .common import ADMISSION_QOS, LATCHED_QOS, ConfigError, NodeParameters, answer_error, run

MAX_GOALS = 3               # action goals held at once (1 running + 2 waiting); the next is rejected
FEEDBACK_PERIOD_S = 0.1     # feedback period, and how often a waiting call looks at the cancel flag
                            # and at its peer's presence
MAX_INSTRUCTION = 4096      # characters
MAX_TIMEOUT_S = 3600.0
# The promise (docs/reliability.md): an answer leaves the node at most this long after the
# request's deadline. The queue answers for a plan still running REAPER_GRACE_S after it; the
# rest is the executor's and the machine's latency (the graph tests measure the whole of it).
OVERRUN_BOUND_S = 0.5
REAPER_GRACE_S = 0.1
# A peer seen before and unseen this long is gone (UNAVAILABLE). DDS drops a dead node after its
# participant lease (config/dds/fastdds_localhost.xml: 2 s); a live node on a starved machine
# can miss its lease too and is found again within a few announcements: shorter than this, the
# call waits for it and sends the request again.
GONE_S = 1.0
# The executor's threads: each held goal blocks one, the service one, and replies to the
# planner's own service calls need the rest.
EXECUTOR_THREADS = MAX_GOALS + 5
# The approach trajectory (pre-grasp -> grasp): a joint-space line of TRAJECTORY_POINTS points,
# its duration set by the joint that needs longest at APPROACH_SPEED_SCALE x its URDF velocity
# limit (slow near the object), at least MIN_APPROACH_S.
TRAJECTORY_POINTS = 5
APPROACH_SPEED_SCALE = 0.25
MIN_APPROACH_S = 0.5


def approach_trajectory(q_pre: np.ndarray, q_grasp: np.ndarray, v_max: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(K,n) positions from q_pre to q_grasp (radians) and their (K,) times, seconds."""
    T = max(MIN_APPROACH_S, float(np.max(np.abs(q_grasp - q_pre) / (APPROACH_SPEED_SCALE * v_max))))
    s = np.linspace(0.0, 1.0, TRAJECTORY_POINTS)
    return q_pre + s[:, None] * (q_grasp - q_pre), s * T


@dataclass(frozen=True)
class NodeConfig:
    planner: PlannerConfig
    service_wait_s: float
    gripper: str
    base_frame: str
    max_queued: int

    def validate(self) -> "NodeConfig":
        try:
            self.planner.validate()
        except ValueError as e:
            raise ConfigError(str(e)) from None
        if not self.service_wait_s > 0:
            raise ConfigError("service_wait_s must be > 0")
        if not 0 <= self.max_queued <= 1000:
            raise ConfigError(f"max_queued must be in 0..1000, got {self.max_queued}")
        return self


def request_error(instruction, timeout_s) -> str | None:
    """Why a plan request (service or goal) is invalid, or None: the instruction's text rule
    (grasp_nodes.textcheck) and a finite deadline in [0.001, 3600] s."""
    why = text_error(instruction, "instruction", MAX_INSTRUCTION, whitespace=True)
    if why is not None:
        return why
    # (NaN fails both comparisons; a Python int assigned to the float64 field arrives as a denormal)
    if not 1e-3 <= timeout_s <= MAX_TIMEOUT_S:
        return f"timeout_s must be in [0.001, {MAX_TIMEOUT_S:g}] s, got {timeout_s}"
    return None


class ServiceStages:
    """The planner's stages as calls to the graph's services (call_async within the deadline)."""
    parallel_generation = True

    def __init__(self, node: "GraspPlanner"):
        self.node = node
        g = ReentrantCallbackGroup()
        self.parse_cli = node.create_client(ParseInstruction, "parse_instruction", callback_group=g)
        self.ground_cli = node.create_client(GroundParts, "ground_parts", callback_group=g)
        self.gen_cli = {a: node.create_client(GenerateGrasps, f"{a}_arm/generate_grasps", callback_group=g)
                        for a in ARM_ID}
        self.pair_cli = node.create_client(SelectGraspPair, "select_grasp_pair", callback_group=g)
        self.ik_cli = node.create_client(SolveIK, "solve_ik", callback_group=g)
        self.seen: set[str] = set()                  # services seen up once
        self.gone_since: dict[str, float] = {}       # seen, and unseen since (time.monotonic())

    def _call(self, cli, request, deadline: Deadline, stage: str, ok=(Status.SUCCESS,)):
        """call_async + wait within the deadline; UNAVAILABLE / TIMEOUT / the peer's status
        (unless in ``ok``) -> GraspNodesError.

        The peer's presence is looked at every FEEDBACK_PERIOD_S. Never seen yet: it gets
        ``service_wait_s`` to appear (a node still starting). Seen before and unseen for
        GONE_S: UNAVAILABLE at once (a dead node, dropped by DDS after its lease). Unseen for
        less (a discovery flap on a loaded machine; the answer may have been lost in it): the
        request is sent again when the peer is back. A cancel stops the wait; a peer that was
        computing finishes its call and its late answer is dropped."""
        name, t_call = cli.srv_name, time.monotonic()
        fut, done = None, threading.Event()
        while True:
            now = time.monotonic()
            if cli.service_is_ready():
                self.seen.add(name)
                self.gone_since.pop(name, None)
                if fut is None:
                    fut, done = cli.call_async(request), threading.Event()
                    fut.add_done_callback(lambda _, d=done: d.set())
            else:
                if fut is not None:
                    cli.remove_pending_request(fut)
                    fut = None
                if name in self.seen:
                    if now - self.gone_since.setdefault(name, now) >= GONE_S:
                        raise GraspNodesError(Status.UNAVAILABLE, f"{stage}: service {name} is gone "
                                                                  f"(unseen for {GONE_S:g} s)")
                elif now - t_call >= self.node.cfg.service_wait_s:
                    raise GraspNodesError(Status.UNAVAILABLE, f"{stage}: service {name} is not available")
            wait = min(FEEDBACK_PERIOD_S, max(deadline.left(), 0.0))
            if fut is not None and done.wait(wait):
                break
            if fut is None:
                time.sleep(wait)
            if deadline.cancelled() or deadline.left() <= 0:
                if fut is not None:
                    cli.remove_pending_request(fut)
                if deadline.cancelled():
                    raise GraspNodesError(Status.CANCELED, f"{stage}: canceled while waiting for {name}")
                raise GraspNodesError(Status.TIMEOUT, f"{stage}: no answer from {name} within the deadline")
        res = fut.result()
        if res is None:
            raise GraspNodesError(Status.UNAVAILABLE, f"{stage}: {cli.srv_name} failed")
        if res.status not in ok:
            raise GraspNodesError(Status(res.status), f"{stage}: {res.message}")
        return res

    def parse(self, text, deadline):
        res = self._call(self.parse_cli, ParseInstruction.Request(text=text), deadline, "parse")
        return cv.parsed_msg_to_result(res.result)

    def ground(self, parsed, regions, deadline):
        att = parsed.attributes
        req = GroundParts.Request(object=parsed.object, colour=att.get("colour") or "",
                                  position=att.get("position") or "",
                                  regions=[RegionSpec(part=r.part or "", split=r.split or "", part_instance=-1)
                                           for r in regions],
                                  max_frame_age_s=float(deadline.max_frame_age_s))
        res = self._call(self.ground_cli, req, deadline, "ground")
        return Grounded(cv.cloud_to_numpy(res.object_cloud), tuple(cv.cloud_to_numpy(c) for c in res.region_clouds),
                        res.category, cv.stamp_to_ns(res.header.stamp),
                        viewpoint=np.array([res.viewpoint.x, res.viewpoint.y, res.viewpoint.z]))

    def generate(self, arm, grounded, region, seed, num_samples, num_returned, deadline, reach_offset_m=None):
        f = self.node.cfg.base_frame
        req = GenerateGrasps.Request(object_cloud=cv.numpy_to_cloud(grounded.object_points, f, grounded.stamp_ns),
                                     region_cloud=cv.numpy_to_cloud(grounded.region_points[region], f,
                                                                    grounded.stamp_ns),
                                     num_samples=num_samples,
                                     num_returned=num_returned, seed=seed, arm=ARM_ID[arm],
                                     within_reach=reach_offset_m is not None,
                                     pregrasp_offset_m=float(reach_offset_m or 0.0))
        res = self._call(self.gen_cli[arm], req, deadline, f"generate ({arm} arm)")
        a = cv.grasps_to_arrays(res.grasps)
        return ArmCandidates(a["poses"], a["widths"], a["global_energy"], a["part_energy"], a["score"])

    def _grasps(self, c: ArmCandidates, arm: str) -> list:
        return cv.arrays_to_grasps(c.poses, c.widths, c.global_energy, c.part_energy, c.score, ARM_ID[arm],
                                   self.node.cfg.base_frame, 0)

    def select(self, left, right, grounded, ask, deadline):
        cloud = cv.numpy_to_cloud(grounded.object_points, self.node.cfg.base_frame, grounded.stamp_ns)
        req = SelectGraspPair.Request(left_candidates=self._grasps(left, "left"),
                                      right_candidates=self._grasps(right, "right"),
                                      object_cloud=cloud, collision_margin_m=float(ask.collision_margin_m),
                                      object_mass_kg=float(ask.object_mass_kg), max_results=int(ask.max_results))
        res = self._call(self.pair_cli, req, deadline, "select")
        return [PairChoice(int(a), int(b)) for a, b in zip(res.left_indices, res.right_indices)]

    def solve_ik(self, targets, pregrasp_offset_m, deadline):
        f = self.node.cfg.base_frame
        req = SolveIK.Request(targets=[cv.matrix_to_pose_stamped(T, f, 0) for _, T in targets],
                              arms=[ARM_ID[a] for a, _ in targets], pregrasp_offset_m=float(pregrasp_offset_m))
        res = self._call(self.ik_cli, req, deadline, "ik", ok=(Status.SUCCESS, Status.NO_IK))
        if len(res.results) != len(targets):
            raise GraspNodesError(Status.INTERNAL, f"ik: {len(res.results)} verdicts for {len(targets)} targets")
        joints = list(zip(res.grasp_joints, res.pregrasp_joints)) if res.status == Status.SUCCESS else []
        out = []
        for k, ((arm, _), r) in enumerate(zip(targets, res.results)):
            # joints come only with a SUCCESS response: in a NO_IK one, a solved target has its
            # verdict and no joints (the planner reads only the verdicts of a failed pair)
            gj, pj = joints[k] if joints else (JointState(), JointState())
            out.append(TargetSolution(arm, r.status == Status.SUCCESS, r.failure, r.at, tuple(r.collision),
                                      np.asarray(gj.position, float), np.asarray(pj.position, float),
                                      r.position_error_m, r.orientation_error_rad, tuple(gj.name)))
        return out


class GraspPlanner(Node):
    def __init__(self, **kwargs):
        super().__init__("grasp_planner", **kwargs)
        params = NodeParameters(self)

        def policy(name, description, **ranges):
            # a planner parameter: checked as a PlannerConfig, applied by rebuilding the Planner
            return params.dynamic(name, description, field=f"planner.{name}", apply=lambda _: self._rebuild(),
                                  **ranges)
        self.cfg = NodeConfig(
            planner=PlannerConfig(
                num_samples=policy("num_samples", "grasps sampled per arm", int_range=(1, 4096)),
                num_returned=policy("num_returned", "ranked candidates kept per arm", int_range=(1, 4096)),
                max_ik_attempts=policy("max_ik_attempts", "candidates (or pairs) tried for IK", int_range=(1, 1000)),
                pregrasp_offset_m=policy("pregrasp_offset_m", "pre-grasp back-off, m", float_range=(0.0, 0.99)),
                seed=policy("seed", "sampling seed given to the generators (0 = random)", int_range=(0, 2**31 - 1)),
                generate_retries=policy("generate_retries", "new-seed retries when no grasp survives",
                                        int_range=(0, 10)),
                screen_single=policy("screen_single", "single-arm: try candidates that are collision-free and "
                                     "force-closed on the object cloud first"),
                collision_margin_m=policy("collision_margin_m", "gripper-gripper clearance asked of the pair "
                                          "selection, m", float_range=(0.0, 0.49)),
                max_frame_age_s=policy("max_frame_age_s", "plan only on a camera frame that arrived at most this "
                                       "long ago, s (0 = any age)", float_range=(0.0, 3600.0)),
                table_z=params.table().height_m,
            ),
            service_wait_s=params.dynamic("service_wait_s", "how long a call waits for an absent peer service "
                                          "to appear, s", field="service_wait_s", float_range=(0.01, 60.0)),
            gripper=params.read_only("gripper", "gripper model"),
            base_frame=params.read_only("base_frame", "frame of the plan"),
            max_queued=params.read_only("max_queued", "plan requests that may wait behind the running one; "
                                        "the next is answered BUSY (a goal: rejected)", int_range=(0, 1000)),
        ).validate()
        try:
            gripper = load_gripper(self.cfg.gripper)
        except (OSError, ValueError) as e:
            raise ConfigError(f"cannot load gripper: {e}") from None
        self.gripper = gripper
        cell = load_cell_model(self.cfg.gripper, with_collisions=False)
        self.v_max = {arm: np.asarray(cell.model.velocityLimit[cell.arm_v_idx[arm]], float) for arm in ARM_ID}
        self.stages = ServiceStages(self)
        self.planner = Planner(self.cfg.planner, self.stages, gripper)
        self.markers = self.create_publisher(MarkerArray, "grasp_markers", LATCHED_QOS)
        self.queue = PlanQueue(self.cfg.max_queued, self._expired, grace_s=REAPER_GRACE_S)
        # wakes the executor when a plan ends on the queue's threads: a waiting service
        # coroutine is resumed when the executor next wakes
        self._wake = self.create_guard_condition(lambda: None)
        self.create_service(PlanGrasp, "plan_grasp", self._plan_service, callback_group=ReentrantCallbackGroup(),
                            qos_profile=ADMISSION_QOS)
        self._goals_lock = threading.Lock()
        self._goals = 0                          # goals accepted and not yet finished
        self._arrival: dict[bytes, float] = {}   # goal id -> arrival, time.monotonic()
        self.action = ActionServer(self, PlanGraspAction, "plan_grasp", execute_callback=self._execute,
                                   goal_callback=self._on_goal, handle_accepted_callback=self._on_accepted,
                                   cancel_callback=lambda _: CancelResponse.ACCEPT,
                                   callback_group=ReentrantCallbackGroup())
        self.get_logger().info(f"grasp_planner ready: {self.cfg.planner.num_samples} samples/arm, "
                               f"{self.cfg.planner.max_ik_attempts} IK attempts, frames at most "
                               f"{self.cfg.planner.max_frame_age_s} s old, {self.cfg.max_queued} requests queued")

    def _rebuild(self) -> None:
        """A policy parameter was set: the next plan uses a Planner with the new config (a plan
        in progress keeps the one it started with)."""
        self.planner = Planner(self.cfg.planner, self.stages, self.gripper)

    def close(self) -> None:
        """At shutdown: stop the queue's threads; requests still waiting are answered UNAVAILABLE."""
        self.queue.close(lambda job: PlanResult(Status.UNAVAILABLE, "the planner is shutting down"))

    # -------------------------------------------------------------- the queue
    def _work(self, instruction: str, on_stage=None):
        """The job's work: one plan, on the queue's worker thread; never raises."""
        def work(job: Job) -> PlanResult:
            self._publish_markers([])
            try:
                return self.planner.plan(instruction, job.deadline - job.arrival, start=job.arrival,
                                         cancelled=job.cancelled, on_stage=on_stage)
            except Exception as e:  # noqa: BLE001 - a bug of ours: the request still gets its answer
                self.get_logger().error(f"plan failed: {type(e).__name__}: {e}")
                return PlanResult(Status.INTERNAL, f"internal error: {type(e).__name__}: {e}")
        return work

    @staticmethod
    def _expired(job: Job, where: str) -> PlanResult:
        if where == QUEUED:
            return PlanResult(Status.TIMEOUT, f"deadline passed while queued ({job.ahead} request(s) ahead)")
        return PlanResult(Status.TIMEOUT, "deadline passed while planning; the plan was stopped")

    def _busy(self) -> str:
        return (f"busy: {self.queue.waiting} plan request(s) waiting (max_queued {self.cfg.max_queued}); "
                f"retry after a back-off")

    # -------------------------------------------------------------- the service
    async def _plan_service(self, request, response):
        """Stamp, check, queue (BUSY when full), await the answer: the executor keeps taking
        requests meanwhile (a coroutine holds no thread while it waits)."""
        t0 = time.monotonic()
        try:
            why = request_error(request.instruction, request.timeout_s)
            if why is not None:
                raise GraspNodesError(Status.INVALID_REQUEST, why)
            done = Future()

            def on_done(res):
                done.set_result(res)
                self._wake.trigger()
            if not self.queue.submit(Job(t0, request.timeout_s, self._work(request.instruction), on_done)):
                raise GraspNodesError(Status.BUSY, self._busy())
            self._fill(await done, response)
        except Exception as e:  # noqa: BLE001 - the callback boundary must answer
            answer_error(self, response, e)
        return response

    # -------------------------------------------------------------- the action
    def _on_goal(self, goal) -> GoalResponse:
        with self._goals_lock:
            if self._goals >= MAX_GOALS or not self.queue.has_room():
                self.get_logger().warning(f"plan_grasp goal rejected: {self._goals} goals held (max {MAX_GOALS}), "
                                          f"{self.queue.waiting} requests waiting (max {self.cfg.max_queued})")
                return GoalResponse.REJECT
            self._goals += 1
        return GoalResponse.ACCEPT

    def _on_accepted(self, goal_handle) -> None:
        self._arrival[bytes(goal_handle.goal_id.uuid)] = time.monotonic()
        goal_handle.execute()

    def _execute(self, goal_handle):
        t0 = self._arrival.pop(bytes(goal_handle.goal_id.uuid), time.monotonic())
        result = PlanGraspAction.Result()
        try:
            self._run_goal(goal_handle, t0, result)
        except Exception as e:  # noqa: BLE001 - the goal must end with a result, never hang
            answer_error(self, result, e)
        finally:
            with self._goals_lock:
                self._goals -= 1
        if result.status == Status.SUCCESS:
            goal_handle.succeed()
        elif result.status == Status.CANCELED and goal_handle.is_cancel_requested:
            goal_handle.canceled()
        else:
            goal_handle.abort()
        return result

    def _run_goal(self, goal_handle, t0: float, result) -> None:
        goal = goal_handle.request
        why = request_error(goal.instruction, goal.timeout_s)
        if why is not None:
            raise GraspNodesError(Status.INVALID_REQUEST, why)
        stage = {"name": "queued", "t": t0}

        def feedback():
            now = time.monotonic()
            goal_handle.publish_feedback(PlanGraspAction.Feedback(
                stage=stage["name"], stage_elapsed_s=now - stage["t"], elapsed_s=now - t0))

        def on_stage(name):
            stage["name"], stage["t"] = name, time.monotonic()
            feedback()
        out: dict = {}
        finished = threading.Event()

        def on_done(res):
            out["res"] = res
            finished.set()
        job = Job(t0, goal.timeout_s, self._work(goal.instruction, on_stage), on_done,
                  cancel_requested=lambda: goal_handle.is_cancel_requested)
        if not self.queue.submit(job):
            raise GraspNodesError(Status.BUSY, self._busy())
        # feedback ("queued" while waiting) until the queue answers; a cancel of a waiting goal
        # takes it out of the queue, a running one is stopped by the planner (job.cancelled())
        while not finished.wait(FEEDBACK_PERIOD_S):
            feedback()
            if goal_handle.is_cancel_requested and self.queue.withdraw(job):
                job.finish(PlanResult(Status.CANCELED, "canceled while queued"))
        self._fill(out["res"], result)

    # -------------------------------------------------------------- the result
    def _fill(self, res, response) -> None:
        """PlanResult -> a PlanGrasp service response or action result (same fields); markers."""
        response.status, response.message = int(res.status), res.message
        response.timings = [StageTiming(stage=s, duration_s=float(t)) for s, t in res.timings]
        if res.parsed is not None:
            response.parsed = cv.parse_result_to_msg(res.parsed)
            response.mode = response.parsed.mode
        if not res.ok:
            self._publish_markers([])
            return
        stamp = res.grounded.stamp_ns if res.grounded is not None else 0
        f = self.cfg.base_frame
        response.grasps = [Grasp(pose=cv.matrix_to_pose_stamped(g.pose, f, stamp), width=g.width, arm=ARM_ID[g.arm],
                                 global_energy=g.global_energy, part_energy=g.part_energy, score=g.score)
                           for g in res.grasps]
        response.grasp_joints = [self._joint_state(s.joint_names, s.grasp_q, stamp) for s in res.solutions]
        response.pregrasp_joints = [self._joint_state(s.joint_names, s.pregrasp_q, stamp) for s in res.solutions]
        response.trajectories = [cv.joint_trajectory(s.joint_names, *approach_trajectory(
            np.asarray(s.pregrasp_q, float), np.asarray(s.grasp_q, float), self.v_max[s.arm]), f, stamp)
            for s in res.solutions]
        self._publish_markers(response.grasps)

    def _joint_state(self, names, q, stamp_ns) -> JointState:
        js = JointState(name=list(names), position=[float(v) for v in q])
        js.header = cv.make_header(self.cfg.base_frame, stamp_ns)
        return js

    def _publish_markers(self, grasps) -> None:
        arr = MarkerArray(markers=[Marker(action=Marker.DELETEALL)])
        for k, g in enumerate(grasps):
            T = cv.pose_to_matrix(g.pose.pose)
            side = ARM_NAME[g.arm]
            for b, (ext, Tb) in enumerate(self.gripper.collision_boxes(g.width)):
                m = Marker(type=Marker.CUBE, action=Marker.ADD, ns=f"grasp_{side}", id=10 * k + b)
                m.header = g.pose.header
                m.pose = cv.matrix_to_pose(T @ Tb)
                m.scale.x, m.scale.y, m.scale.z = (float(v) for v in ext)
                m.color.r, m.color.g, m.color.b, m.color.a = (0.1, 0.8, 0.2, 0.8) if side == "left" else \
                    (0.2, 0.4, 1.0, 0.8)
                arr.markers.append(m)
        self.markers.publish(arr)


def main(args=None):
    raise SystemExit(run(GraspPlanner, multithreaded=EXECUTOR_THREADS, args=args))


if __name__ == "__main__":
    main()
