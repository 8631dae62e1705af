"""MuJoCo lift-and-shake trial of a floating parallel-jaw gripper on an object (headless, CPU).

Scene (built once per object and gripper, in memory; each trial only resets the data):

* the object as a free body whose collision geometry is the union of its convex pieces (mesh
  geoms; MuJoCo collides every mesh as its convex hull), with the object's own mass, COM and
  inertia, resting on a table plane at z = 0 of the object frame (world = object frame);
* a floating hand: a free body welded to a mocap body, with gravity compensation, carrying the
  palm box and two slide-joint fingers (finger link + pad boxes, sizes from
  :class:`grasp_nodes.gripper.GripperModel`), each driven by a force-limited position actuator
  (``grip_force`` per finger). The two finger joints are tied by a joint equality constraint
  (the Baxter URDF's mimic joint, multiplier -1; here both joint axes point outwards, so the
  constraint is q_neg = q_pos), so the pair cannot slide together under a load along the
  closing axis. Pads use stiff contacts (solref/solimp, as the menagerie grippers) with
  torsional friction (condim 4); elliptic cones with impratio 10; multi-point convex contacts
  (``multiccd``) are set explicitly, never left to the MuJoCo version's default.

Trial (``T_obj_grasp`` in the grasp convention of :mod:`grasp_nodes.gripper`): hand placed at
the pose with the jaw pre-shaped to the commanded opening (the plan's grasp width, as a Baxter
cell commands ``command_position`` before the approach; default fully open); settle; close at ``close_speed`` (the command runs past
contact, the force limit sets the grip); squeeze; lift ``lift_height`` straight up; shake:
three translations (x, y, z) and two rotations (+ then -, about a horizontal axis through
the grasp centre), each one smooth pulse ``amp * 64 s^3 (1-s)^3`` (zero velocity AND
acceleration at both ends; peak speed 3.43 amp/T, peak acceleration 24 amp/T^2), signs and
rotation axis drawn from ``seed``; hold. Success = object still held (both fingers touching
it), lifted with the hand, and the object's grasp point (the material point at the grasp
centre at the end of the squeeze) displaced less than ``drift_tol`` in the hand frame and the
object rotated less than ``rot_drift_tol`` in the hand frame, between the end of the squeeze
and the end of the hold (fair to long and compact objects alike: a long handle turning 5
degrees about the grasp no longer counts as 2 cm of drift at a far COM). The trial is
deterministic for a given seed.
MuJoCo resolves a start pose that penetrates the object or table by pushing (it does not
refuse it): ``start_penetration_m`` reports the depth, and the analytic FCL check is the
judge of collision (CFR).

Dual-arm trial (:class:`DualTrialModel`, :func:`run_dual_trial`): the same scene with two
hands (every name suffixed ``_0`` / ``_1``, one XML generator for both; one hand keeps the
unsuffixed names). Both hands are placed, close together, squeeze (no finger of either hand on
the object: ``no_contact``), lift together, and are shaken as a rigid pair: the same three
translations, then the two rotation pulses of both targets about the midpoint of the two grasp centres.
Success = lifted, both fingers of EACH hand on the object (else ``one_finger``), every hand's
grasp-point drift under ``drift_tol`` and the rotation in hand 0's frame under
``rot_drift_tol``. Hands do not collide with each other.

Every parameter's value, real range and source: docs/judge.md.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

import mujoco
import numpy as np
from scipy.spatial import ConvexHull, QhullError

from ..gripper import GripperModel
from ..grasping.collision import check_pose
from ..grasping.mesh import mesh_from_object

__all__ = ["TrialConfig", "TrialResult", "TrialModel", "build_trial_model", "run_trial",
           "run_trials", "DualTrialResult", "DualTrialModel", "build_dual_trial_model",
           "run_dual_trial", "build_mjcf", "REASONS", "pulse", "shake_peaks",
           "sensitivity_configs", "held_by_part", "judge_verdict", "PART_FORCE_SHARE"]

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
    shake_amp: float = 0.015         # m, translation pulse peak displacement
    shake_period: float = 0.3        # s per translation pulse
    shake_rot_amp: float = 0.25      # rad, rotation pulse peak angle
    shake_rot_period: float = 0.5    # s per rotation pulse (two pulses: +amp, then -amp)
    hold_time: float = 0.2
    drift_tol: float = 0.02          # m, grasp-point displacement in the hand frame
    rot_drift_tol: float = 0.25      # rad, object rotation in the hand frame
    table: bool = True
    pad_solref: tuple[float, float] = (0.004, 1.0)
    pad_solimp: tuple[float, float, float] = (0.95, 0.99, 0.001)
    torsional_friction: float = 0.005
    table_friction: float = 0.4      # object-table sliding friction (wood 0.25-0.5, laminate 0.2-0.4)
    weld_solref: tuple[float, float] = (0.01, 1.0)
    multiccd: bool = True            # multi-point convex contacts (set explicitly)
    couple_fingers: bool = True      # finger mimic as an equality constraint (False: the old fault)
    centre_compliant: bool = True    # arm yields along the closing axis while the jaws close
    finger_eq_solref: tuple[float, float] = (0.005, 1.0)
    finger_eq_solimp: tuple[float, float, float] = (0.95, 0.99, 0.001)
    # overrides of the world (None: the gripper model's own value); for sensitivity runs
    grip_force: float | None = None  # N per finger (the gripper's grip_force otherwise)
    friction: float | None = None    # sliding friction of pads and object (gripper.friction)
    mass_scale: float = 1.0          # object mass and inertia scale (COM unchanged)
    # the approach (session 22; 0: every hand placed at its grasp pose, sessions 1-21): each hand
    # starts this far back along its approach axis, pre-shaped, and moves in a straight line to the
    # grasp in approach_time (smoothstep), pushing whatever it meets, before the settle and the close
    approach_distance: float = 0.10  # m: the cell's pre-grasp offset (config/cell.yaml pregrasp_offset_m)
    approach_time: float = 0.45      # s: the lift's profile run backwards (0.10 m in 0.45 s)

    def validate(self) -> "TrialConfig":
        for k in ("timestep", "close_speed", "squeeze_time", "lift_height", "lift_time",
                  "shake_period", "shake_rot_period", "hold_time", "drift_tol", "rot_drift_tol",
                  "table_friction"):
            v = getattr(self, k)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"TrialConfig.{k} must be a finite number > 0, got {v!r}")
        for k in ("grip_force", "friction"):
            v = getattr(self, k)
            if v is not None and not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"TrialConfig.{k} must be None or a finite number > 0, got {v!r}")
        if not (math.isfinite(self.approach_distance) and 0 <= self.approach_distance <= 0.5):
            raise ValueError(f"TrialConfig.approach_distance must be in [0, 0.5] m, got {self.approach_distance!r}")
        if not (math.isfinite(self.approach_time) and self.approach_time > 0):
            raise ValueError(f"TrialConfig.approach_time must be > 0, got {self.approach_time!r}")
        if not (math.isfinite(self.mass_scale) and self.mass_scale > 0):
            raise ValueError(f"TrialConfig.mass_scale must be > 0, got {self.mass_scale!r}")
        if self.pad_solref[0] < 2 * self.timestep:
            raise ValueError("TrialConfig.pad_solref time constant must be >= 2 * timestep")
        return self


@dataclass(frozen=True)
class TrialResult:
    success: bool
    both_contact: bool       # both fingers on the object at the end (after close for no_contact)
    drift_m: float           # grasp-point drift in the hand frame, m (inf when dropped)
    reason: str              # one of REASONS
    lift_m: float = 0.0      # object COM rise at the end, m
    start_penetration_m: float = 0.0   # deepest gripper contact (object or table) at the start
    rot_drift_rad: float = 0.0         # object rotation in the hand frame, rad (inf when dropped)
    # the object's part labels (indices into its part_names) each finger (positive, negative)
    # touches in the physics at the end of the squeeze, the moment of the grasp (empty: none)
    finger_parts: tuple = ((), ())
    # at the same moment, per finger: ((part label, normal force N), ...) of its contacts with
    # the object, by label (-1: a piece without one); what :func:`held_by_part` reads
    finger_part_forces: tuple = ((), ())
    # how far the approach pushed the object (its COM, m) before the close (0 without one)
    approach_push_m: float = 0.0

    @property
    def reason_code(self) -> int:
        return REASONS.index(self.reason)


@dataclass(frozen=True)
class DualTrialResult:
    """Outcome of a two-hand trial (hand a = ``hand_0``, hand b = ``hand_1``)."""

    success: bool
    reason: str              # one of REASONS; "one_finger" when any hand lacks a finger contact
    both_contact_a: bool     # both fingers of hand a on the object at the end
    both_contact_b: bool
    drift_m: float           # largest grasp-point drift of either hand, m (inf when dropped)
    lift_m: float = 0.0
    start_penetration_m: float = 0.0   # deepest contact of either gripper at the start
    rot_drift_rad: float = 0.0         # object rotation in hand a's frame, rad
    finger_parts: tuple = ()           # per hand (a, b), as TrialResult.finger_parts
    finger_part_forces: tuple = ()     # per hand (a, b), as TrialResult.finger_part_forces
    approach_push_m: float = 0.0       # as TrialResult.approach_push_m

    @property
    def reason_code(self) -> int:
        return REASONS.index(self.reason)


#: The part rule's share: a finger holds by a part when that part carries at least this share of
#: the finger's squeeze (the normal force of its contacts at the end of the squeeze). A protocol
#: choice, not a physical parameter: "by its handle" read as "the handle is what it presses on".
PART_FORCE_SHARE = 0.5


def held_by_part(result, label: int | None) -> bool:
    """The judge's part rule (docs/judge.md, "The part rule"): every finger of every hand of
    ``result`` (a :class:`TrialResult` or :class:`DualTrialResult`) pressed on the object at the
    end of the squeeze, and, with ``label`` (a part index of the object; None = the whole
    object), that part carried at least :data:`PART_FORCE_SHARE` of each finger's normal force."""
    hands = result.finger_part_forces
    hands = [hands] if isinstance(result, TrialResult) else list(hands)
    if not hands:
        return False
    for h in hands:
        if len(h) != 2:
            return False
        for finger in h:
            total = sum(f for _, f in finger)
            if not total > 0:
                return False
            if label is not None and sum(f for lab, f in finger if lab == label) < PART_FORCE_SHARE * total:
                return False
    return True


