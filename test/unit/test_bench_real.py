"""`bench real` without the realset cache: a given (synthetic, realset-built) target placed in
the benchmark's scenes, its canonical turn, the instructions, the seeds, the metrics of
hand-made trial rows, and the clear error when the cache is missing."""
from __future__ import annotations

import functools

import numpy as np
import pytest
import trimesh

from grasp_nodes.bench import real
from grasp_nodes.bench.tasks import SEED_BASE as PAPER_SEED_BASE
from grasp_nodes.bench.tasks import paper_tasks
from grasp_nodes.cellconfig import load_cell_config
from grasp_nodes.objects import make_object
from grasp_nodes.realset import load_manifest
from grasp_nodes.realset.loader import instance_from_mesh
from grasp_nodes.scenes import compose_scene
from grasp_nodes.scenes.scene import STAGE_Y_HALF, STAGE_YAW, STAGE_YAW_JITTER, polygon_gap
from grasp_nodes.vocabulary import load_vocabulary

CELL = load_cell_config()


def _closed(*boxes):
    """One watertight mesh on z=0 from boxes ((extents), (centre)), edges <= 2 cm."""
    parts = []
    for ext, c in boxes:
        b = trimesh.creation.box(ext)
        b.apply_translation(c)
        parts.append(b)
    u = trimesh.boolean.union(parts, engine="manifold") if len(parts) > 1 else parts[0]
    V, F = trimesh.remesh.subdivide_to_size(u.vertices, u.faces, max_edge=0.02)
    m = trimesh.Trimesh(V, F)
    m.merge_vertices()
    return m.vertices, m.faces


@functools.lru_cache(maxsize=None)
def _bottle():
    c = trimesh.creation.cylinder(0.035, 0.20, sections=32)
    c.apply_translation([0.2, -0.1, 0.3])          # off-centre and in the air: the builder re-places it
    return instance_from_mesh(c.vertices, c.faces, "bottle", "bottle_cap", mass_kg=0.7)


@functools.lru_cache(maxsize=None)
def _tray():
    V, F = _closed(((0.45, 0.30, 0.02), (0, 0, 0.01)), ((0.02, 0.30, 0.08), (-0.215, 0, 0.04)),
                   ((0.02, 0.30, 0.08), (0.215, 0, 0.04)))
    return instance_from_mesh(V, F, "tray", "tray_handles", density=650.0)


@functools.lru_cache(maxsize=None)
def _laptop():
    """The screen at +y (as the Meta-World laptop is modelled), not at the library's -x."""
    V, F = _closed(((0.32, 0.22, 0.018), (0, 0, 0.009)), ((0.32, 0.008, 0.21), (0, 0.106, 0.123)))
    return instance_from_mesh(V, F, "laptop", "laptop_screen", mass_kg=2.0)


def _check_scene(sc, target):
    """objects[0] is the given mesh; everything rests on the table, inside it, apart."""
    tb, ws = CELL.table, CELL.workspace
    assert sc.objects[0].category == target.category
    assert sc.objects[0].faces.shape == target.faces.shape and np.array_equal(sc.objects[0].faces, target.faces)
    assert len(sc.objects) >= 1 and sc.objects[0].seed is None              # the realset object, not a library one
    assert all(o.seed is not None for o in sc.objects[1:])
    assert len({o.category for o in sc.objects}) == len(sc.objects)          # distractors of other categories
    fps = sc.footprints()
    for o, T, fp in zip(sc.objects, sc.poses, fps):
        assert o.transformed_vertices(T)[:, 2].min() == pytest.approx(tb.height_m, abs=1e-9)
        assert tb.x_range_m[0] <= fp[:, 0].min() and fp[:, 0].max() <= tb.x_range_m[1]
        assert tb.y_range_m[0] <= fp[:, 1].min() and fp[:, 1].max() <= tb.y_range_m[1]
        assert ws.x_range_m[0] <= T[0, 3] <= ws.x_range_m[1] and ws.y_range_m[0] <= T[1, 3] <= ws.y_range_m[1]
    for i in range(len(fps)):
        for j in range(i + 1, len(fps)):
            assert polygon_gap(fps[i], fps[j]) > 0.01


