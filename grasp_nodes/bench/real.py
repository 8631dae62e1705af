"""`grasp-nodes bench real`: the shipped pipeline on scenes whose target is a REAL mesh.

The real-mesh validation set (``grasp_nodes.realset``, docs/realset.md; VALIDATION ONLY, never
trained or calibrated on) gives 20 part-labelled ObjectInstances in 9 vocabulary categories.
Each scene is ``compose_scene`` with ``target_object=`` the real mesh: the same draws as the
procedural scene of the seed (1-3 procedural distractors of other categories, random yaw and
position, footprints inside the table and apart, everything resting on the table top; a
two-handed target staged for both arms). Before that the real mesh is turned about z so the
part its staging faces lies where the library's instance of the category has it
(:func:`canonical_yaw`: the laptop's screen, modelled at +y, goes to the library's -x).

Per scene, exactly as ``bench paper``'s trial: the frame rendered with D435-like depth noise
(the scene seed), the category's instruction (``tasks.SINGLE``/``tasks.DUAL``; the bowl and
the tray, which have none there, get one here in the same style), and the methods ``ours``
and ``ours_gt`` planned by the shipped planner (``paper.run_method``: config/cell.yaml's
planner on the in-process stages, the scene seed) and executed in the MuJoCo judge
(``paper._execute``). Single vs dual by the parsed mode of the instruction.

Grounding, as ``bench grounding`` measures it, with the grounder the planner uses: the frame
segmented with its settings, the target's cluster matched by majority of the render's
instance labels (``grounding._match``); category accuracy = the network's argmax category of
that cluster (an unsegmented target counts as wrong); part IoU = per point of that cluster,
the requested part predicted given the true category against the render's part labels,
pooled per category (``real_part_iou`` = the mean over categories). ``ground_on_target``:
the share of the points the planner's grounding returned that are the target's (the
selection picked the right object).

Scene seeds ``SEED_BASE + 1000 * mesh_index + i`` (mesh_index in config/realset.yaml's order),
disjoint from ``bench paper``'s (tasks.SEED_BASE = 20261213 + 1000 * task). Full run: 5 scenes
per mesh; ``--quick``: the first mesh of each category, 1 scene. Needs the realset cache
(``make realset``); without it ``run`` raises.
"""
from __future__ import annotations

import time
from collections import Counter
from dataclasses import replace

import numpy as np

from . import paper
from .grounding import confidence_calibration
from .tasks import DUAL, SINGLE

SEED_BASE = 30_000_000
SCENES_PER_MESH = 5
METHODS = ("ours", "ours_gt")
#: Instructions for the realset categories that ``tasks`` has none for (the vocabulary's
#: default part; the tray is ``large``: both hands).
EXTRA_INSTRUCTIONS = {
    "bowl": "pick up the bowl by its rim",
    "tray": "lift the tray with both hands by its handles",
}
#: The part whose direction the staging of a two-handed target relies on (scenes.STAGE_YAW).
STAGING_PART = {"laptop": "screen", "tray": "handle", "pot": "handle"}


def instruction(category: str) -> str:
    for table in (SINGLE, DUAL, EXTRA_INSTRUCTIONS):
        if category in table:
            return table[category]
    raise KeyError(f"no bench instruction for category {category!r}")


def scene_seed(mesh_index: int, index: int) -> int:
    return SEED_BASE + 1000 * mesh_index + index


# ------------------------------------------------------------------------- the real target in a scene
def _part_direction(obj, part: str) -> float | None:
    """Angle (rad) in the object's xy of the first instance of ``part`` from the footprint's
    bounding-box centre; None when the object has no such part."""
    if part not in obj.part_names:
        return None
    lab = obj.part_names.index(part)
    m = obj.face_part == lab
    if not m.any():
        return None
    m &= obj.face_part_instance == obj.face_part_instance[m].min()
    c = obj.vertices[obj.faces[m]].reshape(-1, 3).mean(0)[:2]
    fp = obj.footprint()
    d = c - 0.5 * (fp.min(0) + fp.max(0))
    return float(np.arctan2(d[1], d[0]))


