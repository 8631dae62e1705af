"""Shared fixtures and helpers for all four test tiers (unit, node, graph, bag replay)."""
from __future__ import annotations

import itertools
import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "test"))

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("TRANSFORMERS_OFFLINE", "1")
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ["FASTRTPS_DEFAULT_PROFILES_FILE"] = str(ROOT / "config" / "dds" / "fastdds_localhost.xml")

from rosharness import ros_domain_ids  # noqa: E402


def pytest_sessionstart(session):
    """Remove the shared-memory segments and ports Fast DDS left behind for processes that are
    gone (a node killed at teardown, the generator's exit without destroy_node:
    docs/reliability.md) before any graph starts: Fast DDS's own `fastdds shm clean`, which
    leaves every segment a live process holds."""
    import subprocess
    tool = Path(sys.executable).with_name("fastdds")
    if tool.exists() and Path("/dev/shm").is_dir():
        try:
            subprocess.run([str(tool), "shm", "clean"], capture_output=True, timeout=120)
        except (OSError, subprocess.SubprocessError):
            pass


@pytest.fixture
def domain_id() -> int:
    """A ROS_DOMAIN_ID unique to this test (and to this pytest process)."""
    return next(ros_domain_ids)


@pytest.fixture(scope="module")
def domain_id_module() -> int:
    """A ROS_DOMAIN_ID for one test module's shared graph (unique in this pytest process)."""
    return next(ros_domain_ids)


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT
