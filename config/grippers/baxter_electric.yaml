# Baxter electric parallel gripper with extended_narrow fingers and paddle tips, as mounted
# on the left arm of example-robot-data's baxter.urdf (links l_gripper_{l,r}_finger{,_tip}).
# All lengths in metres, in the GRASP frame of grasp_nodes.gripper:
#   origin  = centre between the two finger pads when open (pad centre height),
#   +z      = approach direction (palm -> object),
#   +-x     = closing axis (pads' inner faces at x = +-width/2),
#   y       = z cross x (right-handed).
# Derived from the URDF: finger joints l_gripper_l_finger_joint in [0, 0.020833] (r finger
# mimics with -1), pad boxes 0.042 x 0.0065 x 0.037 whose inner faces are 0.008 m off the
# centre line at q = 0, so the pad gap runs 0.016 .. 0.0577 m. Pad centre sits 0.1177 m above
# left_gripper_base_link, the URDF frame `left_gripper` 0.1327 m above it (0.015 m beyond the
# pad centre, along the approach axis). The URDF closes along its y axis; the grasp frame's x.
# Note: the URDF's right arm carries half-round tips (cylinder r = 0.008 m, gap 0.0065..0.0482);
# the cell uses this paddle-tip model for both arms.
name: baxter_electric
flange_frames: {left: left_gripper, right: right_gripper}
finger_stroke: 0.020833      # per finger, URDF joint upper limit
# The electric gripper's fingers bolt into one of several slots on the slider. The URDF's slot
# leaves a 16 mm gap when closed, too wide for mug/pot handles (10-16 mm); the cell mounts the
# fingers one slot inward (4 mm closed gap, 45.7 mm open), so handles and vessel walls fit.
min_width: 0.004             # pad gap fully closed (q = 0)
pad:
  thickness: 0.0065          # along x (closing)
  width: 0.042               # along y
  length: 0.037              # along z, centred on z = 0
finger:
  thickness: 0.0135          # along x
  width: 0.010               # along y
  inset: 0.001               # finger link inner face sits this far behind the pad face
  tip_z: 0.0202              # fingertip end along +z (URDF finger box ends 0.0202 past the pad centre)
palm:
  # gripper base (URDF cylinder r 0.029, length 0.1 along the closing axis) plus the finger
  # slider blocks, as one box; its +z face is the palm face.
  extents: [0.100, 0.058, 0.0657]
  center_z: -0.1138
approach_depth: 0.081        # grasp origin to palm face along -z
# T_gripper_grasp: the grasp frame in the flange frame (`left_gripper` / `right_gripper`).
# Grasp x = flange y, grasp y = -flange x, grasp z = flange z; origin 0.015 m behind the flange.
T_gripper_grasp:
  xyz: [0.0, 0.0, -0.015]
  xyzw: [0.0, 0.0, 0.7071067811865476, 0.7071067811865476]
# Physics (MuJoCo trial): URDF effort 20 N per finger joint, finger + tip 0.03 kg.
grip_force: 20.0
finger_mass: 0.03
hand_mass: 0.3
friction: 1.0
