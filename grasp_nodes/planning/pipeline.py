"""The plan_grasp policy, free of ROS: one :class:`Planner` that the node, the CLI and every
benchmark run.

    planner = Planner(PlannerConfig.from_cell(), stages)
    result = planner.plan("pick up the mug by its handle", timeout_s=10.0)

Every planning decision is written here and only here:

* parse, then ground the parsed object and its regions (one region for one arm, two for two);
* SINGLE: the parsed arm preference if there is one, else the arm on the part's side of the
  robot first (region centroid y >= 0: left), then the other; DUAL: the region further to +y
  (the robot's left) goes to the left arm, and both arms generate (concurrently when the stages
  allow it);
* generation retries with a new seed (``seed + attempt``; 0 stays nondeterministic) only when
  nothing survived the generator's filters (NO_GRASP); any other failure ends the plan; dual:
  when the first pair selection on the candidates finds no cooperative pair, both arms
  generate again with new seeds (``pair_retries``, ``generate_retries`` times);
* each single-arm candidate is centred on the requested part's observed points between its
  pads (``centre``, ``centre_part``), each dual-arm one on every object point there
  (``centre_dual``) unless it closes within ``centre_dual_view_gate_deg`` of the camera's line
  of sight (``Grounded.viewpoint``), and each candidate is dropped
  when no IK can reach its grasp or pre-grasp (``reach_filter``,
  :mod:`grasp_nodes.kinematics.reach`); an arm left with none retries with a new seed, then
  fails NO_IK (a single-arm task goes on to the other arm);
* each candidate's commanded opening (``open_wide``): the full stroke where the fully open
  gripper is free of the object cloud and the table, else the tight pre-shape the generator
  gives (every observed point between the pads cleared by 5 mm a side);
* candidates are tried reachable-first (:func:`grasp_nodes.planning.pairs.reachable_order`),
  single-arm ones by the screen's tiers and then by how much of the category's weight they
  carry first (:func:`grasp_nodes.planning.single.screen_order`);
* dual-arm pairs must carry the category's weight (``weight_check``; the mass prior is the
  upper end of ``mass_kg`` in config/vocabulary.yaml);
* IK: up to ``max_ik_attempts`` candidates (single) or pairs (dual); a pair's targets go to IK
  left arm first, the right arm seeded with the left arm's solution (so arm-arm collisions
  count); one selection returns up to ``max_ik_attempts`` valid pairs, best first, tried in
  turn; after a dual IK failure the grasp of each arm whose target failed (from the per-target
  verdicts, never from message text) is dropped from the queue and from the selectable
  candidates, and the selection runs again only when the queue is empty;
* one deadline for the whole plan, counted from the request's arrival: every stage is given
  what is left, and the plan is TIMEOUT once it has passed;
* freshness: grounding is asked for a frame no older than ``max_frame_age_s`` (carried by the
  deadline to the stage); a stale or missing camera ends the plan NO_DATA, never a plan on old
  data.

Stages (:class:`Stages`) do the work: the node's call services, :mod:`grasp_nodes.planning.local`'s
call the same core functions in-process. Poses are T_base_grasp (4,4), metres.
"""
from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Protocol, Sequence

import numpy as np

from ..cellconfig import cell_parameters
from ..grasping.cloud import centre_on_cloud, commanded_openings, estimate_com, sink_on_cloud
from ..grasping.completion import complete_loop, revolve_complete
from ..grasping.refine import (checked_roll_variants, on_part_free, slide_variants, weight_end_region,
                              weight_slide_variants)
from ..gripper import GripperModel
from ..kinematics.ik import TargetSolution
from ..parsing.result import ParseResult, Region
from ..status import GraspNodesError, Status
from ..vocabulary import Vocabulary, load_vocabulary
from .pairs import Candidates, reachable_order
from .com_prior import load_com_priors, part_com
from .single import WEIGHT_MODELS, predicted_load_ratio, screen_order

ARMS = ("left", "right")


