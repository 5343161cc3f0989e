"""How closely independent forward kinematics of one arm must agree, and why.

FK agreement (1e-12 m, 1e-12 rad) is float round-off, nothing more: the three FKs evaluate the
same rigid transforms in different orders (MuJoCo composes quaternions, the hand FK multiplies
4x4 matrices, ikpy multiplies RPY and axis-angle matrices). A chain of k transforms with
translations summing to L metres accumulates about k * 4 * eps * (1 + L) of round-off, which for
every arm here (k <= 20, L <= 2 m) is under 6e-14; the worst seen over full joint ranges on seven
arms is 3.6e-15 m and 2.6e-15 rad. 1e-12 leaves a 15x margin over that model and is still three
orders below the 1e-9 at which the spec gate calls a model changed.
"""

FK_POSITION_M = 1e-12
FK_ROTATION_RAD = 1e-12

# Chord of a point turned about an axis: the same round-off argument as above.
CHORD_M = 1e-12
