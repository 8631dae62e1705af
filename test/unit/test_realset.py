"""The real-mesh validation set: labelling rules on synthetic meshes, the manifest schema,
repair and the ObjectInstance it builds. No download needed."""
from __future__ import annotations

import copy

import numpy as np
import pytest
import trimesh
import yaml

from grasp_nodes.grasping.mesh import mesh_from_object
from grasp_nodes.objects import ObjectInstance
from grasp_nodes.paths import config_dir
from grasp_nodes.realset import label_mesh, load_manifest, parse_manifest
from grasp_nodes.realset.geometry import RepairReport, cap_boundary_loops, repair_component
from grasp_nodes.realset.labels import RULE_CATEGORIES
from grasp_nodes.realset.loader import instance_from_mesh
from grasp_nodes.vocabulary import load_vocabulary


def _up(m, z0=0.0):
    m = m.copy()
    m.apply_translation([0, 0, z0 - m.bounds[0, 2]])
    return m


def _dense(m, edge=0.004):
    """Subdivided to edges <= ``edge`` (real scans are dense; the rules use face centroids)."""
    V, F = trimesh.remesh.subdivide_to_size(m.vertices, m.faces, max_edge=edge)
    return trimesh.Trimesh(V, F, process=False)


def _concat(*ms):
    """Disjoint closed meshes side by side (densified), with the face range of each."""
    ms = [_dense(m) for m in ms]
    out = trimesh.util.concatenate(ms)
    ranges, k = [], 0
    for m in ms:
        ranges.append(slice(k, k + len(m.faces)))
        k += len(m.faces)
    return out, ranges


def _mug():
    body = _up(trimesh.creation.cylinder(0.04, 0.10, sections=48))
    handle = trimesh.creation.torus(0.03, 0.006, major_sections=48, minor_sections=12)
    handle.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [1, 0, 0]))
    handle.apply_translation([0.05, 0, 0.05])
    return _concat(body, handle)


def _frac(lab, sl, value):
    return float(np.mean(lab[sl] == value))


def test_mug_rule_labels_the_torus_handle():
    m, (body, handle) = _mug()
    lab, inst = label_mesh("mug_handle", m.vertices, m.faces, "mug")
    parts = load_vocabulary().categories["mug"].parts
    h = parts.index("handle")
    # the torus part outside the body wall is the handle; the body never is
    outside = np.linalg.norm(m.triangles_center[handle][:, :2], axis=1) > 0.042
    assert np.all(lab[handle][outside] == h)
    assert _frac(lab, body, h) == 0.0
    assert np.all(inst == 0)


def test_mug_rule_finds_the_handle_in_any_direction():
    m, (body, handle) = _mug()
    m.apply_transform(trimesh.transformations.rotation_matrix(2.3, [0, 0, 1]))
    lab, _ = label_mesh("mug_handle", m.vertices, m.faces, "mug")
    h = load_vocabulary().categories["mug"].parts.index("handle")
    outside = np.linalg.norm(m.triangles_center[handle][:, :2], axis=1) > 0.042
    assert outside.mean() > 0.5 and np.all(lab[handle][outside] == h)
    assert _frac(lab, body, h) == 0.0


def test_pan_rule_handle_beyond_the_rim():
    body = _up(trimesh.creation.cylinder(0.12, 0.05, sections=64))
    handle = trimesh.creation.box([0.20, 0.03, 0.015])
    handle.apply_translation([0.12 + 0.10 - 0.01, 0, 0.04])
    m, (b, h_) = _concat(body, handle)
    lab, _ = label_mesh("pan_handle", m.vertices, m.faces, "pan")
    hi = load_vocabulary().categories["pan"].parts.index("handle")
    assert _frac(lab, b, hi) == 0.0
    assert _frac(lab, h_, hi) > 0.8


def test_bottle_cap_is_the_slab_above_the_neck():
    body = _up(trimesh.creation.cylinder(0.035, 0.16, sections=48))
    neck = trimesh.creation.cylinder(0.012, 0.03, sections=32)
    neck.apply_translation([0, 0, 0.16 + 0.015])
    cap = trimesh.creation.cylinder(0.016, 0.02, sections=32)
    cap.apply_translation([0, 0, 0.19 + 0.01])
    m, (b, n, c) = _concat(body, neck, cap)
    lab, _ = label_mesh("bottle_cap", m.vertices, m.faces, "bottle")
    ci = load_vocabulary().categories["bottle"].parts.index("cap")
    assert _frac(lab, b, ci) == 0.0
    assert _frac(lab, c, ci) > 0.9


