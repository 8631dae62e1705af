"""The core planner's policy (planning.pipeline.Planner) on scripted stages."""
from __future__ import annotations

import time
from dataclasses import replace

import numpy as np
import pytest

from grasp_nodes.gripper import load_gripper
from grasp_nodes.kinematics.ik import TargetSolution
from grasp_nodes.kinematics.reach import default_reach_bound
from grasp_nodes.parsing.result import ParseResult, Region
from grasp_nodes.planning.pipeline import ArmCandidates, Grounded, PairChoice, Planner, PlannerConfig
from grasp_nodes.status import GraspNodesError, Status

G = load_gripper("baxter_electric")
REACH = default_reach_bound(G.name)


def top_down(x, y, z=0.0):
    """A grasp approaching straight down (reachable_order keeps these in rank order)."""
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])
    T[:3, 3] = (x, y, z)
    return T


def cands(n, y=0.0):
    P = np.stack([top_down(0.6 + 0.01 * k, y) for k in range(n)])
    e = np.arange(n, dtype=float)
    return ArmCandidates(P, np.full(n, 0.04), e, e, np.zeros(n))


class Scripted:
    """Stages whose answers a test sets; every call is logged."""
    parallel_generation = False

    def __init__(self, parsed, grounded, gen=None, ik=None, select=None, delay=0.0):
        self.parsed, self.grounded, self.gen, self.ik, self.sel, self.delay = parsed, grounded, gen, ik, select, delay
        self.log = []

    def parse(self, text, dl):
        self.log.append(("parse", text))
        return self.parsed

    def ground(self, parsed, regions, dl):
        self.log.append(("ground", tuple(regions)))
        time.sleep(self.delay)
        return self.grounded

    def generate(self, arm, grounded, region, seed, n, k, dl, reach_offset_m=None):
        self.log.append(("generate", arm, region, seed))
        out = self.gen(arm, region, seed)
        if isinstance(out, GraspNodesError):
            raise out
        # asked to cut within reach: as the generator node does
        return out if reach_offset_m is None else out.best_within_reach(arm, k, reach_offset_m, REACH)

    def select(self, left, right, grounded, ask, dl):
        self.log.append(("select", len(left), len(right), ask.collision_margin_m, ask.object_mass_kg))
        return [self.sel(left, right) if self.sel else PairChoice(0, 0)]

    def solve_ik(self, targets, offset, dl):
        self.log.append(("ik", tuple((a, round(float(T[0, 3]), 3)) for a, T in targets)))
        return [TargetSolution(a, self.ik(a, T), "" if self.ik(a, T) else "unreachable", "" if self.ik(a, T) else "grasp",
                               grasp_q=np.zeros(7), pregrasp_q=np.zeros(7), position_error_m=0.0)
                for a, T in targets]


def single(arm=None):
    return ParseResult(Status.SUCCESS, "", object="mug", parts=("handle",), mode="single", arm=arm,
                       regions=(Region("handle"),))


def dual():
    return ParseResult(Status.SUCCESS, "", object="basin", parts=("rim",), mode="dual",
                       regions=(Region("rim", "half_a"), Region("rim", "half_b")))


def grounded(*region_y):
    obj = np.random.default_rng(0).normal(0, 0.03, (200, 3)).astype(np.float32) + np.float32([0.6, 0, 0])
    regs = tuple(obj[:20] + np.float32([0, y, 0]) for y in region_y)
    return Grounded(obj, regs)


CFG = PlannerConfig(seed=7, screen_single=False, max_ik_attempts=4)


def test_single_arm_on_the_part_side_first_then_the_other():
    st = Scripted(single(), grounded(-0.2), gen=lambda a, r, s: cands(3), ik=lambda a, T: a == "left")
    res = Planner(CFG, st, G).plan("pick up the mug by its handle")
    assert res.ok and [g.arm for g in res.grasps] == ["left"]
    gens = [c[1] for c in st.log if c[0] == "generate"]
    assert gens == ["right", "left"]                       # part at y < 0: the right arm first
    assert sum(c[0] == "ik" for c in st.log) == 3 + 1      # all right candidates, then the left's first


def test_single_arm_preference_is_honoured():
    st = Scripted(single("right"), grounded(0.3), gen=lambda a, r, s: cands(3), ik=lambda a, T: a == "left")
    res = Planner(CFG, st, G).plan("pick up the mug by its handle with the right hand")
    assert res.status == Status.NO_IK and res.failed_stage == "ik"
    assert {c[1] for c in st.log if c[0] == "generate"} == {"right"}


def test_ik_attempts_are_capped():
    st = Scripted(single("left"), grounded(0.1), gen=lambda a, r, s: cands(10), ik=lambda a, T: False)
    res = Planner(CFG, st, G).plan("x")
    assert res.status == Status.NO_IK
    assert sum(c[0] == "ik" for c in st.log) == CFG.max_ik_attempts


