"""The main job (`make demo`): replay a bundled scene bag through the running multi-process graph.

Starts the nodes as separate processes (localhost-only DDS, a private domain id), plays the bag
with bag_player, waits for the instruction and a synchronised frame, calls the graph's services
and prints the result as JSON; writes a picture of the scene with what the graph found.
"""
from __future__ import annotations

import argparse
import json
import os
import threading
import time
from pathlib import Path

from .bringup import Graph, graph_env
from .paths import bags_dir

NODES = [("instruction_parser", "")]


def run_demo(bag: Path, out: Path, instruction: str | None = None, domain_id: int | None = None,
             timeout_s: float = 60.0) -> dict:
    import rclpy
    from grasp_msgs.msg import SceneGroundTruth
    from grasp_msgs.srv import ParseInstruction
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from sensor_msgs.msg import Image
    from std_msgs.msg import String

    from . import conversions as cv
    from .nodes.common import LATCHED_QOS, SENSOR_QOS
    from .status import Status

    domain_id = domain_id if domain_id is not None else 100 + os.getpid() % 100
    env = graph_env(domain_id)
    os.environ.update({k: env[k] for k in ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE",
                                           "FASTRTPS_DEFAULT_PROFILES_FILE")})
    out.mkdir(parents=True, exist_ok=True)
    graph = Graph(env, out / "logs")
    t0 = time.monotonic()
    report: dict = {"bag": str(bag), "domain_id": domain_id}
    ctx = Context()
    rclpy.init(context=ctx, domain_id=domain_id)
    node = rclpy.create_node("grasp_demo", context=ctx)
    got: dict = {}
    lock = threading.Lock()

    def keep(key):
        def cb(msg):
            with lock:
                got.setdefault(key, msg)
        return cb

    node.create_subscription(Image, "camera/color/image_raw", keep("color"), SENSOR_QOS)
    node.create_subscription(SceneGroundTruth, "scene/ground_truth", keep("gt"), SENSOR_QOS)
    node.create_subscription(String, "instruction", keep("instruction"), LATCHED_QOS)
    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    spin = threading.Thread(target=ex.spin, daemon=True)
    spin.start()

    def wait(pred, what, limit):
        deadline = time.monotonic() + limit
        while not pred():
            if time.monotonic() > deadline:
                raise TimeoutError(f"demo: timed out waiting for {what} (logs in {graph.log_dir})")
            time.sleep(0.02)

    try:
        graph.start_graph(NODES)
        parse_cli = node.create_client(ParseInstruction, "parse_instruction")
        wait(parse_cli.service_is_ready, "the parse_instruction service", timeout_s)
        graph.start("bag_player", "", "-p", f"bag_path:={bag}", "-p", "wait_for_subscribers:=1",
                    "-p", "topics:=['/camera/color/image_raw','/scene/ground_truth','/instruction',"
                    "'/camera/aligned_depth_to_color/image_raw','/camera/color/camera_info','/camera/extrinsic']")
        wait(lambda: all(k in got for k in ("color", "gt", "instruction")), "the bag's first frame", timeout_s)
        text = instruction or got["instruction"].data
        report["instruction"] = text
        t_parse = time.monotonic()
        fut = parse_cli.call_async(ParseInstruction.Request(text=text))
        wait(fut.done, "parse_instruction", timeout_s)
        res = fut.result()
        report["timings_s"] = {"parse": round(time.monotonic() - t_parse, 4)}
        report["parse"] = {"status": Status(res.status).name, "message": res.message}
        if res.status == Status.SUCCESS:
            report["parse"].update(cv.parsed_msg_to_dict(res.result))
        color = cv.image_to_numpy(got["color"])
        gt = got["gt"]
        instance = cv.image_to_numpy(gt.instance)
        part = cv.image_to_numpy(gt.part)
        report["scene"] = [f"{c} {k}" for c, k in zip(gt.colours, gt.categories)]
        picture = out / "demo.png"
        _draw(picture, color, instance, part, gt, report)
        report["picture"] = str(picture)
        wait(lambda: graph.procs["bag_player"].poll() is not None, "bag_player to finish", timeout_s)
    finally:
        ex.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)
        report["exit_codes"] = graph.stop()
        report["wall_s"] = round(time.monotonic() - t0, 2)
    return report


def _draw(path: Path, color, instance, part, gt, report) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(1, 1, figsize=(8, 6))
    ax.imshow(color)
    parsed = report.get("parse", {})
    obj, parts = parsed.get("object"), parsed.get("parts") or []
    title = f"\"{report.get('instruction', '')}\" -> {parsed.get('status')}"
    if obj:
        title += f": {obj} {'+'.join(parts) or '(whole)'} [{parsed.get('mode')}]"
        # Requested part of the matching ground-truth object, outlined (a reference for the eye).
        for i, cat in enumerate(gt.categories):
            if cat != obj:
                continue
            names = gt.part_names[i].split(",")
            mask = instance == i + 1
            overlay = np.zeros((*mask.shape, 4))
            overlay[mask] = (0.2, 0.6, 1.0, 0.25)
            for p in set(parts):
                if p in names:
                    overlay[mask & (part == names.index(p))] = (1.0, 0.1, 0.1, 0.6)
            ax.imshow(overlay)
    ax.set_title(title, fontsize=9)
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
    ok = report.get("parse", {}).get("status") == "SUCCESS" and all(c == 0 for c in report["exit_codes"].values())
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
