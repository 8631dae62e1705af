# Ground truth of a synthetic scene, recorded alongside the RGB-D frames in scene bags.

# Stamp equals the colour image's; frame_id is the camera optical frame of the label images.
std_msgs/Header header
# Per-pixel instance label, mono16: 0 = table/background, i+1 = object i. Same size as the colour image.
sensor_msgs/Image instance
# Per-pixel semantic part label of the hit object, 16SC1: index into that object's part_names; -1 = none.
sensor_msgs/Image part
# Per-pixel index among repeated parts (e.g. handle 0 or 1), 16SC1; -1 = none.
sensor_msgs/Image part_instance
# Category of each object (index i matches instance label i+1).
string[] categories
# Colour name of each object.
string[] colours
# Procedural seed of each object instance (rebuilds the exact mesh with grasp_nodes.objects).
int64[] object_seeds
# T_base_object of each object, metres, in frame base_frame.
geometry_msgs/Pose[] object_poses
# Frame of object_poses (normally "base").
string base_frame
# Part names of each object, joined with "," (object i -> entry i).
string[] part_names
