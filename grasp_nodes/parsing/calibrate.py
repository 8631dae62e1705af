"""Threshold sweep of the embedding path on benchmarks/data/parser_calibration.yaml.

    python -m grasp_nodes.parsing.calibrate

The calibration words are disjoint from benchmarks/data/instructions.yaml (both its splits);
each object word is parsed as "pick up the <word>" and each part phrase as "pick up the
<category> by its <phrase>", through the real parser, for a grid of thresholds.  An object is
right when the category matches (or UNKNOWN_OBJECT for a null word), a part when the part
matches (or NO_PART for null).  Prints the best settings; the chosen ones live in embedded.py.
"""
from __future__ import annotations

import itertools

import yaml

from ..paths import project_root
from ..status import Status

DATA = "benchmarks/data/parser_calibration.yaml"


def load(path=None) -> dict:
    with open(path or project_root() / DATA, encoding="utf-8") as fh:
        return yaml.safe_load(fh)


def object_accuracy(parser, objects: dict) -> tuple[float, int, int]:
    """(accuracy, false accepts of null words, right positives)."""
    ok = fa = tp = 0
    for word, gold in objects.items():
        r = parser.parse(f"pick up the {word}")
        if gold is None:
            good = r.status == Status.UNKNOWN_OBJECT
            fa += not good
        else:
            good = r.ok and r.object == gold
            tp += good
        ok += good
    return ok / len(objects), fa, tp


def part_accuracy(parser, parts: list) -> float:
    ok = 0
    for cat, phrase, gold in parts:
        r = parser.parse(f"pick up the {cat} by its {phrase}")
        ok += (r.status == Status.NO_PART) if gold is None else (r.ok and r.parts[:1] == (gold,))
    return ok / len(parts)


def sweep(parser=None, data=None) -> dict:
    from . import EmbeddedParser
    parser = parser or EmbeddedParser()
    data = data or load()
    best_o, best_p = None, None
    for thr, margin in itertools.product([x / 100 for x in range(40, 66, 2)], (0.0, 0.02, 0.04, 0.06)):
        parser.object_threshold, parser.object_margin = thr, margin
        acc, fa, tp = object_accuracy(parser, data["objects"])
        key = (acc, -fa)
        if best_o is None or key > best_o[0]:
            best_o = (key, thr, margin, fa, tp)
    for thr in [x / 100 for x in range(30, 56, 2)]:
        parser.part_threshold = thr
        acc = part_accuracy(parser, data["parts"])
        if best_p is None or acc > best_p[0]:
            best_p = (acc, thr)
    return {"object_acc": best_o[0][0], "object_threshold": best_o[1], "object_margin": best_o[2],
            "object_false_accepts": best_o[3], "object_true_positives": best_o[4],
            "n_objects": len(data["objects"]), "part_acc": best_p[0], "part_threshold": best_p[1],
            "n_parts": len(data["parts"])}


if __name__ == "__main__":
    import torch
    torch.set_num_threads(1)
    print(sweep())
