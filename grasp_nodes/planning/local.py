"""In-process stages for the :class:`~grasp_nodes.planning.pipeline.Planner`: the same core
calls the nodes make, without ROS.

Each stage does what its node's service callback does (same core function, same settings from
config/cell.yaml, clouds rounded to float32 as on the wire), so a benchmark that plans through
these stages measures the shipped planner (``test/graph/test_planner_equivalence.py`` checks
that the decisions match the running graph's).
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Sequence

import numpy as np

from ..cellconfig import CameraConfig, cell_parameters, load_cell_config
from ..diffusion.sampler import CloudError, SamplerConfig, generate, ranked
from ..grounding.regions import RegionRequest
from ..kinematics.ik import IKConfig, TargetSolution, solve_targets
from ..parsing.result import ParseResult, Region
from ..status import GraspNodesError, Status
from .pairs import PairConfig, select_pair
from .pipeline import ArmCandidates, Deadline, Grounded, PairAsk, PairChoice


def generate_candidates(model, object_points: np.ndarray, region_points: np.ndarray | None, num_samples: int,
                        num_returned: int, seed: int, cfg: SamplerConfig, device: str = "cpu",
                        mode: str | None = None, within_reach: tuple[str, float] | None = None) -> ArmCandidates:
    """The generator node's work: sample, filter, rank (best first, at most ``num_returned``;
    0 = all). ``within_reach`` (arm, pre-grasp offset m): the cut keeps the best of those
    within that arm's reach bound (:meth:`ArmCandidates.best_within_reach`, the model's
    gripper). Seed 0 draws a fresh one. Raises GraspNodesError: the cloud's status
    (NO_DATA, NO_PART, INVALID_REQUEST) or NO_GRASP when nothing survives the filters."""
    seed = int(seed) if seed else int(np.random.SeedSequence().entropy % (2**31))
    part = region_points if region_points is not None and len(region_points) else None
    try:
        c = generate(model, object_points, part, num_samples=int(num_samples), seed=seed, device=device,
                     cfg=cfg, mode=mode)
    except CloudError as e:
        raise GraspNodesError(Status[e.status_name], str(e)) from None
    if len(c) == 0:
        raise GraspNodesError(Status.NO_GRASP, f"no grasp survived the energy, part and collision filters "
                                               f"({c.n_sampled} sampled; removed by {c.why_none()})")
    o = ranked(c, None if within_reach is not None else int(num_returned) or None)
    score = np.nan_to_num(np.asarray(c.disc_score, float), nan=0.0)
    out = ArmCandidates(c.poses[o], c.widths[o], c.global_energy[o], c.part_energy[o], score[o],
                        {"n_sampled": c.n_sampled, "sample_s": c.sample_s, "relaxed": c.relaxed,
                         "energy_relaxed": c.energy_relaxed, "mode": mode})
    return out if within_reach is None else cut_within_reach(out, model.cfg.gripper, int(num_returned), *within_reach)


def cut_within_reach(c: ArmCandidates, gripper: str, num_returned: int, arm: str,
                     pregrasp_offset_m: float) -> ArmCandidates:
    """``c``'s best ``num_returned`` within ``arm``'s reach bound for the cell with ``gripper``
    (:meth:`ArmCandidates.best_within_reach`): what the generator node returns when asked to
    cut within reach."""
    from ..kinematics.reach import default_reach_bound
    return c.best_within_reach(arm, num_returned, float(pregrasp_offset_m), default_reach_bound(gripper))


def pair_config_for(base: PairConfig, collision_margin_m: float, max_global_energy: float = 0.0,
                    max_part_energy: float = 0.0, object_mass_kg: float = 0.0, max_results: int = 1) -> PairConfig:
    """The pair selector node's per-request configuration (0 thresholds = the node's default;
    object_mass_kg 0 = no weight check)."""
    cfg = replace(base, max_global_energy=max_global_energy or base.max_global_energy,
                  max_part_energy=max_part_energy or base.max_part_energy,
                  collision_margin_m=float(collision_margin_m), object_mass_kg=float(object_mass_kg),
                  max_results=int(max_results))
    try:
        return cfg.validate()
    except ValueError as e:
        raise GraspNodesError(Status.INVALID_REQUEST, str(e)) from None


@dataclass
class Frame:
    """One RGB-D frame as the grounding node holds it."""
    color: np.ndarray                 # (H,W,3) uint8
    depth: np.ndarray                 # (H,W) float metres
    camera: CameraConfig
    T_base_camera: np.ndarray         # (4,4)
    stamp_ns: int = 0


class LocalStages:
    """The stages in this process. Set :attr:`frame` before planning (the grounding's input)."""
    parallel_generation = False       # one torch process: the arms generate one after the other

    def __init__(self, parser, grounder, model, gripper, cell, ik_cfg: IKConfig, pair_cfg: PairConfig,
                 sampler_cfg: SamplerConfig, device: str = "cpu"):
        self.parser, self.grounder, self.model, self.gripper = parser, grounder, model, gripper
        self.cell = cell
        self.data, self.gdata = cell.data()
        self.ik_cfg, self.pair_cfg, self.sampler_cfg, self.device = ik_cfg, pair_cfg, sampler_cfg, device
        self.frame: Frame | None = None

    @classmethod
    def from_cell(cls, parser=None, grounder=None, model=None, cell=None) -> "LocalStages":
        """Stages configured as config/cell.yaml configures the nodes (weights as the nodes load them)."""
        from ..diffusion.model import load_generator
        from ..grounding import Grounder
        from ..gripper import load_gripper
        from ..kinematics.cell import load_cell_model
        from ..parsing import make_parser
        from ..paths import project_root
        gen_p = cell_parameters("grasp_generator")
        if model is None:
            path = gen_p.get("checkpoint", "weights/diffusion/generator.pt")
            model = load_generator(path if str(path).startswith("/") else project_root() / path)
        if grounder is None:
            grounder = Grounder(table_height_hint=load_cell_config().table.height_m)
        ik_p = cell_parameters("arm_ik")
        ik = IKConfig(**{k.split(".", 1)[1]: v for k, v in ik_p.items() if k.startswith("ik.")}).validate()
        sel_p = cell_parameters("pair_selector")
        pair = PairConfig(**{k: sel_p[k] for k in ("max_global_energy", "max_part_energy", "friction", "max_pairs",
                                                       "min_load_factor", "fallback_load_factor")
                             if k in sel_p}).validate()
        sampler = SamplerConfig(cloud_collision_filter=bool(gen_p.get("collision_filter", True)))
        return cls(parser or make_parser("embedded"), grounder, model, load_gripper(model.cfg.gripper),
                   cell or load_cell_model(model.cfg.gripper), ik, pair, sampler)

    # ------------------------------------------------------------------ the stages
    def parse(self, text: str, deadline: Deadline) -> ParseResult:
        return self.parser.parse(text)

    def ground(self, parsed: ParseResult, regions: Sequence[Region], deadline: Deadline) -> Grounded:
        f = self.frame
        if f is None:
            raise GraspNodesError(Status.NO_DATA, "no frame to ground on")
        att = parsed.attributes
        g = self.grounder.ground(f.color, f.depth, f.camera, f.T_base_camera, parsed.object,
                                 att.get("colour") or "", att.get("position") or "",
                                 [RegionRequest(r.part or "", r.split or "") for r in regions])
        if not g.ok:
            raise GraspNodesError(g.status, g.message)
        return Grounded(np.asarray(g.object_points, np.float32),
                        tuple(np.asarray(p, np.float32) for p in g.region_points), g.category, f.stamp_ns,
                        viewpoint=np.asarray(f.T_base_camera, float)[:3, 3].copy())

    def generate(self, arm: str, grounded: Grounded, region: int, seed: int, num_samples: int,
                 num_returned: int, deadline: Deadline, reach_offset_m: float | None = None,
                 mode: str | None = None) -> ArmCandidates:
        """``mode``: the sampler's (None = part-guided on a region; the benches' baseline passes
        'unconstrained')."""
        return generate_candidates(self.model, grounded.object_points, grounded.region_points[region],
                                   num_samples, num_returned, seed, self.sampler_cfg, self.device, mode=mode,
                                   within_reach=None if reach_offset_m is None else (arm, reach_offset_m))

    def select(self, left: ArmCandidates, right: ArmCandidates, grounded: Grounded, ask: PairAsk,
               deadline: Deadline) -> list[PairChoice]:
        r = select_pair(left.as_pair_candidates(), right.as_pair_candidates(), grounded.object_points,
                        self.gripper, pair_config_for(self.pair_cfg, ask.collision_margin_m,
                                                      object_mass_kg=ask.object_mass_kg, max_results=ask.max_results))
        return [PairChoice(a, b) for a, b in r.ranked]

    def solve_ik(self, targets: Sequence[tuple[str, np.ndarray]], pregrasp_offset_m: float,
                 deadline: Deadline) -> list[TargetSolution]:
        cfg = replace(self.ik_cfg, pregrasp_offset_m=float(pregrasp_offset_m))
        return solve_targets(self.cell, self.data, self.gdata, self.cell.q_neutral, targets, cfg)
