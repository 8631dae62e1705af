"""Validation of the physics judge against mechanics with known answers: `grasp-nodes bench judge`.

Every case runs through the judge's own trial (:mod:`grasp_nodes.physics.mujoco_trial`, the
Baxter electric gripper of config/grippers/baxter_electric.yaml) on a test body whose mass,
centre of mass and inertia are set directly, so the load is known exactly. The static cases use
:func:`static_config`: the judge's world with a slow lift (2 s for 10 cm, peak acceleration
6 h / T^2 = 0.15 m/s^2, added to g in every prediction) and no shake; the threshold is found by
bisection on the mass and compared with the prediction.

* ``friction``: a 40 x 60 x 100 mm box pinched at its centre (horizontal closing axis, no
  torque). Lifts iff 2 mu F >= m (g + a): m* = 2 mu F / (g + a).
* ``horizontal_torque``: a bar on two pedestals, pinched across its width (horizontal closing
  axis) with the centre of mass ``d`` along the bar: the weight's torque m g d about the closing
  axis is carried by friction in the pad plane only. The contact model's prediction is read
  from the held state of a light trial (every pad contact's normal force f_i and its distance
  r_i from the closing axis): pure-torque capacity tau0 = sum f_i sqrt(mu^2 r_i^2 + mu_t^2)
  (the elliptic cone's maximum-dissipation torque; condim 4), pure-force capacity
  F0 = mu sum f_i, combined by the ellipsoidal limit surface (Goyal, Ruina & Papadopoulos
  1991; Howe & Cutkosky 1996): (W/F0)^2 + (W d/tau0)^2 = 1.
* ``vertical_couple``: the same bar pinched through its thickness t (vertical closing axis):
  the weight is carried by the coupled jaws and the torque by the pad-length couple. Virtual
  work on a tilt theta between the two jaws: each jaw opens (L/2) theta against its force F and
  the contacts slide (t/2) theta against friction: tau* = F (L + mu t), L = the pad's extent
  along the bar (its 42 mm width).
* ``dual``: a 400 mm bar pinched top-down by two hands 300 mm apart: the weight splits, so the
  pair lifts up to 2 x 2 mu F / (g + a) while one hand at the centre lifts only half of it.
* ``part_rule``: which part a pinch holds by, on a wall (``body``) with a 10 mm rail on two
  posts 20 mm in front of it (``handle``), against the geometry each grasp closes on: centred on
  the rail, 12 mm off the rail's centre from the fully open jaw (the compliant hand centres on
  the rail; the ray grid's far finger runs out of its half stroke), straddling wall and rail,
  and on the wall alone. The judge's rule (the part carrying at least half of every finger's
  squeeze, :func:`grasp_nodes.physics.mujoco_trial.held_by_part`) is reported beside the ray
  grid of sessions 1-20 (:func:`grasp_nodes.grasping.contacts.part_hit`).
* ``shake``: the judge's own shake (:func:`grasp_nodes.physics.mujoco_trial.shake_peaks`)
  stays within the Baxter's wrist speed limit (URDF 4 rad/s).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

G = 9.81


# ----------------------------------------------------------------------------- helpers
def grasp_pose(x_axis, z_axis, origin) -> np.ndarray:
    """T_obj_grasp from the closing axis x, the approach axis z and the grasp centre."""
    x = np.asarray(x_axis, float)
    x = x / np.linalg.norm(x)
    z = np.asarray(z_axis, float)
    z = z - x * (x @ z)
    z = z / np.linalg.norm(z)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, np.cross(z, x), z, origin
    return T


def static_config(**kw):
    """The judge's TrialConfig with a slow lift and no shake (a static load test)."""
    from ..physics.mujoco_trial import TrialConfig
    base = dict(lift_time=2.0, shake_amp=0.0, shake_rot_amp=0.0, shake_period=0.002,
                shake_rot_period=0.002, hold_time=0.5)
    base.update(kw)
    return TrialConfig(**base)


def lift_accel(cfg) -> float:
    """Peak acceleration of the smoothstep lift: 6 h / T^2."""
    return 6.0 * cfg.lift_height / cfg.lift_time ** 2


def with_mass(obj, mass: float, com=None):
    """A copy of ``obj`` with mass ``mass`` (inertia scaled with it) and optionally a new COM."""
    com = obj.com if com is None else np.asarray(com, float)
    return dataclasses.replace(obj, mass=float(mass), com=com,
                               inertia=np.asarray(obj.inertia) * (mass / obj.mass))