def test_given_target_rests_on_the_table_inside_and_apart():
    obj = _bottle()
    assert obj.bounds[0, 2] == pytest.approx(0.0, abs=1e-12) and obj.part_mask("cap").any()
    counts = []
    for i in range(8):
        sc = real.real_scene(obj, real.scene_seed(3, i), CELL)
        _check_scene(sc, obj)
        assert np.allclose(sc.objects[0].vertices, obj.vertices)             # a bottle is not turned
        counts.append(len(sc.objects))
    assert max(counts) >= 3 and min(counts) >= 2                              # 1-3 distractors placed


def test_given_target_keeps_the_procedural_scene_draws():
    """With the library's own instance as ``target_object`` the scene is the procedural one:
    the same distractors, colours and poses (the object seed is still drawn)."""
    for seed in (11, 12345):
        proc = compose_scene(seed, target="mug", n_objects=(2, 4), cell=CELL)
        same = compose_scene(seed, n_objects=(2, 4), cell=CELL, target_object=proc.objects[0])
        assert [o.category for o in same.objects] == [o.category for o in proc.objects]
        assert [o.seed for o in same.objects] == [o.seed for o in proc.objects]
        assert same.colours == proc.colours
        assert all(np.allclose(a, b) for a, b in zip(same.poses, proc.poses))
    with pytest.raises(ValueError, match="differs"):
        compose_scene(1, target="mug", cell=CELL, target_object=_bottle())


def test_real_tray_is_staged_for_both_arms():
    obj = _tray()
    assert set(obj.face_part_instance[obj.part_mask("handle")].tolist()) == {0, 1}
    assert real.canonical_yaw(obj) % np.pi == pytest.approx(0.0, abs=1e-9)   # handles already on +-x
    ws = CELL.workspace
    y_mid = 0.5 * (ws.y_range_m[0] + ws.y_range_m[1])
    for i in range(5):
        sc = real.real_scene(obj, real.scene_seed(19, i), CELL)
        _check_scene(sc, obj)
        T = sc.poses[0]
        assert abs(T[1, 3] - y_mid) <= STAGE_Y_HALF + 1e-9
        yaw = np.arctan2(T[1, 0], T[0, 0])
        dev = (yaw - STAGE_YAW["tray"] + np.pi) % (2 * np.pi) - np.pi
        assert abs(dev) <= STAGE_YAW_JITTER + 1e-9


def test_canonical_yaw_turns_the_laptop_screen_to_the_library_side():
    obj = _laptop()
    ref = make_object("laptop", 0)
    assert real._part_direction(obj, "screen") == pytest.approx(np.pi / 2, abs=0.05)
    assert abs(real._part_direction(ref, "screen")) == pytest.approx(np.pi, abs=0.05)
    yaw = real.canonical_yaw(obj)
    assert yaw == pytest.approx(np.pi / 2)
    t = real.yawed(obj, yaw)
    assert abs(real._part_direction(t, "screen")) == pytest.approx(np.pi, abs=0.05)
    # a rigid turn: on z=0, footprint re-centred, the same mass; COM, inertia and hulls turned with it
    assert t.bounds[0, 2] == pytest.approx(0.0, abs=1e-12)
    assert np.allclose(0.5 * (t.bounds[0, :2] + t.bounds[1, :2]), 0.0, atol=1e-12)
    assert np.allclose(t.extents, obj.extents[[1, 0, 2]])
    tm = t.to_trimesh()
    tm.density = obj.mass / tm.volume
    assert t.mass == obj.mass and np.allclose(t.com, tm.center_mass, atol=1e-9)
    assert np.allclose(t.inertia, tm.moment_inertia, atol=1e-9)
    assert all(np.all(np.abs(p[:, :2]) <= 0.5 * t.extents[:2] + 1e-9) for p in t.convex_pieces)
    assert np.array_equal(t.face_part, obj.face_part) and t.params["bench_yaw_deg"] == pytest.approx(90.0)
    assert real.yawed(obj, 0.0) is obj
    sc = real.real_scene(obj, real.scene_seed(18, 0), CELL)
    _check_scene(sc, t)
    assert np.allclose(sc.objects[0].vertices, t.vertices)