def judge_verdict(result, label: int | None) -> str:
    """The judge's verdict on a trial result: its physics reason when it did not hold, else
    ``ok`` when :func:`held_by_part` (``label``) and ``off_part`` when not."""
    if not result.success:
        return result.reason
    return "ok" if held_by_part(result, label) else "off_part"


def _fmt(a) -> str:
    return " ".join(f"{float(x):.9g}" for x in np.ravel(a))


def _valid_pieces(obj, return_index: bool = False):
    """The object's convex pieces MuJoCo can compile (flat slivers dropped); with
    ``return_index`` also the index of each in ``obj.convex_pieces``."""
    pieces = getattr(obj, "convex_pieces", None)
    if pieces is None or len(pieces) == 0:
        raise ValueError("object has no convex_pieces for the physics model")
    out, index = [], []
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
            index.append(i)
    if not out:
        raise ValueError("all convex pieces are degenerate (zero volume)")
    return (out, index) if return_index else out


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


def _friction(g: GripperModel, cfg: TrialConfig) -> float:
    return float(g.friction if cfg.friction is None else cfg.friction)


def _grip_force(g: GripperModel, cfg: TrialConfig) -> float:
    return float(g.grip_force if cfg.grip_force is None else cfg.grip_force)


#: Baxter SDK (baxter_interface gripper.py, Rethink Robotics): force parameters are a
#: percentage of the maximum; default holding force 30 %. The maximum is the URDF's 20 N
#: finger effort. docs/judge.md "Sensitivity".
SDK_DEFAULT_HOLDING_FORCE_PCT = 30.0