def canonical_yaw(obj, reference=None) -> float:
    """The turn about z (a multiple of 90 deg) that puts ``obj``'s staging part
    (``STAGING_PART``) where ``reference`` (default: the library's instance of the category)
    has it; 0 for a category without one."""
    part = STAGING_PART.get(obj.category)
    if part is None:
        return 0.0
    if reference is None:
        from ..objects import make_object
        reference = make_object(obj.category, 0)
    a, b = _part_direction(obj, part), _part_direction(reference, part)
    if a is None or b is None:
        return 0.0
    q = np.pi / 2
    return float(np.round((b - a) / q) * q) % (2 * np.pi)


def yawed(obj, yaw: float):
    """``obj`` turned by ``yaw`` about z, footprint re-centred on the origin (still on z=0):
    vertices, convex pieces, COM and inertia (about the COM) together."""
    if abs(yaw) < 1e-12:
        return obj
    c, s = np.cos(yaw), np.sin(yaw)
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    V = obj.vertices @ R.T
    lo, hi = V.min(0), V.max(0)
    t = -np.array([0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.0])
    return replace(obj, vertices=V + t, convex_pieces=[np.asarray(p) @ R.T + t for p in obj.convex_pieces],
                   com=R @ np.asarray(obj.com) + t, inertia=R @ np.asarray(obj.inertia) @ R.T,
                   params={**obj.params, "bench_yaw_deg": round(float(np.degrees(yaw)), 3)})


def real_scene(obj, seed: int, cell=None):
    """The benchmark scene of real target ``obj`` (canonically turned) at ``seed``: placed as
    ``tasks.paper_scene`` places a procedural target (same object count range)."""
    from ..cellconfig import load_cell_config
    from ..scenes import compose_scene
    return compose_scene(seed, n_objects=(2, 4), cell=cell or load_cell_config(),
                         target_object=yawed(obj, canonical_yaw(obj)))


# ------------------------------------------------------------------------- grounding metrics
def _grounding_metrics(scene, frame, part: str) -> dict:
    """Category and requested-part grounding of the target by the planner's grounder (see
    the module docstring)."""
    from ..grounding.ground import region_confidence
    from ..grounding.model import part_space
    from ..grounding.segment import segment_frame
    from .grounding import _match
    g, cam = paper._CTX["grounder"], paper._CTX["cell"].camera
    obj = scene.objects[0]
    out = {"segmented": False, "predicted_category": "", "part_inter": 0, "part_union": 0, "part_confidence": None}
    seg = segment_frame(frame.depth, frame.color, cam, frame.T_base_camera, g.seg_cfg, g.table_height_hint)
    k = _match(seg, frame.instance, len(scene.objects)).get(0)
    if k is None:
        return out
    c = seg.clusters[k]
    probs = g.predictor.classify([(q.points, q.colors, seg.table_height) for q in seg.clusters])
    names = list(g.vocab.category_names)
    pred = g.predictor.predict(c.points, c.colors, seg.table_height, obj.category)
    space = part_space(g.vocab)
    on_target = frame.instance.ravel()[c.pixels] == 1
    truth = np.where(on_target, frame.part.ravel()[c.pixels] == obj.part_label(part), False)
    hit = pred.labels == space.index(part)
    # how sure the network is of the region it labels as the part (the grounder's confidence)
    conf = region_confidence(pred.part_probs, np.flatnonzero(hit), space.index(part))
    out.update(segmented=True, predicted_category=names[int(np.argmax(probs[k]))],
               part_inter=int((hit & truth).sum()), part_union=int((hit | truth).sum()),
               part_confidence=round(conf, 4) if np.isfinite(conf) else None)
    return out


def _on_target(memo: dict, frame) -> float | None:
    """Share of the planner's grounded object points that are the target's (None when the
    grounding failed)."""
    from scipy.spatial import cKDTree
    from ..scenes.render import backproject
    grounded = [v for key, (v, err) in memo.items() if key[:2] == ("ground", "node") and err is None]
    if not grounded:
        return None
    truth = backproject(frame.depth, paper._CTX["cell"].camera, mask=frame.instance == 1, frame="base")
    if not len(truth):
        return 0.0
    d, _ = cKDTree(truth).query(np.asarray(grounded[0].object_points, float), k=1)
    return round(float(np.mean(d < 2e-3)), 4)