def bar_object(length=0.34, width=0.03, thickness=0.015, height=0.08):
    """A bar along y (centre at height ``height``) on two pedestals at its ends; one part."""
    import trimesh

    from ..grasping.shapes import compose
    bar = trimesh.creation.box(extents=(width, length, thickness))
    bar.apply_translation([0, 0, height])
    parts = [(bar, 0)]
    ph = height - thickness / 2
    for s in (-1, 1):
        p = trimesh.creation.box(extents=(0.04, 0.04, ph))
        p.apply_translation([0, s * (length / 2 - 0.02), ph / 2])
        parts.append((p, 0))
    return compose("bar", ("body",), parts, density=500.0)


def _held(obj, T, gripper, cfg, seed=0) -> bool:
    from ..physics.mujoco_trial import build_trial_model
    return build_trial_model(obj, gripper, cfg).run(T, seed).success


def bisect_mass(make, held, lo: float, hi: float, iters: int = 7) -> float:
    """Largest mass in [lo, hi] for which ``held(make(m))`` (assumes monotone; returns lo or
    hi at the ends)."""
    if not held(make(lo)):
        return lo
    if held(make(hi)):
        return hi
    for _ in range(iters):
        mid = math.sqrt(lo * hi)
        if held(make(mid)):
            lo = mid
        else:
            hi = mid
    return math.sqrt(lo * hi)


def pad_contacts(tm, hand: int = 0):
    """(positions in the hand frame (N,3), normal forces (N,)) of the hand's pad contacts with
    the object in the current state of a compiled trial scene ``tm``."""
    import mujoco
    m, d = tm.model, tm.data
    h = tm.hands[hand]
    Rh, ph = d.xmat[h.body].reshape(3, 3), d.xpos[h.body]
    pads = set().union(*h.finger_geoms)
    pos, fn = [], []
    f6 = np.zeros(6)
    for i in range(d.ncon):
        c = d.contact[i]
        a, b = int(c.geom1), int(c.geom2)
        if (a in pads and b in tm.obj_geoms) or (b in pads and a in tm.obj_geoms):
            mujoco.mj_contactForce(m, d, i, f6)
            pos.append(Rh.T @ (c.pos - ph))
            fn.append(abs(f6[0]))
    return np.array(pos).reshape(-1, 3), np.array(fn)


def _bracket(key: str, make, held, pred: float, quick: bool, tol: float = 0.15,
             span=(0.4, 2.0), per_kg: float = 1.0) -> dict:
    """Quick: held at (1 - tol) pred and not at (1 + tol) pred. Full: the bisected threshold,
    its ratio to the prediction and (``per_kg``: load per kg, e.g. g d) its load."""
    if quick:
        return {f"{key}_below_held": held(make((1 - tol) * pred)),
                f"{key}_above_held": held(make((1 + tol) * pred))}
    m = bisect_mass(make, held, span[0] * pred, span[1] * pred)
    out = {f"{key}_sim_kg": round(m, 3), f"{key}_ratio": round(m / pred, 3)}
    if per_kg != 1.0:
        out[f"{key}_sim_torque_nm"] = round(m * per_kg, 4)
    return out


# ----------------------------------------------------------------------------- the cases
def case_friction(gripper, quick: bool) -> dict:
    from ..grasping.shapes import box_object
    cfg = static_config()
    box = box_object((0.04, 0.06, 0.10))
    T = grasp_pose([1, 0, 0], [0, 0, -1], [0, 0, 0.05 + 0.0])
    T[2, 3] = 0.085                                      # pads on the upper faces, clear of the table
    T_c = T.copy()
    box_c = dataclasses.replace(box, com=np.array([0.0, 0.0, 0.085]))   # pinched at its COM
    pred = 2 * gripper.friction * gripper.grip_force / (G + lift_accel(cfg))
    make = lambda m: with_mass(box_c, m)                 # noqa: E731
    held = lambda o: _held(o, T_c, gripper, cfg)         # noqa: E731
    return {"friction_pred_kg": round(pred, 3),
            **_bracket("friction", make, held, pred, quick, 0.10, (0.5, 1.5))}


def _bar_setup(kind: str):
    bar = bar_object()
    h = 0.08
    if kind == "horizontal":      # top-down, closing across the bar's 30 mm width
        T = grasp_pose([1, 0, 0], [0, 0, -1], [0, 0, h])
    else:                         # from the side, closing through the 15 mm thickness
        T = grasp_pose([0, 0, 1], [1, 0, 0], [0, 0, h])
    return bar, T, h


