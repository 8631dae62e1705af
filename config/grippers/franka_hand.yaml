# Franka Emika Hand (panda_hand + panda_leftfinger/panda_rightfinger), for comparison runs.
# Same GRASP frame as baxter_electric.yaml (see grasp_nodes.gripper): origin between the pads,
# +z approach, +-x closing. Figures from the franka_description URDF/collision meshes, rounded:
# finger joints 0..0.04 m each (max gap 0.08 m), TCP 0.1034 m from panda_hand, fingertip pads
# about 0.018 m wide and 0.02 m long.
name: franka_hand
flange_frames: {left: panda_hand, right: panda_hand}
finger_stroke: 0.04
min_width: 0.0
pad:
  thickness: 0.006
  width: 0.018
  length: 0.02
finger:
  thickness: 0.012
  width: 0.02
  inset: 0.0
  tip_z: 0.012
palm:
  extents: [0.204, 0.063, 0.06]
  center_z: -0.073
approach_depth: 0.043
# grasp frame in panda_hand: panda_hand closes along its y axis, TCP 0.1034 m along z.
T_gripper_grasp:
  xyz: [0.0, 0.0, 0.1034]
  xyzw: [0.0, 0.0, 0.7071067811865476, 0.7071067811865476]
grip_force: 70.0
finger_mass: 0.015
hand_mass: 0.73
friction: 1.0