# ------------------------------------------------------------------------------ configuration
@dataclass(frozen=True)
class PlannerConfig:
    """The planner's policy parameters (config/cell.yaml ``grasp_planner``; defaults below)."""
    num_samples: int = 256            # grasps sampled per arm and generation call
    num_returned: int = 32            # ranked candidates kept per arm
    max_ik_attempts: int = 16         # candidates (single) or pairs (dual) tried for IK
    pregrasp_offset_m: float = 0.10   # pre-grasp back-off along the approach axis
    seed: int = 0                     # generator seed (0 = nondeterministic)
    generate_retries: int = 2         # new-seed retries when no grasp survives
    screen_single: bool = True        # single arm: screened candidates (cloud collision, FC) first
    collision_margin_m: float = 0.01  # gripper-gripper clearance asked of the pair selection
    weight_check: bool = True         # the grasp(s) must carry the category's weight prior: dual
                                      # pairs that cannot are rejected, single-arm ones tried last
    weight_model: str = "torque"      # single arm: how the screen orders by weight (planning.single
                                      # WEIGHT_MODELS: "torque" = the pinch's torque capacities, "lp")
    part_com: bool = True             # single arm: the weight's point from the requested part's share
                                      # of the category's COM (planning.com_prior), where one is fitted
    fc_first: bool = False            # single arm: force-closed-on-the-cloud candidates before the
                                      # other collision-free ones (the screen of sessions 2-6)
    complete_body: bool = True        # the checks (collision, openings, part contacts; dual: the pair
                                      # selection) on the cloud with a revolved body's unseen side added
                                      # (grasping.completion); generation sees the cloud as grounded
    roll_variants: bool = False       # single arm, with the weight order: add each candidate rolled
                                      # about the bar it holds (grasping.refine), so the order can
                                      # pick the closing direction that carries the weight's torque
    roll_gate_ratio: float = 1.0      # single arm, with the weight order and roll_variants off: add the
                                      # roll variants when no generated candidate's predicted load ratio
                                      # (grasping.quality.pinch_load_ratio) is below this, i.e. none is
                                      # predicted to carry the weight (0 = never)
    face_align_cos: float = 0.0       # single arm, with complete_body: a pinch on a flat bar closing more
                                      # than arccos(this) off the bar's seen face's normal comes after
                                      # the others in its screen tier (grasping.refine.bar_face_alignment,
                                      # planning.single.screen_order; 0 = off; bench paper's ours_face:
                                      # 0.9, 26 deg, lost the benchmark's knife 4 trials, gained nothing)
    slide_off_part: bool = True       # single arm, with complete_body: when no candidate is free of the
                                      # cloud with both fingers' contacts on the part, add each one slid
                                      # along its pads or backed out until it is (grasping.refine)
    slide_to_weight: bool = False     # single arm, with the weight order and complete_body: add each candidate
                                      # slid along a straight part towards the weight's point, as far as it
                                      # stays free, on the part and with nothing else between its pads, less
                                      # 10 mm (grasping.refine.weight_slide_variants), before the roll gate
                                      # (off: development pans 28 vs 20 of 60, bench paper's pans 9 vs 9 of 30,
                                      # at 0.2-0.7 s a handle plan; bench paper's ours_slide)
    weight_end: bool = True           # single arm, with the weight order: a straight part's end nearest the
                                      # weight (grasping.refine.weight_end_region) gets a second generation,
                                      # its candidates added to the first's before the screen (development
                                      # pans 24 vs 20 of 60; bench paper's pans 11 vs 9 of 30, single GSR
                                      # 0.719 vs 0.710; its ours_noend is the planner without it)
    weight_end_gate_ratio: float = 1.0  # ... only when no generated candidate's predicted load ratio is below
                                      # this (none is predicted to carry the weight: development pans 1.15-1.81,
                                      # knives, hammers, spatulas 0.001-0.56; 0 = always)
    weight_end_samples: int = 96      # grasps sampled in that second generation (0 = num_samples; development
                                      # pans 18 of 45 with 96, 17 with 256, 12 with 64; knives equal)
    weight_end_skip: float = 0.0      # ... leaving out this share of the part's length at its very end (0.1:
                                      # development pans 14 vs 19 of 46, off_part 4 vs 3)
    weight_end_curved: bool = False   # ... and on a part that is not straight (a kettle's loop), its points
                                      # nearest the weight's vertical line (off: development kettles 9 vs 18
                                      # of 30, no_contact 6 vs 1; mugs the same 17)
    complete_rings: bool = True       # with complete_body: a body whose whole fit fails is fitted again on its
                                      # ring slices alone, the walls (a lid, a floor or a top seen from above is
                                      # a filled disc that spreads its slice's radii: pots, pans and kettles
                                      # failed the fit on every development scene), and its walls are turned
                                      # (development pot / pan / kettle: GSR 38 vs 38 of 70, CFR 40 vs 36;
                                      # bench paper's ours_norings is the planner without it)
    complete_loops: bool = False      # with complete_body: a requested region that fits a circular loop (a
                                      # mug's, kettle's or pot's handle) gets its tube's unseen half and turn
                                      # added to the check cloud (grasping.completion.complete_loop); off:
                                      # development kettles CFR 9 vs 6 of 30 but GSR 10 vs 18 (the pinches
                                      # into the loop that hold are the ones it refuses), mugs and pots equal
    table_z: float = -0.18            # table top, base z (the single-arm screen's floor)
    max_frame_age_s: float = 1.0      # ground only on a frame that arrived at most this long ago
                                      # (0 = any age); a stale or missing camera is NO_DATA
    open_wide: bool = True            # command the full opening where it is collision-free on the
                                      # cloud and table; else (and when False) the tight pre-shape
    centre: bool = True               # single arm: move each grasp along its closing axis to the middle of
                                      # the observed points between its pads (grasping.cloud.centre_on_cloud)
    centre_part: bool = True          # single arm: centre on the requested region's points between the
                                      # pads (when there are some), not on every object point there
    centre_dual: bool = True          # dual arm: centre the candidates on every object point between the
                                      # pads (docs/kinematics_and_planning.md, "Centring on the cloud")
    centre_dual_view_gate_deg: float = 45.0  # dual arm: a candidate whose closing axis is within this
                                      # angle of the camera's line of sight is not centred (the far
                                      # side of what it closes on is unseen; 0 = every one centred)
    pair_retries: bool = True         # dual: no cooperative pair among the candidates (before any
                                      # IK) -> both arms generate again, generate_retries times
    reach_filter: bool = True         # drop the candidates whose grasp or pre-grasp no IK can reach
                                      # (grasp_nodes.kinematics.reach: a provable bound)
    reach_before_cut: bool = True     # with reach_filter: the generator returns every candidate that passed
                                      # its filters, the bound drops the unreachable ones, and the best
                                      # num_returned of those left go on (development pots 36 vs 29 of 70,
                                      # basins 26 vs 25 of 30, single arm 50 vs 48 of 75; bench paper's
                                      # ours_latereach is the planner without it)
    sink: bool = True                 # single arm: each candidate moved along its approach towards the
                                      # middle of the part between its pads, as deep as the gripper stays
                                      # free of the cloud and table (grasping.cloud.sink_on_cloud)

    def validate(self) -> "PlannerConfig":
        if self.num_samples < 1 or self.num_returned < 1 or self.max_ik_attempts < 1:
            raise ValueError("num_samples, num_returned and max_ik_attempts must be >= 1")
        if self.weight_end_samples < 0 or not self.weight_end_gate_ratio >= 0 or not 0 <= self.weight_end_skip < 0.4:
            raise ValueError("weight_end_samples and weight_end_gate_ratio must be >= 0, weight_end_skip in [0, 0.4)")
        if not 0 <= self.pregrasp_offset_m < 1:
            raise ValueError(f"pregrasp_offset_m must be in [0, 1) m, got {self.pregrasp_offset_m}")
        if not 0 <= self.seed < 2**31 or not 0 <= self.generate_retries <= 10:
            raise ValueError("seed must be in [0, 2^31) and generate_retries in 0..10")
        if not 0 <= self.collision_margin_m < 0.5 or not np.isfinite(self.table_z):
            raise ValueError("collision_margin_m must be in [0, 0.5) m and table_z finite")
        if self.weight_model not in WEIGHT_MODELS:
            raise ValueError(f"weight_model must be one of {WEIGHT_MODELS}, got {self.weight_model!r}")
        if not 0 <= self.face_align_cos <= 1:
            raise ValueError(f"face_align_cos must be in [0, 1], got {self.face_align_cos}")
        if not 0 <= self.roll_gate_ratio < 100:
            raise ValueError(f"roll_gate_ratio must be in [0, 100), got {self.roll_gate_ratio}")
        if not 0 <= self.max_frame_age_s <= 3600:
            raise ValueError(f"max_frame_age_s must be in [0, 3600] s, got {self.max_frame_age_s}")
        return self

    @classmethod
    def from_parameters(cls, params: dict) -> "PlannerConfig":
        """From a flat parameter dict (unknown keys ignored; ``table.height_m`` -> table_z)."""
        names = {f.name for f in fields(cls)}
        kw = {k: v for k, v in params.items() if k in names}
        if "table.height_m" in params:
            kw["table_z"] = params["table.height_m"]
        return cls(**kw).validate()

    @classmethod
    def from_cell(cls, path: str | Path | None = None) -> "PlannerConfig":
        return cls.from_parameters(cell_parameters("grasp_planner", path))