def sensitivity_configs(base: TrialConfig | None = None,
                        max_grip_force: float = 20.0) -> dict[str, tuple[TrialConfig, float]]:
    """The world variations of the sensitivity table, ``name -> (TrialConfig, mass_scale)``.

    ``nominal`` (the judge as is), ``grip_low`` (the SDK's default holding force, 30 % of
    ``max_grip_force``), ``grip_high`` (100 %), ``mu_0.6`` / ``mu_1.0`` (pad and object
    sliding friction), ``mass_-30%`` / ``mass_+30%``. ``mass_scale`` is also set inside the
    config (``TrialConfig.mass_scale``), so passing the config to :func:`run_trial` /
    :func:`run_dual_trial` is enough; it is returned for callers that scale a mass
    themselves."""
    from dataclasses import replace
    b = base or TrialConfig()
    out = {
        "nominal": b,
        "grip_low": replace(b, grip_force=max_grip_force * SDK_DEFAULT_HOLDING_FORCE_PCT / 100),
        "grip_high": replace(b, grip_force=max_grip_force),
        "mu_0.6": replace(b, friction=0.6),
        "mu_1.0": replace(b, friction=1.0),
        "mass_-30%": replace(b, mass_scale=b.mass_scale * 0.7),
        "mass_+30%": replace(b, mass_scale=b.mass_scale * 1.3),
    }
    return {k: (c.validate(), c.mass_scale) for k, c in out.items()}


def _hand_suffixes(n_hands: int) -> tuple[str, ...]:
    """Name suffixes of the hands: ``("",)`` for one hand, ``("_0", "_1", ...)`` for several."""
    if isinstance(n_hands, bool) or not isinstance(n_hands, (int, np.integer)) \
            or not 1 <= n_hands <= 2:
        raise ValueError(f"n_hands must be 1 or 2, got {n_hands!r}")
    return ("",) if n_hands == 1 else tuple(f"_{k}" for k in range(n_hands))


