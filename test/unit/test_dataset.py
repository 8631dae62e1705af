"""Dataset generator: labels, files, datasheet, CLI, process pool; integration with the library."""
from __future__ import annotations

import json

import numpy as np
import pytest

from grasp_nodes.dataset.generate import GenerateConfig, generate, generate_instance, main
from grasp_nodes.gripper import load_gripper
from grasp_nodes.grasping.antipodal import sample_antipodal
from grasp_nodes.grasping.collision import check_collision_batch, object_bvh
from grasp_nodes.grasping.contacts import close_fingers_batch
from grasp_nodes.grasping.mesh import mesh_from_object
from grasp_nodes.objects import CATEGORIES, make_object
from grasp_nodes.physics.mujoco_trial import REASONS, build_trial_model


def test_instance_file_and_labels(tmp_path):
    cfg = GenerateConfig(grasps=24)
    s = generate_instance("bottle", 0, cfg, tmp_path)
    z = np.load(tmp_path / s["file"])
    N = s["n"]
    assert N == 24 and z["poses"].shape == (N, 4, 4) and z["poses"].dtype == np.float32
    assert z["widths"].shape == (N,) and z["part"].shape == (N, 2)
    for k in ("cfr", "table_free", "fc", "both_contact", "sim_success"):
        assert z[k].dtype == bool and z[k].shape == (N,)
    # simulated exactly the collision-free ones; success implies simulated and force closure
    simd = z["sim_reason"] != REASONS.index("not_simulated")
    assert np.array_equal(simd, z["cfr"] & z["table_free"])
    assert not np.any(z["sim_success"] & ~simd)
    assert np.all(z["epsilon"][z["fc"]] > 0) and np.all(z["epsilon"][~z["fc"]] == 0)
    # half sampled on the default part (the cap)
    cap = list(z["part_names"]).index("cap")
    assert (z["sampled_part"] == cap).sum() == 12
    # deterministic
    s2 = generate_instance("bottle", 0, cfg, tmp_path / "again")
    z2 = np.load(tmp_path / "again" / s2["file"])
    assert np.array_equal(z["poses"], z2["poses"]) and np.array_equal(z["sim_success"], z2["sim_success"])


def test_generate_pool_datasheet_and_cli(tmp_path):
    out = tmp_path / "ds"
    rc = main(["--out", str(out), "--categories", "knife", "bottle", "--instances", "1",
               "--grasps", "10", "--workers", "2", "--no-progress"])
    assert rc == 0
    index = json.loads((out / "index.json").read_text())
    assert [i["category"] for i in index["instances"]] == ["bottle", "knife"]
    sheet = json.loads((out / "datasheet.json").read_text())
    assert sheet["totals"]["grasps"] == 20 and set(sheet["categories"]) == {"bottle", "knife"}
    assert "handle" in sheet["categories"]["knife"]["parts"]
    md = (out / "datasheet.md").read_text()
    assert "| knife |" in md and "Part hits" in md
    assert main(["--out", str(out), "--categories", "unicorn"]) == 2


def test_ray_local_instance_matches_the_process_pool(tmp_path):
    """The Ray path (a local Ray instance) writes the same labelled files as the local pool."""
    import ray
    tasks = [("knife", 0), ("bottle", 1)]
    cfg = GenerateConfig(grasps=6)
    pool = generate(tasks, cfg, tmp_path / "pool", workers=1, progress=False)
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        sheet = generate(tasks, cfg, tmp_path / "ray", ray_address="local", progress=False)
    finally:
        ray.shutdown()
    assert sheet["totals"] == pool["totals"] and sheet["workers"] is None
    for c, s in tasks:
        a = np.load(tmp_path / "pool" / "instances" / f"{c}_{s}.npz")
        b = np.load(tmp_path / "ray" / "instances" / f"{c}_{s}.npz")
        for k in ("poses", "cfr", "fc", "part", "sim_success"):
            assert np.array_equal(a[k], b[k]), (c, k)


def test_resume_keeps_finished_instances_and_redoes_changed_config(tmp_path):
    cfg = GenerateConfig(grasps=5, simulate=False)
    generate([("knife", 0)], cfg, tmp_path, progress=False)
    f = tmp_path / "instances" / "knife_0.npz"
    mtime = f.stat().st_mtime_ns
    sheet = generate([("knife", 0), ("bottle", 0)], cfg, tmp_path, progress=False)
    assert f.stat().st_mtime_ns == mtime                      # kept, not regenerated
    assert sheet["totals"]["grasps"] == 10
    index = json.loads((tmp_path / "index.json").read_text())
    assert sorted(i["category"] for i in index["instances"]) == ["bottle", "knife"]
    # a different config regenerates; a truncated file is regenerated too
    generate([("knife", 0)], GenerateConfig(grasps=7, simulate=False), tmp_path, progress=False)
    assert len(np.load(f)["poses"]) == 7
    f.write_bytes(f.read_bytes()[:100])
    generate([("knife", 0)], GenerateConfig(grasps=7, simulate=False), tmp_path, progress=False)
    assert len(np.load(f)["poses"]) == 7
    assert not list((tmp_path / "instances").glob(".*tmp*"))


@pytest.mark.parametrize("category", CATEGORIES)
def test_library_objects_pass_the_pipeline(category):
    """Every library category validates, samples, checks and compiles in MuJoCo."""
    g = load_gripper("baxter_electric")
    obj = make_object(category, 0)
    mesh = mesh_from_object(obj)
    A = sample_antipodal(mesh, g, 8, seed=0, table_z=0.0, max_samples=4000)
    assert A.poses.shape[1:] == (4, 4)
    if len(A):
        c, d = check_collision_batch(g, A.poses, g.max_width, object_bvh(mesh), table_z=0.0)
        assert c.shape == (len(A),) and np.all(np.isfinite(d))
        assert len(close_fingers_batch(mesh, g, A.poses)) == len(A)
    tm = build_trial_model(obj, g)
    assert tm.model.nbody >= 5


def test_bottle_cap_grasp_lifts_library_object():
    g = load_gripper("baxter_electric")
    obj = make_object("bottle", 0)
    mesh = mesh_from_object(obj)
    cap = obj.part_label("cap")
    A = sample_antipodal(mesh, g, 64, seed=0, part=cap, table_z=0.0)
    c, _ = check_collision_batch(g, A.poses, g.max_width, object_bvh(mesh), table_z=0.0)
    i = int(np.flatnonzero(~c)[0])
    tm = build_trial_model(obj, g)
    r = tm.run(A.poses[i], seed=0)
    assert r.success and r.lift_m > 0.09
