"""Simple part-labelled solids (box, cylinder, box with a handle) with the object interface.

They expose the fields the grasping, physics and dataset modules read from an
``ObjectInstance`` of grasp_nodes.objects (vertices, faces, face_part, convex_pieces,
convex_piece_part, mass, com, inertia, part_names, category), rest on z = 0 and are used as
test fixtures and as the fallback benchmark set.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import trimesh

__all__ = ["SimpleObject", "box_object", "cylinder_object", "mug_like_object", "compose"]


@dataclass
class SimpleObject:
    category: str
    part_names: tuple[str, ...]
    vertices: np.ndarray
    faces: np.ndarray
    face_part: np.ndarray
    convex_pieces: list
    convex_piece_part: np.ndarray
    mass: float
    com: np.ndarray
    inertia: np.ndarray
    face_part_instance: np.ndarray = field(default=None)


def compose(category: str, part_names, parts: list[tuple[trimesh.Trimesh, int]],
            density: float = 500.0) -> SimpleObject:
    """Concatenate closed part meshes (each also one convex piece) into a SimpleObject.

    Parts may touch but should not overlap (the union is then still a valid closed surface
    set). Mass properties are summed from the parts at ``density`` kg/m^3.
    """
    verts, faces, fpart, pieces, ppart = [], [], [], [], []
    off = 0
    mass, com_acc = 0.0, np.zeros(3)
    for m, label in parts:
        verts.append(m.vertices)
        faces.append(m.faces + off)
        off += len(m.vertices)
        fpart.append(np.full(len(m.faces), label, np.int16))
        pieces.append(np.asarray(m.convex_hull.vertices, float))
        ppart.append(label)
        mi = m.volume * density
        mass += mi
        com_acc += mi * m.center_mass
    com = com_acc / mass
    inertia = np.zeros((3, 3))
    for m, _ in parts:
        mm = m.copy()
        mm.density = density
        d = mm.center_mass - com
        inertia += mm.moment_inertia + mm.mass * (np.dot(d, d) * np.eye(3) - np.outer(d, d))
    return SimpleObject(category, tuple(part_names), np.vstack(verts), np.vstack(faces),
                        np.concatenate(fpart), pieces, np.array(ppart, np.int16), float(mass),
                        com, inertia, np.concatenate(fpart).astype(np.int16))


def box_object(extents=(0.04, 0.06, 0.10), density: float = 500.0) -> SimpleObject:
    """An axis-aligned box resting on z = 0, centred on the z axis; one part 'body'."""
    ext = np.asarray(extents, float)
    m = trimesh.creation.box(extents=ext)
    m.apply_translation([0, 0, ext[2] / 2])
    return compose("box", ("body",), [(m, 0)], density)


def cylinder_object(radius: float = 0.025, height: float = 0.12, sections: int = 32,
                    density: float = 500.0) -> SimpleObject:
    """An upright cylinder resting on z = 0; one part 'body'."""
    m = trimesh.creation.cylinder(radius=radius, height=height, sections=sections)
    m.apply_translation([0, 0, height / 2])
    return compose("cylinder", ("body",), [(m, 0)], density)


def mug_like_object(body=(0.07, 0.07, 0.09), bar: float = 0.02, reach: float = 0.045,
                    density: float = 400.0) -> SimpleObject:
    """A box 'body' (label 0) with a square U 'handle' (label 1) on its +x side.

    The handle is three bars of square section ``bar``: two horizontal arms reaching ``reach``
    out of the body and an upright grip bar joining them, leaving a hole to grasp through.
    """
    bx, by, bz = body
    b = trimesh.creation.box(extents=body)
    b.apply_translation([0, 0, bz / 2])
    z_lo, z_hi = 0.25 * bz, 0.75 * bz
    parts = [(b, 0)]
    for z in (z_lo, z_hi):
        arm = trimesh.creation.box(extents=(reach - bar, bar, bar))
        arm.apply_translation([bx / 2 + (reach - bar) / 2, 0, z])
        parts.append((arm, 1))
    grip = trimesh.creation.box(extents=(bar, bar, z_hi - z_lo + bar))
    grip.apply_translation([bx / 2 + reach - bar / 2, 0, (z_lo + z_hi) / 2])
    parts.append((grip, 1))
    return compose("mug_like", ("body", "handle"), parts, density)
