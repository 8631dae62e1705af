"""MuJoCo lift-and-shake trial of a floating parallel-jaw gripper on an object (headless, CPU).

Scene (built once per object and gripper, in memory; each trial only resets the data):

* the object as a free body whose collision geometry is the union of its convex pieces (mesh
  geoms; MuJoCo collides every mesh as its convex hull), with the object's own mass, COM and
  inertia, resting on a table plane at z = 0 of the object frame (world = object frame);
* a floating hand: a free body welded to a mocap body, with gravity compensation, carrying the
  palm box and two slide-joint fingers (finger link + pad boxes, sizes from
  :class:`grasp_nodes.gripper.GripperModel`), each driven by a force-limited position actuator
  (``grip_force`` per finger). Pads use stiff contacts (solref/solimp) and torsional friction;
  elliptic cones with impratio 10.

Trial (``T_obj_grasp`` in the grasp convention of :mod:`grasp_nodes.gripper`): hand placed at
the pose with the fingers open; settle; close at ``close_speed`` (the command runs past
contact, the force limit sets the grip); squeeze; lift ``lift_height`` straight up; shake
(three translations and one rotation, half-sine accelerations whose signs and rotation axis are
drawn from ``seed``); hold. Success = object still held (both fingers touching it), lifted
with the hand, and its COM drifted less than ``drift_tol`` in the hand frame between the end
of the squeeze and the end of the hold. The trial is deterministic for a given seed.
MuJoCo resolves a start pose that penetrates the object or table by pushing (it does not
refuse it): ``start_penetration_m`` reports the depth, and the analytic FCL check is the
judge of collision (CFR).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np
from scipy.spatial import ConvexHull, QhullError

from ..gripper import GripperModel
from ..grasping.collision import check_pose
from ..grasping.mesh import mesh_from_object

__all__ = ["TrialConfig", "TrialResult", "TrialModel", "build_trial_model", "run_trial",
           "run_trials", "REASONS"]

#: Outcome codes (stable: stored as int8 in datasets).
REASONS = ("ok", "no_contact", "one_finger", "dropped", "slipped", "unstable", "not_simulated")


@dataclass(frozen=True)
class TrialConfig:
    timestep: float = 0.002
    settle_time: float = 0.04
    close_speed: float = 0.1         # m/s, finger command ramp
    close_overshoot: float = 0.01    # command this far past fully closed
    squeeze_time: float = 0.15
    lift_height: float = 0.10
    lift_time: float = 0.45
    shake_amp: float = 0.015         # m, translation shake peak displacement
    shake_period: float = 0.3        # s per shake segment
    shake_rot_amp: float = 0.25      # rad
    hold_time: float = 0.2
    drift_tol: float = 0.02          # m
    table: bool = True
    pad_solref: tuple[float, float] = (0.004, 1.0)
    pad_solimp: tuple[float, float, float] = (0.95, 0.99, 0.001)
    torsional_friction: float = 0.005
    weld_solref: tuple[float, float] = (0.01, 1.0)

    def validate(self) -> "TrialConfig":
        for k in ("timestep", "close_speed", "squeeze_time", "lift_height", "lift_time",
                  "shake_period", "hold_time", "drift_tol"):
            v = getattr(self, k)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"TrialConfig.{k} must be a finite number > 0, got {v!r}")
        if self.pad_solref[0] < 2 * self.timestep:
            raise ValueError("TrialConfig.pad_solref time constant must be >= 2 * timestep")
        return self


@dataclass(frozen=True)
class TrialResult:
    success: bool
    both_contact: bool       # both fingers on the object at the end (after close for no_contact)
    drift_m: float           # object COM drift in the hand frame, m (inf when dropped)
    reason: str              # one of REASONS
    lift_m: float = 0.0      # object COM rise at the end, m
    start_penetration_m: float = 0.0   # deepest gripper contact (object or table) at the start

    @property
    def reason_code(self) -> int:
        return REASONS.index(self.reason)




def _fmt(a) -> str:
    return " ".join(f"{float(x):.9g}" for x in np.ravel(a))


def _valid_pieces(obj) -> list[np.ndarray]:
    pieces = getattr(obj, "convex_pieces", None)
    if pieces is None or len(pieces) == 0:
        raise ValueError("object has no convex_pieces for the physics model")
    out = []
    for i, p in enumerate(pieces):
        p = np.asarray(p, float)
        if p.ndim != 2 or p.shape[1] != 3 or len(p) < 4:
            raise ValueError(f"convex piece {i} must be a (K>=4,3) array, got shape {p.shape}")
        if not np.all(np.isfinite(p)):
            raise ValueError(f"convex piece {i} contains NaN or inf")
        try:
            vol = ConvexHull(p).volume
        except QhullError:
            vol = 0.0
        if vol > 1e-10:          # flat slivers add nothing and break MuJoCo's mesh compiler
            out.append(p)
    if not out:
        raise ValueError("all convex pieces are degenerate (zero volume)")
    return out


def _mass_props(obj):
    mass = float(getattr(obj, "mass", float("nan")))
    com = np.asarray(getattr(obj, "com", [np.nan] * 3), float).reshape(-1)
    I = np.asarray(getattr(obj, "inertia", np.full((3, 3), np.nan)), float)
    if not (math.isfinite(mass) and mass > 0):
        raise ValueError(f"object mass must be finite and > 0, got {mass}")
    if com.shape != (3,) or not np.all(np.isfinite(com)):
        raise ValueError("object com must be a finite (3,) vector")
    if I.shape != (3, 3) or not np.all(np.isfinite(I)):
        raise ValueError("object inertia must be a finite (3,3) matrix")
    I = (I + I.T) / 2
    ev = np.linalg.eigvalsh(I)
    if ev.min() <= 0:
        raise ValueError("object inertia is not positive definite")
    # MuJoCo demands the triangle inequality on principal moments; nudge flat-object round-off
    if ev[0] + ev[1] < ev[2]:
        I = I + np.eye(3) * (ev[2] - ev[0] - ev[1]) * 1.01
    return mass, com, I


def build_mjcf(obj, gripper: GripperModel, cfg: TrialConfig) -> str:
    """The MJCF text of the trial scene (see the module docstring)."""
    pieces = _valid_pieces(obj)
    mass, com, I = _mass_props(obj)
    g = gripper
    mu = g.friction
    assets = "\n".join(f'    <mesh name="piece{i}" vertex="{_fmt(p)}"/>' for i, p in enumerate(pieces))
    obj_geoms = "\n".join(
        f'      <geom name="obj{i}" type="mesh" mesh="piece{i}" contype="1" conaffinity="3" '
        f'friction="{mu} 0.005 0.0001" group="1"/>' for i in range(len(pieces)))
    pe = np.array([g.pad_thickness, g.pad_width, g.pad_length]) / 2
    z0, z1 = -g.approach_depth, g.finger_tip_z
    fe = np.array([g.finger_thickness, g.finger_width, z1 - z0]) / 2
    pad_x = g.min_width / 2 + g.pad_thickness / 2
    link_x = g.min_width / 2 + g.finger_inset + g.finger_thickness / 2
    sr = _fmt(cfg.pad_solref)
    si = _fmt(cfg.pad_solimp)
    kp = g.grip_force / 0.004            # full force 4 mm past contact
    fm = g.finger_mass
    finger_inertia = _fmt([fm * 1e-4] * 3)
    fingers = []
    for name, s in (("pos", 1.0), ("neg", -1.0)):
        fingers.append(f"""
      <body name="finger_{name}" gravcomp="1">
        <joint name="finger_{name}" type="slide" axis="{s} 0 0" range="0 {g.finger_stroke:.9g}"
               damping="{2 * math.sqrt(kp * fm):.6g}" armature="0.01"/>
        <inertial pos="{s * pad_x:.9g} 0 0" mass="{fm:.6g}" diaginertia="{finger_inertia}"/>
        <geom name="pad_{name}" type="box" size="{_fmt(pe)}" pos="{s * pad_x:.9g} 0 0"
              contype="2" conaffinity="1" condim="4" friction="{mu} {cfg.torsional_friction} 0.0001"
              solref="{sr}" solimp="{si}" priority="1"/>
        <geom name="link_{name}" type="box" size="{_fmt(fe)}" pos="{s * link_x:.9g} 0 {(z0 + z1) / 2:.9g}"
              contype="2" conaffinity="1" friction="{mu} 0.005 0.0001" solref="{sr}" solimp="{si}"/>
      </body>""")
    table = (f'    <geom name="table" type="plane" size="1 1 0.01" contype="1" conaffinity="1" '
             f'friction="0.8 0.005 0.0001"/>' if cfg.table else "")
    palm_e = np.array(g.palm_extents) / 2
    hm = g.hand_mass
    hand_I = _fmt(hm / 12 * np.array([palm_e[1] ** 2 + palm_e[2] ** 2, palm_e[0] ** 2 + palm_e[2] ** 2,
                                      palm_e[0] ** 2 + palm_e[1] ** 2]) * 4)
    return f"""<mujoco model="lift_shake_trial">
  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>
  <option timestep="{cfg.timestep}" cone="elliptic" impratio="10" integrator="implicitfast"
          gravity="0 0 -9.81"/>
  <size memory="8M"/>
  <asset>
{assets}
  </asset>
  <worldbody>
{table}
    <body name="object" pos="0 0 0">
      <freejoint name="object_free"/>
      <inertial pos="{_fmt(com)}" mass="{mass:.9g}"
                fullinertia="{_fmt([I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]])}"/>
{obj_geoms}
    </body>
    <body name="hand_target" mocap="true" pos="0 0 0.5"/>
    <body name="hand" pos="0 0 0.5" gravcomp="1">
      <freejoint name="hand_free"/>
      <inertial pos="0 0 {g.palm_center_z:.9g}" mass="{hm:.6g}" diaginertia="{hand_I}"/>
      <geom name="palm" type="box" size="{_fmt(palm_e)}" pos="0 0 {g.palm_center_z:.9g}"
            contype="2" conaffinity="1" friction="{mu} 0.005 0.0001"/>
{"".join(fingers)}
    </body>
  </worldbody>
  <equality>
    <weld body1="hand_target" body2="hand" solref="{_fmt(cfg.weld_solref)}"/>
  </equality>
  <actuator>
    <position name="act_pos" joint="finger_pos" kp="{kp:.6g}" ctrlrange="{-cfg.close_overshoot} {g.finger_stroke:.9g}"
              forcerange="{-g.grip_force} {g.grip_force}"/>
    <position name="act_neg" joint="finger_neg" kp="{kp:.6g}" ctrlrange="{-cfg.close_overshoot} {g.finger_stroke:.9g}"
              forcerange="{-g.grip_force} {g.grip_force}"/>
  </actuator>