def horizontal_prediction(gripper, cfg, d: float) -> dict:
    """The contact model's capacity of the horizontal-axis bar pinch (see the module doc)."""
    from ..physics.mujoco_trial import build_trial_model
    bar, T, h = _bar_setup("horizontal")
    light = with_mass(bar, 0.05, [0.0, 0.0, h])
    tm = build_trial_model(light, gripper, cfg)
    r = tm.run(T, 0)
    if not r.success:
        raise RuntimeError(f"light horizontal bar pinch failed: {r}")
    P, f = pad_contacts(tm)
    mu, mut = gripper.friction, cfg.torsional_friction
    rad = np.linalg.norm(P[:, 1:], axis=1)               # distance from the closing (x) axis
    tau0 = float(np.sum(f * np.sqrt((mu * rad) ** 2 + mut ** 2)))
    F0 = float(mu * f.sum())
    ge = G + lift_accel(cfg)
    m = 1.0 / math.sqrt((ge / F0) ** 2 + (ge * d / tau0) ** 2)
    return {"tau0": tau0, "F0": F0, "m_pred": m, "n_contacts": len(f)}


def case_horizontal(gripper, quick: bool, d: float = 0.12) -> dict:
    cfg = static_config()
    bar, T, h = _bar_setup("horizontal")
    p = horizontal_prediction(gripper, cfg, d)
    pred = p["m_pred"]
    make = lambda m: with_mass(bar, m, [0.0, d, h])      # noqa: E731
    held = lambda o: _held(o, T, gripper, cfg)           # noqa: E731
    out = {"horizontal_d_m": d, "horizontal_tau0_nm": round(p["tau0"], 4),
           "horizontal_contacts": p["n_contacts"], "horizontal_pred_kg": round(pred, 3),
           "horizontal_pred_torque_nm": round(pred * G * d, 4)}
    return {**out, **_bracket("horizontal", make, held, pred, quick, per_kg=G * d)}


def vertical_prediction(gripper, cfg, d: float, thickness: float = 0.015) -> float:
    """Mass at which the pad-length couple F (L + mu t) equals m (g + a) d."""
    tau = gripper.grip_force * (gripper.pad_width + gripper.friction * thickness)
    return tau / ((G + lift_accel(cfg)) * d)


def case_vertical(gripper, quick: bool, d: float = 0.12) -> dict:
    cfg = static_config()
    bar, T, h = _bar_setup("vertical")
    pred = vertical_prediction(gripper, cfg, d)
    make = lambda m: with_mass(bar, m, [0.0, d, h])      # noqa: E731
    held = lambda o: _held(o, T, gripper, cfg)           # noqa: E731
    return {"vertical_d_m": d, "vertical_pred_kg": round(pred, 3),
            "vertical_pred_torque_nm": round(pred * G * d, 4),
            **_bracket("vertical", make, held, pred, quick, per_kg=G * d)}


def dual_bar():
    import trimesh

    from ..grasping.shapes import compose
    b = trimesh.creation.box(extents=(0.03, 0.40, 0.03))
    b.apply_translation([0, 0, 0.015])
    return compose("bar", ("body",), [(b, 0)], density=500.0)


def case_dual(gripper, quick: bool) -> dict:
    from ..physics.mujoco_trial import build_dual_trial_model, build_trial_model
    cfg = static_config()
    bar = dual_bar()
    z = 0.02
    Ta = grasp_pose([1, 0, 0], [0, 0, -1], [0, 0.15, z])
    Tb = grasp_pose([-1, 0, 0], [0, 0, -1], [0, -0.15, z])
    Tc = grasp_pose([1, 0, 0], [0, 0, -1], [0, 0, z])
    one = 2 * gripper.friction * gripper.grip_force / (G + lift_accel(cfg))
    pred = 2 * one
    dm = build_dual_trial_model
    make = lambda m: with_mass(bar, m, [0.0, 0.0, 0.015])  # noqa: E731
    held2 = lambda o: dm(o, gripper, cfg).run(Ta, Tb, 0).success  # noqa: E731
    held1 = lambda o: build_trial_model(o, gripper, cfg).run(Tc, 0).success  # noqa: E731
    out = {"dual_pred_kg": round(pred, 3), "dual_one_hand_pred_kg": round(one, 3)}
    m_mid = 1.5 * one                          # above one hand's limit, below the pair's
    out["dual_mid_pair_held"] = held2(make(m_mid))
    out["dual_mid_one_hand_held"] = held1(make(m_mid))
    return {**out, **_bracket("dual", make, held2, pred, quick, span=(0.5, 1.5))}


