"""`grasp-nodes`: the offline mirror of the graph's services, plus data tools and benchmarks.

    grasp-nodes parse "pick up the mug by its handle" --json
    grasp-nodes ground --bag bags/mug_handle --object mug --part handle --png masks.png
    grasp-nodes generate --bag bags/mug_handle --object mug --part handle --png grasps.png
    grasp-nodes plan --bag bags/basin_rim "lift the basin with both hands by its rim"
    grasp-nodes scenes --out bags/mug_handle --target mug --instruction "..." --seed 3
    grasp-nodes bench render [--quick]
    grasp-nodes dataset --help
"""
from __future__ import annotations

import argparse
import json
import os
import sys

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("TRANSFORMERS_OFFLINE", "1")


def _cmd_parse(args) -> int:
    from .parsing import make_parser
    kw = {}
    if args.backend == "vlm":
        kw = dict(endpoint=args.endpoint, model=args.model, api_key_env=args.api_key_env, timeout_s=args.timeout)
    parser = make_parser(args.backend, **kw)
    result = parser.parse(args.text)
    if args.json:
        print(json.dumps(result.to_json_dict(), ensure_ascii=False))
    else:
        d = result.to_json_dict()
        print(f"status:  {d['status']} ({d['message']})")
        if result.ok:
            print(f"object:  {d['object']}  attributes: {d['attributes']}")
            print(f"parts:   {d['parts']}  mode: {d['mode']}  arm: {d['arm']}")
            print(f"regions: {d['regions']}  confidence: {d['confidence']:.2f}  backend: {d['backend']}")
    return 0 if result.ok else 1


def _cmd_scenes(args) -> int:
    from .bags.scenebag import write_synthetic_scene_bag
    summary = write_synthetic_scene_bag(args.out, seed=args.seed, target=args.target,
                                        instruction=args.instruction, n_frames=args.frames,
                                        period_s=1.0 / args.rate, n_objects=(args.min_objects, args.max_objects))
    print(json.dumps(summary))
    return 0


def _cmd_ground(args) -> int:
    from .grounding.ground import cli_ground
    check_scene_bag(args.bag)
    check_object(args.object)
    res = cli_ground(args.bag, args.object, args.part, png=args.png, colour=args.colour,
                     position=args.position, split=args.split)
    out = {"status": res.status.name, "message": res.message, "category": res.category,
           "confidence": round(float(res.confidence), 3), "object_points": int(len(res.object_points)),
           "region_points": [int(len(r)) for r in res.region_points]}
    if len(res.object_points):
        out["object_centroid_m"] = [round(float(v), 4) for v in res.object_points.mean(0)]
    print(json.dumps(out))
    return 0 if res.status == 0 else 1


def _cmd_generate(args) -> int:
    import numpy as np

    from .diffusion.model import load_generator
    from .diffusion.sampler import generate
    from .grounding.ground import cli_ground
    from .paths import project_root
    check_scene_bag(args.bag)
    check_object(args.object)
    res = cli_ground(args.bag, args.object, args.part)
    if res.status != 0:
        print(json.dumps({"status": res.status.name, "message": f"grounding: {res.message}"}))
        return 1
    part = res.region_points[0] if args.part else None
    model = load_generator(project_root() / args.checkpoint, args.device)
    cands = generate(model, res.object_points, part, num_samples=args.num_samples, seed=args.seed,
                     device=args.device, mode="unconstrained" if args.unconstrained else None)
    top = cands.top(args.top)
    print(json.dumps({"status": "SUCCESS" if len(cands) else "NO_GRASP", "sampled": cands.n_sampled,
                      "survivors": len(cands), "sampling_s": round(cands.sample_s, 3), "grasps": [
                          {"position_m": np.round(T[:3, 3], 4).tolist(), "approach": np.round(T[:3, 2], 3).tolist(),
                           "width_m": round(float(w), 4), "global_energy": round(float(ge), 3),
                           "part_energy": round(float(pe), 3)}
                          for T, w, ge, pe in zip(top.poses, top.widths, top.global_energy, top.part_energy)]}))
    if args.png:
        _draw_grasps_on_cloud(args.png, res.object_points, part, top.poses, top.widths)
    return 0 if len(cands) else 1


