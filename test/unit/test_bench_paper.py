"""Pieces of the paper benchmark that need no models: the FPS+KNN baseline regions and the
summary of trial rows (rates, stage counts, per-object tables)."""
from __future__ import annotations

import numpy as np
import pytest

from grasp_nodes.bench.paper import (DUAL_ABLATIONS, DUAL_METHODS, SINGLE_ABLATIONS, SINGLE_METHODS,
                                     fps_knn_regions, summarise)

from geometry_fixtures import box_cloud  # noqa: E402


def test_fps_knn_regions_are_far_apart_neighbourhoods():
    pts = box_cloud(ext=(0.40, 0.10, 0.05), n=4000)
    a, b = fps_knn_regions(pts, k=64, seed=3)
    assert a.shape == b.shape == (64, 3)
    # the two centres are near opposite ends of the long (x) axis
    assert abs(a[:, 0].mean() - b[:, 0].mean()) > 0.3
    # each region is a tight neighbourhood of cloud points
    assert np.ptp(a[:, 0]) < 0.1 and np.ptp(b[:, 0]) < 0.1
    assert len(fps_knn_regions(pts[:10], k=64)[0]) == 10


def _row(mode, cat, stages: dict):
    """A trial row: every method of the benchmark "ok" unless ``stages`` says otherwise."""
    methods = SINGLE_METHODS + SINGLE_ABLATIONS if mode == "single" else DUAL_METHODS + DUAL_ABLATIONS
    assert set(stages) <= set(methods), set(stages) - set(methods)
    r = {"mode": mode, "category": cat, "seed": 0, "parsed_object": cat}
    for m in methods:
        st = stages.get(m, "ok")
        ok = st == "ok"
        r[m] = {"success": ok, "lifted": ok or st == "off_part", "cfr": st not in ("ground", "ik"),
                "part_force": ok, "part_hit": ok, "part_contact": ok, "stage": st, "plan_s": 1.0}
    return r


def test_summary_rates_stages_and_tables():
    rows = [_row("single", "mug", {"unconstrained": "ground", "antipodal": "generate"}),
            _row("single", "mug", {"ours": "off_part", "ours_gt": "ik", "antipodal": "generate"}),
            _row("single", "knife", {"ours_noscreen": "sim:dropped"}),
            _row("dual", "basin", {"ours_gt": "select", "fps_knn": "ik"})]
    s = summarise(rows)
    assert s["single_trials"] == 3 and s["dual_trials"] == 1
    assert s["single_gsr_ours"] == round(2 / 3, 3) and s["single_lifted_ours"] == 1.0
    assert s["single_gsr_antipodal"] == round(1 / 3, 3)
    assert s["single_stages_antipodal"] == {"generate": 2, "ok": 1}
    assert s["single_cfr_ours_gt"] == round(2 / 3, 3)
    # CFR over executed trials only leaves out the ones that planned nothing
    assert s["single_cfr_executed_unconstrained"] == 1.0
    assert s["single_per_object"]["mug"]["ours"] == {"gsr": 0.5, "lifted": 1.0, "cfr": 1.0, "part_force": 0.5,
                                                     "part_hit": 0.5, "gsr_by_part_rays": 0.5, "n": 2}
    assert s["part_rule"] == "squeeze_force_share_0.5" and s["judge_approach_m"] == 0.10
    assert s["dual_gsr_ours"] == 1.0 and s["dual_gsr_fps_knn"] == 0.0
    assert s["goal_single_gsr"] == 0.9 and s["goal_dual_gsr"] == 0.85
    # a subset of methods (bench ablations) summarises only those
    sub = summarise(rows, ("ours", "ours_noreach"), ("ours",))
    assert "single_gsr_ours_noreach" in sub and "single_gsr_antipodal" not in sub and "dual_gsr_fps_knn" not in sub
    # the ray grid of sessions 1-20 beside the rule: the off_part mug of ``ours`` on the part
    # by its rays, the knife's trials not
    for r, rays in zip(rows[:3], (True, True, False)):
        for m in r:
            if isinstance(r[m], dict):
                r[m]["part_hit"] = rays
    s = summarise(rows)
    assert s["single_gsr_ours"] == round(2 / 3, 3)                        # the rule: unchanged
    assert s["single_part_hit_ours"] == round(2 / 3, 3)
    assert s["single_gsr_by_part_rays_ours"] == round(2 / 3, 3)           # mug x2 by rays; knife not
    assert s["single_gsr_by_part_rays_antipodal"] == 0.0                  # lifted only on the knife
    assert s["single_part_contact_ours"] == round(2 / 3, 3)


