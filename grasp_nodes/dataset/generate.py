"""Grasp dataset generator: antipodal grasps on library objects, labelled analytically and in
simulation.

For every (category, seed) instance of grasp_nodes.objects, M antipodal grasps are sampled
(a ``part_fraction`` share restricted to the category's default part, the rest anywhere) and
labelled with

* ``cfr``: no gripper-object collision at the pose with the gripper open (FCL, margin 0),
  ``table_free``: no gripper-table penetration, ``min_dist``: signed distance (m);
* ``both_contact``, ``part`` (N,2): part label under each finger after closing (-1 none),
  ``closed_width``;
* ``fc``, ``epsilon``: force closure and Ferrari-Canny epsilon of the two finger contacts;
* ``sim_success``, ``sim_reason`` (index into physics.mujoco_trial.REASONS), ``drift``,
  ``lift``: MuJoCo lift-and-shake outcome. Poses that collide (object or table) are not
  simulated (reason ``not_simulated``) unless ``sim_all``.

Output under ``out_dir``: ``instances/<category>_<seed>.npz`` (poses float32 (N,4,4)
T_obj_grasp in the grasp convention of grasp_nodes.gripper, widths float32 and the labels
above), ``index.json`` (one entry per instance) and ``datasheet.json`` / ``datasheet.md``
(counts per category and part, success ratios, rates). Runs on a local process pool with a
tqdm bar, or on a Ray cluster with ``--ray-address``.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

__all__ = ["GenerateConfig", "generate_instance", "generate", "write_datasheet", "main"]


@dataclass(frozen=True)
class GenerateConfig:
    grasps: int = 100
    gripper: str = "baxter_electric"
    part_fraction: float = 0.5
    simulate: bool = True
    sim_all: bool = False
    n_rotations: int = 4


def _default_part_label(obj) -> int | None:
    from ..vocabulary import load_vocabulary
    cat = load_vocabulary().categories.get(obj.category)
    if cat is None or cat.default_part is None or cat.default_part not in obj.part_names:
        return None
    return obj.part_names.index(cat.default_part)


def label_grasps(obj, mesh, gripper, poses, sim_seed: int = 0, simulate: bool = True,
                 sim_all: bool = False) -> dict:
    """Analytic and simulated labels for (N,4,4) poses on one object (see module docstring)."""
    from ..grasping.collision import check_collision_batch, object_bvh
    from ..grasping.contacts import close_fingers_batch
    from ..grasping.quality import grasp_quality
    from ..physics.mujoco_trial import REASONS, build_trial_model

    N = len(poses)
    col, dist = check_collision_batch(gripper, poses, gripper.max_width, object_bvh(mesh),
                                      table_z=None)
    clear_t = np.array([_table_clearance(gripper, T) for T in poses], float).reshape(N)
    table_free = clear_t >= 0
    dist_t = np.minimum(dist, clear_t)
    contacts = close_fingers_batch(mesh, gripper, poses) if N else []
    L = mesh.characteristic_length
    quals = [grasp_quality(c, gripper.friction, obj.com, L) for c in contacts]
    out = dict(
        cfr=~col, table_free=table_free, min_dist=dist_t.astype(np.float32),
        both_contact=np.array([c.both for c in contacts], bool),
        part=np.array([c.parts for c in contacts], np.int16).reshape(N, 2),
        closed_width=np.array([c.closed_width for c in contacts], np.float32),
        fc=np.array([q.force_closure for q in quals], bool),
        epsilon=np.array([q.epsilon for q in quals], np.float32),
        sim_success=np.zeros(N, bool),
        sim_reason=np.full(N, REASONS.index("not_simulated"), np.int8),
        drift=np.full(N, np.inf, np.float32), lift=np.zeros(N, np.float32),
    )
    if simulate and N:
        tm = build_trial_model(obj, gripper)
        todo = np.arange(N) if sim_all else np.flatnonzero(out["cfr"] & table_free)
        for i in todo:
            r = tm.run(poses[i], sim_seed + int(i))
            out["sim_success"][i] = r.success
            out["sim_reason"][i] = r.reason_code
            out["drift"][i] = r.drift_m
            out["lift"][i] = r.lift_m
    return out


def _table_clearance(gripper, T) -> float:
    """Height of the open gripper's lowest box corner above the table plane z = 0, m."""
    from ..grasping.collision import box_corners
    return min(box_corners(e, T @ Tb)[:, 2].min() for e, Tb in gripper.collision_boxes())