def _draw_grasps_on_cloud(path, cloud, part, poses, widths) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    ax.scatter(*cloud.T, s=1, c="0.6")
    if part is not None and len(part):
        ax.scatter(*part.T, s=2, c="red")
    for T, w in zip(poses, widths):
        c, x, z = T[:3, 3], T[:3, 0], T[:3, 2]
        tips = [c + x * w / 2, c - x * w / 2]
        for tip in tips:
            ax.plot(*np.stack([tip - 0.04 * z, tip + 0.02 * z]).T, c="green", lw=1)
        ax.plot(*np.stack([tips[0] - 0.04 * z, tips[1] - 0.04 * z]).T, c="green", lw=1)
        ax.plot(*np.stack([c - 0.04 * z, c - 0.08 * z]).T, c="green", lw=1)
    ax.set_box_aspect(np.ptp(cloud, axis=0) + 0.05)
    fig.savefig(path, dpi=100)
    plt.close(fig)


class InputError(ValueError):
    """Bad command-line input, found before anything starts: one line, exit 2."""


def check_scene_bag(path) -> None:
    """InputError unless ``path`` is a readable scene bag with colour, depth and camera_info."""
    from .bags.rosbag2 import BagError, BagReader
    from .cellconfig import load_cell_config
    try:
        topics = BagReader(path).topics
    except (BagError, OSError) as e:
        why = " ".join(str(e).split()).removeprefix(f"bag {path}: ")   # one line (YAML errors span several)
        raise InputError(f"cannot read bag {path}: {why}") from None
    tp = load_cell_config().topics.as_dict()
    missing = [k for k in ("color", "depth", "camera_info") if "/" + tp[k].lstrip("/") not in topics]
    if missing:
        raise InputError(f"bag {path} lacks the {', '.join(missing)} topic(s); it has {', '.join(sorted(topics))}")


def check_object(name: str) -> None:
    """InputError unless ``name`` is a category of config/vocabulary.yaml."""
    from .vocabulary import load_vocabulary
    known = load_vocabulary().categories
    if name not in known:
        raise InputError(f"unknown object {name!r}; known: {', '.join(sorted(known))}")


def check_instruction(text: str) -> None:
    """InputError when the offline parser finds no known object in ``text`` (as the graph's
    parse_instruction would answer UNKNOWN_OBJECT, but before any process starts)."""
    os.environ.setdefault("HF_HUB_DISABLE_PROGRESS_BARS", "1")   # the one line, no loading bar before it
    from .parsing import make_parser
    from .status import Status
    res = make_parser("embedded").parse(text)
    if res.status in (Status.UNKNOWN_OBJECT, Status.INVALID_REQUEST):
        raise InputError(f"instruction {text!r}: {res.message}")


def _cmd_plan(args) -> int:
    from pathlib import Path

    from .demo import run_demo
    check_scene_bag(args.bag)
    if args.instruction is not None:
        check_instruction(args.instruction)
    report = run_demo(Path(args.bag), Path(args.out), args.instruction, timeout_s=args.timeout)
    print(json.dumps(report, indent=2))
    return 0 if report.get("status") == "SUCCESS" else 1


def _cmd_bag_repair(args) -> int:
    from .bags import repair_bag
    n = repair_bag(args.path)
    print(f"{args.path}: {n} messages in a complete bag")
    return 0


def _cmd_bench(args) -> int:
    from .bench import BENCHMARKS, run_benchmark
    names = BENCHMARKS if args.name == "all" else [args.name]
    if (args.single_only or args.keep_oracle) and names != ["paper"]:
        raise SystemExit("--single-only and --keep-oracle are options of `bench paper` only")
    opts = {k: True for k in ("single_only", "keep_oracle") if getattr(args, k)}
    for n in names:
        res = run_benchmark(n, quick=args.quick, **opts)
        print(json.dumps(res, indent=2))
    return 0


