"""The bundled bag suite: one scene bag per paper task, plus a cluttered and an occluded scene.

Each bag is a synthetic tabletop scene (the paper task's instruction, its target among
distractors) rendered as 3 noisy RGB-D frames with its ground truth. The suite is regression
data for the graph (test/bag replays every bag through the running nodes and checks the plan
against the ground truth); it is not an evaluation set: the seeds (``SEED_BASE`` + index) are
apart from the benchmark's scenes (bench/tasks.py ``SEED_BASE``) and from the training data,
and were fixed before any plan was made on them (the occluded bag's seed is the first one whose
scene meets the occlusion bounds below, the cluttered bag's the first that places all five
objects; both found without planning).

Regenerate with ``scripts/make_bags.sh`` (``python -m grasp_nodes.bags.suite bags``); the bags
are deterministic for the seeds given.
"""
from __future__ import annotations

import argparse
import json
import shutil
from dataclasses import dataclass
from pathlib import Path

from ..bench.tasks import DUAL, SINGLE

SEED_BASE = 4100             # bag seeds: SEED_BASE + 10 * index (+ the occlusion search)
START_NS = 1_700_000_000_000_000_000
BAG_SPACING_NS = 10_000_000_000   # each bag's stamps start 10 s after the previous one's
N_FRAMES = 3
#: the occluded bag: the target's visible pixels, against the target rendered alone, lie in
#: this range, and at least ``OCCLUDED_MIN_PART`` of the requested part stays visible (the task
#: stays possible: a fully hidden handle is a different bag, one that must fail)
OCCLUDED_VISIBLE = (0.35, 0.75)
OCCLUDED_MIN_PART = 0.3
OCCLUSION_SEARCH = 400        # seeds tried per bag


@dataclass(frozen=True)
class BagSpec:
    name: str
    target: str
    instruction: str
    mode: str                      # "single" | "dual"
    parts: tuple[str, ...]         # what the parser must return (the default part included)
    n_objects: tuple[int, int] = (2, 4)
    occluded: bool = False
    seed: int | None = None        # a fixed seed (the two bags of earlier releases), else from the index
    expect: str = "plan"           # "plan": a plan correct against the ground truth; "refuse": no
                                   # plan (NO_GRASP / NO_IK), the task being infeasible for a
                                   # parallel jaw (docs/judge.md "Infeasible or limited")

    @property
    def part(self) -> str:
        return self.parts[0]


def _task_part(category: str, text: str, mode: str) -> tuple[str, ...]:
    """The parts the parser returns for a paper task: the part the phrasing names, or (keyboard,
    laptop) the category's default; a repeated part on a dual task once per arm (the pot)."""
    from ..vocabulary import load_vocabulary
    cat = load_vocabulary().categories[category]
    parts = tuple(p for p in cat.parts if p in text)[:1] or (cat.default_part,)
    return parts * 2 if mode == "dual" and parts[0] in cat.repeated else parts


def _suite() -> list[BagSpec]:
    out = []
    # the two bags of earlier releases keep their names and seeds (the demo's default is
    # mug_handle; graph and load tests replay both)
    names = {"mug": "mug_handle", "basin": "basin_rim", "pot": "pot_handles", "bottle": "bottle_cap",
             "keyboard": "keyboard_both", "laptop": "laptop_both"}
    kept = {"mug": dict(seed=5), "basin": dict(seed=2, n_objects=(2, 3)),
            # the judge's oracle finds no grasp that holds in any benchmark scene (mechanics in
            # docs/judge.md): the correct answer is a refusal with its reason
            "keyboard": dict(expect="refuse"), "laptop": dict(expect="refuse")}
    for mode, tasks in (("single", SINGLE), ("dual", DUAL)):
        for cat, text in tasks.items():
            out.append(BagSpec(names.get(cat, f"{cat}_handle"), cat, text, mode, _task_part(cat, text, mode),
                               **kept.get(cat, {})))
    out.append(BagSpec("cluttered_knife", "knife", "grab the knife by its handle", "single", ("handle",),
                       n_objects=(5, 5)))
    out.append(BagSpec("occluded_mug", "mug", "pick up the mug by the handle", "single", ("handle",),
                       n_objects=(3, 4), occluded=True))
    return out


SUITE: list[BagSpec] = _suite()
BY_NAME = {s.name: s for s in SUITE}


