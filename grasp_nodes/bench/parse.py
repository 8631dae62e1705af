"""Parser benchmark: accuracy per field and latency on benchmarks/data/instructions.yaml.

Fields are scored as follows: object and status on every instruction; parts, mode and arm
only where a SUCCESS is expected (their payload is meaningless otherwise); all_fields_acc
requires every applicable field to match.  Latency: one full warm-up pass (loads MiniLM and
fills the phrase cache), then ``cold_*`` = the first timed pass with a fresh phrase cache
(only the vocabulary index kept) and ``median_ms``/``p90_ms`` = a second pass (steady state).
"""
from __future__ import annotations

import os
import statistics
import time

import yaml

from ..paths import project_root

DATA = "benchmarks/data/instructions.yaml"
#: the hand-written held-out set of session 6 (split "fresh"), kept apart from DATA and the
#: calibration set: written before that session's parser changes, nothing tuned on it
FRESH = "benchmarks/data/instructions_fresh.yaml"
#: the independent sets of session 18 (splits "indep_dev", "indep_test"): written by a writer who
#: saw only the label space and the labelling conventions (no parser code, no other set), dealt
#: at random into a development part (its misses may be read and worked on) and a test part
#: (scored, its items never read while changing the parser); docs/parser.md
#: ... and session 19's second set, all development (split "indep2_dev"), by another writer apart
INDEP = ("benchmarks/data/instructions_indep_dev.yaml", "benchmarks/data/instructions_indep_test.yaml",
         "benchmarks/data/instructions_indep2_dev.yaml")
INDEP_SPLITS = ("indep_dev", "indep_test", "indep2_dev")


def load_set(path=None) -> list[dict]:
    """The evaluation set: ``path``, or DATA, FRESH and the INDEP sets together."""
    items = []
    for p in ([path] if path else [project_root() / f for f in (DATA, FRESH, *INDEP)]):
        with open(p, encoding="utf-8") as fh:
            items += yaml.safe_load(fh)["instructions"]
    return items


def score(item: dict, r) -> dict[str, bool]:
    d = r.to_json_dict()
    ok = {"object": d["object"] == (item["object"] or ""), "status": d["status"] == item["status"]}
    if item["status"] == "SUCCESS":
        ok["parts"] = d["parts"] == list(item["parts"])
        ok["mode"] = d["mode"] == item["mode"]
        ok["arm"] = d["arm"] == item["arm"]
    for k, v in (item.get("attributes") or {}).items():
        ok[f"attr_{k}"] = d["attributes"].get(k) == v
    return ok


def _acc(rows, field):
    vals = [r[field] for r in rows if field in r]
    return round(sum(vals) / len(vals), 4) if vals else None


def _pct(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(round(q * (len(xs) - 1))))]


def evaluate(parser, items: list[dict]) -> tuple[dict, list[dict]]:
    rows, fails = [], []
    for it in items:
        r = parser.parse(it["text"])
        ok = score(it, r)
        core = [v for k, v in ok.items() if not k.startswith("attr_")]
        ok["all"] = all(core)
        ok["split"] = it.get("split", "main")
        rows.append(ok)
        if not ok["all"]:
            fails.append({"split": ok["split"], "text": it["text"], "expected": {k: it[k] for k in
                          ("object", "parts", "mode", "arm", "status")}, "got": r.to_json_dict()})
    out = {}
    # the unprefixed figures: DATA and FRESH (as before the independent sets came)
    own = [r for r in rows if r["split"] not in INDEP_SPLITS]
    out["n"] = len(own)
    for f in ("object", "parts", "mode", "arm", "status"):
        out[f"{f}_acc"] = _acc(own, f)
    out["all_fields_acc"] = _acc(own, "all")
    attr = [v for r in own for k, v in r.items() if k.startswith("attr_")]
    out["attributes_acc"] = round(sum(attr) / len(attr), 4) if attr else None
    for split in ("main", "heldout", "fresh", *INDEP_SPLITS):
        sub = [r for r in rows if r["split"] == split]
        out[f"{split}_n"] = len(sub)
        for f in ("object", "parts", "mode", "all", *(("arm", "status") if split in INDEP_SPLITS else ())):
            key = f"{split}_{'all_fields' if f == 'all' else f}_acc"
            out[key] = _acc(sub, f)
    return out, fails


def run(quick: bool = False) -> dict:
    import torch
    torch.set_num_threads(1)
    from ..parsing import EmbeddedParser
    items = load_set()
    if quick:
        items = items[:60]
    parser = EmbeddedParser()
    t0 = time.perf_counter()
    parser.warm_up()
    warm_s = time.perf_counter() - t0
    acc, fails = evaluate(parser, items)                 # pass 1 = warm-up + accuracy
    emb = parser.embedder
    emb._cache.clear()                                   # cold phrase cache, model loaded
    cold = []
    for it in items:
        t = time.perf_counter()
        parser.parse(it["text"])
        cold.append((time.perf_counter() - t) * 1e3)
    warm = []
    for it in items:
        t = time.perf_counter()
        parser.parse(it["text"])
        warm.append((time.perf_counter() - t) * 1e3)
    res = {**acc, "timed_n": len(items),
           "median_ms": round(statistics.median(warm), 3), "p90_ms": round(_pct(warm, 0.9), 3),
           "max_ms": round(max(warm), 3),
           "cold_median_ms": round(statistics.median(cold), 3),
           "cold_p90_ms": round(_pct(cold, 0.9), 3), "cold_max_ms": round(max(cold), 3),
           "warm_up_s": round(warm_s, 2), "torch_threads": torch.get_num_threads(),
           "n_failures": sum(f["split"] not in INDEP_SPLITS for f in fails)}
    if os.environ.get("GRASP_NODES_BENCH_VERBOSE"):     # print every miss with what came back,
        for f in fails:                                  # except the independent test part's
            if f["split"] != "indep_test":
                print(f)
    return res