def build_parser() -> argparse.ArgumentParser:
    from .bench import BENCHMARKS
    ap = argparse.ArgumentParser(prog="grasp-nodes", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)

    p = sub.add_parser("parse", help="parse an instruction (the parse_instruction service, offline)")
    p.add_argument("text")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--backend", choices=["embedded", "vlm"], default="embedded")
    p.add_argument("--endpoint", default="http://127.0.0.1:8000/v1")
    p.add_argument("--model", default="gpt-4o")
    p.add_argument("--api-key-env", default="OPENAI_API_KEY")
    p.add_argument("--timeout", type=float, default=10.0)
    p.set_defaults(func=_cmd_parse)

    p = sub.add_parser("scenes", help="render a synthetic tabletop scene into a scene bag (rosbag2 MCAP)")
    p.add_argument("--out", required=True, help="bag folder to create")
    p.add_argument("--target", required=True, help="target object category")
    p.add_argument("--instruction", required=True)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--frames", type=int, default=3)
    p.add_argument("--rate", type=float, default=10.0, help="frames per second")
    p.add_argument("--min-objects", type=int, default=2)
    p.add_argument("--max-objects", type=int, default=4)
    p.set_defaults(func=_cmd_scenes)

    p = sub.add_parser("ground", help="ground an object and part on a scene bag's first frame (ground_parts, offline)")
    p.add_argument("--bag", required=True)
    p.add_argument("--object", required=True)
    p.add_argument("--part", default="")
    p.add_argument("--colour", default="")
    p.add_argument("--position", default="")
    p.add_argument("--split", default="", choices=["", "half_a", "half_b"])
    p.add_argument("--png", default=None, help="write the masks over the image here")
    p.set_defaults(func=_cmd_ground)

    p = sub.add_parser("generate", help="ground, then sample grasps on the part (generate_grasps, offline)")
    p.add_argument("--bag", required=True)
    p.add_argument("--object", required=True)
    p.add_argument("--part", default="")
    p.add_argument("--num-samples", type=int, default=128)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--top", type=int, default=10)
    p.add_argument("--unconstrained", action="store_true", help="the baseline: no part guidance")
    p.add_argument("--checkpoint", default="weights/diffusion/generator.pt")
    p.add_argument("--device", default="cpu")
    p.add_argument("--png", default=None, help="write the grasps on the cloud here")
    p.set_defaults(func=_cmd_generate)

    p = sub.add_parser("plan", help="run the whole graph on a bag and call plan_grasp (writes a picture)")
    p.add_argument("instruction", nargs="?", default=None, help="default: the bag's /instruction")
    p.add_argument("--bag", required=True)
    p.add_argument("--out", default="plan_out")
    p.add_argument("--timeout", type=float, default=90.0)
    p.set_defaults(func=_cmd_plan)

    p = sub.add_parser("bag-repair", help="make a truncated bag (a killed recorder) complete again, in place")
    p.add_argument("path")
    p.set_defaults(func=_cmd_bag_repair)

    p = sub.add_parser("bench", help="run a benchmark; writes benchmarks/results/NAME.json")
    p.add_argument("name", choices=list(BENCHMARKS) + ["all"])
    p.add_argument("--quick", action="store_true", help="a reduced run that finishes within a minute")
    p.add_argument("--single-only", action="store_true",
                   help="paper: rerun the single-arm trials only, the dual-arm trials and every oracle kept "
                        "from the last full run's benchmarks/results/paper_trials.json (for a single-arm change)")
    p.add_argument("--keep-oracle", action="store_true",
                   help="paper: rerun every method's trials, each scene's oracle kept from the last full run's "
                        "benchmarks/results/paper_trials.json (for a planner change: the oracle reads the mesh)")
    p.set_defaults(func=_cmd_bench)

    sub.add_parser("dataset", help="generate the labelled grasp dataset (grasp-nodes dataset --help)")
    return ap


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["dataset"]:  # its own argument parser takes everything after the word
        from .dataset.generate import main as dataset_main
        return int(dataset_main(argv[1:]) or 0)
    args = build_parser().parse_args(argv)
    from .bags.rosbag2 import BagError
    try:
        return args.func(args)
    except (ValueError, FileNotFoundError, BagError) as e:
        print(f"grasp-nodes {args.cmd}: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