def generate_instance(category: str, seed: int, cfg: GenerateConfig, out_dir) -> dict:
    """Sample and label one instance, write ``instances/<category>_<seed>.npz``; summary dict."""
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    from ..grasping.antipodal import sample_antipodal
    from ..grasping.mesh import mesh_from_object
    from ..gripper import load_gripper
    from ..objects import make_object

    t0 = time.perf_counter()
    gripper = load_gripper(cfg.gripper)
    obj = make_object(category, seed)
    mesh = mesh_from_object(obj)
    part = _default_part_label(obj)
    n_part = int(round(cfg.part_fraction * cfg.grasps)) if part is not None else 0
    rs = 1000 * seed + 17
    sets = []
    if n_part:
        sets.append((sample_antipodal(mesh, gripper, n_part, seed=rs, part=part,
                                      n_rotations=cfg.n_rotations, table_z=0.0), part))
    sets.append((sample_antipodal(mesh, gripper, cfg.grasps - sum(len(s) for s, _ in sets),
                                  seed=rs + 1, n_rotations=cfg.n_rotations, table_z=0.0), -1))
    poses = np.concatenate([s.poses for s, _ in sets]) if sets else np.zeros((0, 4, 4))
    widths = np.concatenate([s.widths for s, _ in sets])
    sampled_part = np.concatenate([np.full(len(s), p, np.int16) for s, p in sets])
    t1 = time.perf_counter()
    labels = label_grasps(obj, mesh, gripper, poses, sim_seed=rs, simulate=cfg.simulate,
                          sim_all=cfg.sim_all)
    t2 = time.perf_counter()
    out = Path(out_dir) / "instances"
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{category}_{seed}.npz"
    tmp = out / f".{category}_{seed}.{os.getpid()}.tmp.npz"
    np.savez_compressed(tmp, poses=poses.astype(np.float32), widths=widths.astype(np.float32),
                        sampled_part=sampled_part, part_names=np.array(obj.part_names),
                        category=np.array(category), seed=np.array(seed),
                        gripper=np.array(gripper.name), config=np.array(_config_key(cfg)),
                        timing=np.array([t1 - t0, t2 - t1]), **labels)
    os.replace(tmp, path)
    return _summary(path, out_dir)


def _config_key(cfg: GenerateConfig) -> str:
    return json.dumps(cfg.__dict__, sort_keys=True)


def _summary(path: Path, out_dir) -> dict:
    """Index entry of one written instance file (also used when resuming)."""
    with np.load(path) as z:
        names = [str(n) for n in z["part_names"]]
        sp = z["sampled_part"]
        dp = int(sp.max()) if len(sp) and sp.max() >= 0 else None
        timing = z["timing"] if "timing" in z else np.zeros(2)
        return dict(category=str(z["category"]), seed=int(z["seed"]),
                    file=str(Path(path).relative_to(out_dir)), n=int(len(z["poses"])),
                    n_simulated=int((z["sim_reason"] != 6).sum()), part_names=names,
                    default_part=None if dp is None else names[dp],
                    sample_s=round(float(timing[0]), 3), label_s=round(float(timing[1]), 3))


def _done(out_dir: Path, category: str, seed: int, cfg: GenerateConfig) -> Path | None:
    """The instance file if it exists, is readable and was made with this config."""
    path = out_dir / "instances" / f"{category}_{seed}.npz"
    try:
        with np.load(path) as z:
            if "config" in z and str(z["config"]) == _config_key(cfg):
                return path
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile):
        return None
    return None


def _run_local(tasks, cfg, out_dir, workers: int, progress: bool):
    from tqdm import tqdm
    results = []
    if workers <= 1:
        it = (generate_instance(c, s, cfg, out_dir) for c, s in tasks)
        for r in tqdm(it, total=len(tasks), disable=not progress, desc="instances"):
            results.append(r)
        return results
    import multiprocessing as mp
    ctx = mp.get_context("spawn")
    with ctx.Pool(workers) as pool:
        futs = [pool.apply_async(generate_instance, (c, s, cfg, str(out_dir))) for c, s in tasks]
        for f in tqdm(futs, total=len(futs), disable=not progress, desc="instances"):
            results.append(f.get())
    return results


def _run_ray(tasks, cfg, out_dir, address: str, progress: bool):
    try:
        import ray
    except ImportError as e:
        raise RuntimeError("--ray-address needs the 'ray' package (pip install ray==2.58.0); "
                           "without it use the local pool (--workers)") from e
    from tqdm import tqdm
    if not ray.is_initialized():
        if address == "local":
            ray.init(num_cpus=os.cpu_count() or 1, include_dashboard=False, log_to_driver=False)
        else:
            ray.init(address=address, log_to_driver=False)
    remote = ray.remote(num_cpus=1)(generate_instance)
    refs = [remote.remote(c, s, cfg, str(out_dir)) for c, s in tasks]
    results = []
    with tqdm(total=len(refs), disable=not progress, desc="instances (ray)") as bar:
        pending = refs
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            results.extend(ray.get(done))
            bar.update(len(done))
    return results


