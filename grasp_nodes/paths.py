"""Locations of the project's data files (config, bags, weights), relative to the package."""
from __future__ import annotations

import os
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent


def project_root() -> Path:
    """Where config/, bags/ and weights/ live: GRASP_NODES_ROOT when set, the source tree for an
    editable install, else the package's share directory of a colcon/ament install layout
    (<prefix>/lib/python3.X/site-packages/grasp_nodes -> <prefix>/share/grasp_nodes)."""
    env = os.environ.get("GRASP_NODES_ROOT")
    if env:
        return Path(env).resolve()
    if (PACKAGE_DIR.parent / "config").is_dir():
        return PACKAGE_DIR.parent
    share = PACKAGE_DIR.parents[3] / "share" / "grasp_nodes"
    if share.is_dir():
        return share
    return PACKAGE_DIR.parent


def config_dir() -> Path:
    return project_root() / "config"


def bags_dir() -> Path:
    return project_root() / "bags"


def results_dir() -> Path:
    return project_root() / "benchmarks" / "results"
