"""The main job (`make demo`): replay a bundled scene bag through the running multi-process graph.

Starts every node of the graph as its own process (localhost-only DDS, a private domain id),
loops the bag with bag_player, calls plan_grasp with the bag's instruction, prints the plan as
JSON (grasps, joint solutions, stage timings) and writes a picture of the planned grippers.
"""
from __future__ import annotations

import argparse
import json
import os
import threading
import time
from pathlib import Path

from .bringup import GRAPH as NODES
from .bringup import Graph, graph_env
from .paths import bags_dir
from .status import ARM_NAME, Arm


class GraphSession:
    """The whole graph running as processes with a bag looping through it, and a client.

        with GraphSession(bag, log_dir) as s:
            res = s.plan("pick up the mug by its handle", timeout_s=30)
    """

    def __init__(self, bag: Path, log_dir: Path, domain_id: int | None = None, timeout_s: float = 90.0,
                 params: dict[str, list[str]] | None = None):
        self.bag, self.log_dir, self.timeout_s = Path(bag), Path(log_dir), timeout_s
        self.params = params or {}   # executable -> ["name:=value", ...] overrides of config/cell.yaml
        self.domain_id = domain_id if domain_id is not None else 100 + os.getpid() % 100
        self.graph = Graph(graph_env(self.domain_id), self.log_dir)
        self.got: dict = {}
        self.tf_static: list = []          # every /tf_static message received (graph and bag)
        self.allow_dead: set[str] = set()   # nodes a caller stops on purpose (fault tests)

    def unclean_exits(self, tail_chars: int = 4000) -> dict:
        """After the session: {process: (exit code, its log's tail)} for every process that did
        not exit 0 (a node killed at teardown leaves every thread's stack at its log's end,
        bringup's SIGUSR1 before the SIGKILL), so a failing check shows where it hung."""
        out = {}
        for k, c in getattr(self, "exit_codes", {}).items():
            if c != 0:
                log = self.log_dir / f"{k.replace('/', '_')}.log"
                out[k] = (c, log.read_text(errors="replace")[-tail_chars:] if log.is_file() else "(no log)")
        return out

    def _wait(self, pred, what, limit):
        deadline = time.monotonic() + limit
        while not pred():
            dead = {k: v for k, v in self.graph.dead().items() if k not in self.allow_dead}
            if dead:
                raise RuntimeError(f"node(s) exited {dead} while waiting for {what} (logs in {self.log_dir})")
            if time.monotonic() > deadline:
                raise TimeoutError(f"timed out waiting for {what} (logs in {self.log_dir})")
            time.sleep(0.02)

    def __enter__(self) -> "GraphSession":
        import rclpy
        from grasp_msgs.msg import SceneGroundTruth
        from grasp_msgs.srv import (GenerateGrasps, GroundParts, ParseInstruction, PlanGrasp, SelectGraspPair,
                                    SolveIK)
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor
        from sensor_msgs.msg import CameraInfo, Image
        from std_msgs.msg import String
        from tf2_msgs.msg import TFMessage

        from .nodes.cell_description import TF_STATIC_QOS
        from .nodes.common import LATCHED_QOS, SENSOR_QOS
        self.ctx = Context()
        rclpy.init(context=self.ctx, domain_id=self.domain_id)
        self.node = rclpy.create_node("grasp_demo", context=self.ctx)
        lock = threading.Lock()

        def keep(key):
            def cb(msg):
                with lock:
                    self.got.setdefault(key, msg)
            return cb

        self.node.create_subscription(Image, "camera/color/image_raw", keep("color"), SENSOR_QOS)
        self.node.create_subscription(CameraInfo, "camera/color/camera_info", keep("info"), LATCHED_QOS)
        self.node.create_subscription(SceneGroundTruth, "scene/ground_truth", keep("gt"), SENSOR_QOS)
        self.node.create_subscription(String, "instruction", keep("instruction"), LATCHED_QOS)
        # what RViz / Foxglove read: the cell's frames and URDF (cell_description), latched
        self.node.create_subscription(TFMessage, "/tf_static", lambda m: self.tf_static.append(m), TF_STATIC_QOS)
        self.node.create_subscription(String, "robot_description", keep("robot_description"), LATCHED_QOS)
        self.ex = SingleThreadedExecutor(context=self.ctx)
        self.ex.add_node(self.node)
        self._spin = threading.Thread(target=self.ex.spin, daemon=True)
        self._spin.start()
        try:
            self.graph.start_graph(NODES, self.params)
            self.plan_cli = self.node.create_client(PlanGrasp, "plan_grasp")
            # every node is up when its service is (the parser loads its embedding model first)
            peers = [self.node.create_client(s, n) for s, n in (
                (ParseInstruction, "parse_instruction"), (GroundParts, "ground_parts"),
                (GenerateGrasps, "left_arm/generate_grasps"), (GenerateGrasps, "right_arm/generate_grasps"),
                (SelectGraspPair, "select_grasp_pair"), (SolveIK, "solve_ik"))] + [self.plan_cli]
            for cli in peers:
                self._wait(cli.service_is_ready, f"the {cli.srv_name} service", self.timeout_s)
            self._ground_cli = peers[1]
            self._play(self.bag)
        except BaseException:
            self.__exit__(None, None, None)
            raise
        return self

    def _play(self, bag: Path) -> None:
        """Loop ``bag`` (so the grounding node always has a recent synchronised frame) and wait
        until part_grounding holds one of its frames."""
        from grasp_msgs.srv import GroundParts

        from .bags.scenebag import read_scene_frames
        from .conversions import stamp_to_ns
        from .status import Status
        stamps = {f.stamp_ns for f in read_scene_frames(bag)}
        for key in ("color", "info", "gt", "instruction"):     # the bag's; the graph's stay
            self.got.pop(key, None)
        self.graph.start("bag_player", "", "-p", f"bag_path:={bag}", "-p", "loop:=true",
                         "-p", "exit_when_done:=false")
        self._wait(lambda: all(k in self.got for k in ("color", "info", "gt", "instruction",
                                                       "robot_description")) and self.tf_static,
                   "the bag's first frame, /tf_static and robot_description", self.timeout_s)

        # part_grounding discovers the player on its own time: wait until it holds a frame of
        # this bag (by stamp: a bag switched to must not be planned on the last one's frame)
        def grounding_has_frame():
            fut = self._ground_cli.call_async(GroundParts.Request(object=""))
            self._wait(fut.done, "ground_parts", 10.0)
            r = fut.result()
            if r.status == Status.NO_DATA or stamp_to_ns(r.header.stamp) not in stamps:
                time.sleep(0.1)
                return False
            return True
        self._wait(grounding_has_frame, f"part_grounding to receive a synchronised frame of {bag.name}",
                   self.timeout_s)
        self.bag = Path(bag)

    def switch_bag(self, bag: Path) -> int:
        """Replay another bag through the running graph: stop the player (returns its exit
        code), start one on ``bag`` and wait until part_grounding holds a frame of it."""
        code = self.graph.stop_one("bag_player")
        self._play(Path(bag))
        return code

    def plan(self, text: str | None = None, timeout_s: float | None = None):
        from grasp_msgs.srv import PlanGrasp

        from .textcheck import text_error
        timeout_s = float(timeout_s or self.timeout_s)
        # a NUL would be cut off on the way (rosidl C strings): refuse what the planner cannot see
        if text is not None and "\x00" in text:
            raise ValueError(text_error(text, "instruction", len(text), whitespace=True))
        fut = self.plan_cli.call_async(PlanGrasp.Request(instruction=text or self.got["instruction"].data,
                                                         timeout_s=timeout_s))
        self._wait(fut.done, "plan_grasp", timeout_s + 10)
        return fut.result()

    def __exit__(self, *exc) -> None:
        import rclpy
        if hasattr(self, "ex"):
            # the spin thread must be out of its wait set before the node's entities go: an
            # entity destroyed under a wait set being built has deadlocked rclpy (GIL held)
            self.ex.shutdown(timeout_sec=5.0)
            self._spin.join(timeout=5.0)
            self.node.destroy_node()
        rclpy.try_shutdown(context=self.ctx)
        self.exit_codes = self.graph.stop()