def _hand_xml(g: GripperModel, cfg: TrialConfig, suffix: str = "") -> tuple[str, str, str]:
    """MJCF fragments ``(bodies, weld, actuators)`` of one floating hand.

    Every name (``hand``, ``hand_target``, ``hand_free``, ``palm``, ``finger_pos``,
    ``pad_pos``, ``link_pos``, ``act_pos``, ... ) gets ``suffix`` appended.
    """
    x = suffix
    mu = _friction(g, cfg)
    force = _grip_force(g, cfg)
    pe = np.array([g.pad_thickness, g.pad_width, g.pad_length]) / 2
    z0, z1 = -g.approach_depth, g.finger_tip_z
    fe = np.array([g.finger_thickness, g.finger_width, z1 - z0]) / 2
    pad_x = g.min_width / 2 + g.pad_thickness / 2
    link_x = g.min_width / 2 + g.finger_inset + g.finger_thickness / 2
    sr = _fmt(cfg.pad_solref)
    si = _fmt(cfg.pad_solimp)
    kp = force / 0.004                   # full force 4 mm past contact
    fm = g.finger_mass
    finger_inertia = _fmt([fm * 1e-4] * 3)
    fingers = []
    for name, s in (("pos", 1.0), ("neg", -1.0)):
        fingers.append(f"""
      <body name="finger_{name}{x}" gravcomp="1">
        <joint name="finger_{name}{x}" type="slide" axis="{s} 0 0" range="0 {g.finger_stroke:.9g}"
               damping="{2 * math.sqrt(kp * fm):.6g}" armature="0.01"/>
        <inertial pos="{s * pad_x:.9g} 0 0" mass="{fm:.6g}" diaginertia="{finger_inertia}"/>
        <geom name="pad_{name}{x}" type="box" size="{_fmt(pe)}" pos="{s * pad_x:.9g} 0 0"
              contype="2" conaffinity="1" condim="4" friction="{mu} {cfg.torsional_friction} 0.0001"
              solref="{sr}" solimp="{si}" priority="1"/>
        <geom name="link_{name}{x}" type="box" size="{_fmt(fe)}" pos="{s * link_x:.9g} 0 {(z0 + z1) / 2:.9g}"
              contype="2" conaffinity="1" friction="{mu} 0.005 0.0001" solref="{sr}" solimp="{si}"/>
      </body>""")
    palm_e = np.array(g.palm_extents) / 2
    hm = g.hand_mass
    hand_I = _fmt(hm / 12 * np.array([palm_e[1] ** 2 + palm_e[2] ** 2, palm_e[0] ** 2 + palm_e[2] ** 2,
                                      palm_e[0] ** 2 + palm_e[1] ** 2]) * 4)
    bodies = f"""    <body name="hand_target{x}" mocap="true" pos="0 0 0.5"/>
    <body name="hand{x}" pos="0 0 0.5" gravcomp="1">
      <freejoint name="hand_free{x}"/>
      <inertial pos="0 0 {g.palm_center_z:.9g}" mass="{hm:.6g}" diaginertia="{hand_I}"/>
      <geom name="palm{x}" type="box" size="{_fmt(palm_e)}" pos="0 0 {g.palm_center_z:.9g}"
            contype="2" conaffinity="1" friction="{mu} 0.005 0.0001"/>
{"".join(fingers)}
    </body>"""
    weld = f'    <weld body1="hand_target{x}" body2="hand{x}" solref="{_fmt(cfg.weld_solref)}"/>'
    if cfg.couple_fingers:      # URDF mimic (multiplier -1 on same-direction axes) = equal q here
        weld += (f'\n    <joint joint1="finger_neg{x}" joint2="finger_pos{x}" polycoef="0 1 0 0 0" '
                 f'solref="{_fmt(cfg.finger_eq_solref)}" solimp="{_fmt(cfg.finger_eq_solimp)}"/>')
    acts = "\n".join(
        f'    <position name="act_{name}{x}" joint="finger_{name}{x}" kp="{kp:.6g}" '
        f'ctrlrange="{-cfg.close_overshoot} {g.finger_stroke:.9g}"\n'
        f'              forcerange="{-force:.9g} {force:.9g}"/>' for name in ("pos", "neg"))
    return bodies, weld, acts


