# The whole cell in one file: a ROS 2 parameters file (`--ros-args --params-file`) that the
# project's own bringup and the core modules read too. Shared keys under /**, per-node blocks
# below. Frames follow REP-103; quaternions are xyzw; lengths in metres.
/**:
  ros__parameters:
    base_frame: base
    world_frame: world
    camera_frame: camera_color_optical_frame
    # A RealSense D435-like colour camera with depth aligned to it, 640x480.
    camera:
      width: 640
      height: 480
      fx: 615.0
      fy: 615.0
      cx: 320.0
      cy: 240.0
      depth_min_m: 0.2
      depth_max_m: 3.0
      # T_base_camera: optical frame (z forward, x right, y down) above the torso looking at the table.
      T_base_camera_xyz: [0.12, 0.0, 0.62]
      T_base_camera_xyzw: [0.67082, -0.67082, 0.223607, -0.223607]
    # Table top plane in the base frame (Baxter's base sits about 0.93 m above the floor).
    table:
      height_m: -0.18
      x_range_m: [0.45, 1.05]
      y_range_m: [-0.5, 0.5]
    # Area where scene objects are placed on the table.
    workspace:
      x_range_m: [0.55, 0.85]
      y_range_m: [-0.28, 0.28]
    topics:
      color: camera/color/image_raw
      depth: camera/aligned_depth_to_color/image_raw
      camera_info: camera/color/camera_info
      extrinsic: camera/extrinsic
      ground_truth: scene/ground_truth
      instruction: instruction
    device: cpu

# ---- per-node parameters (defaults shown; each node validates them at start) ----
instruction_parser:
  ros__parameters:
    backend: embedded            # embedded | vlm
    vlm:
      endpoint: http://127.0.0.1:8000/v1
      model: gpt-4o
      api_key_env: OPENAI_API_KEY
      timeout_s: 10.0
      retries: 1
/**/grasp_generator:             # one per arm: left_arm/grasp_generator, right_arm/grasp_generator
  ros__parameters:
    checkpoint: weights/diffusion/generator.pt
    max_samples: 1024
    num_threads: 1
pair_selector:
  ros__parameters:
    collision_margin_m: 0.01
    friction: 0.8
arm_ik:
  ros__parameters:
    ik:
      num_seeds: 8
      max_iters: 150
      check_collisions: true
grasp_planner:
  ros__parameters:
    num_samples: 256
    num_returned: 32
    max_ik_attempts: 16
    pregrasp_offset_m: 0.10