# ------------------------------------------------------------------------------ stage types
class Deadline:
    """The plan's one deadline on the steady clock, counted from ``start`` (a time.monotonic()
    value: the request's arrival; default now), and the plan's cancel flag: ``cancelled()`` is
    polled between stages and by stages that wait (a stage may stop waiting and raise CANCELED).
    ``max_frame_age_s``: the oldest sensor frame the plan accepts (0 = any), asked of the
    grounding stage (PlannerConfig.max_frame_age_s)."""

    def __init__(self, timeout_s: float, start: float | None = None, cancelled=None, on_stage=None,
                 max_frame_age_s: float = 0.0):
        self.t_end = (time.monotonic() if start is None else start) + timeout_s
        self._cancelled = cancelled
        self.on_stage = on_stage              # called with a stage's name when it starts
        self.max_frame_age_s = float(max_frame_age_s)

    def left(self) -> float:
        return self.t_end - time.monotonic()

    def cancelled(self) -> bool:
        return self._cancelled is not None and bool(self._cancelled())

    def check(self, stage: str) -> None:
        if self.cancelled():
            raise GraspNodesError(Status.CANCELED, f"{stage}: canceled")
        if self.left() <= 0:
            raise GraspNodesError(Status.TIMEOUT, f"{stage}: the plan's deadline passed")


@dataclass(frozen=True)
class Grounded:
    """The grounding stage's output: base frame, metres; float32 as on the wire."""
    object_points: np.ndarray                 # (N,3)
    region_points: tuple                      # one (M_i,3) per requested region, same order
    category: str = ""
    stamp_ns: int = 0                         # the sensor stamp of the frame
    viewpoint: np.ndarray | None = None       # (3,) the camera's origin, base frame (None = unknown)