def build_mjcf(obj, gripper: GripperModel, cfg: TrialConfig, n_hands: int = 1) -> str:
    """The MJCF text of the trial scene (see the module docstring) with 1 or 2 hands (0: the
    object on the table alone, for the validation of the table contact)."""
    hands = [_hand_xml(gripper, cfg, x) for x in (_hand_suffixes(n_hands) if n_hands != 0 else ())]
    pieces = _valid_pieces(obj)
    mass, com, I = _mass_props(obj)
    mass, I = mass * cfg.mass_scale, I * cfg.mass_scale
    mu = _friction(gripper, cfg)
    assets = "\n".join(f'    <mesh name="piece{i}" vertex="{_fmt(p)}"/>' for i, p in enumerate(pieces))
    obj_geoms = "\n".join(
        f'      <geom name="obj{i}" type="mesh" mesh="piece{i}" contype="1" conaffinity="3" '
        f'friction="{mu} 0.005 0.0001" group="1"/>' for i in range(len(pieces)))
    # the table's priority equals the pads': object-table contacts take the table's friction
    # (MuJoCo takes the larger of two equal-priority geoms' coefficients, which made the
    # object's pad-side value the table's too), pad-table contacts keep the pads' value
    table = (f'    <geom name="table" type="plane" size="1 1 0.01" contype="1" conaffinity="1" '
             f'friction="{cfg.table_friction} 0.005 0.0001" priority="1"/>' if cfg.table else "")
    bodies, welds, acts = ("\n".join(h[k] for h in hands) for k in range(3))
    return f"""<mujoco model="lift_shake_trial">
  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>
  <option timestep="{cfg.timestep}" cone="elliptic" impratio="10" integrator="implicitfast"
          gravity="0 0 -9.81">
    <flag multiccd="{'enable' if cfg.multiccd else 'disable'}"/>
  </option>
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
{bodies}
  </worldbody>
  <equality>
{welds}
  </equality>
  <actuator>
{acts}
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


def _steps(duration: float, dt: float) -> int:
    return max(1, int(round(duration / dt)))


def _smooth(s: float) -> float:
    """Smoothstep 0 -> 1 (zero velocity at both ends): the lift profile."""
    return 3 * s * s - 2 * s ** 3


#: Peak |d/ds| and |d2/ds2| of :func:`pulse` on [0, 1].
PULSE_PEAK_RATE, PULSE_PEAK_ACCEL = 3.4346, 24.0


def pulse(s: float) -> float:
    """Shake pulse 0 -> 1 -> 0 on s in [0, 1]: 64 s^3 (1-s)^3, zero velocity and acceleration at
    both ends. A pulse of amplitude A over T seconds peaks at speed 3.43 A/T and acceleration
    24 A/T^2 (:data:`PULSE_PEAK_RATE`, :data:`PULSE_PEAK_ACCEL`)."""
    s = min(max(s, 0.0), 1.0)
    return 64.0 * (s * (1.0 - s)) ** 3


def shake_peaks(cfg: "TrialConfig") -> dict:
    """Peak speeds and accelerations of the shake of ``cfg`` (translation and rotation)."""
    return {"trans_speed_m_s": PULSE_PEAK_RATE * cfg.shake_amp / cfg.shake_period,
            "trans_accel_m_s2": PULSE_PEAK_ACCEL * cfg.shake_amp / cfg.shake_period ** 2,
            "rot_speed_rad_s": PULSE_PEAK_RATE * cfg.shake_rot_amp / cfg.shake_rot_period,
            "rot_accel_rad_s2": PULSE_PEAK_ACCEL * cfg.shake_rot_amp / cfg.shake_rot_period ** 2}


@dataclass(frozen=True)
class _HandIds:
    """Indices of one hand (names with the given suffix) in a compiled trial scene."""

    body: int
    mocap: int
    q_free: int
    q_fingers: tuple[int, int]                       # (finger_pos, finger_neg) qpos addresses
    acts: tuple[int, int]                            # (act_pos, act_neg) actuator ids
    bodies: frozenset                                # hand + finger bodies
    finger_geoms: tuple[frozenset, frozenset]        # geoms of (finger_pos, finger_neg)

    @classmethod
    def find(cls, m: mujoco.MjModel, suffix: str) -> "_HandIds":
        bid = lambda n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, n + suffix)  # noqa: E731
        jid = lambda n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n + suffix)  # noqa: E731
        aid = lambda n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, n + suffix)  # noqa: E731
        fb = (bid("finger_pos"), bid("finger_neg"))
        return cls(body=bid("hand"), mocap=int(m.body_mocapid[bid("hand_target")]),
                   q_free=int(m.jnt_qposadr[jid("hand_free")]),
                   q_fingers=(int(m.jnt_qposadr[jid("finger_pos")]),
                              int(m.jnt_qposadr[jid("finger_neg")])),
                   acts=(int(aid("act_pos")), int(aid("act_neg"))),
                   bodies=frozenset((bid("hand"),) + fb),
                   finger_geoms=tuple(frozenset(g for g in range(m.ngeom) if m.geom_bodyid[g] == b)
                                      for b in fb))


@dataclass
class _TrialScene:
    """A compiled scene (object + ``n_hands`` hands) plus scratch data; the shared trial code.

    One trial: place every hand at its pose (fingers open), settle, close all together,
    squeeze, lift all mocap targets, shake them rigidly (three translations, then two rotation pulses
    about the midpoint of the grasp centres), hold. See :class:`TrialModel`,
    :class:`DualTrialModel`.
    """

    model: mujoco.MjModel
    data: mujoco.MjData
    gripper: GripperModel
    cfg: TrialConfig
    xml: str = field(repr=False)
    n_hands: ClassVar[int] = 1

    def __post_init__(self):
        m = self.model
        self.b_obj = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "object")
        self.q_obj = m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "object_free")]
        self.obj_geoms = {g for g in range(m.ngeom) if m.geom_bodyid[g] == self.b_obj}
        self.hands = [_HandIds.find(m, x) for x in _hand_suffixes(self.n_hands)]
        self._gripper_bodies = frozenset().union(*(h.bodies for h in self.hands))
        self._pen0 = 0.0
        self._push = 0.0
        self.geom_part: dict = {}       # object geom id -> part label (set by _compile)
        self._squeeze_parts: list = [((), ()) for _ in self.hands]
        self._squeeze_forces: list = [((), ()) for _ in self.hands]

    # ---------------------------------------------------------------------------------
    def _finger_object_contacts(self):
        """(contact index, hand index, finger 0 | 1, object geom) of every current finger-object
        contact."""
        d = self.data
        for i in range(d.ncon):
            c = d.contact[i]
            a, b = int(c.geom1), int(c.geom2)
            if a in self.obj_geoms or b in self.obj_geoms:
                obj, other = (a, b) if a in self.obj_geoms else (b, a)
                for n, h in enumerate(self.hands):
                    for k in (0, 1):
                        if other in h.finger_geoms[k]:
                            yield i, n, k, obj

    def hand_contacts(self) -> list[tuple[bool, bool]]:
        """Per hand, whether its (positive, negative) finger touches the object."""
        touch = [[False, False] for _ in self.hands]
        for _, n, k, _ in self._finger_object_contacts():
            touch[n][k] = True
        return [(t[0], t[1]) for t in touch]

    def finger_parts(self) -> list[tuple[tuple, tuple]]:
        """Per hand, the part labels its (positive, negative) finger touches now (sorted)."""
        parts = [[set(), set()] for _ in self.hands]
        for _, n, k, obj in self._finger_object_contacts():
            if obj in self.geom_part:
                parts[n][k].add(self.geom_part[obj])
        return [(tuple(sorted(p[0])), tuple(sorted(p[1]))) for p in parts]

    def finger_part_forces(self) -> list[tuple[tuple, tuple]]:
        """Per hand, per (positive, negative) finger: ((part label, normal force N), ...), the
        normal forces of its contacts with the object now summed by the touched piece's label
        (-1 for a piece without one), sorted by label."""
        f = [[{}, {}] for _ in self.hands]
        w = np.zeros(6)
        for i, n, k, obj in self._finger_object_contacts():
            mujoco.mj_contactForce(self.model, self.data, i, w)
            lab = int(self.geom_part.get(obj, -1))
            f[n][k][lab] = f[n][k].get(lab, 0.0) + abs(float(w[0]))     # w[0]: along the contact normal
        return [tuple(tuple(sorted((lab, round(v, 4)) for lab, v in fk.items())) for fk in h) for h in f]

    def gripper_penetration(self) -> float:
        """Deepest penetration (m, >= 0) of any gripper geom into the object or the table."""
        d = self.data
        deepest = 0.0
        for i in range(d.ncon):
            c = d.contact[i]
            if self.model.geom_bodyid[c.geom1] in self._gripper_bodies or \
                    self.model.geom_bodyid[c.geom2] in self._gripper_bodies:
                deepest = max(deepest, -float(c.dist))
        return deepest

    def object_in_hand(self, hand: int = 0) -> np.ndarray:
        """Object COM in the frame of hand ``hand``."""
        d = self.data
        b = self.hands[hand].body
        return d.xmat[b].reshape(3, 3).T @ (d.xipos[self.b_obj] - d.xpos[b])

    def object_pose_in_hand(self, hand: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """(R, p): the object body frame in the frame of hand ``hand`` (= its grasp frame)."""
        d = self.data
        b = self.hands[hand].body
        Rh = d.xmat[b].reshape(3, 3)
        return Rh.T @ d.xmat[self.b_obj].reshape(3, 3), Rh.T @ (d.xpos[self.b_obj] - d.xpos[b])

    def grasp_drift(self, ref) -> tuple[float, float]:
        """(translation, rotation) of the object in the hand frames since ``ref`` (a list of
        :meth:`object_pose_in_hand` per hand): the largest displacement over the hands of the
        object's material point that sat at that hand's grasp centre, and the rotation angle of
        the object in hand 0's frame."""
        worst = 0.0
        for k, (R0, p0) in enumerate(ref):
            R1, p1 = self.object_pose_in_hand(k)
            x_obj = -R0.T @ p0                 # grasp centre in object coordinates at ref
            worst = max(worst, float(np.linalg.norm(R1 @ x_obj + p1)))
        R0, _ = ref[0]
        R1, _ = self.object_pose_in_hand(0)
        c = (np.trace(R1 @ R0.T) - 1.0) / 2.0
        return worst, float(math.acos(min(1.0, max(-1.0, c))))

    # ---------------------------------------------------------------------------------
    def strokes(self, widths) -> np.ndarray:
        """(n_hands,) finger stroke (each finger's travel from closed) at the commanded pre-grasp
        openings ``widths`` (pad gaps, m; None or a None entry: fully open). An opening outside
        ``[min_width, max_width]`` (1 um tolerance) or not finite raises ValueError."""
        g = self.gripper
        if widths is None:
            widths = [None] * len(self.hands)
        widths = list(widths)
        if len(widths) != len(self.hands):
            raise ValueError(f"{len(self.hands)} opening width(s) needed, got {len(widths)}")
        out = np.empty(len(self.hands))
        for k, w in enumerate(widths):
            w = g.max_width if w is None else float(w)
            if not (math.isfinite(w) and g.min_width - 1e-6 <= w <= g.max_width + 1e-6):
                raise ValueError(f"opening width {w!r} outside [{g.min_width}, {g.max_width:.6f}] m")
            out[k] = min(max((w - g.min_width) / 2.0, 0.0), g.finger_stroke)
        return out

    def _simulate(self, poses, seed: int, widths=None):
        """Run one trial with hand k at ``poses[k]``, its jaw pre-shaped to ``widths[k]``
        (the commanded opening before closing, as the Baxter SDK's ``command_position``;
        None: fully open).

        Returns ``(reason, touches, drift, rot_drift, lift)``: touches per hand at the end.
        """
        m, d, g, cfg = self.model, self.data, self.gripper, self.cfg
        stroke = self.strokes(widths)
        none = [(False, False)] * len(self.hands)
        rng = np.random.default_rng(seed)
        signs = rng.choice([-1.0, 1.0], size=4)
        rot_axis = rng.normal(size=3)
        rot_axis[2] = 0.0
        rot_axis /= max(np.linalg.norm(rot_axis), 1e-9)
        mujoco.mj_resetData(m, d)
        self._squeeze_parts = [((), ()) for _ in self.hands]
        self._squeeze_forces = [((), ()) for _ in self.hands]
        Rs = [np.asarray(T, float)[:3, :3].copy() for T in poses]
        P0 = np.array([np.asarray(T, float)[:3, 3] for T in poses])
        # with an approach, each hand starts back along its approach axis (grasp z)
        start = P0 - cfg.approach_distance * np.array([R[:, 2] for R in Rs])
        qs = [_mat2quat(R) for R in Rs]
        mocap = [h.mocap for h in self.hands]
        d.qpos[self.q_obj:self.q_obj + 7] = [0, 0, 0, 1, 0, 0, 0]
        for h, p, q, s in zip(self.hands, start, qs, stroke):
            d.qpos[h.q_free:h.q_free + 3] = p
            d.qpos[h.q_free + 3:h.q_free + 7] = q
            d.qpos[list(h.q_fingers)] = s
            d.mocap_pos[h.mocap] = p
            d.mocap_quat[h.mocap] = q
            d.ctrl[list(h.acts)] = s
        mujoco.mj_forward(m, d)
        self._pen0 = self.gripper_penetration()
        obj_z0 = float(d.xipos[self.b_obj][2])
        dt = cfg.timestep

        self._push = 0.0
        if cfg.approach_distance > 0:       # the straight-line approach to the grasp poses
            c0 = d.xipos[self.b_obj].copy()
            n_app = _steps(cfg.approach_time, dt)
            for i in range(n_app):
                d.mocap_pos[mocap] = start + (P0 - start) * _smooth((i + 1) / n_app)
                mujoco.mj_step(m, d)
            self._push = float(np.linalg.norm(d.xipos[self.b_obj] - c0))
        # settle, then close: every hand's command ramps from its opening past fully closed
        # at close_speed (a pre-shaped jaw reaches the object sooner, at the same speed)
        mujoco.mj_step(m, d, _steps(cfg.settle_time, dt))
        travel = stroke + cfg.close_overshoot
        n_hand = [_steps(t / cfg.close_speed, dt) for t in travel]
        for i in range(max(n_hand)):
            for h, s, t, n in zip(self.hands, stroke, travel, n_hand):
                d.ctrl[list(h.acts)] = s - t * min(i + 1, n) / n
            mujoco.mj_step(m, d)
            self._comply(Rs)
        for _ in range(_steps(cfg.squeeze_time, dt)):
            mujoco.mj_step(m, d)
            self._comply(Rs)
        P0 = np.array([d.mocap_pos[h.mocap] for h in self.hands])
        if not np.all(np.isfinite(d.qpos)):
            return "unstable", none, math.inf, math.inf, 0.0
        self._squeeze_parts = self.finger_parts()
        self._squeeze_forces = self.finger_part_forces()
        if not any(any(t) for t in self.hand_contacts()):
            return "no_contact", none, math.inf, math.inf, 0.0
        ref = [self.object_pose_in_hand(k) for k in range(len(self.hands))]

        # motion of the mocap targets: lift, shake (x, y, z pulses, then +/- rotation), hold
        n_lift = _steps(cfg.lift_time, dt)
        for i in range(n_lift):
            d.mocap_pos[mocap] = P0 + [0, 0, cfg.lift_height * _smooth((i + 1) / n_lift)]
            mujoco.mj_step(m, d)
        top = P0 + [0, 0, cfg.lift_height]
        n_sh = _steps(cfg.shake_period, dt)
        for k in range(3):
            e = np.zeros(3)
            e[k] = signs[k] * cfg.shake_amp
            for i in range(n_sh):
                d.mocap_pos[mocap] = top + e * pulse((i + 1) / n_sh)
                mujoco.mj_step(m, d)
            if self._dropped(obj_z0):
                return self._outcome(ref, obj_z0, "dropped")
        # rotate the hands rigidly about the midpoint of the grasp centres (one hand: about its
        # grasp centre), so the object is shaken, not swung: one pulse each way
        mid = top.mean(axis=0)
        n_rot = _steps(cfg.shake_rot_period, dt)
        for sign in (signs[3], -signs[3]):
            for i in range(n_rot):
                Rk = _axis_angle_mat(rot_axis, sign * cfg.shake_rot_amp * pulse((i + 1) / n_rot))
                for h, p, R in zip(self.hands, top, Rs):
                    d.mocap_quat[h.mocap] = _mat2quat(Rk @ R)
                    d.mocap_pos[h.mocap] = mid + Rk @ (p - mid)
                mujoco.mj_step(m, d)
        for h, p, q in zip(self.hands, top, qs):
            d.mocap_quat[h.mocap] = q
            d.mocap_pos[h.mocap] = p
        mujoco.mj_step(m, d, _steps(cfg.hold_time, dt))
        return self._outcome(ref, obj_z0, None)

    def _comply(self, Rs) -> None:
        """While the fingers close, each hand's target follows the hand along its closing axis
        (``cfg.centre_compliant``): the arm yields as the self-centring jaws centre on the
        object, instead of the jaws shoving an object that the table or the other hand holds."""
        if not self.cfg.centre_compliant:
            return
        d = self.data
        for h, R in zip(self.hands, Rs):
            x = R[:, 0]
            d.mocap_pos[h.mocap] += x * float(x @ (d.xpos[h.body] - d.mocap_pos[h.mocap]))

    def _dropped(self, z0) -> bool:
        touching = any(any(t) for t in self.hand_contacts())
        return not touching and self.data.xipos[self.b_obj][2] - z0 < self.cfg.lift_height / 2

    def _outcome(self, ref, z0, reason):
        """Classify the end state: ``(reason, touches, drift, rot_drift, lift)`` (see
        :data:`REASONS`)."""
        d = self.data
        if not np.all(np.isfinite(d.qpos)):
            return "unstable", [(False, False)] * len(self.hands), math.inf, math.inf, 0.0
        touches = self.hand_contacts()
        touching = any(any(t) for t in touches)
        lift = float(d.xipos[self.b_obj][2] - z0)
        drift, rot = self.grasp_drift(ref)
        if reason is None:
            if not touching or lift < self.cfg.lift_height / 2:
                reason = "dropped"
            elif not all(all(t) for t in touches):
                reason = "one_finger"
            elif drift >= self.cfg.drift_tol or rot >= self.cfg.rot_drift_tol:
                reason = "slipped"
            else:
                reason = "ok"
        if reason == "dropped" and not touching:
            drift = rot = math.inf
        return reason, touches, drift, rot, lift