def test_generation_retries_new_seeds_only_on_no_grasp():
    seeds = []

    def gen(arm, region, seed):
        seeds.append(seed)
        return GraspNodesError(Status.NO_GRASP, "none") if len(seeds) < 3 else cands(2)
    st = Scripted(single("left"), grounded(0.1), gen=gen, ik=lambda a, T: True)
    assert Planner(CFG, st, G).plan("x").ok
    assert seeds == [7, 8, 9]
    # any other generator status ends the plan at once
    st = Scripted(single("left"), grounded(0.1), gen=lambda a, r, s: GraspNodesError(Status.NO_PART, "far"),
                  ik=lambda a, T: True)
    res = Planner(CFG, st, G).plan("x")
    assert res.status == Status.NO_PART and res.failed_stage == "generate"
    assert sum(c[0] == "generate" for c in st.log) == 1


def test_random_seed_stays_random_on_retries():
    seeds = []

    def gen(arm, region, seed):
        seeds.append(seed)
        return GraspNodesError(Status.NO_GRASP, "none")
    res = Planner(PlannerConfig(seed=0, generate_retries=2), Scripted(single("left"), grounded(0.1), gen=gen), G).plan("x")
    assert res.status == Status.NO_GRASP and seeds == [0, 0, 0]


def test_dual_regions_go_to_the_arm_on_their_side():
    st = Scripted(dual(), grounded(-0.2, 0.2), gen=lambda a, r, s: cands(2), ik=lambda a, T: True)
    res = Planner(CFG, st, G).plan("lift the basin with both hands")
    assert res.ok and [g.arm for g in res.grasps] == ["left", "right"]
    assert sorted((c[1], c[2]) for c in st.log if c[0] == "generate") == [("left", 1), ("right", 0)]
    ik = [c for c in st.log if c[0] == "ik"]
    assert [a for a, _ in ik[0][1]] == ["left", "right"]    # one request, the left arm first


def test_dual_ik_failure_drops_only_the_failing_arms_grasp():
    # the right arm reaches only its third candidate (x = 0.62); the left arm reaches all
    st = Scripted(dual(), grounded(0.2, -0.2), gen=lambda a, r, s: cands(4),
                  ik=lambda a, T: a == "left" or abs(T[0, 3] - 0.62) < 1e-9)
    res = Planner(CFG, st, G).plan("x")
    assert res.ok
    sel = [c for c in st.log if c[0] == "select"]
    assert [(c[1], c[2]) for c in sel] == [(4, 4), (4, 3), (4, 2)]   # left kept, right shrinks
    assert res.grasps[0].pose[0, 3] == pytest.approx(0.60) and res.grasps[1].pose[0, 3] == pytest.approx(0.62)


def test_dual_selection_failure_after_ik_failures_is_no_ik():
    def sel(left, right):
        if len(right) < 4:
            raise GraspNodesError(Status.NO_GRASP, "no cooperative pair")
        return PairChoice(0, 0)
    st = Scripted(dual(), grounded(0.2, -0.2), gen=lambda a, r, s: cands(4), ik=lambda a, T: a == "left", select=sel)
    res = Planner(CFG, st, G).plan("x")
    assert res.status == Status.NO_IK and "no cooperative pair" in res.message
    # a selection failure on the first try is the selection's own status
    st = Scripted(dual(), grounded(0.2, -0.2), gen=lambda a, r, s: cands(4), ik=lambda a, T: True,
                  select=lambda l, r: (_ for _ in ()).throw(GraspNodesError(Status.NO_GRASP, "none")))
    res = Planner(CFG, st, G).plan("x")
    assert res.status == Status.NO_GRASP and res.failed_stage == "select"


def test_deadline_ends_the_plan_with_timeout():
    st = Scripted(single("left"), grounded(0.1), gen=lambda a, r, s: cands(2), ik=lambda a, T: True, delay=0.3)
    res = Planner(CFG, st, G).plan("x", timeout_s=0.1)
    assert res.status == Status.TIMEOUT
    assert not any(c[0] == "generate" for c in st.log)
    assert Planner(CFG, st, G).plan("x", timeout_s=float("nan")).status == Status.INVALID_REQUEST
    assert Planner(CFG, st, G).plan("x", timeout_s=1e10).status == Status.INVALID_REQUEST


def test_parse_failure_and_region_count_mismatch():
    bad = ParseResult(Status.UNKNOWN_OBJECT, "what is a florp")
    res = Planner(CFG, Scripted(bad, grounded(0.1)), G).plan("grab the florp")
    assert res.status == Status.UNKNOWN_OBJECT and res.failed_stage == "parse"
    res = Planner(CFG, Scripted(dual(), grounded(0.1), gen=lambda a, r, s: cands(2)), G).plan("x")
    assert res.status == Status.INTERNAL and res.failed_stage == "ground"


def test_timings_name_every_stage_that_ran():
    st = Scripted(dual(), grounded(0.2, -0.2), gen=lambda a, r, s: cands(2), ik=lambda a, T: True)
    res = Planner(CFG, st, G).plan("x")
    assert [s for s, _ in res.timings] == ["parse", "ground", "complete", "generate_left", "generate_right", "select", "ik"]
    assert all(t >= 0 for _, t in res.timings)


