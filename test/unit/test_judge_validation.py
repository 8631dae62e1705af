"""The physics judge against mechanics with known answers (quick cases of `bench judge`).

Each case brackets the predicted threshold: held 15 % (friction: 10 %) below it, dropped or
slipped 15 % (10 %) above it, so a judge that is too strong or too weak fails.
"""
from __future__ import annotations

import pytest

from grasp_nodes.bench import judge
from grasp_nodes.gripper import load_gripper
from grasp_nodes.physics.mujoco_trial import TrialConfig, shake_peaks


@pytest.fixture(scope="module")
def gripper():
    return load_gripper("baxter_electric")


def test_friction_threshold_2_mu_f(gripper):
    r = judge.case_friction(gripper, quick=True)
    assert r["friction_pred_kg"] == pytest.approx(2 * 1.0 * 20.0 / (9.81 + 0.15), rel=1e-3)
    assert r["friction_below_held"] and not r["friction_above_held"], r


def test_horizontal_pinch_slips_at_the_contact_model_torque(gripper):
    r = judge.case_horizontal(gripper, quick=True)
    assert r["horizontal_contacts"] >= 6          # multiccd: several points per pad
    assert r["horizontal_below_held"] and not r["horizontal_above_held"], r


def test_vertical_pinch_holds_to_the_pad_length_couple(gripper):
    r = judge.case_vertical(gripper, quick=True)
    assert r["vertical_below_held"] and not r["vertical_above_held"], r


def test_dual_arm_weight_splits(gripper):
    r = judge.case_dual(gripper, quick=True)
    assert r["dual_mid_pair_held"] and not r["dual_mid_one_hand_held"], r
    assert r["dual_below_held"] and not r["dual_above_held"], r


def test_the_part_rule_follows_what_the_fingers_press_on(gripper):
    """On the rail object: the judge's part rule (force share) says "by the handle" exactly where
    both fingers close on the rail by the geometry; the ray grid of sessions 1-20 misses the
    pinch 12 mm off the rail's centre, which the compliant hand centres on the rail, and a
    centred pinch on a rail thinner than its row spacing."""
    r = judge.case_part_rule(gripper)
    for name, (_, _, truth) in judge.PART_RULE_CASES.items():
        assert r[f"part_rule_{name}_force"] == (truth == "handle"), (name, r)
    assert r["part_rule_offset_finger_parts"] == [["handle"], ["handle"]], r
    assert not r["part_rule_offset_rays"] and r["part_rule_centred_rays"], r
    # a 10 mm tall rail lies between the grid's rows: the rays miss even the centred pinch
    assert r["part_rule_thin_force"] and not r["part_rule_thin_rays"], r
    assert r["part_rule_force_agrees"] == "5/5"
    assert "body" in sum(r["part_rule_straddle_finger_parts"], []), r
    assert min(r["part_rule_centred_handle_share"]) == 1.0 and max(r["part_rule_wall_handle_share"]) == 0.0, r


def test_held_by_part_reads_every_finger_of_every_hand():
    from grasp_nodes.physics.mujoco_trial import DualTrialResult, TrialResult, held_by_part

    def single(a, b):
        return TrialResult(True, True, 0.0, "ok", finger_part_forces=(a, b))
    on = ((1, 9.0), (0, 1.0))
    assert held_by_part(single(on, ((1, 5.0),)), 1)
    assert not held_by_part(single(on, ((1, 4.9), (0, 5.1))), 1)      # the body carries the larger share
    assert held_by_part(single(on, ((1, 5.0), (0, 5.0))), 1)           # half counts
    assert not held_by_part(single(on, ()), 1) and not held_by_part(single(on, ()), None)   # a finger on nothing
    assert held_by_part(single(((0, 1.0),), ((2, 1.0),)), None)        # the whole object: any part
    assert not held_by_part(single(((1, 0.0),), ((1, 0.0),)), 1)       # touching without force

    def dual(*hands):
        return DualTrialResult(True, "ok", True, True, 0.0, finger_part_forces=hands)
    assert held_by_part(dual((on, on), (on, on)), 1)
    assert not held_by_part(dual((on, on), (on, ((0, 2.0),))), 1)
    assert not held_by_part(dual(), 1)