def test_every_realset_category_has_a_parsed_instruction():
    from grasp_nodes.parsing import make_parser
    vocab = load_vocabulary()
    parser = make_parser("embedded")
    cats = {e.category for e in load_manifest().meshes}
    assert {"bowl", "tray"} <= cats
    for c in sorted(cats):
        p = parser.parse(real.instruction(c))
        cat = vocab.categories[c]
        assert p.ok and p.object == c
        assert p.mode == ("dual" if cat.large else "single"), c
        assert p.parts and p.parts[0] in cat.parts
    assert parser.parse(real.instruction("tray")).parts[0] == vocab.categories["tray"].default_part
    with pytest.raises(KeyError):
        real.instruction("teapot")


def test_seeds_are_disjoint_from_bench_paper():
    cats = {e.id: e.category for e in load_manifest().meshes}
    full = real.tasks_for(False, cats)
    quick = real.tasks_for(True, cats)
    assert len(full) == real.SCENES_PER_MESH * len(cats) and len({s for _, s in full}) == len(full)
    assert sorted({cats[m] for m, _ in quick}) == sorted(set(cats.values())) and len(quick) == len(set(cats.values()))
    assert set(quick) <= set(full)
    paper_seeds = range(PAPER_SEED_BASE, PAPER_SEED_BASE + 1000 * len(paper_tasks()))
    assert not any(s in paper_seeds for _, s in full)
    assert all(s >= real.SEED_BASE for _, s in full)


def _o(stage, cfr=False, part_hit=False, plan_s=1.0):
    ok = stage == "ok"
    return {"success": ok, "lifted": ok or stage == "off_part", "cfr": cfr or ok, "part_force": ok,
            "part_hit": part_hit or ok, "part_contact": part_hit or ok, "stage": stage, "plan_s": plan_s, "message": ""}


def _row(mesh, cat, mode, pred, inter, union, ours, gt, on_target=1.0, oracle=True):
    return {"oracle": {"success": oracle, "reason": "ok" if oracle else "dropped", "level": 0, "wall_s": 1.0},"mesh": mesh, "category": cat, "seed": 0, "mode": mode, "text": "", "part": "", "parsed_object": cat,
            "n_objects": 3, "segmented": bool(pred), "predicted_category": pred, "part_inter": inter,
            "part_union": union, "ground_on_target": on_target, "ours": ours, "ours_gt": gt,
            "part_confidence": round(0.5 + inter / 200, 3) if union else None}


def _rows():
    return [
        _row("mugA", "mug", "single", "mug", 50, 100, _o("ok", plan_s=0.5), _o("sim:dropped", cfr=True, part_hit=True)),
        _row("mugB", "mug", "single", "bowl", 30, 100, _o("ground", plan_s=0.0), _o("ok", plan_s=2.0), None),
        _row("bowlA", "bowl", "single", "", 0, 0, _o("sim:no_contact", cfr=True, plan_s=3.0), _o("generate"),
             oracle=False),
        _row("trayA", "tray", "dual", "basin", 10, 40, _o("ground", plan_s=0.0), _o("sim:slipped", True, True)),
        _row("trayA", "tray", "dual", "tray", 30, 40, _o("ok", plan_s=4.0), _o("ok")),
    ]