def fin_object(gap: float = 0.03):
    """A 10 mm fin standing between two walls whose inner faces are ``gap`` from its middle,
    on one base plate (all one part): a pinch of the fin that a fully open Baxter jaw cannot
    reach (its finger links land on the walls) and a pre-shaped one can."""
    import trimesh

    from ..grasping.shapes import compose
    parts = []
    for ext, c in (((0.12, 0.06, 0.01), (0, 0, 0.005)), ((0.01, 0.06, 0.05), (0, 0, 0.035)),
                   ((0.01, 0.06, 0.05), (gap + 0.005, 0, 0.035)),
                   ((0.01, 0.06, 0.05), (-gap - 0.005, 0, 0.035))):
        b = trimesh.creation.box(extents=ext)
        b.apply_translation(c)
        parts.append((b, 0))
    return compose("fin", ("body",), parts, density=500.0)


def case_preshape(gripper) -> dict:
    """The jaw opens to the commanded width before the approach (Baxter SDK
    ``command_position``): a top-down pinch of :func:`fin_object`'s fin pre-shaped to 20 mm
    starts clear of the walls and holds; fully open, its finger links start inside the walls
    (placed at the grasp: the trial reports the start penetration, the FCL check calls it a
    collision) or, approaching from the pre-grasp (the judge's protocol since session 22), land
    on them (``preshape_{name}_approach_*``)."""
    from ..grasping.collision import check_collision_batch, object_bvh
    from ..grasping.mesh import mesh_from_object
    from ..physics.mujoco_trial import TrialConfig, build_trial_model
    obj = fin_object()
    T = grasp_pose([1, 0, 0], [0, 0, -1], [0, 0, 0.045])
    placed = build_trial_model(obj, gripper, TrialConfig(approach_distance=0.0))
    tm = build_trial_model(obj, gripper)
    bvh = object_bvh(mesh_from_object(obj))
    out = {}
    for name, w in (("preshaped", 0.02), ("open", None)):
        r = placed.run(T, 0, width=w)
        a = tm.run(T, 0, width=w)
        col = check_collision_batch(gripper, T[None], gripper.max_width if w is None else w, bvh,
                                    table_z=0.0, with_distance=False)[0][0]
        out.update({f"preshape_{name}_held": bool(r.success),
                    f"preshape_{name}_start_penetration_mm": round(1000 * r.start_penetration_m, 2),
                    f"preshape_{name}_collision": bool(col),
                    f"preshape_{name}_approach_held": bool(a.success),
                    f"preshape_{name}_approach_reason": a.reason})
    return out


def rail_object(rail_height: float = 0.016):
    """A 10 mm wall 120 mm long (``body``, label 0) on a base plate (``body``) with a rail 10 mm
    thick and ``rail_height`` tall along it, 20 mm in front of it at 60 mm height, held by two
    posts (``handle``, label 1): a loop handle's geometry with the faces where each pinch lands
    known. (At 10 mm tall the ray grid's rows, 11-13 mm apart, pass above and below the rail
    even on the centred pinch: the resolution question of docs/judge.md.)"""
    import trimesh

    from ..grasping.shapes import compose
    parts = []
    for ext, c, lab in (((0.07, 0.12, 0.005), (0.01, 0, 0.0025), 0),          # base plate
                        ((0.01, 0.12, 0.08), (0, 0, 0.045), 0),               # wall, x in [-5, 5] mm
                        ((0.01, 0.08, rail_height), (0.03, 0, 0.06), 1),      # rail, x in [25, 35] mm
                        ((0.02, 0.01, rail_height), (0.015, 0.045, 0.06), 1),  # posts to the wall
                        ((0.02, 0.01, rail_height), (0.015, -0.045, 0.06), 1)):
        b = trimesh.creation.box(extents=ext)
        b.apply_translation(c)
        parts.append((b, lab))
    return compose("rail", ("body", "handle"), parts, density=500.0)