def visibility(scene, cell) -> tuple[float, dict[int, float]]:
    """Visible fraction of the target (objects[0]) and of each of its parts: pixels seen in the
    scene over pixels seen with the target alone on the table (noise-free renders)."""
    from ..scenes import Scene, render_frame
    full = render_frame(scene, cell.camera, noise=False)
    alone = render_frame(Scene([scene.objects[0]], [scene.poses[0]], scene.table_height, scene.seed,
                               scene.colours[:1], scene.table_x_range, scene.table_y_range),
                         cell.camera, noise=False)
    seen, ref = full.instance == 1, alone.instance == 1
    total = max(int(ref.sum()), 1)
    parts = {}
    for label in range(len(scene.objects[0].part_names)):
        r = int((ref & (alone.part == label)).sum())
        parts[label] = float((seen & (full.part == label)).sum()) / r if r else 0.0
    return float(seen.sum()) / total, parts


def spec_scene(spec: BagSpec, index: int, cell=None):
    """The scene of the suite's bag ``index``: the first seed from its base (stepping by 1000)
    whose scene places every object asked for (a distractor with no free spot is left out by
    compose_scene) and, for the occluded bag, meets the occlusion bounds."""
    from ..cellconfig import load_cell_config
    from ..scenes import compose_scene
    cell = cell or load_cell_config()
    base = spec.seed if spec.seed is not None else SEED_BASE + 10 * index
    for k in range(OCCLUSION_SEARCH):
        scene = compose_scene(base + 1000 * k, target=spec.target, n_objects=spec.n_objects, cell=cell)
        if len(scene.objects) < spec.n_objects[0]:
            continue
        if not spec.occluded:
            return scene
        vis, parts = visibility(scene, cell)
        label = scene.objects[0].part_names.index(spec.part)
        if OCCLUDED_VISIBLE[0] <= vis <= OCCLUDED_VISIBLE[1] and parts[label] >= OCCLUDED_MIN_PART:
            return scene
    raise RuntimeError(f"no scene within {OCCLUSION_SEARCH} seeds meets the bounds of {spec.name}")


def expected_errors(res, spec: BagSpec, frames) -> list[str]:
    """Why a PlanGrasp response is not what the bag expects (empty when it is): for a "plan"
    bag, a plan correct against the bag's ground truth (:func:`grasp_nodes.evaluation.plan_errors`)
    made on a frame of this bag; for a "refuse" bag, NO_GRASP or NO_IK with a reason.
    ``frames``: the bag's :func:`~grasp_nodes.bags.scenebag.read_scene_frames`."""
    from ..conversions import stamp_to_ns
    from ..evaluation import plan_errors
    from ..status import Status
    if spec.expect == "refuse":
        if res.status in (Status.NO_GRASP, Status.NO_IK) and res.message:
            return []
        return [f"{Status(res.status).name} on a task infeasible for a parallel jaw: {res.message}"]
    errors = plan_errors(res, frames[0].ground_truth, spec.target, spec.part, spec.mode)
    stamps = {f.stamp_ns for f in frames}
    if not errors and any(stamp_to_ns(g.pose.header.stamp) not in stamps for g in res.grasps):
        errors = ["grasps stamped with a frame of another bag"]
    return errors


def bag_start_ns(index: int) -> int:
    return START_NS + index * BAG_SPACING_NS


def make_suite(out_dir, names=None) -> list[dict]:
    """Write the suite's bags (or those named) under ``out_dir``; returns their summaries."""
    from ..bags.scenebag import write_scene_bag
    from ..cellconfig import load_cell_config
    cell = load_cell_config()
    out_dir = Path(out_dir)
    summaries = []
    for i, spec in enumerate(SUITE):
        if names and spec.name not in names:
            continue
        scene = spec_scene(spec, i, cell)
        path = out_dir / spec.name
        if path.exists():
            shutil.rmtree(path)
        s = write_scene_bag(path, scene, spec.instruction, n_frames=N_FRAMES, start_ns=bag_start_ns(i), cell=cell)
        vis, parts = visibility(scene, cell)
        s.update(name=spec.name, mode=spec.mode, visible=round(vis, 3),
                 part_visible=round(parts[scene.objects[0].part_names.index(spec.part)], 3))
        summaries.append(s)
    return summaries


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out", help="folder to write the bags under (bags/)")
    ap.add_argument("--only", nargs="*", default=None, help="bag names to (re)write")
    args = ap.parse_args(argv)
    for s in make_suite(args.out, args.only):
        print(json.dumps(s))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