def test_bowl_rim_is_the_top_band():
    m = _up(trimesh.creation.cylinder(0.08, 0.06, sections=48))
    lab, _ = label_mesh("bowl_rim", m.vertices, m.faces, "bowl")
    ri = load_vocabulary().categories["bowl"].parts.index("rim")
    zc = m.triangles_center[:, 2]
    assert np.all(lab[zc > 0.06 - 0.0072 + 1e-9] == ri)
    assert np.all(lab[zc < 0.05] != ri)


def test_flat_tool_thick_side_is_the_handle():
    blade = trimesh.creation.box([0.12, 0.02, 0.002])
    blade.apply_translation([0.06, 0, 0.001])
    handle = trimesh.creation.box([0.10, 0.022, 0.012])
    handle.apply_translation([-0.05, 0, 0.006])
    m, (b, h) = _concat(blade, handle)
    lab, _ = label_mesh("flat_tool", m.vertices, m.faces, "knife")
    parts = load_vocabulary().categories["knife"].parts
    assert _frac(lab, h, parts.index("handle")) == 1.0
    # the split falls within one 5 % bin (11 mm) of the junction at x = 0
    xs = m.triangles_center[b][:, 0]
    assert np.all(lab[b][xs > 0.012] == parts.index("blade"))
    assert _frac(lab, b, parts.index("blade")) > 0.85


def test_hammer_head_is_the_wide_end():
    handle = trimesh.creation.box([0.30, 0.03, 0.03])
    head = trimesh.creation.box([0.03, 0.13, 0.03])
    head.apply_translation([0.165, 0, 0])
    m, (h, hd) = _concat(_up(handle), _up(head))
    lab, _ = label_mesh("hammer_head", m.vertices, m.faces, "hammer")
    parts = load_vocabulary().categories["hammer"].parts
    assert _frac(lab, hd, parts.index("head")) == 1.0
    xs = m.triangles_center[h][:, 0]
    assert np.all(lab[h][xs < 0.1] == parts.index("handle"))


def test_laptop_screen_above_the_base():
    base = _up(trimesh.creation.box([0.32, 0.22, 0.018]))
    lid = trimesh.creation.box([0.32, 0.008, 0.21])
    lid.apply_translation([0, 0.106, 0.018 + 0.105])
    m, (b, s) = _concat(base, lid)
    lab, _ = label_mesh("laptop_screen", m.vertices, m.faces, "laptop")
    parts = load_vocabulary().categories["laptop"].parts
    assert _frac(lab, b, parts.index("base")) == 1.0
    assert _frac(lab, s, parts.index("screen")) > 0.6


def test_tray_handles_two_instances():
    base = _up(trimesh.creation.box([0.45, 0.30, 0.02]))
    ends = []
    for x in (-0.215, 0.215):
        w = trimesh.creation.box([0.02, 0.30, 0.08])
        w.apply_translation([x, 0, 0.04])
        ends.append(w)
    m, (b, e0, e1) = _concat(base, *ends)
    lab, inst = label_mesh("tray_handles", m.vertices, m.faces, "tray")
    hi = load_vocabulary().categories["tray"].parts.index("handle")
    assert _frac(lab, b, hi) == 0.0
    top0 = m.triangles_center[e0][:, 2] > 0.05
    top1 = m.triangles_center[e1][:, 2] > 0.05
    assert np.all(lab[e0][top0] == hi) and np.all(lab[e1][top1] == hi)
    assert set(inst[e0][top0]) == {0} and set(inst[e1][top1]) == {1}


def test_kettle_rule_handle_spout_lid():
    body = _up(trimesh.creation.cylinder(0.07, 0.18, sections=48))
    handle = trimesh.creation.torus(0.04, 0.008, major_sections=48, minor_sections=12)
    handle.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [1, 0, 0]))
    handle.apply_translation([0.085, 0, 0.10])
    spout = trimesh.creation.cylinder(0.01, 0.06, sections=16)
    spout.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    spout.apply_translation([-0.095, 0, 0.13])
    m, (b, h, s) = _concat(body, handle, spout)
    lab, _ = label_mesh("kettle_parts", m.vertices, m.faces, "kettle")
    parts = load_vocabulary().categories["kettle"].parts
    far_h = m.triangles_center[h][:, 0] > 0.09
    far_s = m.triangles_center[s][:, 0] < -0.09
    assert np.all(lab[h][far_h] == parts.index("handle"))
    assert np.all(lab[s][far_s] == parts.index("spout"))
    top = m.triangles_center[b][:, 2] > 0.17
    assert np.all(lab[b][top] == parts.index("lid"))


