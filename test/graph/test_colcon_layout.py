"""The install layout `ros2 run` resolves: executables, ament index, and a node that comes up."""
from __future__ import annotations

import ast
import subprocess
import sys

from rosharness import ROOT, Proc, processes, ros_env




def declared_nodes() -> list[str]:
    tree = ast.parse((ROOT / "setup.py").read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", "") == "NODES":
            return [e.value for e in node.value.elts]
    raise AssertionError("setup.py declares no NODES list")


def test_every_declared_node_is_installed(install_layout):
    nodes = declared_nodes()
    assert {"instruction_parser", "bag_player", "scene_recorder"} <= set(nodes)
    for n in nodes:
        exe = install_layout.exe(n)
        assert exe.is_file(), f"missing {exe}"
        assert exe.stat().st_mode & 0o111, f"{exe} is not executable"
    index = install_layout.prefix / "grasp_nodes" / "share" / "ament_index" / "resource_index" / "packages"
    assert (index / "grasp_nodes").is_file()
    msgs_index = install_layout.prefix / "grasp_msgs" / "share" / "ament_index" / "resource_index"
    assert (msgs_index / "packages" / "grasp_msgs").is_file()
    assert (msgs_index / "rosidl_interfaces" / "grasp_msgs").read_text().count("srv/PlanGrasp.srv") == 1
    share = install_layout.prefix / "grasp_nodes" / "share" / "grasp_nodes"
    assert (share / "package.xml").is_file() and (share / "config" / "cell.yaml").is_file()


def test_installed_tree_is_what_runs(install_layout, domain_id, tmp_path):
    env = ros_env(domain_id, install_layout.env())
    code = "import grasp_nodes, grasp_msgs, grasp_nodes.paths as p; print(grasp_nodes.__file__); print(p.config_dir())"
    out = subprocess.run([sys.executable, "-c", code], env=env, cwd=tmp_path, capture_output=True, text=True,
                         check=True).stdout
    mod, cfg = out.split()
    assert mod.startswith(str(install_layout.prefix)), mod
    assert cfg.startswith(str(install_layout.prefix)) and cfg.endswith("share/grasp_nodes/config"), cfg


def test_installed_executable_comes_up_and_exits_cleanly(install_layout, domain_id, tmp_path):
    env = ros_env(domain_id, install_layout.env())
    with processes() as procs:
        p = Proc([str(install_layout.exe("scene_recorder")), "--ros-args", "-p", "topics:=['/chatter']",
                  "-p", f"output_path:={tmp_path / 'rec'}"], env, tmp_path / "rec.log")
        procs.append(p)
        p.wait_output("recording /chatter", timeout=30)
        assert p.stop() == 0, p.output()
    assert (tmp_path / "rec" / "metadata.yaml").is_file()
