"""MuJoCo lift-and-shake trial: real lifts, failures where physics says so, clear bad-input errors."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from grasp_nodes.gripper import load_gripper
from grasp_nodes.grasping.collision import check_collision, object_bvh
from grasp_nodes.grasping.mesh import mesh_from_object
from grasp_nodes.grasping.shapes import SimpleObject, box_object, cylinder_object, mug_like_object
from grasp_nodes.physics.mujoco_trial import (REASONS, TrialConfig, build_mjcf, build_trial_model,
                                              run_trial, run_trials, sensitivity_configs)
from geometry_fixtures import pose


@pytest.fixture(scope="module")
def gripper():
    return load_gripper("baxter_electric")


@pytest.fixture(scope="module")
def box():
    return box_object((0.04, 0.06, 0.10))


def test_top_down_box_grasp_lifts_the_object(gripper, box):
    tm = build_trial_model(box, gripper)
    T = pose([1, 0, 0], [0, 0, -1], [0, 0, 0.085])
    r = tm.run(T, seed=0)
    assert r.success and r.reason == "ok" and r.both_contact
    assert r.drift_m < 0.005
    # the object really went up with the hand: read the simulated positions
    assert r.lift_m == pytest.approx(0.10, abs=0.01)
    z_obj = tm.data.xipos[tm.b_obj][2]
    assert z_obj == pytest.approx(box.com[2] + 0.10, abs=0.01)
    # the pads stopped on the 4 cm faces: finger joints at (0.04 - min_width) / 2
    q = tm.data.qpos[[tm.q_fpos, tm.q_fneg]]
    assert np.allclose(q, (0.04 - gripper.min_width) / 2, atol=1.5e-3)


def test_side_grasp_on_cylinder_succeeds(gripper):
    cyl = cylinder_object(radius=0.02, height=0.12)
    r = run_trial(cyl, pose([0, 1, 0], [1, 0, 0], [0, 0, 0.06]), gripper, seed=1)
    assert r.success and r.lift_m > 0.09


def test_handle_grasp_succeeds_and_part_is_hit(gripper):
    mug = mug_like_object()
    xg = 0.035 + 0.045 - 0.01
    r = run_trial(mug, pose([0, 1, 0], [-1, 0, 0], [xg, 0, 0.045]), gripper, seed=0)
    assert r.success, r


def test_finger_parts_name_what_each_finger_touches_in_the_physics(gripper, box):
    mug = mug_like_object()
    xg = 0.035 + 0.045 - 0.01
    r = run_trial(mug, pose([0, 1, 0], [-1, 0, 0], [xg, 0, 0.045]), gripper, seed=0)
    assert r.finger_parts == ((1,), (1,))            # both pads on the handle (label 1)
    # a top-down pinch across the body, away from the handle: both fingers on the body only
    r = run_trial(mug, pose([0, 1, 0], [0, 0, -1], [-0.01, 0, 0.09]), gripper, seed=0)
    assert r.finger_parts == ((0,), (0,)), r
    r = run_trial(box, pose([1, 0, 0], [0, 0, -1], [0, 0, 0.3]), gripper, seed=0)
    assert r.finger_parts == ((), ())


def test_free_space_grasp_fails(gripper, box):
    r = run_trial(box, pose([1, 0, 0], [0, 0, -1], [0, 0, 0.3]), gripper, seed=0)
    assert not r.success and r.reason == "no_contact" and not r.both_contact


def test_heavy_object_with_low_friction_drops(gripper):
    heavy = box_object((0.04, 0.06, 0.10), density=5000.0)          # 1.2 kg, 11.8 N
    slippery = dataclasses.replace(gripper, friction=0.25)          # 2 x 0.25 x 20 N = 10 N
    r = run_trial(heavy, pose([1, 0, 0], [0, 0, -1], [0, 0, 0.085]), slippery, seed=0)
    assert not r.success and r.reason == "dropped"
    r = run_trial(heavy, pose([1, 0, 0], [0, 0, -1], [0, 0, 0.085]), gripper, seed=0)
    assert r.success


def test_deterministic_for_a_seed_and_batch(gripper, box):
    T = pose([1, 0, 0], [0, 0, -1], [0.0, 0.01, 0.08])
    a = run_trial(box, T, gripper, seed=5)
    b = run_trial(box, T, gripper, seed=5)
    assert a == b
    rs = run_trials(box, np.stack([T, T]), gripper, seed=5)
    assert rs[0] == a and len(rs) == 2


def test_intersecting_grasp_is_flagged_by_fcl(gripper, box):
    T = pose([1, 0, 0], [0, 0, -1], [0.03, 0, 0.085])     # -x pad inside the box
    c, d = check_collision(gripper, T, gripper.max_width, object_bvh(mesh_from_object(box)))
    assert c and d < -0.005


def test_bad_inputs_raise(gripper, box):
    T = pose([1, 0, 0], [0, 0, -1], [0, 0, 0.085])
    T[1, 3] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        run_trial(box, T, gripper)
    with pytest.raises(ValueError, match="orthonormal"):
        run_trial(box, np.diag([2.0, 1, 1, 1]), gripper)
    bad = dataclasses.replace(gripper, finger_stroke=-0.01)
    with pytest.raises(ValueError, match="finger_stroke"):
        build_trial_model(box, bad)
    # non-watertight mesh (one face removed), zero-area faces, empty mesh
    open_mesh = dataclasses.replace(box, faces=box.faces[1:], face_part=box.face_part[1:])
    with pytest.raises(ValueError, match="watertight"):
        build_trial_model(open_mesh, gripper)
    v = box.vertices.copy()
    v[box.faces[0, 1]] = v[box.faces[0, 0]]
    with pytest.raises(ValueError, match="zero-area"):
        build_trial_model(dataclasses.replace(box, vertices=v), gripper)
    empty = dataclasses.replace(box, vertices=np.zeros((0, 3)), faces=np.zeros((0, 3), int))
    with pytest.raises(ValueError, match="non-empty"):
        build_trial_model(empty, gripper)
    # degenerate physics data
    flat = [np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], float)]
    with pytest.raises(ValueError, match="degenerate"):
        build_trial_model(dataclasses.replace(box, convex_pieces=flat), gripper)
    with pytest.raises(ValueError, match="mass"):
        build_trial_model(dataclasses.replace(box, mass=0.0), gripper)
    with pytest.raises(ValueError, match="timestep"):
        build_trial_model(box, gripper, TrialConfig(timestep=float("nan")))


def test_reasons_are_stable():
    assert REASONS[0] == "ok" and REASONS.index("not_simulated") == 6
    assert isinstance(box_object(), SimpleObject)


# ---- the four judge modelling faults of issue 16, each against a known mechanical answer ----
def test_coupled_fingers_carry_a_vertical_pinch_load(gripper):
    """Baxter URDF mimic (multiplier -1) as an equality constraint: a 0.5 kg bar pinched through
    its thickness (closing axis vertical) is carried by the jaws staying symmetric; uncoupled,
    the pair slides together to a joint stop (the old fault: ~9 mm of drift)."""
    from grasp_nodes.bench import judge
    bar, T, h = judge._bar_setup("vertical")
    obj = judge.with_mass(bar, 0.5, [0.0, 0.0, h])
    tm = build_trial_model(obj, gripper, TrialConfig())
    r = tm.run(T, seed=0)
    q = tm.data.qpos[[tm.q_fpos, tm.q_fneg]]
    assert r.success and r.drift_m < 0.002 and abs(q[0] - q[1]) < 1e-3, (r, q)
    assert tm.model.neq == 2                                  # weld + finger coupling
    loose = build_trial_model(obj, gripper, TrialConfig(couple_fingers=False))
    r2 = loose.run(T, seed=0)
    q2 = loose.data.qpos[[loose.q_fpos, loose.q_fneg]]
    assert abs(q2[0] - q2[1]) > 5e-3 and r2.drift_m > 0.005, (r2, q2)


def test_shake_pulse_is_smooth_and_within_baxter_limits():
    from grasp_nodes.physics.mujoco_trial import PULSE_PEAK_ACCEL, PULSE_PEAK_RATE, pulse, shake_peaks
    s = np.linspace(0.0, 1.0, 20001)
    b = np.array([pulse(x) for x in s])
    v = np.gradient(b, s)
    a = np.gradient(v, s)
    assert b[0] == 0.0 and b[-1] == 0.0 and b.max() == pytest.approx(1.0, abs=1e-6)
    assert abs(v[0]) < 1e-3 and abs(v[-1]) < 1e-3           # zero speed at both ends
    assert abs(a[1]) < 0.05 and abs(a[-2]) < 0.05          # zero acceleration at both ends
    assert np.abs(v).max() == pytest.approx(PULSE_PEAK_RATE, rel=1e-3)
    assert np.abs(a[5:-5]).max() == pytest.approx(PULSE_PEAK_ACCEL, rel=1e-2)
    pk = shake_peaks(TrialConfig())
    assert pk["rot_speed_rad_s"] < 4.0                     # Baxter URDF wrist limit
    assert pk["rot_accel_rad_s2"] * 0.2 < 9.81             # < 1 g at 0.2 m from the grasp


def test_multiccd_is_set_explicitly_and_gives_multi_point_pads(gripper, box):
    """A 0.5 kg box pinched at its centre: several contacts per pad hold it; with one contact
    per pad (multiccd off) it slips (the MuJoCo 3.x default)."""
    import mujoco

    from grasp_nodes.bench import judge
    bit = int(mujoco.mjtDisableBit.mjDSBL_MULTICCD)
    T = pose([1, 0, 0], [0, 0, -1], [0, 0, 0.085])
    obj = judge.with_mass(box, 0.5)
    on = build_trial_model(obj, gripper, TrialConfig())
    assert 'multiccd="enable"' in on.xml and not on.model.opt.disableflags & bit
    r = on.run(T, seed=0)
    assert r.success and len(judge.pad_contacts(on)[1]) >= 6
    off = build_trial_model(obj, gripper, TrialConfig(multiccd=False))
    assert off.model.opt.disableflags & bit
    r2 = off.run(T, seed=0)
    assert len(judge.pad_contacts(off)[1]) <= 2 and not r2.success


def test_drift_is_measured_at_the_grasp_not_the_com(gripper):
    """A long object turning 0.1 rad about the grasp centre, its COM 0.2 m away: the old COM
    measure read 20 mm; the grasp-point drift reads ~0 and the rotation 0.1 rad. A 5 mm
    translation in the hand reads 5 mm for long and compact objects alike."""
    import mujoco

    from grasp_nodes.bench import judge
    bar = judge.with_mass(judge.bar_object(), 0.2, [0.0, 0.2, 0.08])
    tm = build_trial_model(bar, gripper)
    m, d = tm.model, tm.data
    mujoco.mj_resetData(m, d)
    c = np.array([0.0, 0.0, 0.08])                         # grasp centre (hand origin)
    d.qpos[tm.q_hand:tm.q_hand + 3] = c
    d.qpos[tm.q_hand + 3:tm.q_hand + 7] = [1, 0, 0, 0]
    mujoco.mj_kinematics(m, d)
    ref = [tm.object_pose_in_hand(0)]
    com0 = tm.object_in_hand(0)
    th = 0.1
    R = np.array([[1, 0, 0], [0, np.cos(th), -np.sin(th)], [0, np.sin(th), np.cos(th)]])
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, R.reshape(-1))
    d.qpos[tm.q_obj:tm.q_obj + 3] = c - R @ c                # rotate about the grasp centre
    d.qpos[tm.q_obj + 3:tm.q_obj + 7] = q
    mujoco.mj_kinematics(m, d)
    drift, rot = tm.grasp_drift(ref)
    assert drift < 1e-9 and rot == pytest.approx(th, abs=1e-9)
    assert np.linalg.norm(tm.object_in_hand(0) - com0) > 0.019      # what the COM rule saw
    d.qpos[tm.q_obj:tm.q_obj + 3] = [0.0, 0.005, 0.0]
    d.qpos[tm.q_obj + 3:tm.q_obj + 7] = [1, 0, 0, 0]
    mujoco.mj_kinematics(m, d)
    drift, rot = tm.grasp_drift(ref)
    assert drift == pytest.approx(0.005, abs=1e-9) and rot < 1e-9


def test_trial_model_has_no_dead_finger_contacts():
    from grasp_nodes.physics.mujoco_trial import TrialModel
    assert not hasattr(TrialModel, "finger_contacts")


def test_world_overrides_and_sensitivity_configs(gripper, box):
    """TrialConfig overrides the grip force, friction and object mass of the compiled world;
    sensitivity_configs gives the table's variations (SDK default holding force 30 % of
    20 N, mu 0.6 / 1.0, mass +-30 %)."""
    import mujoco
    v = sensitivity_configs()
    assert set(v) == {"nominal", "grip_low", "grip_high", "mu_0.6", "mu_1.0", "mass_-30%", "mass_+30%"}
    assert v["grip_low"][0].grip_force == pytest.approx(6.0)
    assert v["grip_high"][0].grip_force == pytest.approx(20.0)
    assert v["mass_-30%"][1] == pytest.approx(0.7) and v["mass_+30%"][0].mass_scale == pytest.approx(1.3)
    m0 = mujoco.MjModel.from_xml_string(build_mjcf(box, gripper, TrialConfig()))
    cfg = dataclasses.replace(TrialConfig(), grip_force=6.0, friction=0.6, mass_scale=1.3)
    m1 = mujoco.MjModel.from_xml_string(build_mjcf(box, gripper, cfg))
    b = mujoco.mj_name2id(m0, mujoco.mjtObj.mjOBJ_BODY, "object")
    assert m1.body_mass[b] == pytest.approx(1.3 * m0.body_mass[b])
    assert np.allclose(m1.body_inertia[b], 1.3 * m0.body_inertia[b])
    assert m1.actuator_forcerange[0, 1] == pytest.approx(6.0) and m0.actuator_forcerange[0, 1] == 20.0
    pad = mujoco.mj_name2id(m1, mujoco.mjtObj.mjOBJ_GEOM, "pad_pos")
    assert m1.geom_friction[pad, 0] == pytest.approx(0.6)
    with pytest.raises(ValueError):
        dataclasses.replace(TrialConfig(), mass_scale=0.0).validate()
    with pytest.raises(ValueError):
        dataclasses.replace(TrialConfig(), grip_force=-1.0).validate()
    # a heavy box held at 20 N and mu 1 (2 mu F = 40 N > 11.8 N) drops at mu 0.25 via the config
    heavy = box_object((0.04, 0.06, 0.10), density=5000.0)
    T = pose([1, 0, 0], [0, 0, -1], [0, 0, 0.085])
    assert run_trial(heavy, T, gripper, seed=0).success
    assert not run_trial(heavy, T, gripper, seed=0, cfg=dataclasses.replace(TrialConfig(), friction=0.25)).success


def test_the_approach_from_the_pre_grasp_meets_what_is_in_the_way(gripper, box):
    """With ``approach_distance`` each hand starts back along its approach axis and moves in to
    the grasp: a jaw pre-shaped narrower than the part lands on it and never pinches it, where
    a hand placed at the grasp pose has the solver push its pads out of the box and holds."""
    T = pose([1, 0, 0], [0, 0, -1], [0, 0, 0.085])         # top-down across the 40 mm faces
    app = TrialConfig()
    assert app.approach_distance == pytest.approx(0.10)    # the default: the cell's pre-grasp offset
    placed_cfg = TrialConfig(approach_distance=0.0)
    # a clear path (the jaw opened wider than the box): the same hold either way
    for w in (None, 0.045):
        assert run_trial(box, T, gripper, seed=0, width=w, cfg=placed_cfg).success
        r = run_trial(box, T, gripper, seed=0, width=w, cfg=app)
        assert r.success and r.lift_m == pytest.approx(0.10, abs=0.01), r
    # pre-shaped to 30 mm on a 40 mm box: placed at the grasp it starts 5 mm inside each face
    placed = run_trial(box, T, gripper, seed=0, width=0.030, cfg=placed_cfg)
    assert placed.start_penetration_m > 0.004 and placed.success
    r = run_trial(box, T, gripper, seed=0, width=0.030, cfg=app)
    assert not r.success and r.lift_m < 0.01, r
    assert placed.approach_push_m == 0.0 < r.approach_push_m              # the approach met the box
    # the dual trial approaches with both hands
    from grasp_nodes.physics.mujoco_trial import run_dual_trial
    bar = box_object((0.04, 0.24, 0.06))
    Ta = pose([1, 0, 0], [0, 0, -1], [0, 0.07, 0.045])
    Tb = pose([1, 0, 0], [0, 0, -1], [0, -0.07, 0.045])
    assert run_dual_trial(bar, Ta, Tb, gripper, seed=0, cfg=placed_cfg, widths=(0.045, 0.030)).success
    assert run_dual_trial(bar, Ta, Tb, gripper, seed=0, cfg=app, widths=(0.045, 0.045)).success
    assert not run_dual_trial(bar, Ta, Tb, gripper, seed=0, cfg=app, widths=(0.045, 0.030)).success
    for bad in (-0.01, 0.6, float("nan")):
        with pytest.raises(ValueError):
            dataclasses.replace(TrialConfig(), approach_distance=bad).validate()
    with pytest.raises(ValueError):
        dataclasses.replace(TrialConfig(), approach_time=0.0).validate()