def test_config_comes_from_cell_yaml_and_is_validated(tmp_path):
    cfg = PlannerConfig.from_cell()
    assert cfg.num_samples == 256 and cfg.table_z == pytest.approx(-0.18)
    p = tmp_path / "cell.yaml"
    p.write_text("/**:\n  ros__parameters:\n    table:\n      height_m: -0.2\n"
                 "grasp_planner:\n  ros__parameters:\n    num_samples: 64\n    collision_margin_m: 0.02\n")
    cfg = PlannerConfig.from_cell(p)
    assert (cfg.num_samples, cfg.collision_margin_m, cfg.table_z) == (64, 0.02, -0.2)
    with pytest.raises(ValueError):
        PlannerConfig(num_samples=0).validate()
    with pytest.raises(ValueError):
        PlannerConfig(pregrasp_offset_m=1.5).validate()
    for age in (-0.1, float("nan"), 1e9):
        with pytest.raises(ValueError, match="max_frame_age_s"):
            PlannerConfig(max_frame_age_s=age).validate()


def test_grounding_is_asked_for_a_fresh_frame_and_a_stale_one_ends_the_plan_no_data():
    """The configured freshness (cell.yaml: 1 s by default, never 'any age') reaches the
    grounding stage with the plan's deadline; the stage's NO_DATA ends the plan there."""
    assert PlannerConfig.from_cell().max_frame_age_s == pytest.approx(1.0)
    asked = []
    st = Scripted(single("left"), grounded(0.1), gen=lambda a, r, s: cands(2), ik=lambda a, T: True)
    fresh = st.ground

    def ground(parsed, regions, dl):
        asked.append(dl.max_frame_age_s)
        if len(asked) > 1:
            raise GraspNodesError(Status.NO_DATA, "latest frame is 3.20 s old (no frame since), older than "
                                                  "max_frame_age_s 0.50")
        return fresh(parsed, regions, dl)
    st.ground = ground
    assert Planner(replace(CFG, max_frame_age_s=0.5), st, G).plan("x").ok
    res = Planner(replace(CFG, max_frame_age_s=0.5), st, G).plan("x")
    assert asked == [0.5, 0.5]
    assert res.status == Status.NO_DATA and res.failed_stage == "ground" and "3.20 s old" in res.message
    assert not any(c[0] == "generate" for c in st.log[st.log.index(("parse", "x"), 1):])


def test_deadline_counts_from_the_given_arrival():
    """A request that waited before its plan started gets only what is left of its deadline."""
    st = Scripted(single("left"), grounded(0.1), gen=lambda a, r, s: cands(2), ik=lambda a, T: True)
    res = Planner(CFG, st, G).plan("x", timeout_s=1.0, start=time.monotonic() - 2.0)
    assert res.status == Status.TIMEOUT and res.failed_stage == "parse"
    assert st.log == []



def test_dual_selection_is_asked_to_carry_the_categorys_weight():
    from grasp_nodes.vocabulary import load_vocabulary
    vocab = load_vocabulary()
    basin = vocab.categories["basin"]
    assert basin.mass_kg is not None and basin.mass_kg[0] <= basin.mass_kg[1]
    st = Scripted(dual(), grounded(0.2, -0.2), gen=lambda a, r, s: cands(2), ik=lambda a, T: True)
    assert Planner(CFG, st, G, vocab).plan("x").ok
    assert [c[4] for c in st.log if c[0] == "select"] == [basin.mass_kg[1]]
    st = Scripted(dual(), grounded(0.2, -0.2), gen=lambda a, r, s: cands(2), ik=lambda a, T: True)
    assert Planner(replace(CFG, weight_check=False), st, G, vocab).plan("x").ok
    assert [c[4] for c in st.log if c[0] == "select"] == [0.0]


def test_dual_tries_the_queued_valid_pairs_before_selecting_again():
    # one selection returns three valid pairs; the right arm reaches only x = 0.62 (right index 2)
    def sel(left, right):
        return [PairChoice(0, 0), PairChoice(1, 1), PairChoice(0, 2)]
    st = Scripted(dual(), grounded(0.2, -0.2), gen=lambda a, r, s: cands(4),
                  ik=lambda a, T: a == "left" or abs(T[0, 3] - 0.62) < 1e-9)
    st.select = lambda left, right, grounded, ask, dl: (st.log.append(("select", len(left), len(right))), sel(left, right))[1]
    res = Planner(CFG, st, G).plan("x")
    assert res.ok and res.grasps[1].pose[0, 3] == pytest.approx(0.62)
    assert sum(c[0] == "select" for c in st.log) == 1
    assert [c[1] for c in st.log if c[0] == "ik"] == [(("left", 0.6), ("right", 0.6)), (("left", 0.61), ("right", 0.61)),
                                                     (("left", 0.6), ("right", 0.62))]