@dataclass
class TrialModel(_TrialScene):
    """A compiled scene for one object and one hand plus scratch data (reuse for many trials)."""

    def __post_init__(self):
        super().__post_init__()
        h = self.hands[0]
        self.b_hand, self.mocap_id, self.q_hand = h.body, h.mocap, h.q_free
        self.q_fpos, self.q_fneg = h.q_fingers
        self.hand_bodies = set(h.bodies)
        self.finger_geoms = tuple(set(f) for f in h.finger_geoms)

    def run(self, T_obj_grasp, seed: int = 0, width: float | None = None) -> TrialResult:
        """One trial; ``width``: the commanded opening before closing (None: fully open)."""
        T = check_pose(T_obj_grasp, "T_obj_grasp")
        reason, touches, drift, rot, lift = self._simulate([T], seed, [width])
        return TrialResult(reason == "ok", all(touches[0]), drift, reason, lift, self._pen0, rot,
                           self._squeeze_parts[0], self._squeeze_forces[0], self._push)


@dataclass
class DualTrialModel(_TrialScene):
    """A compiled scene for one object and two hands (``hand_0``, ``hand_1``); reusable."""

    n_hands: ClassVar[int] = 2

    def run(self, T_obj_grasp_a, T_obj_grasp_b, seed: int = 0, widths=None) -> DualTrialResult:
        """One trial; ``widths``: (a, b) commanded openings before closing (None: fully open)."""
        Ta = check_pose(T_obj_grasp_a, "T_obj_grasp_a")
        Tb = check_pose(T_obj_grasp_b, "T_obj_grasp_b")
        reason, touches, drift, rot, lift = self._simulate([Ta, Tb], seed, widths)
        return DualTrialResult(reason == "ok", reason, all(touches[0]), all(touches[1]), drift,
                               lift, self._pen0, rot, tuple(self._squeeze_parts), tuple(self._squeeze_forces),
                               self._push)


