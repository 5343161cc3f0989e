"""Solver names, as the CLI, results and reports spell them."""

from __future__ import annotations

from enum import StrEnum


class SolverName(StrEnum):
    """The solvers, by the name the CLI and reports use."""

    IKPY = "ikpy"
    IKPY_POSE = "ikpy-pose"
    IKPY_REGULARIZED = "ikpy-regularized"
    DLS_NUMERIC = "dls-numeric"
    DLS_MUJOCO = "dls-mujoco"
    OURS = "ours"
    ANALYTIC = "analytic"  # closed form (EAIK): every branch of a pose


class PeerName(StrEnum):
    """The field's numeric IK solvers (:mod:`arm_kinematics_gate.ik.peers`, extra ``[peers]``).

    A separate enum: the shipped checks vouch for every :class:`SolverName` on the user's arm;
    the peers are yardsticks the benchmarks time beside ours, present only with the extra.
    """

    PINOCCHIO = "pinocchio"
    MINK = "mink"


# Any solver's name, as results and reports carry it.
AnyName = SolverName | PeerName