# ------------------------------------------------------------------------- one scene
def _trial(mesh_id: str, obj, seed: int) -> dict:
    from ..planning.local import Frame
    from ..scenes import render_frame
    cell, base = paper._CTX["cell"], paper._CTX["stages"]
    text = instruction(obj.category)
    parsed = base.parser.parse(text)
    cat = base.grounder.vocab.categories[obj.category]
    part = (parsed.parts[0] if parsed.ok and parsed.parts else None) or cat.default_part or ""
    large = bool(cat.large)
    mode = parsed.mode if parsed.ok and parsed.mode in ("single", "dual") else ("dual" if large else "single")
    scene = real_scene(obj, seed, cell)
    frame = render_frame(scene, cell.camera, rng=np.random.default_rng(seed))
    base.frame = Frame(frame.color, frame.depth, cell.camera, frame.T_base_camera)
    row = {"mesh": mesh_id, "category": obj.category, "seed": seed, "mode": mode, "text": text, "part": part,
           "parsed_object": parsed.object if parsed.ok else "", "n_objects": len(scene.objects),
           **_grounding_metrics(scene, frame, part)}
    memo: dict = {}
    for m in METHODS:
        res, o = paper.run_method(m, base, memo, scene, frame, seed, text)
        row[m] = {**o.__dict__, "message": "" if res.ok else str(res.message)[:240]}
        if m == "ours":
            row["ground_on_target"] = _on_target(memo, frame)
    row["oracle"] = _oracle(scene, mode, part)
    return row


def _oracle(scene, mode: str, part: str) -> dict:
    """The judge's ceiling on this scene: ``bench.oracle.oracle_search`` (the true mesh and
    part labels, antipodal sampling, IK, the same judge) on the requested part, with the first
    step of its search ladder only (2048 samples, 256 IK attempts, 32 trials): the full ladder
    took up to 6 min on one real bowl scene (42 k faces, no grasp holds), so here the oracle
    is a lower bound of the ceiling, as ``bench paper``'s was in sessions 4-7."""
    from .oracle import SEARCH_LADDER, oracle_search
    r = oracle_search(scene, mode, part, ladder=SEARCH_LADDER[:1])
    return {"success": bool(r["success"]), "reason": r["reason"], "level": r["level"], "wall_s": r["wall_s"]}


# ------------------------------------------------------------------------- aggregation
def _mean(xs) -> float | None:
    xs = [float(x) for x in xs if x is not None]
    return round(float(np.mean(xs)), 3) if xs else None


def _iou(rows) -> float | None:
    union = sum(r["part_union"] for r in rows if r["segmented"])
    return round(sum(r["part_inter"] for r in rows if r["segmented"]) / union, 3) if union else None


def _group(rows: list[dict]) -> dict:
    """Grounding and per-method rates of a group of rows (one mode: a category or a mesh);
    the per-method rates are ``paper.summarise``'s."""
    s = paper.summarise(rows, METHODS, METHODS)
    mode = rows[0]["mode"]
    out = {"mode": mode, "n": len(rows),
           "category_accuracy": _mean(r["predicted_category"] == r["category"] for r in rows),
           "segmented": _mean(r["segmented"] for r in rows), "part_iou": _iou(rows),
           "ground_on_target": _mean(r["ground_on_target"] for r in rows)}
    for m in METHODS:
        out[m] = {k: s[f"{mode}_{k}_{m}"] for k in ("gsr", "cfr", "part_force", "part_hit", "lifted", "stages")}
    out["oracle"] = _mean(r["oracle"]["success"] for r in rows if "oracle" in r)
    return out


