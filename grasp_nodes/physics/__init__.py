"""Physics judge: MuJoCo lift-and-shake trials (grasp_nodes.physics.mujoco_trial)."""
