"""Trajectories: straight Cartesian paths, solving them, joint jumps, and the cures report."""