def summarise(rows: list[dict]) -> dict:
    """Flat headline keys (``real_*``) and per-category / per-mesh breakdowns of trial rows."""
    if not rows:
        raise ValueError("no trial rows to summarise")
    s = paper.summarise(rows, METHODS, METHODS)
    cats = sorted({r["category"] for r in rows})
    per_cat = {c: _group([r for r in rows if r["category"] == c]) for c in cats}
    out = {"real_scenes": len(rows), "real_meshes": len({r["mesh"] for r in rows}), "real_categories": len(cats),
           "real_category_accuracy": _mean(r["predicted_category"] == r["category"] for r in rows),
           "real_part_iou": _mean(per_cat[c]["part_iou"] for c in cats),
           "real_part_iou_pooled": _iou(rows),
           "real_segmented_rate": _mean(r["segmented"] for r in rows),
           "real_ground_on_target": _mean(r["ground_on_target"] for r in rows),
           "real_parse_correct": _mean(r["parsed_object"] == r["category"] for r in rows),
           **{f"real_{k}": v for k, v in confidence_calibration(
               [(r["part_confidence"], r["part_inter"] / r["part_union"]) for r in rows
                if r.get("part_confidence") is not None and r["part_union"]]).items()},
           "real_category_confusions": dict(Counter(f"{r['category']}->{r['predicted_category'] or 'unsegmented'}"
                                                    for r in rows if r["predicted_category"] != r["category"]))}
    for mode in ("single", "dual"):
        out[f"real_{mode}_scenes"] = s.get(f"{mode}_trials", 0)
        for m in METHODS:
            for k in ("gsr", "cfr", "part_force", "part_hit", "gsr_by_part_rays", "lifted", "cfr_executed", "stages", "plan_median_s"):
                out[f"real_{mode}_{k}_{m}"] = s.get(f"{mode}_{k}_{m}")
        # the judge's ceiling on the same scenes (bench.oracle), and each method's share of it
        mine = [r for r in rows if r["mode"] == mode and "oracle" in r]
        oracle = float(np.mean([r["oracle"]["success"] for r in mine])) if mine else None
        out[f"real_oracle_{mode}"] = None if oracle is None else round(oracle, 3)
        out[f"real_oracle_{mode}_reasons"] = dict(Counter(r["oracle"]["reason"] for r in mine).most_common())
        for m in METHODS:
            g = float(np.mean([r[m]["success"] for r in mine])) if mine else None
            out[f"real_{mode}_gsr_ratio_to_oracle_{m}"] = round(g / oracle, 3) if g is not None and oracle else None
    for m in METHODS:
        out[f"real_stages_{m}"] = dict(Counter(r[m]["stage"] for r in rows).most_common())
        out[f"real_plan_median_s_{m}"] = round(float(np.median([r[m]["plan_s"] for r in rows])), 3)
    out["real_per_category"] = per_cat
    out["real_per_mesh"] = {}
    for mid in dict.fromkeys(r["mesh"] for r in rows):
        rs = [r for r in rows if r["mesh"] == mid]
        out["real_per_mesh"][mid] = {"category": rs[0]["category"], **_group(rs)}
    return out


# ------------------------------------------------------------------------- the run
def check_cache(root=None) -> None:
    """Raise when the realset meshes are not fetched (``make realset``)."""
    from ..realset.fetch import mesh_path
    from ..realset.manifest import cache_root, load_manifest
    files = [mesh_path(e.package, f.path, root) for e in load_manifest().meshes for f in e.files]
    missing = [p for p in files if not p.exists()]
    if missing:
        raise RuntimeError(f"bench real needs the real-mesh validation set: {len(missing)} of {len(files)} mesh "
                           f"files missing under {root or cache_root()} (e.g. {missing[0]}); run `make realset` "
                           f"first")


def tasks_for(quick: bool, categories: dict) -> list[tuple[str, int]]:
    """(mesh id, scene seed) of the run, from {mesh id: category} in the manifest's order: every
    mesh x SCENES_PER_MESH, or (quick) the first mesh of each category x 1."""
    ids = list(categories)
    if quick:
        firsts = {}
        for mid in ids:
            firsts.setdefault(categories[mid], mid)
        return [(mid, scene_seed(ids.index(mid), 0)) for mid in firsts.values()]
    return [(mid, scene_seed(k, i)) for k, mid in enumerate(ids) for i in range(SCENES_PER_MESH)]


