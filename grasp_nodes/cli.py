"""`grasp-nodes`: the offline mirror of the graph's services, plus data tools and benchmarks.

    grasp-nodes parse "pick up the mug by its handle" --json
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


def _cmd_bag_repair(args) -> int:
    from .bags import repair_bag
    n = repair_bag(args.path)
    print(f"{args.path}: {n} messages in a complete bag")
    return 0


def _cmd_bench(args) -> int:
    from .bench import BENCHMARKS, run_benchmark
    names = BENCHMARKS if args.name == "all" else [args.name]
    for n in names:
        res = run_benchmark(n, quick=args.quick)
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

    p = sub.add_parser("bag-repair", help="make a truncated bag (a killed recorder) complete again, in place")
    p.add_argument("path")
    p.set_defaults(func=_cmd_bag_repair)

    p = sub.add_parser("bench", help="run a benchmark; writes benchmarks/results/NAME.json")
    p.add_argument("name", choices=list(BENCHMARKS) + ["all"])
    p.add_argument("--quick", action="store_true", help="a reduced run that finishes within a minute")
    p.set_defaults(func=_cmd_bench)

    sub.add_parser("dataset", help="generate the labelled grasp dataset (grasp-nodes dataset --help)")
    return ap


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["dataset"]:  # its own argument parser takes everything after the word
        from .dataset.generate import main as dataset_main
        return int(dataset_main(argv[1:]) or 0)
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, FileNotFoundError) as e:
        print(f"grasp-nodes {args.cmd}: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