def test_summarise_hand_made_rows():
    s = real.summarise(_rows())
    assert (s["real_scenes"], s["real_meshes"], s["real_categories"]) == (5, 4, 3)
    assert (s["real_single_scenes"], s["real_dual_scenes"]) == (3, 2)
    assert s["real_category_accuracy"] == 0.4                     # mug, tray right; the bowl unsegmented
    assert s["real_segmented_rate"] == 0.8
    assert s["real_part_iou_pooled"] == round(120 / 280, 3)
    assert s["real_part_iou"] == 0.45                             # mean of mug 0.4 and tray 0.5 (bowl: none)
    assert s["real_ground_on_target"] == 1.0                      # the failed grounding (None) left out
    assert s["real_category_confusions"] == {"mug->bowl": 1, "bowl->unsegmented": 1, "tray->basin": 1}
    # the part confidence against the part IoU, over the four segmented rows (IoU 0.5, 0.3, 0.25, 0.75)
    assert s["real_part_confidence_regions"] == 4 and s["real_part_confidence_spearman_iou"] == 0.632
    assert s["real_part_iou_confidence_0.6_0.8_share"] == 0.75 and s["real_part_iou_confidence_0.0_0.6_mean_iou"] == 0.25
    assert s["real_single_gsr_ours"] == 0.333 and s["real_single_cfr_ours"] == 0.667
    assert s["real_single_gsr_ours_gt"] == 0.333 and s["real_single_cfr_ours_gt"] == 0.667
    assert s["real_dual_gsr_ours"] == 0.5 and s["real_dual_cfr_ours"] == 0.5
    assert s["real_dual_gsr_ours_gt"] == 0.5 and s["real_dual_cfr_ours_gt"] == 1.0
    assert s["real_dual_part_hit_ours_gt"] == 1.0 and s["real_dual_lifted_ours_gt"] == 0.5
    # the oracle: every scene but the bowl's; the ratio is the GSR over it
    assert s["real_oracle_single"] == 0.667 and s["real_oracle_dual"] == 1.0
    assert s["real_oracle_single_reasons"] == {"ok": 2, "dropped": 1}
    assert s["real_single_gsr_ratio_to_oracle_ours"] == 0.5 and s["real_dual_gsr_ratio_to_oracle_ours"] == 0.5
    assert s["real_stages_ours"] == {"ok": 2, "ground": 2, "sim:no_contact": 1}
    assert s["real_stages_ours_gt"] == {"ok": 2, "sim:dropped": 1, "generate": 1, "sim:slipped": 1}
    assert s["real_single_stages_ours"] == {"ok": 1, "ground": 1, "sim:no_contact": 1}
    assert s["real_plan_median_s_ours"] == 0.5 and s["real_single_plan_median_s_ours"] == 0.5
    pc = s["real_per_category"]
    assert set(pc) == {"mug", "bowl", "tray"}
    assert pc["mug"]["n"] == 2 and pc["mug"]["category_accuracy"] == 0.5 and pc["mug"]["part_iou"] == 0.4
    assert pc["mug"]["ours"]["gsr"] == 0.5 and pc["mug"]["ours_gt"]["gsr"] == 0.5
    assert pc["bowl"]["part_iou"] is None and pc["bowl"]["segmented"] == 0.0
    assert pc["bowl"]["ours"]["stages"] == {"sim:no_contact": 1} and pc["bowl"]["ours"]["cfr"] == 1.0
    assert pc["tray"]["mode"] == "dual" and pc["tray"]["ours"]["gsr"] == 0.5 and pc["tray"]["ours_gt"]["cfr"] == 1.0
    assert pc["bowl"]["oracle"] == 0.0 and pc["mug"]["oracle"] == 1.0
    pm = s["real_per_mesh"]
    assert list(pm) == ["mugA", "mugB", "bowlA", "trayA"]
    assert pm["trayA"]["n"] == 2 and pm["trayA"]["category"] == "tray" and pm["trayA"]["part_iou"] == 0.5
    assert pm["mugB"]["ours"]["stages"] == {"ground": 1} and pm["mugB"]["ground_on_target"] is None
    assert pm["mugA"]["ours"]["gsr"] == 1.0 and pm["mugA"]["ours_gt"]["lifted"] == 0.0
    with pytest.raises(ValueError):
        real.summarise([])


def test_missing_cache_is_a_clear_error(tmp_path):
    with pytest.raises(RuntimeError, match="make realset"):
        real.check_cache(tmp_path)
    with pytest.raises(RuntimeError, match=r"bench real needs .* mesh files missing"):
        real.run(quick=True, root=tmp_path)


def test_markdown_tables_carry_every_category_and_mesh():
    md = real.markdown_tables(real.summarise(_rows()))
    assert "| GSR ours | | 0.333 | 0.500 |" in md
    assert "| tray | dual | 2 | 0.50 | 0.50 | 0.50 / 0.50 | 0.50 / 1.00 | 1.00 |" in md
    assert "| oracle (the judge's ceiling) | | 0.67 | 1.00 |" in md
    for mesh in ("mugA", "mugB", "bowlA", "trayA"):
        assert f"| {mesh} |" in md
    assert "sim:no_contact 1" in md