def generate(tasks, cfg: GenerateConfig, out_dir, workers: int = 1, ray_address: str | None = None,
             progress: bool = True, resume: bool = True) -> dict:
    """Generate every (category, seed) task; writes the index and datasheet; returns the sheet.

    With ``resume`` an instance file already written with the same config is kept, so a run
    that was stopped continues where it stopped (instance files are written atomically).
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    results, todo = [], []
    for c, s in tasks:
        path = _done(out_dir, c, s, cfg) if resume else None
        if path is not None:
            results.append(_summary(path, out_dir))
        else:
            todo.append((c, s))
    if results and progress:
        print(f"resuming: {len(results)} of {len(tasks)} instances already written", file=sys.stderr)
    if todo and ray_address:
        results += _run_ray(todo, cfg, out_dir, ray_address, progress)
    elif todo:
        results += _run_local(todo, cfg, out_dir, workers, progress)
    wall = time.perf_counter() - t0
    results.sort(key=lambda r: (r["category"], r["seed"]))
    with open(out_dir / "index.json", "w", encoding="utf-8") as fh:
        json.dump(dict(config=cfg.__dict__, instances=results), fh, indent=1)
    return write_datasheet(out_dir, wall_s=wall, workers=workers if not ray_address else None)


def _ratio(a, b):
    return round(float(a) / float(b), 4) if b else None


def write_datasheet(out_dir, wall_s: float | None = None, workers: int | None = None) -> dict:
    """Summarise every instance listed in ``index.json`` into datasheet.json and .md."""
    from ..physics.mujoco_trial import REASONS
    out_dir = Path(out_dir)
    index = json.loads((out_dir / "index.json").read_text())
    cats: dict = {}
    reasons_all = np.zeros(len(REASONS), np.int64)
    tot = dict(grasps=0, cfr=0, table_free=0, fc=0, simulated=0, sim_success=0, instances=0)
    sim_time = 0.0
    for inst in index["instances"]:
        z = np.load(out_dir / inst["file"])
        names = [str(x) for x in z["part_names"]]
        c = cats.setdefault(inst["category"], dict(instances=0, grasps=0, cfr=0, table_free=0,
                                                   fc=0, simulated=0, sim_success=0, parts={}))
        simd = z["sim_reason"] != REASONS.index("not_simulated")
        vals = dict(grasps=len(z["poses"]), cfr=int(z["cfr"].sum()),
                    table_free=int(z["table_free"].sum()), fc=int(z["fc"].sum()),
                    simulated=int(simd.sum()), sim_success=int(z["sim_success"].sum()))
        c["instances"] += 1
        tot["instances"] += 1
        for k, v in vals.items():
            c[k] += v
            tot[k] += v
        reasons_all += np.bincount(z["sim_reason"].astype(int), minlength=len(REASONS))
        sim_time += inst["label_s"]
        part = z["part"]
        for li, name in enumerate(names):
            hit = (part[:, 0] == li) & (part[:, 1] == li)
            p = c["parts"].setdefault(name, dict(part_hit=0, part_hit_cfr=0, part_hit_fc=0,
                                                 part_hit_success=0, sampled_on=0))
            p["part_hit"] += int(hit.sum())
            p["part_hit_cfr"] += int((hit & z["cfr"] & z["table_free"]).sum())
            p["part_hit_fc"] += int((hit & z["fc"]).sum())
            p["part_hit_success"] += int((hit & z["sim_success"]).sum())
            p["sampled_on"] += int((z["sampled_part"] == li).sum())
    for c in cats.values():
        c["cfr_ratio"] = _ratio(c["cfr"], c["grasps"])
        c["fc_ratio"] = _ratio(c["fc"], c["grasps"])
        c["success_ratio"] = _ratio(c["sim_success"], c["grasps"])
        c["success_ratio_simulated"] = _ratio(c["sim_success"], c["simulated"])
    sheet = dict(config=index["config"], totals=tot,
                 totals_ratios=dict(cfr=_ratio(tot["cfr"], tot["grasps"]),
                                    table_free=_ratio(tot["table_free"], tot["grasps"]),
                                    fc=_ratio(tot["fc"], tot["grasps"]),
                                    success=_ratio(tot["sim_success"], tot["grasps"]),
                                    success_simulated=_ratio(tot["sim_success"], tot["simulated"])),
                 sim_reasons={r: int(n) for r, n in zip(REASONS, reasons_all)},
                 wall_s=None if wall_s is None else round(wall_s, 1), workers=workers,
                 label_cpu_s=round(sim_time, 1),
                 grasps_per_s_wall=_ratio(tot["grasps"], wall_s) if wall_s else None,
                 categories=cats)
    (out_dir / "datasheet.json").write_text(json.dumps(sheet, indent=1))
    (out_dir / "datasheet.md").write_text(_markdown(sheet))
    return sheet


def _markdown(s: dict) -> str:
    cfg = s["config"]
    lines = [f"# Grasp dataset datasheet", "",
             f"Gripper `{cfg['gripper']}`, {cfg['grasps']} grasps per instance "
             f"({cfg['part_fraction']:.0%} sampled on the default part), "
             f"simulated: {'all' if cfg['sim_all'] else 'collision-free only'}.", "",
             f"Totals: {s['totals']['instances']} instances, {s['totals']['grasps']} grasps, "
             f"CFR {s['totals_ratios']['cfr']}, table-free {s['totals_ratios']['table_free']}, "
             f"force closure {s['totals_ratios']['fc']}, sim success {s['totals_ratios']['success']} "
             f"(of simulated {s['totals_ratios']['success_simulated']}). "
             f"Wall {s['wall_s']} s, {s['grasps_per_s_wall']} grasps/s.", "",
             "Simulation outcomes: " + ", ".join(f"{k} {v}" for k, v in s["sim_reasons"].items()), "",
             "| category | inst | grasps | CFR | FC | simulated | success | success/simulated |",
             "|---|---|---|---|---|---|---|---|"]
    for name, c in sorted(s["categories"].items()):
        lines.append(f"| {name} | {c['instances']} | {c['grasps']} | {c['cfr_ratio']} | {c['fc_ratio']} "
                     f"| {c['simulated']} | {c['sim_success']} | {c['success_ratio_simulated']} |")
    lines += ["", "Part hits (both fingers on the part): hits / collision-free hits / force-closed "
              "hits / sim successes, and grasps sampled on the part.", "",
              "| category | part | hits | hits CFR | hits FC | hits success | sampled on |",
              "|---|---|---|---|---|---|---|"]
    for name, c in sorted(s["categories"].items()):
        for pn, p in c["parts"].items():
            lines.append(f"| {name} | {pn} | {p['part_hit']} | {p['part_hit_cfr']} | "
                         f"{p['part_hit_fc']} | {p['part_hit_success']} | {p['sampled_on']} |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    from ..objects import CATEGORIES
    ap = argparse.ArgumentParser(prog="grasp-nodes dataset", description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True, help="output directory")
    ap.add_argument("--categories", nargs="*", default=None, help=f"default: all ({len(CATEGORIES)})")
    ap.add_argument("--instances", type=int, default=2, help="instances (seeds) per category")
    ap.add_argument("--seed-offset", type=int, default=0)
    ap.add_argument("--grasps", type=int, default=100, help="grasps per instance")
    ap.add_argument("--gripper", default="baxter_electric")
    ap.add_argument("--part-fraction", type=float, default=0.5)
    ap.add_argument("--no-sim", action="store_true", help="analytic labels only")
    ap.add_argument("--sim-all", action="store_true", help="simulate colliding poses too")
    ap.add_argument("--workers", type=int, default=max(1, (os.cpu_count() or 1)))
    ap.add_argument("--ray-address", default=None,
                    help="Ray cluster address ('auto', 'ray://host:10001', or 'local')")
    ap.add_argument("--no-progress", action="store_true")
    ap.add_argument("--fresh", action="store_true",
                    help="regenerate every instance (default: keep files made with the same config)")
    a = ap.parse_args(argv)
    cats = a.categories or list(CATEGORIES)
    bad = [c for c in cats if c not in CATEGORIES]
    if bad:
        print(f"unknown categories: {', '.join(bad)}; known: {', '.join(CATEGORIES)}", file=sys.stderr)
        return 2
    if a.grasps < 1 or a.instances < 1 or not 0 <= a.part_fraction <= 1:
        print("--grasps and --instances must be >= 1, --part-fraction in [0, 1]", file=sys.stderr)
        return 2
    cfg = GenerateConfig(grasps=a.grasps, gripper=a.gripper, part_fraction=a.part_fraction,
                         simulate=not a.no_sim, sim_all=a.sim_all)
    tasks = [(c, a.seed_offset + i) for c in cats for i in range(a.instances)]
    try:
        sheet = generate(tasks, cfg, a.out, workers=a.workers, ray_address=a.ray_address,
                         progress=not a.no_progress, resume=not a.fresh)
    except (RuntimeError, ValueError) as e:
        print(f"dataset generation failed: {e}", file=sys.stderr)
        return 1
    t = sheet["totals_ratios"]
    print(f"{sheet['totals']['grasps']} grasps in {sheet['wall_s']} s; CFR {t['cfr']}, FC {t['fc']}, "
          f"success {t['success']}; datasheet: {Path(a.out) / 'datasheet.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
