"""Grasp dataset generation: antipodal sampling labelled analytically and in simulation."""