</mujoco>
"""


def _mat2quat(R: np.ndarray) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(R, float).reshape(-1))
    return q


def _axis_angle_mat(axis, angle) -> np.ndarray:
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


@dataclass
class TrialModel:
    """A compiled scene for one object and gripper plus scratch data (reuse for many trials)."""

    model: mujoco.MjModel
    data: mujoco.MjData
    gripper: GripperModel
    cfg: TrialConfig
    xml: str = field(repr=False)

    def __post_init__(self):
        m = self.model
        bid = lambda n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, n)
        jid = lambda n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)
        self.b_obj, self.b_hand = bid("object"), bid("hand")
        self.mocap_id = m.body_mocapid[bid("hand_target")]
        self.q_obj = m.jnt_qposadr[jid("object_free")]
        self.q_hand = m.jnt_qposadr[jid("hand_free")]
        self.q_fpos = m.jnt_qposadr[jid("finger_pos")]
        self.q_fneg = m.jnt_qposadr[jid("finger_neg")]
        self.hand_bodies = {self.b_hand, bid("finger_pos"), bid("finger_neg")}
        self.obj_geoms = {g for g in range(m.ngeom) if m.geom_bodyid[g] == self.b_obj}
        self.finger_geoms = ({g for g in range(m.ngeom) if m.geom_bodyid[g] == bid("finger_pos")},
                             {g for g in range(m.ngeom) if m.geom_bodyid[g] == bid("finger_neg")})

    # ---------------------------------------------------------------------------------
    def finger_contacts(self) -> tuple[bool, bool]:
        d = self.data
        touch = [False, False]
        for i in range(d.ncon):
            c = d.contact[i]
            a, b = int(c.geom1), int(c.geom2)
            if a in self.obj_geoms or b in self.obj_geoms:
                other = b if a in self.obj_geoms else a
                for k in (0, 1):
                    if other in self.finger_geoms[k]:
                        touch[k] = True
        return touch[0], touch[1]

    def gripper_penetration(self) -> float:
        """Deepest penetration (m, >= 0) of any gripper geom into the object or the table."""
        d = self.data
        deepest = 0.0
        for i in range(d.ncon):
            c = d.contact[i]
            if self.model.geom_bodyid[c.geom1] in self.hand_bodies or \
                    self.model.geom_bodyid[c.geom2] in self.hand_bodies:
                deepest = max(deepest, -float(c.dist))
        return deepest

    def object_in_hand(self) -> np.ndarray:
        """Object COM in the hand frame."""
        d = self.data
        p = d.xipos[self.b_obj]
        return d.xmat[self.b_hand].reshape(3, 3).T @ (p - d.xpos[self.b_hand])

    def run(self, T_obj_grasp, seed: int = 0) -> TrialResult:
        T = check_pose(T_obj_grasp, "T_obj_grasp")
        m, d, g, cfg = self.model, self.data, self.gripper, self.cfg
        rng = np.random.default_rng(seed)
        signs = rng.choice([-1.0, 1.0], size=4)
        rot_axis = rng.normal(size=3)
        rot_axis[2] = 0.0
        rot_axis /= max(np.linalg.norm(rot_axis), 1e-9)
        mujoco.mj_resetData(m, d)
        R0, p0 = T[:3, :3].copy(), T[:3, 3].copy()
        q0 = _mat2quat(R0)
        d.qpos[self.q_obj:self.q_obj + 7] = [0, 0, 0, 1, 0, 0, 0]
        d.qpos[self.q_hand:self.q_hand + 3] = p0
        d.qpos[self.q_hand + 3:self.q_hand + 7] = q0
        d.qpos[self.q_fpos] = d.qpos[self.q_fneg] = g.finger_stroke
        d.mocap_pos[self.mocap_id] = p0
        d.mocap_quat[self.mocap_id] = q0
        d.ctrl[:] = g.finger_stroke
        mujoco.mj_forward(m, d)
        self._pen0 = self.gripper_penetration()
        obj_z0 = float(d.xipos[self.b_obj][2])
        dt = cfg.timestep

        def steps(duration):
            return max(1, int(round(duration / dt)))

        # settle, then close: the command ramps past fully closed at close_speed
        mujoco.mj_step(m, d, steps(cfg.settle_time))
        n_close = steps((g.finger_stroke + cfg.close_overshoot) / cfg.close_speed)
        for i in range(n_close):
            d.ctrl[:] = g.finger_stroke - (g.finger_stroke + cfg.close_overshoot) * (i + 1) / n_close
            mujoco.mj_step(m, d)
        mujoco.mj_step(m, d, steps(cfg.squeeze_time))
        if not np.all(np.isfinite(d.qpos)):
            return TrialResult(False, False, math.inf, "unstable", 0.0, self._pen0)
        t0, t1 = self.finger_contacts()
        if not (t0 or t1):
            return TrialResult(False, False, math.inf, "no_contact", 0.0, self._pen0)
        x_ref = self.object_in_hand()

        # motion of the mocap target: lift, shake (x, y, z, rotation), hold
        n_lift = steps(cfg.lift_time)
        for i in range(n_lift):
            s = (i + 1) / n_lift
            d.mocap_pos[self.mocap_id] = p0 + [0, 0, cfg.lift_height * (3 * s * s - 2 * s ** 3)]
            mujoco.mj_step(m, d)
        top = p0 + [0, 0, cfg.lift_height]
        n_sh = steps(cfg.shake_period)
        for k in range(3):
            e = np.zeros(3)
            e[k] = signs[k] * cfg.shake_amp
            for i in range(n_sh):
                s = (i + 1) / n_sh
                d.mocap_pos[self.mocap_id] = top + e * (1 - math.cos(2 * math.pi * s)) / 2
                mujoco.mj_step(m, d)
            if self._dropped(obj_z0):
                return self._result(x_ref, obj_z0, "dropped")
        for i in range(n_sh):
            s = (i + 1) / n_sh
            ang = signs[3] * cfg.shake_rot_amp * math.sin(2 * math.pi * s)
            Rk = _axis_angle_mat(rot_axis, ang)
            d.mocap_quat[self.mocap_id] = _mat2quat(Rk @ R0)
            # rotate about the grasp centre so the object is shaken, not swung
            d.mocap_pos[self.mocap_id] = top
            mujoco.mj_step(m, d)
        d.mocap_quat[self.mocap_id] = q0
        mujoco.mj_step(m, d, steps(cfg.hold_time))
        return self._result(x_ref, obj_z0, None)

    def _dropped(self, z0) -> bool:
        t = self.finger_contacts()
        return not (t[0] or t[1]) and self.data.xipos[self.b_obj][2] - z0 < self.cfg.lift_height / 2

    def _result(self, x_ref, z0, reason) -> TrialResult:
        d = self.data
        if not np.all(np.isfinite(d.qpos)):
            return TrialResult(False, False, math.inf, "unstable", 0.0, self._pen0)
        t0, t1 = self.finger_contacts()
        both = t0 and t1
        lift = float(d.xipos[self.b_obj][2] - z0)
        drift = float(np.linalg.norm(self.object_in_hand() - x_ref))
        if reason is None:
            if not (t0 or t1) or lift < self.cfg.lift_height / 2:
                reason = "dropped"
            elif not both:
                reason = "one_finger"
            elif drift >= self.cfg.drift_tol:
                reason = "slipped"
            else:
                reason = "ok"
        if reason == "dropped":
            drift = math.inf if not (t0 or t1) else drift
        return TrialResult(reason == "ok", both, drift, reason, lift, self._pen0)


def build_trial_model(obj, gripper: GripperModel, cfg: TrialConfig | None = None) -> TrialModel:
    """Validate the object (mesh, convex pieces, mass properties) and compile the scene."""
    cfg = (cfg or TrialConfig()).validate()
    gripper.validate()
    mesh_from_object(obj)           # degenerate / non-watertight meshes are refused here too
    xml = build_mjcf(obj, gripper, cfg)
    try:
        model = mujoco.MjModel.from_xml_string(xml)
    except ValueError as e:
        raise ValueError(f"MuJoCo could not compile the trial scene: {e}") from e
    return TrialModel(model, mujoco.MjData(model), gripper, cfg, xml)


_MODELS: dict = {}


def _cached_model(obj, gripper, cfg) -> TrialModel:
    key = (id(obj), gripper, cfg)
    tm = _MODELS.get(key)
    if tm is None or tm[0] is not obj:
        if len(_MODELS) > 8:
            _MODELS.clear()
        tm = (obj, build_trial_model(obj, gripper, cfg))
        _MODELS[key] = tm
    return tm[1]


def run_trial(obj, T_obj_grasp, gripper: GripperModel, seed: int = 0,
              cfg: TrialConfig | None = None) -> TrialResult:
    """One lift-and-shake trial; the compiled scene is cached per (object, gripper, config)."""
    check_pose(T_obj_grasp, "T_obj_grasp")
    return _cached_model(obj, gripper, cfg or TrialConfig()).run(T_obj_grasp, seed)


def run_trials(obj, T_obj_grasp, gripper: GripperModel, seed: int = 0,
               cfg: TrialConfig | None = None) -> list[TrialResult]:
    """Trials for (N,4,4) poses on one compiled scene; trial i uses seed ``seed + i``."""
    Ts = np.asarray(T_obj_grasp, float)
    if Ts.ndim != 3 or Ts.shape[1:] != (4, 4):
        raise ValueError(f"T_obj_grasp must be (N,4,4), got {Ts.shape}")
    for T in Ts:
        check_pose(T, "T_obj_grasp")
    tm = _cached_model(obj, gripper, cfg or TrialConfig())
    return [tm.run(T, seed + i) for i, T in enumerate(Ts)]