def _wall_scene():
    """A wall of points 30 mm beside a grasp at (0.6, 0, 0): the fully open finger (its link's
    outer face 37 mm off the centre line) meets it, a 10 mm pre-shape (20 mm) does not."""
    wall = np.array([[0.630, y, z] for y in np.linspace(-0.01, 0.01, 5) for z in np.linspace(0.0, 0.05, 6)])
    return Grounded(wall.astype(np.float32), (wall[:10].astype(np.float32),))


def test_commanded_opening_is_the_full_stroke_where_free_and_the_pre_shape_elsewhere():
    from grasp_nodes.grasping.cloud import commanded_openings
    g = _wall_scene()
    P = np.stack([top_down(0.6, 0.0), top_down(0.6, 0.3)])
    w = commanded_openings(P, [0.01, 0.01], g.object_points, G)
    assert w[0] == pytest.approx(0.01) and w[1] == pytest.approx(G.max_width)
    # the table counts too: a grasp whose open fingertips go below it keeps the pre-shape
    assert commanded_openings(P[1:], [0.01], g.object_points, G, table_z=0.0)[0] == pytest.approx(0.01)


@pytest.mark.parametrize("open_wide", [True, False])
def test_the_plan_commands_the_opening_policy(open_wide):
    g = _wall_scene()
    for y, wide in ((0.0, 0.01), (0.3, G.max_width)):
        c = ArmCandidates(np.stack([top_down(0.6, y)]), np.full(1, 0.01), np.zeros(1), np.zeros(1), np.zeros(1))
        st = Scripted(single("left"), g, gen=lambda a, r, s: c, ik=lambda a, T: True)
        res = Planner(replace(CFG, open_wide=open_wide), st, G).plan("x")
        assert res.ok and res.grasps[0].width == pytest.approx(wide if open_wide else 0.01)


def far_cands(n, near=0, y=0.0):
    """``near`` reachable top-down candidates after ``n - near`` 1.6 m out (beyond either arm)."""
    P = np.stack([top_down(1.6 + 0.01 * k, y) for k in range(n - near)] +
                 [top_down(0.6 + 0.01 * k, y) for k in range(near)])
    e = np.arange(n, dtype=float)
    return ArmCandidates(P, np.full(n, 0.04), e, e, np.zeros(n))


def test_best_within_reach_keeps_the_generators_order_and_falls_back_to_the_best():
    c = replace(far_cands(10, near=4), info={"n_sampled": 64})
    k = c.best_within_reach("left", 3, 0.1, REACH)
    assert list(k.global_energy) == [6.0, 7.0, 8.0]           # the best 3 of the 4 in reach, in order
    assert k.info == {"n_sampled": 64, "within_reach": 4}
    assert list(c.best_within_reach("left", 0, 0.1, REACH).global_energy) == [6.0, 7.0, 8.0, 9.0]
    # none in reach: the best of all, said so by the count
    none = far_cands(10).best_within_reach("left", 3, 0.1, REACH)
    assert list(none.global_energy) == [0.0, 1.0, 2.0] and none.info["within_reach"] == 0
    # the pre-grasp counts: a top-down grasp 0.8 m out is in reach, its pre-grasp 0.3 m above is not
    edge = ArmCandidates(np.stack([top_down(0.8, 0.0)]), np.full(1, 0.04), np.zeros(1), np.zeros(1), np.zeros(1))
    assert edge.best_within_reach("left", 1, 0.1, REACH).info["within_reach"] == 1
    assert edge.best_within_reach("left", 1, 0.3, REACH).info["within_reach"] == 0
    assert len(replace(far_cands(3), poses=np.zeros((0, 4, 4)), widths=np.zeros(0), global_energy=np.zeros(0),
                       part_energy=np.zeros(0), score=np.zeros(0)).best_within_reach("left", 3, 0.1, REACH)) == 0


def test_candidates_out_of_reach_never_reach_ik():
    st = Scripted(single("left"), grounded(0.1), gen=lambda a, r, s: far_cands(6, near=2), ik=lambda a, T: False)
    res = Planner(CFG, st, G).plan("x")
    assert res.status == Status.NO_IK
    assert [c[1][0][1] for c in st.log if c[0] == "ik"] == [0.6, 0.61]      # only the two in reach
    st = Scripted(single("left"), grounded(0.1), gen=lambda a, r, s: far_cands(6, near=2), ik=lambda a, T: False)
    res = Planner(replace(CFG, reach_filter=False), st, G).plan("x")
    assert sum(c[0] == "ik" for c in st.log) == CFG.max_ik_attempts           # the ablation tries them


