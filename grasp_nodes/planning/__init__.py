"""Dual-arm pair selection and (later) the plan_grasp pipeline, free of ROS."""
from .pairs import Candidates, PairConfig, PairResult, cloud_contacts, select_pair

__all__ = ["Candidates", "PairConfig", "PairResult", "cloud_contacts", "select_pair"]