def test_summary_reports_the_oracle_ceiling_and_each_methods_ratio_to_it():
    rows = [_row("single", "mug", {"antipodal": "generate"}),
            _row("single", "mug", {"ours": "ik", "ours_gt": "ik", "antipodal": "generate"}),
            _row("single", "knife", {})]
    for r, ok in zip(rows, (True, False, True)):
        r["oracle"] = {"success": ok, "part": "handle", "reason": "ok" if ok else "ik", "wall_s": 1.0}
    s = summarise(rows)
    assert s["oracle_single_mug"] == 0.5 and s["oracle_single_knife"] == 1.0
    assert s["oracle_single"] == round(2 / 3, 3)
    assert s["single_gsr_ratio_to_oracle_ours"] == round(s["single_gsr_ours"] / s["oracle_single"], 3)
    assert s["single_per_object"]["mug"]["ours"]["ratio_to_oracle"] == 1.0
    assert "oracle_dual" not in s
    assert "oracle_single_first_trial" not in s                 # rows without the oracle's trial count
    for r, n in zip(rows, (1, 32, 5)):
        r["oracle"]["trials"] = n
    s = summarise(rows)
    assert s["oracle_single_first_trial_mug"] == 0.5 and s["oracle_single_first_trial_knife"] == 0.0
    assert s["oracle_single_first_trial"] == round(1 / 3, 3) and s["oracle_single_trials_median"] == 5.0


def test_world_variations_leave_out_the_nominal_duplicates(monkeypatch):
    from grasp_nodes.bench import paper
    from grasp_nodes.gripper import load_gripper
    monkeypatch.setitem(paper._CTX, "gripper", load_gripper("baxter_electric"))
    w = paper.world_variations()
    # 20 N and mu 1.0 are the nominal gripper: grip_high and mu_1.0 would repeat the nominal run
    assert set(w) == {"grip_low", "mu_0.6", "mass_minus30pct", "mass_plus30pct"}
    assert w["grip_low"].grip_force == 6.0 and w["mass_plus30pct"].mass_scale == 1.3


def test_summary_reports_ours_and_the_oracle_in_each_world():
    rows = [_row("single", "mug", {}), _row("single", "mug", {}), _row("single", "knife", {"ours": "ik"})]
    for r, (ours, orc) in zip(rows, ((True, True), (False, True), (False, False))):
        r["ours_worlds"] = {"grip_low": ours, "mu_0.6": True and r["ours"]["success"]}
        r["oracle"] = {"success": True, "part": "handle", "reason": "ok", "wall_s": 1.0,
                       "worlds": {"grip_low": orc, "mu_0.6": True}}
    s = summarise(rows)
    assert s["single_gsr_ours_world_grip_low"] == round(1 / 3, 3)
    assert s["single_gsr_ours_world_mu_0.6"] == round(2 / 3, 3)
    assert s["oracle_single_world_grip_low"] == round(2 / 3, 3) and s["oracle_single_world_mu_0.6"] == 1.0
    assert s["single_per_object"]["mug"]["ours"]["gsr_world_grip_low"] == 0.5
    assert s["single_per_object"]["knife"]["oracle"]["success_world_grip_low"] == 0.0