@dataclass(frozen=True)
class ArmCandidates:
    """One arm's ranked candidates, best first (the generator's order)."""
    poses: np.ndarray                         # (N,4,4) T_base_grasp
    widths: np.ndarray                        # (N,) m
    global_energy: np.ndarray                 # (N,)
    part_energy: np.ndarray                   # (N,)
    score: np.ndarray                         # (N,) discriminator probability (0 when none)
    info: dict = field(default_factory=dict, compare=False)   # how they were made (n_sampled, ...)

    def __len__(self) -> int:
        return len(self.poses)

    def take(self, idx) -> "ArmCandidates":
        """The candidates at ``idx``, in that order (how they were made, :attr:`info`, kept)."""
        idx = np.asarray(idx, dtype=np.int64)
        return ArmCandidates(*(np.asarray(a)[idx] for a in (self.poses, self.widths, self.global_energy,
                                                             self.part_energy, self.score)), info=self.info)

    def best_within_reach(self, arm: str, num_returned: int, pregrasp_offset_m: float, reach) -> "ArmCandidates":
        """The best ``num_returned`` (0 = all) of those whose grasp and pre-grasp (backed off
        ``pregrasp_offset_m``) are within ``arm``'s provable reach bound (``reach``: a
        :class:`~grasp_nodes.kinematics.reach.ReachBound` of the cell with this gripper), the
        generator's order kept; where none is, the best ``num_returned`` of all (the planner's
        bound after centring then says so). ``info['within_reach']`` counts those in reach."""
        keep = np.flatnonzero(reach.within(arm, self.poses, pregrasp_offset_m)) if len(self) else np.zeros(0, int)
        idx = keep if len(keep) else np.arange(len(self))
        out = self.take(idx[:num_returned] if num_returned else idx)
        return replace(out, info={**self.info, "within_reach": int(len(keep))})

    @staticmethod
    def concat(parts: Sequence["ArmCandidates"]) -> "ArmCandidates":
        """The candidates of ``parts`` one after the other (each part's order kept)."""
        return ArmCandidates(*(np.concatenate([np.asarray(getattr(p, f)) for p in parts])
                               for f in ("poses", "widths", "global_energy", "part_energy", "score")))

    def as_pair_candidates(self) -> Candidates:
        return Candidates(self.poses, self.widths, self.global_energy, self.part_energy)


@dataclass(frozen=True)
class PairChoice:
    left: int                                 # index into the left candidates
    right: int
    spacing_m: float = 0.0


@dataclass(frozen=True)
class PairAsk:
    """What the planner asks of a pair selection."""
    collision_margin_m: float                 # gripper-gripper clearance, m
    object_mass_kg: float = 0.0               # > 0: the pair must carry this weight (0 = no check)
    max_results: int = 1                      # valid pairs wanted, best first


class Stages(Protocol):
    """What the planner calls. Each raises :class:`GraspNodesError` with a status on failure
    and is given the plan's deadline (it must answer, or raise TIMEOUT, within it)."""
    parallel_generation: bool                 # may generate() run for both arms at once

    def parse(self, text: str, deadline: Deadline) -> ParseResult: ...

    def ground(self, parsed: ParseResult, regions: Sequence[Region], deadline: Deadline) -> Grounded: ...

    def generate(self, arm: str, grounded: Grounded, region: int, seed: int, num_samples: int,
                 num_returned: int, deadline: Deadline, reach_offset_m: float | None = None) -> ArmCandidates:
        """``reach_offset_m`` not None: the best ``num_returned`` of the survivors within the
        arm's reach bound for a pre-grasp that far back (:meth:`ArmCandidates.best_within_reach`),
        cut where the survivors are, so only those travel."""

    def select(self, left: ArmCandidates, right: ArmCandidates, grounded: Grounded, ask: PairAsk,
               deadline: Deadline) -> list[PairChoice]: ...

    def solve_ik(self, targets: Sequence[tuple[str, np.ndarray]], pregrasp_offset_m: float,
                 deadline: Deadline) -> list[TargetSolution]: ...


# ------------------------------------------------------------------------------ the result
@dataclass(frozen=True)
class PlannedGrasp:
    arm: str
    pose: np.ndarray                          # (4,4) T_base_grasp
    width: float
    global_energy: float
    part_energy: float
    score: float


@dataclass
class PlanResult:
    """status SUCCESS: ``grasps`` and ``solutions`` (same order, one per arm used) are valid.
    Otherwise ``failed_stage`` says where it ended (parse | ground | generate | select | ik)."""
    status: Status
    message: str
    failed_stage: str = ""
    parsed: ParseResult | None = None
    grounded: Grounded | None = None
    grasps: list = field(default_factory=list)          # PlannedGrasp
    solutions: list = field(default_factory=list)       # TargetSolution
    timings: list = field(default_factory=list)         # (stage, seconds)

    @property
    def ok(self) -> bool:
        return self.status == Status.SUCCESS

    @property
    def mode(self) -> str:
        return self.parsed.mode if self.parsed is not None else "single"


class _StageError(Exception):
    def __init__(self, stage: str, err: GraspNodesError):
        super().__init__(err.message)
        self.stage, self.err = stage, err


class _NoPair(Exception):
    """The first pair selection on a set of candidates found no cooperative pair."""
    def __init__(self, err: _StageError):
        super().__init__(err.err.message)
        self.err = err