def _compile(obj, gripper: GripperModel, cfg: TrialConfig | None, cls):
    """Validate the object (mesh, convex pieces, mass properties) and compile ``cls``'s scene."""
    cfg = (cfg or TrialConfig()).validate()
    gripper.validate()
    mesh_from_object(obj)           # degenerate / non-watertight meshes are refused here too
    xml = build_mjcf(obj, gripper, cfg, cls.n_hands)
    try:
        model = mujoco.MjModel.from_xml_string(xml)
    except ValueError as e:
        raise ValueError(f"MuJoCo could not compile the trial scene: {e}") from e
    scene = cls(model, mujoco.MjData(model), gripper, cfg, xml)
    # object geom "obj{k}" is the k-th valid piece; its part is that piece's label
    _, index = _valid_pieces(obj, return_index=True)
    labels = getattr(obj, "convex_piece_part", None)
    if labels is not None and len(labels) == len(obj.convex_pieces):
        for k, i in enumerate(index):
            gid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"obj{k}")
            scene.geom_part[int(gid)] = int(labels[i])
    return scene


def build_trial_model(obj, gripper: GripperModel, cfg: TrialConfig | None = None) -> TrialModel:
    """Validate the object (mesh, convex pieces, mass properties) and compile the scene."""
    return _compile(obj, gripper, cfg, TrialModel)


