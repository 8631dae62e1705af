"""Object- and part-level grounding of an RGB-D frame (docs/grounding.md).

    from grasp_nodes.grounding import Grounder, RegionRequest
    g = Grounder()                                    # loads weights/grounding/model.pt
    res = g.ground(color, depth, camera, T_base_camera, "mug", regions=[RegionRequest("handle")])
    res.status, res.object_points, res.region_points[0], res.object_mask

Core modules (no rclpy): segment (table plane + clustering), model (the point network),
predict (inference), select (target choice), regions (parts, halves, outliers), data/train.
"""
from .ground import Grounder, GroundingResult, cli_ground, write_overlay_png
from .regions import RegionRequest, principal_split, region_indices, remove_outliers, split_instances
from .segment import Cluster, Segmentation, SegmentConfig, segment_frame
from .select import Instance, ObjectMatcher, colour_fractions, colour_name, select_target

__all__ = ["Grounder", "GroundingResult", "cli_ground", "write_overlay_png", "RegionRequest",
           "principal_split", "region_indices", "remove_outliers", "split_instances", "Cluster",
           "Segmentation", "SegmentConfig", "segment_frame", "Instance", "ObjectMatcher",
           "colour_fractions", "colour_name", "select_target"]
