"""Part-labelled object library: procedural instances of every vocabulary category and a
loader for external meshes. Core module (no rclpy)."""
from .instance import ObjectInstance
from .library import CATEGORIES, PARAM_RANGES, make_object
from .mesh_io import load_mesh_object

__all__ = ["ObjectInstance", "CATEGORIES", "PARAM_RANGES", "make_object", "load_mesh_object"]