def test_an_arm_with_nothing_in_reach_hands_over_to_the_other():
    def gen(arm, region, seed):
        return far_cands(4) if arm == "left" else cands(3, y=-0.1)
    st = Scripted(single(), grounded(0.2), gen=gen, ik=lambda a, T: True)
    res = Planner(CFG, st, G).plan("x")
    assert res.ok and [g.arm for g in res.grasps] == ["right"]
    # the left arm got its retries (new seeds) before the right one was asked
    assert [c[1] for c in st.log if c[0] == "generate"] == ["left"] * (1 + CFG.generate_retries) + ["right"]
    st = Scripted(single(), grounded(0.2), gen=lambda a, r, s: far_cands(4), ik=lambda a, T: True)
    res = Planner(CFG, st, G).plan("x")
    assert res.status == Status.NO_IK and not any(c[0] == "ik" for c in st.log)
    assert "left arm): all 4 candidates out of the arm's reach" in res.message
    assert "right arm): all 4 candidates out of the arm's reach" in res.message


class Cutting(Scripted):
    """A generator that returns its best ``k`` (0 = every one), as the generator node does."""

    def generate(self, arm, grounded, region, seed, n, k, dl, reach_offset_m=None):
        self.log.append(("generate", arm, region, seed, k, reach_offset_m))
        c = self.gen(arm, region, seed)
        if reach_offset_m is not None:
            return c.best_within_reach(arm, k, reach_offset_m, REACH)
        return c.take(np.arange(len(c))[:k or None])


@pytest.mark.parametrize("early", [True, False])
def test_the_reach_bound_runs_before_the_generators_cut(early):
    """40 survivors, the best 35 out of reach: with ``reach_before_cut`` the generator is asked
    to cut within the arm's reach (for the planner's pre-grasp) and the 5 in reach go on (best
    first); without, its best 32 are all out of reach and the arm fails NO_IK after its retries."""
    cfg = replace(CFG, reach_before_cut=early, num_returned=32)
    st = Cutting(single("left"), grounded(0.1), gen=lambda a, r, s: far_cands(40, near=5), ik=lambda a, T: True)
    res = Planner(cfg, st, G).plan("x")
    asked = [c[4:] for c in st.log if c[0] == "generate"]
    if early:
        assert res.ok and asked == [(32, cfg.pregrasp_offset_m)] and res.grasps[0].pose[0, 3] == pytest.approx(0.6)
        assert res.grasps[0].global_energy == 35.0          # the generator's rank kept
    else:
        assert res.status == Status.NO_IK and set(asked) == {(32, None)} and len(asked) == 1 + CFG.generate_retries   # the asked arm only
        assert "all 32 candidates out of the arm's reach" in res.message
    # nothing in reach at all: the best num_returned go on and the bound after centring says so
    st = Cutting(single("left"), grounded(0.1), gen=lambda a, r, s: far_cands(40), ik=lambda a, T: True)
    res = Planner(cfg, st, G).plan("x")
    assert res.status == Status.NO_IK and "all 32 candidates out of the arm's reach" in res.message


def test_dual_pairs_are_selected_among_reachable_candidates():
    st = Scripted(dual(), grounded(0.15, -0.15), gen=lambda a, r, s: far_cands(5, near=2, y=0.15 if a == "left" else -0.15),
                  ik=lambda a, T: True)
    res = Planner(CFG, st, G).plan("x")
    assert res.ok
    assert [c[1:3] for c in st.log if c[0] == "select"] == [(2, 2)]


def test_dual_without_a_cooperative_pair_generates_again_with_new_seeds():
    calls = []

    def sel(left, right):
        calls.append(1)
        if len(calls) < 3:
            raise GraspNodesError(Status.NO_GRASP, "no cooperative pair: 9 pairs")
        return PairChoice(0, 0)
    st = Scripted(dual(), grounded(0.15, -0.15), gen=lambda a, r, s: cands(2, y=0.15 if a == "left" else -0.15),
                  ik=lambda a, T: True, select=sel)
    res = Planner(CFG, st, G).plan("x")
    assert res.ok and len(calls) == 3
    rounds = 1 + CFG.generate_retries
    seeds = [c[3] for c in st.log if c[0] == "generate" and c[1] == "left"]
    assert seeds == [CFG.seed + k * rounds for k in range(3)]            # a new seed each round
    # every round without a pair: the plan ends NO_GRASP with the selection's reason
    st = Scripted(dual(), grounded(0.15, -0.15), gen=lambda a, r, s: cands(2, y=0.15 if a == "left" else -0.15),
                  ik=lambda a, T: True,
                  select=lambda l, r: (_ for _ in ()).throw(GraspNodesError(Status.NO_GRASP, "no cooperative pair")))
    res = Planner(CFG, st, G).plan("x")
    assert res.status == Status.NO_GRASP and res.failed_stage == "select" and "no cooperative pair" in res.message
    assert sum(c[0] == "generate" and c[1] == "left" for c in st.log) == rounds


def _revolved_grounded():
    """A seen half of a vertical cylinder (r 4 cm) and two 'handle' regions beside it."""
    rng = np.random.default_rng(5)
    a = np.pi + rng.uniform(-1.4, 1.4, 1500)
    z = rng.uniform(0.0, 0.1, 1500)
    body = np.c_[0.6 + 0.04 * np.cos(a), 0.04 * np.sin(a), z]
    h = [np.c_[np.full(60, 0.6), np.full(60, y), rng.uniform(0.03, 0.07, 60)] for y in (0.07, -0.07)]
    return Grounded(np.r_[body, h[0], h[1]].astype(np.float32), tuple(x.astype(np.float32) for x in h))


