# The whole cell in one file, and the only place any parameter's default is written down: a
# ROS 2 parameters file (`--ros-args --params-file`) that the project's bringup and launch file
# pass to every node, and that the nodes (grasp_nodes.nodes.common.NodeParameters) and the core
# modules (grasp_nodes.cellconfig) read their defaults from. Shared keys under /**, one block per
# node below; every key here is a parameter its node declares (test/node/test_parameters.py).
# Frames follow REP-103; quaternions are xyzw; lengths in metres.
/**:
  ros__parameters:
    base_frame: base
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
    device: cpu                   # torch device: cpu | cuda[:N]
    gripper: baxter_electric      # config/grippers/<name>.yaml

# ---- per-node parameters ('set' = may be changed at run time with `ros2 param set`) ----
instruction_parser:
  ros__parameters:
    backend: embedded            # embedded | vlm
    vocabulary_path: ""          # '' = config/vocabulary.yaml
    vlm:
      endpoint: http://127.0.0.1:8000/v1
      model: gpt-4o
      api_key_env: OPENAI_API_KEY
      timeout_s: 10.0            # set
      retries: 1                 # set
      proxy: ""                  # '' = direct (http(s)_proxy of the environment is ignored)
      allow_insecure_http: false # plain http only to loopback unless true
part_grounding:
  ros__parameters:
    grounding:
      checkpoint: weights/grounding/model.pt
    sync_slop_s: 0.02            # set: colour/depth/info stamp tolerance, s
    queue_size: 5
    max_frame_age_s: 0.0         # set: 0 = any age
/**/grasp_generator:             # one per arm: left_arm/grasp_generator, right_arm/grasp_generator
  ros__parameters:
    checkpoint: weights/diffusion/generator.pt
    arm: ""                      # '' = from the namespace
    max_samples: 1024            # set
    num_threads: 1
    collision_filter: true       # set
pair_selector:
  ros__parameters:
    max_global_energy: 1.0e+9
    max_part_energy: 1.0e+9
    friction: 0.8
    max_pairs: 4096
    min_load_factor: 1.5         # a pair must carry this many times the weight it is asked for
    fallback_load_factor: 1.0    # ... or, when none does, this many (>= min_load_factor: no fallback)
arm_ik:
  ros__parameters:
    ik:
      num_seeds: 8
      max_iters: 150
      damping: 0.001
      pos_tol_m: 0.001
      rot_tol_rad: 0.01
      check_collisions: true
grasp_planner:
  ros__parameters:
    num_samples: 256
    num_returned: 32
    max_ik_attempts: 16
    pregrasp_offset_m: 0.10
    service_wait_s: 0.5          # how long a call waits for an absent peer service to appear
    max_frame_age_s: 1.0         # set: plan only on a camera frame at most this old (0 = any)
    max_queued: 10               # plan requests waiting behind the running one; the next is BUSY
    seed: 0
    generate_retries: 2
    screen_single: true
    collision_margin_m: 0.01     # gripper-gripper clearance the planner asks of select_grasp_pair
bag_player:
  ros__parameters:
    rate: 1.0                    # set
    loop: false                  # set
    start_offset_s: 0.0
    topics: [""]                 # [''] = every topic of the bag
    wait_for_subscribers: 0
    wait_timeout_s: 10.0
    exit_when_done: true         # set
scene_recorder:
  ros__parameters:
    topics: [""]                 # absolute names
    reliability: best_effort     # best_effort | reliable
    flush_period_s: 1.0
    max_duration_s: 0.0          # set: 0 = until shutdown