def test_markdown_tables_show_every_method_and_world():
    from grasp_nodes.bench.paper import markdown_tables
    rows = [_row("single", "mug", {}), _row("single", "knife", {"ours": "ik"}), _row("dual", "basin", {})]
    for r in rows:
        r["ours_worlds"] = {"grip_low": r["ours"]["success"]}
        r["oracle"] = {"success": True, "part": "handle", "reason": "ok", "wall_s": 1.0, "worlds": {"grip_low": False}}
    md = markdown_tables(summarise(rows))
    assert "| mug | 1.00 | 1.00 / 1.00 / 1.00 (1.00) |" in md
    assert all(m in md for m in SINGLE_METHODS + DUAL_METHODS)
    assert "| knife | 0.00 / 1.00 | 0.00 / 0.00 |" in md and "grip_low" in md


def test_every_listed_benchmark_has_a_run():
    import importlib

    from grasp_nodes.bench import BENCHMARKS
    assert "paper" in BENCHMARKS and "real" in BENCHMARKS and "tasks" not in BENCHMARKS
    for name in BENCHMARKS:
        assert callable(getattr(importlib.import_module(f"grasp_nodes.bench.{name}"), "run", None)), name


def test_every_benchmark_method_is_a_real_planner_variant():
    # a method name the planner does not know must not quietly run as `ours`
    import pytest

    from grasp_nodes.bench.paper import (ABLATION_CONFIG, BASELINES, STAGE_METHODS, _method_planner)
    from grasp_nodes.planning.pipeline import PlannerConfig
    for m in SINGLE_METHODS + DUAL_METHODS + SINGLE_ABLATIONS + DUAL_ABLATIONS:
        assert m == "ours" or m in ABLATION_CONFIG or m in STAGE_METHODS or m in BASELINES, m
    for m, cfg in ABLATION_CONFIG.items():      # every ablation is a valid config
        PlannerConfig(**cfg).validate()
    with pytest.raises(ValueError, match="unknown method"):
        _method_planner("ours_norolgate", None, {}, None, None, 0)


def test_single_only_refresh_keeps_a_full_runs_dual_rows_and_oracles(tmp_path):
    """`bench paper --single-only`: the dual-arm rows and the single-arm oracles come from a
    full run's trials file; a file that is not one is refused with the reason."""
    import json
    from grasp_nodes.bench.paper import DUAL, PART_RULE, SINGLE, judge_approach_m, kept_rows, scene_seed
    A = judge_approach_m()
    assert A == pytest.approx(0.10)
    rows = [{"mode": "single", "category": c, "seed": scene_seed(c, i),
             "oracle": {"success": i % 2 == 0, "part_rule": PART_RULE, "approach_m": A}}
            for c in SINGLE for i in range(30)]
    rows += [{"mode": "dual", "category": c, "seed": scene_seed(c, i), "ours": {}} for c in DUAL for i in range(30)]
    p = tmp_path / "paper_trials.json"
    p.write_text(json.dumps(rows))
    dual, oracle = kept_rows(p)
    assert len(dual) == 30 * len(DUAL) and all(r["mode"] == "dual" for r in dual)
    assert oracle[("mug", scene_seed("mug", 2))] == {"success": True, "part_rule": PART_RULE, "approach_m": A}
    # an oracle judged by another part rule (the ray grid of sessions 1-20) is not kept
    p.write_text(json.dumps([{**r, "oracle": {"success": True}} if r["mode"] == "single" else r for r in rows]))
    with pytest.raises(ValueError, match="another part rule"):
        kept_rows(p)
    # nor one judged with the hands placed at the grasp (sessions 1-21: no approach recorded)
    p.write_text(json.dumps([{**r, "oracle": {"success": True, "part_rule": PART_RULE}} if r["mode"] == "single"
                             else r for r in rows]))
    with pytest.raises(ValueError, match="another approach"):
        kept_rows(p)
    p.write_text(json.dumps(rows))
    p.write_text(json.dumps(rows[:-1]))                      # a dual row short: not a full run
    with pytest.raises(ValueError, match="not a full run"):
        kept_rows(p)
    with pytest.raises(ValueError, match="full run's scenes"):
        __import__("grasp_nodes.bench.paper", fromlist=["run"]).run(quick=True, single_only=True)
    with pytest.raises(ValueError, match="full run's scenes"):
        __import__("grasp_nodes.bench.paper", fromlist=["run"]).run(trials=2, keep_oracle=True)
    # --keep-oracle: the dual scenes' oracles too; a file without them is not a full run
    p.write_text(json.dumps(rows[:-1] + [{**rows[-1], "oracle": {"success": False}}]))
    with pytest.raises(ValueError, match="oracles 211 of 330"):
        kept_rows(p, ("single", "dual"))
    full = [{**r, "oracle": r.get("oracle", {"success": True, "k": r["seed"], "part_rule": PART_RULE, "approach_m": A})}
            for r in rows]
    p.write_text(json.dumps(full))
    _, both = kept_rows(p, ("single", "dual"))
    assert len(both) == 30 * (len(SINGLE) + len(DUAL)) and both[("pot", scene_seed("pot", 3))]["k"] == scene_seed("pot", 3)


