"""ObjectInstance: one part-labelled, watertight object mesh with physics data."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True, eq=False)
class ObjectInstance:
    """A rigid object in its own frame: resting on z=0 (lowest point z=0, upright),
    origin at the centre of the footprint's xy bounding box; metres, kg.

    vertices (V,3) float64, faces (F,3) int64 (outward, consistently oriented, one closed
    watertight mesh), face_part (F,) int16 = index into part_names (the vocabulary label),
    face_part_instance (F,) int16 (0, 1, ... for repeated parts such as a pot's handles,
    0 otherwise). convex_pieces: list of (K,3) float64 vertex arrays, each convex, whose
    union approximates the solid (for physics engines that collide convex hulls);
    convex_piece_part / convex_piece_instance label them. com (3,), inertia (3,3) about
    the com in object-frame axes, kg m^2.
    """
    category: str
    part_names: tuple[str, ...]
    vertices: np.ndarray
    faces: np.ndarray
    face_part: np.ndarray
    face_part_instance: np.ndarray
    convex_pieces: list
    convex_piece_part: list
    mass: float
    com: np.ndarray
    inertia: np.ndarray
    seed: int | None = None
    params: dict = field(default_factory=dict)
    convex_piece_instance: list = field(default_factory=list)

    # --- parts -------------------------------------------------------------------------
    def part_label(self, name: str) -> int:
        """Vocabulary label of part `name`; ValueError listing the valid names."""
        if name not in self.part_names:
            raise ValueError(f"{self.category} has no part {name!r}; parts: "
                             f"{', '.join(self.part_names)}")
        return self.part_names.index(name)

    def part_mask(self, name: str, instance: int | None = None) -> np.ndarray:
        """(F,) bool mask of the faces of part `name` (optionally one instance of it)."""
        m = self.face_part == self.part_label(name)
        if instance is not None:
            m &= self.face_part_instance == instance
        return m

    def part_instances(self, name: str) -> tuple[int, ...]:
        """The instance ids present for part `name`, e.g. (0, 1) for a pot's handles."""
        return tuple(int(i) for i in np.unique(self.face_part_instance[self.part_mask(name)]))

    def part_submesh(self, name: str, instance: int | None = None):
        """trimesh.Trimesh of the faces of one part (open surface patch)."""
        import trimesh
        m = self.part_mask(name, instance)
        return trimesh.Trimesh(self.vertices, self.faces[m], process=False).copy()

    # --- geometry ----------------------------------------------------------------------
    def to_trimesh(self):
        """trimesh.Trimesh (process=False, so face order = face_part order)."""
        import trimesh
        return trimesh.Trimesh(self.vertices.copy(), self.faces.copy(), process=False)

    @property
    def bounds(self) -> np.ndarray:
        """(2,3) axis-aligned min/max corners, metres."""
        return np.stack([self.vertices.min(0), self.vertices.max(0)])

    @property
    def extents(self) -> np.ndarray:
        return self.bounds[1] - self.bounds[0]

    @property
    def volume(self) -> float:
        return float(self.to_trimesh().volume)

    def footprint(self) -> np.ndarray:
        """(M,2) counter-clockwise convex hull of the object projected on the xy plane."""
        from scipy.spatial import ConvexHull
        xy = self.vertices[:, :2]
        h = ConvexHull(xy)
        return xy[h.vertices]

    def transformed_vertices(self, T: np.ndarray) -> np.ndarray:
        """(V,3) vertices under the (4,4) transform T (e.g. T_base_object)."""
        return self.vertices @ T[:3, :3].T + T[:3, 3]