def run_demo(bag: Path, out: Path, instruction: str | None = None, domain_id: int | None = None,
             timeout_s: float = 90.0, attempts_max: int = 3) -> dict:
    """Start the whole graph, loop the bag through it, call plan_grasp (again, up to
    ``attempts_max`` times, while it fails), print the plan and draw the result."""
    from . import conversions as cv
    from .cellconfig import load_cell_config
    from .status import Status

    out.mkdir(parents=True, exist_ok=True)
    t0 = time.monotonic()
    session = GraphSession(bag, out / "logs", domain_id, timeout_s)
    report: dict = {"bag": str(bag), "domain_id": session.domain_id}
    try:
        with session as s:
            text = instruction or s.got["instruction"].data
            report["instruction"] = text
            # like a task executive, try again (new samples, a newer frame) when a plan fails
            attempts = []
            for _ in range(attempts_max):
                t_plan = time.monotonic()
                res = s.plan(text)
                attempts.append({"status": Status(res.status).name, "message": res.message,
                                 "wall_s": round(time.monotonic() - t_plan, 3)})
                if res.status == Status.SUCCESS:
                    break
            report["attempts"] = attempts
            report["plan_wall_s"] = attempts[-1]["wall_s"]
            report.update(plan_to_dict(res))
            gt = s.got["gt"]
            report["scene"] = [f"{c} {k}" for c, k in zip(gt.colours, gt.categories)]
            picture = out / "demo.png"
            draw_plan(picture, cv.image_to_numpy(s.got["color"]), cv.camera_info_to_intrinsics(s.got["info"]),
                      load_cell_config().camera.T_base_camera, res, gt, report)
            report["picture"] = str(picture)
    finally:
        report["exit_codes"] = getattr(session, "exit_codes", {})
        report["wall_s"] = round(time.monotonic() - t0, 2)
    return report


