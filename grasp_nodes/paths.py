"""Locations of the project's data files (config, bags, weights), relative to the package."""
from __future__ import annotations

import os
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent


def project_root() -> Path:
    """The source tree root (editable install) or GRASP_NODES_ROOT when set."""
    env = os.environ.get("GRASP_NODES_ROOT")
    return Path(env).resolve() if env else PACKAGE_DIR.parent


def config_dir() -> Path:
    return project_root() / "config"


def bags_dir() -> Path:
    return project_root() / "bags"


def results_dir() -> Path:
    return project_root() / "benchmarks" / "results"