def test_rule_category_mismatch_raises():
    m, _ = _mug()
    with pytest.raises(ValueError, match="does not label"):
        label_mesh("mug_handle", m.vertices, m.faces, "knife")
    with pytest.raises(ValueError, match="unknown part rule"):
        label_mesh("nope", m.vertices, m.faces, "mug")


def test_fan_cap_closes_an_open_cup():
    m = trimesh.creation.cylinder(0.04, 0.1, sections=24)
    m.update_faces(m.face_normals[:, 2] < 0.9)     # remove the top: an open cup
    m.remove_unreferenced_vertices()
    assert not m.is_watertight
    V, F, n = cap_boundary_loops(m.vertices, m.faces)
    assert n == 1 and trimesh.Trimesh(V, F, process=False).is_watertight
    rep = RepairReport(components=1)
    fixed = repair_component(m, rep)
    assert fixed.is_watertight and fixed.is_winding_consistent
    assert fixed.volume == pytest.approx(np.pi * 0.04 ** 2 * 0.1, rel=0.03)
    assert rep.closed_as_read + rep.filled_holes + (rep.capped_loops > 0) == 1


def test_instance_from_mesh_is_a_valid_object():
    m, _ = _mug()
    u = trimesh.boolean.union([trimesh.Trimesh(m.vertices, m.faces[sl]) for sl in _mug()[1]],
                              engine="manifold")
    u.apply_translation([0.3, -0.2, 0.05])
    obj = instance_from_mesh(u.vertices, u.faces, "mug", "mug_handle", density=2300.0)
    assert isinstance(obj, ObjectInstance)
    assert obj.bounds[0, 2] == pytest.approx(0.0, abs=1e-12)
    assert np.allclose((obj.bounds[0, :2] + obj.bounds[1, :2]) / 2, 0.0, atol=1e-12)
    assert obj.mass == pytest.approx(2300.0 * u.volume, rel=1e-6)
    assert obj.part_mask("handle").any() and obj.part_mask("body").any()
    mesh = mesh_from_object(obj)                     # watertight, valid for the grasping code
    assert len(mesh.faces) == len(obj.faces)
    assert set(obj.convex_piece_part) == {0, 1}
    obj2 = instance_from_mesh(u.vertices, u.faces, "mug", "mug_handle", mass_kg=0.3)
    assert obj2.mass == pytest.approx(0.3) and np.allclose(obj2.com, obj.com)