def plan_to_dict(res) -> dict:
    """A PlanGrasp response as a plain dict (what the demo prints)."""
    from . import conversions as cv
    from .status import Status
    d = {"status": Status(res.status).name, "message": res.message,
         "mode": "dual" if res.mode else "single",
         "parsed": cv.parsed_msg_to_dict(res.parsed) if res.parsed.object else None,
         "timings_s": {t.stage: round(t.duration_s, 4) for t in res.timings}}
    if res.status == Status.SUCCESS:
        d["grasps"] = []
        for g, gj, pj in zip(res.grasps, res.grasp_joints, res.pregrasp_joints):
            p, q = g.pose.pose.position, g.pose.pose.orientation
            d["grasps"].append({
                "arm": ARM_NAME[g.arm], "frame": g.pose.header.frame_id,
                "position_m": [round(p.x, 4), round(p.y, 4), round(p.z, 4)],
                "orientation_xyzw": [round(q.x, 4), round(q.y, 4), round(q.z, 4), round(q.w, 4)],
                "width_m": round(g.width, 6), "global_energy": round(g.global_energy, 3),
                "part_energy": round(g.part_energy, 3), "score": round(g.score, 3),
                "grasp_joints": dict(zip(gj.name, [round(v, 4) for v in gj.position])),
                "pregrasp_joints": dict(zip(pj.name, [round(v, 4) for v in pj.position]))})
    return d


def draw_plan(path: Path, color, intr, T_base_camera, res, gt, report) -> None:
    """The colour image with the requested part outlined (ground truth, for the eye) and the
    planned grippers (their collision boxes) projected into it."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from . import conversions as cv
    from .gripper import load_gripper

    fig, ax = plt.subplots(1, 1, figsize=(9, 7))
    ax.imshow(color)
    parsed = report.get("parsed") or {}
    obj, parts = parsed.get("object"), parsed.get("parts") or []
    instance, part = cv.image_to_numpy(gt.instance), cv.image_to_numpy(gt.part)
    overlay = np.zeros((*instance.shape, 4))
    for i, cat in enumerate(gt.categories):
        if cat == obj:
            names = gt.part_names[i].split(",")
            for p in set(parts):
                if p in names:
                    overlay[(instance == i + 1) & (part == names.index(p))] = (1.0, 0.9, 0.1, 0.45)
    ax.imshow(overlay)
    T_cam_base = np.linalg.inv(T_base_camera)
    gripper = load_gripper("baxter_electric")
    edges = [(0, 1), (1, 3), (3, 2), (2, 0), (4, 5), (5, 7), (7, 6), (6, 4), (0, 4), (1, 5), (2, 6), (3, 7)]
    corners = np.array([[sx, sy, sz] for sx in (-0.5, 0.5) for sy in (-0.5, 0.5) for sz in (-0.5, 0.5)])
    for g in res.grasps:
        T = cv.pose_to_matrix(g.pose.pose)
        colour = "lime" if g.arm == Arm.LEFT else "deepskyblue"
        for ext, Tb in gripper.collision_boxes(g.width):
            P = (T @ Tb)[:3, :3] @ (corners * ext).T + (T @ Tb)[:3, 3:4]
            C = T_cam_base[:3, :3] @ P + T_cam_base[:3, 3:4]
            uv = np.stack([intr.fx * C[0] / C[2] + intr.cx, intr.fy * C[1] / C[2] + intr.cy])
            for a, b in edges:
                ax.plot(uv[0, [a, b]], uv[1, [a, b]], color=colour, lw=1.2)
        ax.plot([], [], color=colour, label=f"{ARM_NAME[g.arm]} arm, score {g.score:.2f}")
    title = f"\"{report.get('instruction', '')}\" -> {report.get('status')}"
    if obj:
        title += f": {obj} {'+'.join(parts) or '(whole)'} [{report.get('mode')}]"
    ax.set_title(title, fontsize=9)
    if res.grasps:
        ax.legend(loc="lower right", fontsize=8)
    ax.set_xlim(0, color.shape[1])
    ax.set_ylim(color.shape[0], 0)
    ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bag", type=Path, default=bags_dir() / "mug_handle")
    ap.add_argument("--instruction", default=None, help="override the bag's instruction")
    ap.add_argument("--out", type=Path, default=Path("demo_out"))
    ap.add_argument("--timeout", type=float, default=90.0)
    args = ap.parse_args(argv)
    report = run_demo(args.bag, args.out, args.instruction, timeout_s=args.timeout)
    print(json.dumps(report, indent=2))
    ok = report.get("status") == "SUCCESS" and all(c == 0 for c in report["exit_codes"].values())
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
