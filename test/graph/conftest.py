"""Graph tier: build the package and grasp_msgs with colcon into a temporary install tree once per
session and start the executables from there (the layout `ros2 run grasp_nodes <exe>` resolves)."""
from __future__ import annotations

import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
VENV = Path(sys.prefix)


@dataclass(frozen=True)
class InstallLayout:
    prefix: Path

    def exe(self, name: str) -> Path:
        return self.prefix / "grasp_nodes" / "lib" / "grasp_nodes" / name

    def env(self) -> dict:
        """What `source install/setup.bash` would add, for the two packages."""
        py = f"python{sys.version_info.major}.{sys.version_info.minor}"
        pkgs = [self.prefix / "grasp_nodes", self.prefix / "grasp_msgs"]
        env = {
            "AMENT_PREFIX_PATH": os.pathsep.join([str(p) for p in pkgs] + [str(VENV)]),
            "PYTHONPATH": os.pathsep.join(str(p / "lib" / py / "site-packages") for p in pkgs),
            "LD_LIBRARY_PATH": os.pathsep.join([str(self.prefix / "grasp_msgs" / "lib"),
                                                os.environ.get("LD_LIBRARY_PATH", "")]),
        }
        return env


@pytest.fixture(scope="session")
def install_layout(tmp_path_factory) -> InstallLayout:
    # GRASP_NODES_TEST_INSTALL=<dir> reuses (or creates) a build there: a local speed-up only.
    keep = os.environ.get("GRASP_NODES_TEST_INSTALL")
    base = Path(keep) if keep else tmp_path_factory.mktemp("colcon")
    base.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, AMENT_PREFIX_PATH=str(VENV), CMAKE_PREFIX_PATH=str(VENV),
               PATH=f"{VENV / 'bin'}{os.pathsep}{os.environ['PATH']}")
    cmd = [str(VENV / "bin" / "colcon"), "--log-base", str(base / "log"), "build",
           "--base-paths", str(ROOT), str(ROOT / "msg_defs"),
           "--build-base", str(base / "build"), "--install-base", str(base / "install"),
           "--cmake-args", "-DBUILD_TESTING=OFF", f"-DPython3_EXECUTABLE={VENV / 'bin' / 'python'}"]
    r = subprocess.run(cmd, cwd=base, env=env, capture_output=True, text=True, timeout=900)
    if r.returncode != 0:
        raise RuntimeError(f"colcon build failed ({r.returncode}):\n{r.stdout[-4000:]}\n{r.stderr[-4000:]}")
    return InstallLayout(base / "install")