def test_decomposed_pieces_take_the_part_of_the_faces_they_hold(tmp_path):
    # the judge's collision pieces for a real mesh: a torus handle cut into pieces around its
    # loop (as a convex decomposition does) leaves the loop open, and each piece takes the
    # part of the faces it holds; computed once, then read from the cache
    from scipy.spatial import ConvexHull

    from grasp_nodes.realset.decompose import convex_decomposition, label_pieces
    m, _ = _mug()
    u = trimesh.boolean.union([trimesh.Trimesh(m.vertices, m.faces[sl]) for sl in _mug()[1]],
                              engine="manifold")
    calls = []

    def cut(V, F, threshold):
        calls.append(threshold)
        cen = V[F].mean(1)
        x0, z0 = V[:, 0].min() + 0.04, V[:, 2].min()          # the body's axis, wherever the mesh is
        body = np.hypot(cen[:, 0] - x0, cen[:, 1]) < 0.0415
        ang = np.arctan2(cen[:, 2] - z0 - 0.05, cen[:, 0] - x0 - 0.05)
        out = [V[np.unique(F[body])]]
        for k in range(8):                           # the handle's faces in eight sectors
            sel = ~body & (ang >= -np.pi + k * np.pi / 4) & (ang < -np.pi + (k + 1) * np.pi / 4)
            if sel.sum() >= 4:
                out.append(V[np.unique(F[sel])])
        return out
    pieces = convex_decomposition(u.vertices, u.faces, tmp_path, run=cut)
    again = convex_decomposition(u.vertices, u.faces, tmp_path, run=cut)
    assert len(calls) == 1 and len(again) == len(pieces) and all(np.array_equal(a, b) for a, b in zip(pieces, again))
    obj = instance_from_mesh(u.vertices, u.faces, "mug", "mug_handle", density=2300.0,
                             decompose=lambda V, F: convex_decomposition(V, F, tmp_path / "placed", run=cut))
    h = obj.part_names.index("handle")
    assert len(obj.convex_pieces) >= 6 and obj.convex_piece_part.count(h) >= 5
    assert obj.convex_piece_part.count(obj.part_names.index("body")) >= 1
    # the loop's hole (the handle's centre) is inside no piece, as it is in the mesh; the one
    # hull of the handle that the pieces replace holds it
    hole = np.array([[0.05, 0.0, 0.05]]) + np.asarray(obj.params["origin_shift"])
    inside = [bool((ConvexHull(p).equations[:, :3] @ hole[0] + ConvexHull(p).equations[:, 3]).max() < 0)
              for p in obj.convex_pieces]
    assert not any(inside)
    hulls = instance_from_mesh(u.vertices, u.faces, "mug", "mug_handle", density=2300.0)
    hp = [p for p, lab in zip(hulls.convex_pieces, hulls.convex_piece_part) if lab == h]
    assert any((ConvexHull(p).equations[:, :3] @ hole[0] + ConvexHull(p).equations[:, 3]).max() < 0 for p in hp)
    parts, _ = label_pieces(obj.convex_pieces, obj.vertices, obj.faces, obj.face_part, obj.face_part_instance)
    assert parts == list(obj.convex_piece_part)
    with pytest.raises(ValueError, match="fewer than 4"):
        convex_decomposition(u.vertices, u.faces, None, run=lambda V, F, t: [V[:3]])


# --- the manifest ------------------------------------------------------------------------

def _raw():
    with open(config_dir() / "realset.yaml", encoding="utf-8") as fh:
        return yaml.safe_load(fh)


def test_manifest_schema_every_entry():
    man = load_manifest()
    vocab = load_vocabulary()
    assert len(man.meshes) >= 20
    cats = {e.category for e in man.meshes}
    assert len(cats) >= 8
    for e in man.meshes:
        assert e.category in vocab.categories
        assert e.category in RULE_CATEGORIES[e.rule]
        assert e.source_licence.strip() and e.origin.strip()
        assert e.files and all(f.path and not f.path.startswith("/") for f in e.files)
        assert e.package in man.packages
        pkg = man.packages[e.package]
        assert pkg.licence.strip() and len(pkg.sha256) == 64
        assert pkg.wheel.startswith(pkg.name.replace("-", "_") + "-" + pkg.version + "-")
        assert (e.mass_kg is None) != (e.density_kg_m3 is None)
        assert (e.mass_source if e.mass_kg is not None else e.density_source).strip()
        assert e.scale > 0 and e.scale_note.strip() and e.upright_note.strip()


@pytest.mark.parametrize("mutate, message", [
    (lambda d: d["meshes"][0].update(category="spaceship"), "not in the vocabulary"),
    (lambda d: d["meshes"][0].pop("source_licence"), "source_licence"),
    (lambda d: d["meshes"][0].update(rule="hammer_head"), "does not label"),
    (lambda d: d["meshes"][0].update(package="nowhere"), "not pinned"),
    (lambda d: d["meshes"][0].update(mass_kg=0.3, mass_source="x"), "exactly one"),
    (lambda d: d["meshes"][0]["files"][0].update(path="../etc/passwd"), "relative"),
    (lambda d: d["packages"]["metaworld"].update(version=">=3"), "pinned"),
    (lambda d: d["meshes"].append(copy.deepcopy(d["meshes"][0])), "duplicate"),
])
def test_manifest_rejects_bad_entries(mutate, message):
    d = _raw()
    mutate(d)
    with pytest.raises(ValueError, match=message):
        parse_manifest(d)


def test_nothing_in_training_reads_the_realset():
    """Validation only: no module of the dataset, diffusion or grounding training imports it."""
    from pathlib import Path
    import grasp_nodes
    root = Path(grasp_nodes.__file__).parent
    readers = []
    for sub in ("dataset", "diffusion", "grounding"):
        for p in (root / sub).rglob("*.py"):
            text = p.read_text(encoding="utf-8")
            if "realset" in text:
                readers.append(str(p))
    assert readers == []