def test_verdict_and_the_part_label_of_a_parse():
    from grasp_nodes.bench.paper import _part_index
    from grasp_nodes.objects import make_object
    from grasp_nodes.physics.mujoco_trial import TrialResult, judge_verdict
    on = ((1, 9.0), (0, 1.0))
    assert judge_verdict(TrialResult(True, True, 0.0, "ok", finger_part_forces=(on, on)), 1) == "ok"
    assert judge_verdict(TrialResult(True, True, 0.0, "ok", finger_part_forces=(on, on)), 0) == "off_part"
    assert judge_verdict(TrialResult(False, False, 0.0, "dropped", finger_part_forces=(on, on)), 1) == "dropped"
    mug = make_object("mug", seed=0)
    assert _part_index(mug, "") is None and _part_index(mug, "handle") == mug.part_names.index("handle")
    # a part the object lacks (a wrong parse) is carried by none of its pieces: never held by it
    lacking = _part_index(mug, "blade")
    assert lacking not in range(len(mug.part_names)) and lacking != -1
    assert judge_verdict(TrialResult(True, True, 0.0, "ok", finger_part_forces=(on, on)), lacking) == "off_part"

def test_table_contact_takes_the_table_friction(gripper):
    # a box launched along the table slides v0^2 / (2 mu_table g): 32 mm at mu 0.4; with the
    # larger of the two coefficients (the object's 1.0) it would stop after 13 mm
    r = judge.case_table(gripper)
    assert r["table_slide_ratio"] == pytest.approx(1.0, abs=0.1), r
    assert r["table_slide_rest_speed"] < 1e-3, r


def test_shake_within_baxter_wrist_limits():
    pk = shake_peaks(TrialConfig())
    assert pk["rot_speed_rad_s"] < 4.0            # URDF wrist velocity limit
    assert pk["rot_accel_rad_s2"] * 0.2 < 9.81     # < 1 g at 0.2 m from the grasp
    assert pk["trans_accel_m_s2"] < 9.81


def test_oracle_finds_a_mug_handle_grasp_and_a_basin_pair():
    from grasp_nodes.bench import oracle
    r = oracle.oracle_scene(oracle.paper_scene("mug", 0), "single", "handle", budget=96,
                            max_ik=16, max_trials=4)
    assert r["success"] and r["trials"] >= 1 and r["reason"] == "ok", r
    r = oracle.oracle_scene(oracle.paper_scene("basin", 0), "dual", "rim", budget=96,
                            max_ik=16, max_trials=4)
    assert r["success"] and r["reason"] == "ok", r
    with pytest.raises(ValueError, match="mode"):
        oracle.oracle_scene(oracle.paper_scene("mug", 0), "triple", "handle")


def test_oracle_search_widens_until_a_step_succeeds(monkeypatch):
    from grasp_nodes.bench import oracle
    calls = []

    def fake(scene, mode, part, budget, max_ik, max_trials, cfg=None):
        calls.append(budget)
        return {"success": budget >= 20, "trials": max_trials, "wall_s": 0.5, "reason": "ok" if budget >= 20 else "dropped"}
    monkeypatch.setattr(oracle, "oracle_scene", fake)
    r = oracle.oracle_search(None, "single", "handle", ladder=((10, 1, 2), (20, 1, 3), (40, 1, 4)))
    assert calls == [10, 20] and r["success"] and r["level"] == 1 and r["trials"] == 5 and r["wall_s"] == 1.0
    calls.clear()
    r = oracle.oracle_search(None, "single", "handle", ladder=((1, 1, 1), (2, 1, 1)))
    assert calls == [1, 2] and not r["success"] and r["level"] == 1 and r["reason"] == "dropped"


def test_preshaped_jaw_starts_at_the_commanded_opening(gripper):
    r = judge.case_preshape(gripper)
    assert r["preshape_preshaped_held"] and not r["preshape_preshaped_collision"], r
    assert r["preshape_preshaped_start_penetration_mm"] < 0.5, r
    # fully open, the finger links start 7 mm inside the walls: what the pre-shape avoids
    assert r["preshape_open_collision"] and r["preshape_open_start_penetration_mm"] > 5.0, r
    # approaching from the pre-grasp (the judge's protocol), the pre-shaped jaw still holds
    assert r["preshape_preshaped_approach_held"] and r["preshape_preshaped_approach_reason"] == "ok", r


def test_opening_width_is_validated_and_maps_to_the_finger_stroke(gripper):
    from grasp_nodes.physics.mujoco_trial import build_dual_trial_model
    tm = build_dual_trial_model(judge.fin_object(), gripper)
    s = tm.strokes([0.02, None])
    assert s[0] == pytest.approx((0.02 - gripper.min_width) / 2)
    assert s[1] == pytest.approx(gripper.finger_stroke)
    for bad in ([float("nan"), None], [gripper.max_width + 1e-3, None], [0.0, None], [0.02]):
        with pytest.raises(ValueError):
            tm.strokes(bad)