def build_dual_trial_model(obj, gripper: GripperModel,
                           cfg: TrialConfig | None = None) -> DualTrialModel:
    """Like :func:`build_trial_model`, with two hands (``hand_0``, ``hand_1``)."""
    return _compile(obj, gripper, cfg, DualTrialModel)


_MODELS: dict = {}


def _cached_model(obj, gripper, cfg, cls=TrialModel):
    key = (id(obj), gripper, cfg, cls)
    tm = _MODELS.get(key)
    if tm is None or tm[0] is not obj:
        if len(_MODELS) > 8:
            _MODELS.clear()
        tm = (obj, _compile(obj, gripper, cfg, cls))
        _MODELS[key] = tm
    return tm[1]


def run_trial(obj, T_obj_grasp, gripper: GripperModel, seed: int = 0,
              cfg: TrialConfig | None = None, width: float | None = None) -> TrialResult:
    """One lift-and-shake trial; the compiled scene is cached per (object, gripper, config).
    ``width``: the commanded opening before closing (the plan's grasp width; None: fully open)."""
    check_pose(T_obj_grasp, "T_obj_grasp")
    return _cached_model(obj, gripper, cfg or TrialConfig()).run(T_obj_grasp, seed, width)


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


def run_dual_trial(obj, T_obj_grasp_a, T_obj_grasp_b, gripper: GripperModel, seed: int = 0,
                   cfg: TrialConfig | None = None, widths=None) -> DualTrialResult:
    """One two-hand lift-and-shake trial; the compiled scene is cached like :func:`run_trial`.
    ``widths``: (a, b) commanded openings before closing (None: both fully open)."""
    check_pose(T_obj_grasp_a, "T_obj_grasp_a")
    check_pose(T_obj_grasp_b, "T_obj_grasp_b")
    return _cached_model(obj, gripper, cfg or TrialConfig(), DualTrialModel).run(
        T_obj_grasp_a, T_obj_grasp_b, seed, widths)