#: The part rule's cases on :func:`rail_object`: name -> (grasp centre x (m), commanded opening
#: (None: fully open), the part both fingers close on by the geometry: "handle" or "" = not
#: the handle alone). Top-down pinches closing along x at 60 mm height, y = 0.
PART_RULE_CASES = {
    "centred": (0.030, 0.020, "handle"),
    "offset": (0.042, None, "handle"),        # pads at 19 / 65 mm: 6 and 30 mm from the rail
    "straddle": (0.015, 0.042, ""),           # pads on the wall's back (-5 mm) and the rail's front (35 mm)
    "wall": (0.000, 0.020, ""),
}


def case_part_rule(gripper) -> dict:
    """Each of :data:`PART_RULE_CASES` squeezed in the judge: the judge's part rule (force
    share), the ray grid's verdict and the parts each finger touches, against the geometry; and
    the centred pinch on a 10 mm tall rail (``thin``)."""
    from ..grasping.contacts import close_fingers_batch, part_hit
    from ..grasping.mesh import mesh_from_object
    from ..physics.mujoco_trial import build_trial_model, held_by_part
    out = {}
    agree = 0
    cases = [(name, rail_object(), c) for name, c in PART_RULE_CASES.items()]
    cases.append(("thin", rail_object(0.010), PART_RULE_CASES["centred"]))
    for name, obj, (x, w, truth) in cases:
        mesh = mesh_from_object(obj)
        tm = build_trial_model(obj, gripper, static_config())
        T = grasp_pose([1, 0, 0], [0, 0, -1], [x, 0, 0.06])
        r = tm.run(T, 0, width=w)
        rays = part_hit(close_fingers_batch(mesh, gripper, T[None], open_width=w)[0], 1)
        force = held_by_part(r, 1)
        agree += force == (truth == "handle")
        out.update({f"part_rule_{name}_truth_handle": truth == "handle", f"part_rule_{name}_force": bool(force),
                    f"part_rule_{name}_rays": bool(rays),
                    f"part_rule_{name}_finger_parts": [[obj.part_names[k] for k in f] for f in r.finger_parts],
                    f"part_rule_{name}_handle_share": [round(sum(v for k, v in f if k == 1) / max(sum(v for _, v in f), 1e-12), 3)
                                                       for f in r.finger_part_forces]})
    out["part_rule_force_agrees"] = f"{agree}/{len(cases)}"
    return out


def case_table(gripper, v0: float = 0.5) -> dict:
    """A box on the judge's table, launched along x at v0, slides d = v0^2 / (2 mu_table g)
    before it stops (the object-table contact takes the table's friction, not the pads')."""
    import mujoco

    from ..grasping.shapes import box_object
    from ..physics.mujoco_trial import TrialConfig, build_mjcf
    cfg = TrialConfig()
    box = with_mass(box_object((0.10, 0.10, 0.04)), 0.5)
    m = mujoco.MjModel.from_xml_string(build_mjcf(box, gripper, cfg, n_hands=0))
    d = mujoco.MjData(m)
    for _ in range(int(0.2 / m.opt.timestep)):           # settle on the table
        mujoco.mj_step(m, d)
    x0 = float(d.qpos[0])
    d.qvel[0] = v0
    for _ in range(int(1.0 / m.opt.timestep)):
        mujoco.mj_step(m, d)
    pred = v0 ** 2 / (2 * cfg.table_friction * G)
    sim = float(d.qpos[0]) - x0
    return {"table_friction": cfg.table_friction, "table_slide_pred_m": round(pred, 4),
            "table_slide_sim_m": round(sim, 4), "table_slide_ratio": round(sim / pred, 3),
            "table_slide_rest_speed": round(abs(float(d.qvel[0])), 4)}


def case_shake() -> dict:
    from ..physics.mujoco_trial import TrialConfig, shake_peaks
    pk = shake_peaks(TrialConfig())
    return {"shake_" + k: round(v, 3) for k, v in pk.items()}


def run(quick: bool = False) -> dict:
    from ..gripper import load_gripper
    g = load_gripper("baxter_electric")
    out = {"gripper": g.name, "grip_force_n": g.grip_force, "friction": g.friction}
    out.update(case_shake())
    out.update(case_friction(g, quick))
    out.update(case_horizontal(g, quick))
    out.update(case_vertical(g, quick))
    out.update(case_dual(g, quick))
    out.update(case_preshape(g))
    out.update(case_part_rule(g))
    out.update(case_table(g))
    return out


if __name__ == "__main__":      # pragma: no cover
    import json
    import sys
    print(json.dumps(run(quick="--quick" in sys.argv), indent=1))