def test_a_methods_own_generator_is_asked_for_every_candidate_when_the_planner_asks_for_all():
    """The planner asks for every survivor (num_returned 0) when its reach bound runs before
    the cut; a method's own generator (the antipodal sampler, the external baselines) then
    makes as many as the diffusion samples, never none."""
    import numpy as np
    from grasp_nodes.bench.paper import _MethodStages
    from grasp_nodes.planning.pipeline import Grounded
    asked = []

    def own(grounded, region, seed, num_returned):
        asked.append(num_returned)
        return "candidates"
    pts = np.random.default_rng(0).normal(size=(50, 3)).astype(np.float32)
    st = _MethodStages(None, {}, generate=own)
    assert st.generate("left", Grounded(pts, (pts[:10],)), 0, 3, 256, 0, None) == "candidates"
    assert st.generate("left", Grounded(pts, (pts[:10],)), 0, 4, 256, 32, None) == "candidates"
    assert asked == [256, 32]


def test_the_benchs_generation_is_shared_by_the_arms_and_cut_within_each_arms_reach():
    """Asked to cut within reach (the shipped planner's reach_before_cut), a method's stage makes
    every candidate once per cloud and seed and cuts it within each arm's bound, as each arm's
    generator node would."""
    import numpy as np
    from types import SimpleNamespace
    from grasp_nodes.bench.paper import _MethodStages
    from grasp_nodes.kinematics.reach import default_reach_bound
    from grasp_nodes.planning.pipeline import ArmCandidates, Grounded
    asked = []
    P = np.tile(np.eye(4), (6, 1, 1))
    P[:, :3, :3] = np.diag([1.0, -1.0, -1.0])                 # top-down, at y = +-0.5 (one arm's side each)
    P[:, 0, 3], P[:, 1, 3] = 0.75, [0.5, -0.5, 0.5, -0.5, 0.5, -0.5]
    every = ArmCandidates(P, np.full(6, 0.04), np.arange(6.0), np.zeros(6), np.zeros(6))

    def own(grounded, region, seed, n):
        asked.append(n)
        return every
    st = _MethodStages(SimpleNamespace(gripper=SimpleNamespace(name="baxter_electric")), {}, generate=own)
    g = Grounded(np.zeros((5, 3), np.float32), (np.zeros((5, 3), np.float32),))
    left = st.generate("left", g, 0, 3, 256, 2, None, reach_offset_m=0.1)
    right = st.generate("right", g, 0, 3, 256, 2, None, reach_offset_m=0.1)
    bound = default_reach_bound()
    assert asked == [256]                                      # one generation, every candidate
    for arm, c in (("left", left), ("right", right)):
        inside = np.flatnonzero(bound.within(arm, P, 0.1))
        assert 0 < len(inside) < 6 and list(c.global_energy) == list(inside[:2].astype(float))
