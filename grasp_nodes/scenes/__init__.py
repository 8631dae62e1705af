"""Synthetic tabletop scenes and RGB-D rendering with exact labels. Core module (no rclpy)."""
from .colours import COLOUR_RGB, part_albedo, scene_colours
from .noise import DepthNoise, apply_depth_noise
from .render import Frame, backproject, render_frame
from .scene import Scene, compose_scene, polygon_gap

__all__ = ["Scene", "compose_scene", "polygon_gap", "Frame", "render_frame", "backproject",
           "DepthNoise", "apply_depth_noise", "COLOUR_RGB", "part_albedo", "scene_colours"]