@pytest.mark.parametrize("complete", [False, True])
def test_completion_reaches_the_checks_and_never_the_generator(complete):
    g = _revolved_grounded()
    seen = []

    class Logged(Scripted):
        def generate(self, arm, grounded, region, seed, n, k, dl, reach_offset_m=None):
            seen.append(("generate", len(grounded.object_points)))
            return super().generate(arm, grounded, region, seed, n, k, dl, reach_offset_m)

        def select(self, left, right, grounded, ask, dl):
            seen.append(("select", len(grounded.object_points)))
            return super().select(left, right, grounded, ask, dl)
    st = Logged(dual(), g, gen=lambda a, r, s: cands(2, y=0.07 if a == "left" else -0.07), ik=lambda a, T: True)
    res = Planner(replace(CFG, complete_body=complete), st, G).plan("x")
    assert res.ok
    n = len(g.object_points)
    assert all(k == n for what, k in seen if what == "generate")
    selected = [k for what, k in seen if what == "select"]
    # completed: the body (not the two handles) turned three times about its axis, every 2nd point kept
    assert selected == ([n + 3 * 1500 // 2] if complete else [n])


@pytest.mark.parametrize("sink", [False, True])
def test_single_arm_candidates_are_sunk_on_the_checked_cloud_and_dual_ones_never(monkeypatch, sink):
    import grasp_nodes.planning.pipeline as pipeline
    calls = []

    def logged(P, W, cloud, gripper, table_z, part_cloud=None, **view):
        calls.append((len(P), len(cloud), None if part_cloud is None else len(part_cloud), table_z))
        Q = np.array(P)
        Q[:, 2, 3] -= 0.004
        return Q, np.asarray(W), np.full(len(P), 0.004)
    monkeypatch.setattr(pipeline, "sink_on_cloud", logged)
    g = _revolved_grounded()
    cfg = replace(CFG, sink=sink, centre=False, reach_filter=False, open_wide=False)
    st = Scripted(single(), Grounded(g.object_points, g.region_points[:1]), gen=lambda a, r, s: cands(3),
                  ik=lambda a, T: True)
    res = Planner(cfg, st, G).plan("x")
    assert res.ok
    if sink:
        # the completed cloud of the checks (the body and the handle not asked for, turned
        # three times, every 2nd point), the requested part's points, the table
        assert calls == [(3, len(g.object_points) + 3 * 1560 // 2, 60, cfg.table_z)]
        assert res.grasps[0].pose[2, 3] == pytest.approx(-0.004)
    else:
        assert calls == [] and res.grasps[0].pose[2, 3] == pytest.approx(0.0)
    calls.clear()
    st = Scripted(dual(), g, gen=lambda a, r, s: cands(2, y=0.07 if a == "left" else -0.07), ik=lambda a, T: True)
    assert Planner(cfg, st, G).plan("x").ok and calls == []


@pytest.mark.parametrize("centre,centre_dual", [(True, False), (False, True)])
def test_centring_runs_on_the_modes_the_config_names(monkeypatch, centre, centre_dual):
    # single-arm candidates are centred with ``centre`` (on the requested part's points),
    # dual-arm ones with ``centre_dual`` (on every point)
    import grasp_nodes.planning.pipeline as pipeline
    calls, parts, views = [], [], []

    def logged(P, W, cloud, gripper, table_z, part_cloud=None, **view):
        calls.append(len(P))
        parts.append(None if part_cloud is None else len(part_cloud))
        views.append((None if view["viewpoint"] is None else tuple(view["viewpoint"]), view["view_gate_deg"]))
        Q = np.array(P)
        Q[:, 0, 3] += 0.002
        return Q, np.asarray(W)
    monkeypatch.setattr(pipeline, "centre_on_cloud", logged)
    g = _revolved_grounded()
    cfg = replace(CFG, centre=centre, centre_dual=centre_dual, sink=False, reach_filter=False, open_wide=False)
    st = Scripted(single(), Grounded(g.object_points, g.region_points[:1]), gen=lambda a, r, s: cands(3),
                  ik=lambda a, T: True)
    res = Planner(cfg, st, G).plan("x")
    assert res.ok and calls == ([3] if centre else [])
    assert parts == ([len(g.region_points[0])] if centre else [])
    assert res.grasps[0].pose[0, 3] == pytest.approx(0.6 + (0.002 if centre else 0.0))
    assert views == ([(None, 0.0)] if centre else [])          # single arm: no view gate
    calls.clear()
    parts.clear()
    views.clear()
    eye = (0.12, 0.0, 0.62)
    st = Scripted(dual(), replace(g, viewpoint=np.array(eye)), gen=lambda a, r, s: cands(2, y=0.07 if a == "left" else -0.07),
                  ik=lambda a, T: True)
    res = Planner(cfg, st, G).plan("x")
    assert res.ok and calls == ([2, 2] if centre_dual else []) and parts == ([None, None] if centre_dual else [])
    # dual: the grounding's viewpoint and the configured gate reach the centring
    assert views == ([(eye, cfg.centre_dual_view_gate_deg)] * 2 if centre_dual else [])
    assert cfg.centre_dual_view_gate_deg == 45.0
    assert res.grasps[0].pose[0, 3] == pytest.approx(0.6 + (0.002 if centre_dual else 0.0))


def test_success_message_reports_the_plans_wall_time_not_the_sum_of_concurrent_stages():
    class Concurrent(Scripted):
        parallel_generation = True

        def generate(self, arm, grounded, region, seed, n, k, dl, reach_offset_m=None):
            time.sleep(0.2)
            return super().generate(arm, grounded, region, seed, n, k, dl, reach_offset_m)
    st = Concurrent(dual(), grounded(0.05, -0.05), gen=lambda a, r, s: cands(2, y=0.05 if a == "left" else -0.05),
                    ik=lambda a, T: True)
    t = time.monotonic()
    res = Planner(CFG, st, G).plan("x")
    wall = time.monotonic() - t
    assert res.ok
    reported = float(res.message.rsplit(" in ", 1)[1].removesuffix(" s"))
    summed = sum(d for _, d in res.timings)
    assert summed >= 0.4 and reported <= wall + 0.01 and reported < summed - 0.1


def test_roll_gate_opens_only_when_no_candidate_is_predicted_to_carry_the_weight():
    from grasp_nodes.grasping.quality import pinch_load_ratio
    p = Planner(CFG, Scripted(single(), grounded(0.0)), G)
    com = np.array([0.6, 0.0, 0.0])
    near, far = cands(2), cands(2, y=0.3)        # closing along x; the far ones' lever is along y
    r = lambda c: pinch_load_ratio(c.poses, com, 1.0 * 9.81, G.grip_force, G.friction)   # noqa: E731
    assert r(near).max() < 1.0 <= r(far).min()  # the far pinches spin about their closing axis
    assert not p._short_of_weight(near, None, com, 1.0)
    assert p._short_of_weight(far, None, com, 1.0)
    assert not p._short_of_weight(ArmCandidates.concat([far, near]), None, com, 1.0)   # one carries it
    assert not Planner(replace(CFG, roll_gate_ratio=0.0), p.stages, G)._short_of_weight(far, None, com, 1.0)
    with pytest.raises(ValueError):
        replace(CFG, roll_gate_ratio=-1.0).validate()


@pytest.mark.parametrize("gate", [0.0, 1.0])
def test_the_plan_adds_roll_variants_when_the_gate_opens(monkeypatch, gate):
    calls = []

    def rolls(self, arm, c, grounded, cloud=None):
        calls.append(len(c))
        return c
    monkeypatch.setattr(Planner, "_with_rolls", rolls)
    # a 1.5 kg-prior kettle held 0.3 m from its cloud, across the lever: no candidate carries it
    parsed = replace(single(), object="kettle")
    st = Scripted(parsed, grounded(0.0), gen=lambda a, r, s: cands(3, y=0.3), ik=lambda a, T: True)
    cfg = replace(CFG, screen_single=True, roll_gate_ratio=gate, reach_filter=False, sink=False, centre=False)
    assert Planner(cfg, st, G).plan("x").ok
    assert calls == ([3] if gate else [])


@pytest.mark.parametrize("slide", [False, True])
def test_slid_copies_are_added_only_when_no_candidate_is_free_on_the_part(monkeypatch, slide):
    import grasp_nodes.planning.pipeline as pl
    calls, free_on = [], {"v": False}

    def slides(self, arm, c, part, cloud):
        calls.append(len(c))
        return c
    monkeypatch.setattr(Planner, "_with_slides", slides)
    monkeypatch.setattr(pl, "on_part_free", lambda P, *a, **k: np.full(len(P), free_on["v"]))
    st = Scripted(single(), grounded(0.0), gen=lambda a, r, s: cands(3), ik=lambda a, T: True)
    cfg = replace(CFG, screen_single=True, slide_off_part=slide, roll_gate_ratio=0.0, reach_filter=False,
                  sink=False, centre=False)
    assert Planner(cfg, st, G).plan("x").ok
    assert calls == ([3] if slide else [])
    free_on["v"] = True                       # a candidate already passes: nothing is slid
    calls.clear()
    assert Planner(cfg, st, G).plan("x").ok and calls == []


@pytest.mark.parametrize("on", [False, True])
def test_copies_slid_towards_the_weight_are_added_with_a_weight_prior(monkeypatch, on):
    """slide_to_weight: the single-arm plan appends the copies of
    grasping.refine.weight_slide_variants (the weight's point from the COM prior or the cloud)
    to the candidates, as the other variants, before the roll gate; none without a weight prior."""
    import grasp_nodes.planning.pipeline as pl
    seen = []

    def fake(P, cloud, part, gripper, com, table_z=None):
        seen.append((len(P), np.asarray(com, float).shape))
        V = P[[0]].copy()
        V[:, 1, 3] += 0.02
        return V, np.array([0.03]), np.array([0])
    monkeypatch.setattr(pl, "weight_slide_variants", fake)
    parsed = replace(single(), object="pan")
    st = Scripted(parsed, grounded(0.0), gen=lambda a, r, s: cands(3), ik=lambda a, T: True)
    cfg = replace(CFG, screen_single=True, slide_to_weight=on, roll_gate_ratio=0.0, reach_filter=False,
                  sink=False, centre=False)
    res = Planner(cfg, st, G).plan("x")
    assert res.ok and seen == ([(3, (3,))] if on else [])
    seen.clear()                               # no weight prior (weight_check off): no slide
    assert Planner(replace(cfg, weight_check=False), st, G).plan("x").ok and seen == []


@pytest.mark.parametrize("on", [False, True])
def test_a_second_generation_on_the_weight_end(on):
    """weight_end: with a weight prior, the single-arm plan generates again (another seed) on the
    requested straight part's end nearest the weight and appends those candidates; a part that
    is not straight gets no second generation."""
    rng = np.random.default_rng(1)
    obj = (rng.normal(0, 0.03, (300, 3)) + [0.6, 0.0, 0.0]).astype(np.float32)
    bar = np.c_[np.linspace(0.62, 0.80, 120), rng.normal(0, 0.004, 120), rng.normal(0, 0.004, 120)].astype(np.float32)
    regions = []

    class Seen(Scripted):
        def generate(self, arm, grounded, region, seed, n, k, dl, reach_offset_m=None):
            regions.append((seed, np.asarray(grounded.region_points[region]).copy(), n))
            return super().generate(arm, grounded, region, seed, n, k, dl, reach_offset_m)
    parsed = replace(single(), object="pan")
    st = Seen(parsed, Grounded(np.r_[obj, bar], (bar,)), gen=lambda a, r, s: cands(3), ik=lambda a, T: True)
    cfg = replace(CFG, screen_single=True, weight_end=on, weight_end_gate_ratio=0.0, roll_gate_ratio=0.0,
                  reach_filter=False, sink=False, centre=False, part_com=False, slide_off_part=False)
    res = Planner(cfg, st, G).plan("x")
    assert res.ok and len(regions) == (2 if on else 1)
    for gate, n in ((1e-9, 2), (1e9, 1)):      # the gate: only when no candidate carries the weight
        regions.clear()
        assert Planner(replace(cfg, weight_end_gate_ratio=gate), st, G).plan("x").ok
        assert len(regions) == (n if on else 1)
    regions.clear()
    res = Planner(cfg, st, G).plan("x")
    if on:
        (s0, r0, n0), (s1, r1, n1) = regions
        assert s1 != s0 and len(r1) < 0.6 * len(r0)
        assert (n0, n1) == (cfg.num_samples, cfg.weight_end_samples)
        assert r1[:, 0].max() < 0.62 + 0.45 * 0.18                # the end nearest the body at x = 0.6
    regions.clear()
    st.grounded = Grounded(obj, (obj[:60],))                   # a blob: not straight, one generation
    assert Planner(cfg, st, G).plan("x").ok and len(regions) == 1


def test_slid_copies_follow_their_sources_and_keep_their_scores(monkeypatch):
    import grasp_nodes.planning.pipeline as pl
    c = cands(3)
    V = c.poses[[2]].copy()
    V[:, 0, 3] += 0.008
    monkeypatch.setattr(pl, "slide_variants", lambda P, *a, **k: (V, np.array([0.03]), np.array([2])))
    p = Planner(replace(CFG, reach_filter=False, open_wide=False), Scripted(single(), grounded(0.0)), G)
    out = p._with_slides("left", c, np.zeros((10, 3)), np.zeros((10, 3)))
    assert len(out) == 4 and np.allclose(out.poses[3], V[0]) and out.widths[3] == 0.03
    assert out.global_energy[3] == c.global_energy[2] and out.part_energy[3] == c.part_energy[2]


@pytest.mark.parametrize("cos", [0.0, 0.9])
def test_face_preference_reaches_the_screen(monkeypatch, cos):
    import grasp_nodes.planning.pipeline as pl
    seen = []
    real = pl.screen_order

    def spy(*a, **k):
        seen.append(k.get("face_align_cos"))
        return real(*a, **k)
    monkeypatch.setattr(pl, "screen_order", spy)
    st = Scripted(single(), grounded(0.0), gen=lambda a, r, s: cands(3), ik=lambda a, T: True)
    cfg = replace(CFG, screen_single=True, face_align_cos=cos, reach_filter=False, sink=False, centre=False)
    assert Planner(cfg, st, G).plan("x").ok and seen == [cos]
    with pytest.raises(ValueError):
        replace(CFG, face_align_cos=1.5).validate()
