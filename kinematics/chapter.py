"""The book chapter's reference targets for the Epson CX4-A601C (see the reference digest).

Positions are in the world frame [m], Z up, the arm stretched along -X at q = 0.
"""

from __future__ import annotations

import numpy as np

PICK = (-0.18, -0.30, 0.02)
PLACE = (0.30, -0.12, 0.02)

# A gripper pointing straight down: the tool's -X axis (its approach direction) along world -Z.
TOP_DOWN = ((0.0, 0.0, -1.0), (0.0, 1.0, 0.0), (1.0, 0.0, 0.0))

# The chapter's 5-point trajectory: x = -0.18, z = 0.04, y from 0.30 to 0.12.
JUMP_PATH_START = (-0.18, 0.30, 0.04)
JUMP_PATH_END = (-0.18, 0.12, 0.04)
JUMP_PATH_POINTS = 5


def accuracy_grid() -> np.ndarray:
    """(18, 3) the chapter's accuracy grid [m].

    x in (-0.35, -0.25, -0.15), y in (-0.2, 0, 0.2), z in (0.08, 0.18).
    """
    return np.array(
        [[x, y, z] for x in (-0.35, -0.25, -0.15) for y in (-0.2, 0.0, 0.2) for z in (0.08, 0.18)]
    )


# A well-conditioned box for trajectory checks, in front of the arm at table level
# (x in [-0.45, -0.30], y in [-0.20, 0.20], z in [0.02, 0.20] m): at least 0.30 m from the base
# axis (J1's singularity) and clear of the folded-elbow region nearer the shoulder. On a
# 9 x 9 x 9 grid of IK solutions in it the smallest singular value of the position Jacobian is
# 0.157 m/rad, so a 5 mm minimum-norm step moves the joints by at most 5 mm / 0.157 = 1.82 deg
# (norm) to first order, under the suite's 2 degrees. (x = -0.25 would let it fall to 0.125.)
WELL_CONDITIONED_LOWER = (-0.45, -0.20, 0.02)
WELL_CONDITIONED_UPPER = (-0.30, 0.20, 0.20)