# ------------------------------------------------------------------------------ the planner
class Planner:
    """The plan_grasp policy over a set of stages (see the module docstring)."""

    def __init__(self, cfg: PlannerConfig, stages: Stages, gripper: GripperModel, vocabulary: Vocabulary | None = None):
        self.cfg = cfg.validate()
        self.stages = stages
        self.gripper = gripper
        self.vocabulary = vocabulary if vocabulary is not None else load_vocabulary()

    def _reach(self):
        from ..kinematics.reach import default_reach_bound
        return default_reach_bound(self.gripper.name)

    def with_config(self, **changes) -> "Planner":
        return Planner(replace(self.cfg, **changes), self.stages, self.gripper, self.vocabulary)

    def plan(self, text: str, timeout_s: float = 10.0, *, start: float | None = None, cancelled=None,
             on_stage=None) -> PlanResult:
        """Plan within ``timeout_s`` from ``start`` (time.monotonic(); default now). ``cancelled()``
        -> True ends the plan CANCELED at the next stage boundary (or sooner, in a stage that
        polls it); ``on_stage(name)`` is called as each stage starts (feedback)."""
        if not (isinstance(timeout_s, (int, float)) and 1e-3 <= timeout_s <= 3600.0):
            return PlanResult(Status.INVALID_REQUEST, f"timeout_s must be in [0.001, 3600] s, got {timeout_s}")
        res = PlanResult(Status.INTERNAL, "")
        t0 = time.monotonic()
        dl = Deadline(float(timeout_s), start, cancelled, on_stage, self.cfg.max_frame_age_s)
        try:
            self._plan(text, dl, res)
        except _StageError as e:
            res.status, res.message, res.failed_stage = e.err.status, e.err.message, e.stage
            return res
        res.status = Status.SUCCESS
        # the plan's own wall time (the two arms generate concurrently: the sum of the stage
        # timings would count that time twice)
        res.message = (f"{res.mode}-arm plan for {res.parsed.object} ({', '.join(g.arm for g in res.grasps)}) "
                       f"in {time.monotonic() - t0:.2f} s")
        return res

    # -------------------------------------------------------------- plumbing
    def _stage(self, res: PlanResult, name: str, kind: str, dl: Deadline, fn):
        """Run one stage: deadline first, time it, any GraspNodesError ends the plan at ``kind``."""
        t = time.monotonic()
        try:
            dl.check(name)
            if dl.on_stage is not None:
                dl.on_stage(name)
            return fn()
        except GraspNodesError as e:
            raise _StageError(kind, e) from None
        finally:
            res.timings.append((name, time.monotonic() - t))

    def _generate(self, res, dl, grounded: Grounded, jobs: list[tuple[str, int]], seed_offset: int = 0,
                  cloud=None, sink: bool = False, centre: bool = True, centre_part: bool = False,
                  view_gate_deg: float = 0.0, num_samples: int | None = None) -> dict:
        """arm -> ArmCandidates (reachable-first), retrying with new seeds on NO_GRASP
        (``seed + seed_offset + attempt``); with ``centre`` centred (on the region's points with
        ``centre_part``; not those closing within ``view_gate_deg`` of the camera's line of
        sight; with ``sink`` sunk) and opened on ``cloud`` (default: the grounded object cloud;
        the planner passes the completed one, :meth:`_check_cloud`)."""
        cloud = grounded.object_points if cloud is None else cloud
        out: dict = {}
        errors: dict = {}

        def work(arm, region):
            for attempt in range(1 + self.cfg.generate_retries):
                seed = self.cfg.seed + seed_offset + attempt if self.cfg.seed else 0
                # reach_before_cut: the generator drops the survivors outside the reach bound
                # before it cuts to its best num_returned (where none is in reach it returns its
                # best, and the bound below says so after centring)
                early = self.cfg.pregrasp_offset_m if self.cfg.reach_filter and self.cfg.reach_before_cut else None
                try:
                    c = self._stage(res, f"generate_{arm}", "generate", dl, lambda: self.stages.generate(
                        arm, grounded, region, seed, num_samples or self.cfg.num_samples,
                        self.cfg.num_returned, dl, reach_offset_m=early))
                except _StageError as e:
                    if e.err.status == Status.NO_GRASP and attempt < self.cfg.generate_retries:
                        continue
                    errors[arm] = e
                    return
                if len(c) and centre:
                    P, W = centre_on_cloud(c.poses, c.widths, cloud, self.gripper, self.cfg.table_z,
                                           part_cloud=_region(grounded, region) if centre_part else None,
                                           viewpoint=grounded.viewpoint, view_gate_deg=view_gate_deg)
                    c = replace(c, poses=P, widths=W)
                if len(c) and sink:
                    P, W, _ = sink_on_cloud(c.poses, c.widths, cloud, self.gripper, self.cfg.table_z,
                                            part_cloud=_region(grounded, region))
                    c = replace(c, poses=P, widths=W)
                if len(c) and self.cfg.reach_filter:
                    keep = self._reach().within(arm, c.poses, self.cfg.pregrasp_offset_m)
                    if not keep.any():
                        if attempt < self.cfg.generate_retries:
                            continue
                        errors[arm] = _StageError("ik", GraspNodesError(Status.NO_IK, (
                            f"generate ({arm} arm): all {len(c)} candidates out of the arm's reach (the wrist "
                            "beyond the span of its shoulder and elbow)")))
                        return
                    c = c.take(np.flatnonzero(keep))
                if len(c) and self.cfg.open_wide:
                    c = replace(c, widths=commanded_openings(c.poses, c.widths, cloud,
                                                             self.gripper, self.cfg.table_z))
                out[arm] = c.take(reachable_order(c.poses)) if len(c) else c
                return
        if self.stages.parallel_generation and len(jobs) > 1:
            threads = [threading.Thread(target=work, args=j) for j in jobs]
            for t in threads:
                t.start()
            for t in threads:
                t.join()
        else:
            for j in jobs:
                work(*j)
                if errors:
                    break
        for arm, _ in jobs:                     # the first arm's error, in job order
            if arm in errors:
                raise errors[arm]
        return out

    # -------------------------------------------------------------- the policy
    def _plan(self, text: str, dl: Deadline, res: PlanResult) -> None:
        parsed = self._stage(res, "parse", "parse", dl, lambda: self.stages.parse(text, dl))
        if not parsed.ok:
            raise _StageError("parse", GraspNodesError(parsed.status, f"parse: {parsed.message}"))
        res.parsed = parsed
        regions = list(parsed.regions) or [Region(None)]
        grounded = self._stage(res, "ground", "ground", dl, lambda: self.stages.ground(parsed, regions, dl))
        if len(grounded.region_points) != len(regions):
            raise _StageError("ground", GraspNodesError(
                Status.INTERNAL, f"ground: {len(grounded.region_points)} region clouds for {len(regions)} regions"))
        res.grounded = grounded
        if parsed.mode == "dual":
            self._plan_dual(res, dl, grounded)
        else:
            self._plan_single(res, dl, parsed, grounded)

    def _single_arm_order(self, parsed: ParseResult, grounded: Grounded) -> list[str]:
        if parsed.arm in ARMS:
            return [parsed.arm]
        pts = grounded.region_points[0] if len(grounded.region_points[0]) else grounded.object_points
        return ["left", "right"] if float(np.mean(pts[:, 1])) >= 0 else ["right", "left"]

    def _plan_single(self, res: PlanResult, dl: Deadline, parsed: ParseResult, grounded: Grounded) -> None:
        last: _StageError | None = None
        cloud = self._stage(res, "complete", "ground", dl, lambda: self._check_cloud(grounded))
        for arm in self._single_arm_order(parsed, grounded):
            try:
                cands = self._generate(res, dl, grounded, [(arm, 0)], cloud=cloud, sink=self.cfg.sink,
                                       centre=self.cfg.centre, centre_part=self.cfg.centre_part)[arm]
            except _StageError as e:
                if e.err.status != Status.NO_IK:       # out of this arm's reach: the other may reach
                    raise
                last = _chain(last, e)
                continue
            if not len(cands):
                last = _chain(last, _StageError("generate", GraspNodesError(
                    Status.NO_GRASP, f"no candidates for the {arm} arm")))
                continue
            if self.cfg.screen_single and len(grounded.object_points) >= 10:
                mass = self._mass_prior(parsed.object) if self.cfg.weight_check else 0.0
                com = self._com_prior(parsed, grounded) if mass > 0 else None
                part = grounded.region_points[0] if self.cfg.complete_body and len(grounded.region_points[0]) else None
                if self.cfg.weight_end and mass > 0 and len(grounded.region_points[0]) and (
                        not self.cfg.weight_end_gate_ratio > 0
                        or self._short_of_weight(cands, cloud, com, mass, self.cfg.weight_end_gate_ratio)):
                    cands = self._with_weight_end(res, dl, arm, cands, grounded, cloud,
                                                  estimate_com(cloud) if com is None else com)
                if self.cfg.slide_to_weight and mass > 0 and part is not None:
                    w_com = estimate_com(cloud) if com is None else com
                    cands = self._stage(res, "screen", "generate", dl, lambda: self._with_variants(
                        arm, cands, *weight_slide_variants(cands.poses, cloud, part, self.gripper, w_com,
                                                           self.cfg.table_z), cloud))
                if mass > 0 and (self.cfg.roll_variants or self._short_of_weight(cands, cloud, com, mass)):
                    cands = self._stage(res, "screen", "generate", dl,
                                        lambda: self._with_rolls(arm, cands, grounded, cloud))
                if self.cfg.slide_off_part and part is not None and not on_part_free(
                        cands.poses, cands.widths, cloud, part, self.gripper, self.cfg.table_z).any():
                    cands = self._stage(res, "screen", "generate", dl,
                                        lambda: self._with_slides(arm, cands, part, cloud))
                cands = cands.take(self._stage(res, "screen", "generate", dl, lambda: screen_order(
                    cands.poses, cands.widths, cloud, self.gripper, self.cfg.table_z,
                    mass_kg=mass, weight_model=self.cfg.weight_model, com=com, fc_first=self.cfg.fc_first,
                    part_cloud=part, face_align_cos=self.cfg.face_align_cos)))
            for i in range(min(len(cands), self.cfg.max_ik_attempts)):
                sol = self._stage(res, "ik", "ik", dl, lambda: self.stages.solve_ik(
                    [(arm, cands.poses[i])], self.cfg.pregrasp_offset_m, dl))[0]
                if sol.success:
                    res.grasps = [_planned(arm, cands, i)]
                    res.solutions = [sol]
                    return
                arm_last = _StageError("ik", GraspNodesError(Status.NO_IK, f"ik: {arm} arm: {_why(sol)}"))
            last = _chain(last, arm_last)
        raise last or _StageError("generate", GraspNodesError(Status.NO_GRASP, "no candidates"))

    def _check_cloud(self, grounded: Grounded) -> np.ndarray:
        """The cloud the planner's checks run on (collision, openings, part contacts; dual: the
        pair selection): with ``complete_body``, the grounded object cloud with its revolved
        body's unseen side added, every requested region left where it was seen
        (grasping.completion); else as grounded. Generation always sees the cloud as grounded."""
        if not self.cfg.complete_body or len(grounded.object_points) < 10:
            return grounded.object_points
        regions = [r for r in grounded.region_points if len(r)]
        part = np.concatenate(regions) if regions else None
        cloud = revolve_complete(grounded.object_points, part, ring_slices=self.cfg.complete_rings)[0]
        if self.cfg.complete_loops and regions:
            cloud = np.concatenate([cloud] + [complete_loop(r, grounded.object_points, self.cfg.table_z,
                                                            grounded.viewpoint)[0] for r in regions])
        return cloud.astype(np.float32)

    def _short_of_weight(self, cands: ArmCandidates, cloud, com, mass_kg: float, gate: float | None = None) -> bool:
        """Whether every candidate's predicted load ratio (the weight ``mass_kg`` at ``com``,
        default the cloud's footprint estimate; :func:`grasp_nodes.planning.single.predicted_load_ratio`,
        the screen's order) is at least ``gate`` (default ``roll_gate_ratio``; False when it is 0)."""
        gate = self.cfg.roll_gate_ratio if gate is None else gate
        if not gate > 0 or not len(cands):
            return False
        r = predicted_load_ratio(cands.poses, cloud, self.gripper, mass_kg, com)
        return bool(np.min(r) >= gate)

    def _with_rolls(self, arm: str, cands: ArmCandidates, grounded: Grounded, cloud=None) -> ArmCandidates:
        """``cands`` followed by their roll variants that pass the cloud checks
        (:func:`grasp_nodes.grasping.refine.checked_roll_variants`), as :meth:`_with_variants`."""
        part = grounded.region_points[0]
        if len(part) < 8:
            return cands
        cloud = grounded.object_points if cloud is None else cloud
        V, W, src = checked_roll_variants(cands.poses, cloud, part, self.gripper, self.cfg.table_z)
        return self._with_variants(arm, cands, V, W, src, cloud)

    def _with_slides(self, arm: str, cands: ArmCandidates, part, cloud) -> ArmCandidates:
        """``cands`` followed by the slid copies of those off the part
        (:func:`grasp_nodes.grasping.refine.slide_variants`), as :meth:`_with_variants`."""
        V, W, src = slide_variants(cands.poses, cloud, part, self.gripper, self.cfg.table_z)
        return self._with_variants(arm, cands, V, W, src, cloud)

    def _with_weight_end(self, res, dl, arm: str, cands: ArmCandidates, grounded: Grounded, cloud, com) -> ArmCandidates:
        """``cands`` followed by the candidates generated (as the first ones, another seed) on the
        end of the requested straight part nearest the weight ``com``; ``cands`` alone where the
        part is not straight or that generation returns nothing."""
        sub = weight_end_region(grounded.region_points[0], com, curved=self.cfg.weight_end_curved,
                                skip=self.cfg.weight_end_skip)
        if sub is None:
            return cands
        g2 = replace(grounded, region_points=(sub.astype(np.float32),) + tuple(grounded.region_points[1:]))
        try:
            extra = self._generate(res, dl, g2, [(arm, 0)], seed_offset=1000, cloud=cloud, sink=self.cfg.sink,
                                   centre=self.cfg.centre, centre_part=self.cfg.centre_part,
                                   num_samples=self.cfg.weight_end_samples or None)[arm]
        except _StageError as e:
            if e.err.status in (Status.NO_GRASP, Status.NO_IK):
                return cands
            raise
        return ArmCandidates.concat([cands, extra]) if len(extra) else cands

    def _with_variants(self, arm: str, cands: ArmCandidates, V, W, src, cloud) -> ArmCandidates:
        """``cands`` followed by the variants ``V`` (tight openings ``W``) of the candidates
        ``src`` that pass, as the generated ones did, the reach bound, with the commanded
        opening; a variant keeps its source's energies and score."""
        if len(V) and self.cfg.reach_filter:
            keep = self._reach().within(arm, V, self.cfg.pregrasp_offset_m)
            V, W, src = V[keep], W[keep], src[keep]
        if not len(V):
            return cands
        if self.cfg.open_wide:
            W = commanded_openings(V, W, cloud, self.gripper, self.cfg.table_z)
        return ArmCandidates.concat([cands, replace(cands.take(src), poses=V, widths=W)])

    def _com_prior(self, parsed: ParseResult, grounded: Grounded):
        """The weight's point for the single-arm order: from the requested part's fitted share of
        the category's COM (planning.com_prior) when there is one (``part_com``), else None (the
        screen's footprint estimate)."""
        if not self.cfg.part_com or not parsed.parts or not len(grounded.region_points[0]):
            return None
        share = load_com_priors().get(parsed.object, {}).get(parsed.parts[0])
        return None if share is None else part_com(grounded.object_points, grounded.region_points[0], share)

    def _mass_prior(self, category: str) -> float:
        """The weight the pair must carry: the upper end of the category's real mass range
        (config/vocabulary.yaml ``mass_kg``, sourced in docs/judge.md); 0 = unknown, no check."""
        cat = self.vocabulary.categories.get(category) if self.vocabulary is not None else None
        return float(cat.mass_kg[1]) if cat is not None and cat.mass_kg else 0.0

    def _plan_dual(self, res: PlanResult, dl: Deadline, grounded: Grounded) -> None:
        if len(grounded.region_points) != 2:
            raise _StageError("ground", GraspNodesError(
                Status.INTERNAL, f"dual-arm plan needs two regions, got {len(grounded.region_points)}"))
        ys = [float(np.mean(r[:, 1])) if len(r) else 0.0 for r in grounded.region_points]
        li, ri = (0, 1) if ys[0] >= ys[1] else (1, 0)
        rounds = 1 + self.cfg.generate_retries if self.cfg.pair_retries else 1
        cloud = self._stage(res, "complete", "ground", dl, lambda: self._check_cloud(grounded))
        checked = grounded if cloud is grounded.object_points else replace(grounded, object_points=cloud)
        for k in range(rounds):
            # no cooperative pair among these candidates (before any IK): generate both arms
            # again with new seeds, as a generation that ends NO_GRASP is retried
            cands = self._generate(res, dl, grounded, [("left", li), ("right", ri)], seed_offset=k * rounds,
                                   cloud=cloud, centre=self.cfg.centre_dual,
                                   view_gate_deg=self.cfg.centre_dual_view_gate_deg)
            try:
                return self._pair_and_solve(res, dl, checked, cands["left"], cands["right"])
            except _NoPair as e:
                if k + 1 == rounds:
                    raise e.err from None

    def _pair_and_solve(self, res: PlanResult, dl: Deadline, grounded: Grounded, left, right) -> None:
        mass = self._mass_prior(res.parsed.object) if self.cfg.weight_check else 0.0
        ask = PairAsk(self.cfg.collision_margin_m, mass, self.cfg.max_ik_attempts)
        L, R = np.arange(len(left)), np.arange(len(right))        # still selectable, indices into left/right
        queue: list = []          # valid pairs of the last selection not yet tried, best first
        last = None
        for _ in range(self.cfg.max_ik_attempts):
            if not queue:
                if not len(L) or not len(R):
                    break
                try:
                    found = self._stage(res, "select", "select", dl, lambda: self.stages.select(
                        left.take(L), right.take(R), grounded, ask, dl))
                except _StageError as e:
                    if last is None and e.err.status == Status.NO_GRASP:
                        raise _NoPair(e) from None
                    if last is None or e.err.status == Status.TIMEOUT:
                        raise
                    # the pairs that passed selection could not be reached: that is the cause
                    raise _StageError("ik", GraspNodesError(Status.NO_IK, f"{last.err.message}; then {e.err.message}"))
                queue = [(int(L[c.left]), int(R[c.right])) for c in found]
            i, j = queue.pop(0)
            sols = self._stage(res, "ik", "ik", dl, lambda: self.stages.solve_ik(
                [("left", left.poses[i]), ("right", right.poses[j])], self.cfg.pregrasp_offset_m, dl))
            if all(s.success for s in sols):
                res.grasps = [_planned("left", left, i), _planned("right", right, j)]
                res.solutions = list(sols)
                return
            last = _StageError("ik", GraspNodesError(Status.NO_IK, "ik: " + "; ".join(
                f"{s.arm} arm: {_why(s)}" for s in sols if not s.success)))
            # drop the grasp of each arm whose own target failed (from the selectable candidates
            # and from the valid pairs still queued), then try the next valid pair
            if not sols[0].success:
                L = L[L != i]
                queue = [q for q in queue if q[0] != i]
            if not sols[1].success:
                R = R[R != j]
                queue = [q for q in queue if q[1] != j]
        raise last or _StageError("ik", GraspNodesError(Status.NO_IK, "no reachable pair"))


def _region(grounded: "Grounded", k: int):
    """Region ``k``'s points, or None where the grounding has no such region."""
    return grounded.region_points[k] if 0 <= k < len(grounded.region_points) else None


def _chain(first: "_StageError | None", then: "_StageError") -> "_StageError":
    """One arm's failure after another's: the message keeps both (the status is the later's)."""
    if first is None:
        return then
    return _StageError(then.stage, GraspNodesError(then.err.status, f"{first.err.message}; then {then.err.message}"))


def _planned(arm: str, c: ArmCandidates, i: int) -> PlannedGrasp:
    return PlannedGrasp(arm, np.asarray(c.poses[i], float), float(c.widths[i]), float(c.global_energy[i]),
                        float(c.part_energy[i]), float(c.score[i]))


def _why(s: TargetSolution) -> str:
    detail = f" ({s.collision[0]} touches {s.collision[1]})" if len(s.collision) == 2 else ""
    return f"no IK for the {s.at or 'grasp'}: {s.failure}{detail}, residual {s.position_error_m:.3f} m"