def run(quick: bool = False, root=None, log=lambda s: print(s, flush=True)) -> dict:
    import json

    from ..paths import results_dir
    from ..planning.pipeline import PlannerConfig
    from ..realset import load_manifest, load_realset
    check_cache(root)
    t0 = time.perf_counter()
    objects = load_realset(root)
    load_s = time.perf_counter() - t0
    paper._init_worker(1)
    tasks = tasks_for(quick, {e.id: e.category for e in load_manifest().meshes})
    rows = []
    for k, (mid, seed) in enumerate(tasks):
        t = time.perf_counter()
        r = _trial(mid, objects[mid], seed)
        rows.append(r)
        log(f"[{k + 1}/{len(tasks)}] {mid} seed {seed} {r['mode']}: category {r['predicted_category'] or '-'} "
            f"part IoU {r['part_inter'] / max(r['part_union'], 1):.2f} on-target {r['ground_on_target']} "
            + " ".join(f"{m}={r[m]['stage']}" for m in METHODS) + f" ({time.perf_counter() - t:.1f} s)")
    res = results_dir()
    res.mkdir(parents=True, exist_ok=True)
    with open(res / f"real_trials{'_quick' if quick else ''}.json", "w", encoding="utf-8") as fh:
        json.dump(rows, fh, indent=0)
    return {"methods": list(METHODS), "scenes_per_mesh": 1 if quick else SCENES_PER_MESH, "seed_base": SEED_BASE,
            "workers": 1, "planner_config": PlannerConfig.from_cell().__dict__, "realset_load_s": round(load_s, 1),
            **summarise(rows), "part_rule": paper.PART_RULE, "judge_approach_m": paper.judge_approach_m(),
            "trials_wall_s": round(time.perf_counter() - t0, 1),
            "validation_only": "real meshes (grasp_nodes.realset): never trained or calibrated on"}


def markdown_tables(s: dict) -> str:
    """The headline, per-category and per-mesh tables of a `bench real` summary as Markdown
    (docs/realset.md)."""
    f = lambda v: "-" if v is None else f"{v:.2f}"
    stages = lambda d: ", ".join(f"{k} {v}" for k, v in d.items())
    L = ["| | all | single ({}) | dual ({}) |".format(s["real_single_scenes"], s["real_dual_scenes"]),
         "|---|---|---|---|",
         f"| category accuracy | {f(s['real_category_accuracy'])} | | |",
         f"| part IoU (mean over categories / pooled) | {f(s['real_part_iou'])} / {f(s['real_part_iou_pooled'])} | | |",
         f"| ground on target | {f(s['real_ground_on_target'])} | | |"]
    for m in METHODS:
        for k in ("gsr", "cfr"):
            L.append(f"| {k.upper()} {m} | | {s[f'real_single_{k}_{m}']:.3f} | {s[f'real_dual_{k}_{m}']:.3f} |")
    if s.get("real_oracle_single") is not None or s.get("real_oracle_dual") is not None:
        L.append(f"| oracle (the judge's ceiling) | | {f(s.get('real_oracle_single'))} | {f(s.get('real_oracle_dual'))} |")
    L.append("| plan median s, " + " / ".join(METHODS) + " | " + " / ".join(f(s[f"real_plan_median_s_{m}"]) for m in METHODS)
             + " | " + " / ".join(f(s[f"real_single_plan_median_s_{m}"]) for m in METHODS) + " | "
             + " / ".join(f(s[f"real_dual_plan_median_s_{m}"]) for m in METHODS) + " |")
    L += ["", "Per category:", "",
          "| category | mode | scenes | category acc. | part IoU | " + " | ".join(f"GSR / CFR {m}" for m in METHODS)
          + " | oracle |", "|---" * (6 + len(METHODS)) + "|"]
    for c, g in s["real_per_category"].items():
        L.append(f"| {c} | {g['mode']} | {g['n']} | {f(g['category_accuracy'])} | {f(g['part_iou'])} | "
                 + " | ".join(f"{f(g[m]['gsr'])} / {f(g[m]['cfr'])}" for m in METHODS) + f" | {f(g.get('oracle'))} |")
    L += ["", "Per mesh (GSR and the stage of every scene):", "",
          "| mesh | category | category acc. | part IoU | on target | GSR " + " / ".join(METHODS) + " | oracle | "
          + " | ".join(f"stages {m}" for m in METHODS) + " |", "|---" * (6 + len(METHODS)) + "|"]
    for mid, g in s["real_per_mesh"].items():
        L.append(f"| {mid} | {g['category']} | {f(g['category_accuracy'])} | {f(g['part_iou'])} | "
                 f"{f(g['ground_on_target'])} | " + " / ".join(f(g[m]["gsr"]) for m in METHODS)
                 + f" | {f(g.get('oracle'))} | "
                 + " | ".join(stages(g[m]["stages"]) for m in METHODS) + " |")
    return "\n".join(L) + "\n"
