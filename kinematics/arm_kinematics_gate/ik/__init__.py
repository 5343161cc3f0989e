"""Inverse kinematics: every solver behind one interface, every result judged by MuJoCo FK.

``make_solver(name, arm, **params).solve(target, seed) -> IKResult`` by :class:`SolverName`:
this project's iterative solver (:mod:`~arm_kinematics_gate.ik.ours`), the closed-form one
(:mod:`~arm_kinematics_gate.ik.analytic`: every branch of a pose), or by :class:`PeerName` the
field's (:mod:`~arm_kinematics_gate.ik.peers`, pinocchio and mink: the extra ``[peers]``).
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.errors import SolverParameterError, UnknownSolverError, listed
from arm_kinematics_gate.ik.analytic import AnalyticSolver, Branch, PoseSolutions
from arm_kinematics_gate.ik.base import Solver, default_seed
from arm_kinematics_gate.ik.dls import DLSSolver, JacobianSource
from arm_kinematics_gate.ik.ikpy_solver import IkpyMode, IkpySolver
from arm_kinematics_gate.ik.names import AnyName, PeerName, SolverName
from arm_kinematics_gate.ik.ours import OurSolver
from arm_kinematics_gate.ik.peers.mink_ik import MinkSolver
from arm_kinematics_gate.ik.peers.pinocchio_clik import PinocchioSolver
from arm_kinematics_gate.ik.result import IKResult, evaluate
from arm_kinematics_gate.ik.target import Target

# ikpy adds its regularisation term to every residual, so any weight biases the solution; 1e-8
# is the largest power of ten that still meets the suite's 1e-6 m on the chapter's targets
# (1e-7 gives 1.7e-6 m). The trajectory report measures larger weights too.
IKPY_REGULARIZATION = 1e-8

__all__ = [
    "IKPY_REGULARIZATION",
    "AnalyticSolver",
    "Branch",
    "DLSSolver",
    "IKResult",
    "IkpyMode",
    "IkpySolver",
    "JacobianSource",
    "MinkSolver",
    "OurSolver",
    "PeerName",
    "PinocchioSolver",
    "PoseSolutions",
    "Solver",
    "SolverName",
    "Target",
    "default_seed",
    "evaluate",
    "make_solver",
    "solver_name",
]


# Per name: the solver's class, the arguments the name gives it (a default the user may
# override, for ikpy-regularized), and the constructor keywords it does not expose.
_SOLVERS: dict[AnyName, tuple[Callable[..., Solver], dict[str, Any], tuple[str, ...]]] = {
    SolverName.IKPY: (IkpySolver, {"mode": IkpyMode.POSITION}, ("regularization",)),
    SolverName.IKPY_POSE: (IkpySolver, {"mode": IkpyMode.POSE}, ("regularization",)),
    SolverName.IKPY_REGULARIZED: (
        IkpySolver,
        {"mode": IkpyMode.POSITION, "regularization": IKPY_REGULARIZATION},
        (),
    ),
    SolverName.DLS_NUMERIC: (DLSSolver, {"jacobian": JacobianSource.NUMERIC}, ()),
    SolverName.DLS_MUJOCO: (DLSSolver, {"jacobian": JacobianSource.MUJOCO}, ("difference_step",)),
    SolverName.OURS: (OurSolver, {}, ()),
    SolverName.ANALYTIC: (AnalyticSolver, {}, ()),
    PeerName.PINOCCHIO: (PinocchioSolver, {}, ()),
    PeerName.MINK: (MinkSolver, {}, ()),
}


def solver_parameters(name: AnyName) -> list[str]:
    """Keyword parameters ``make_solver`` accepts for a solver."""
    cls, _, fixed = _SOLVERS[name]
    params = inspect.signature(cls).parameters.values()
    return sorted(p.name for p in params if p.kind is p.KEYWORD_ONLY and p.name not in fixed)


def solver_name(name: AnyName | str) -> AnyName:
    """The solver or peer of a name.

    Raises:
        UnknownSolverError: no such solver (the message lists every solver and peer).
    """
    for kind in (SolverName, PeerName):
        try:
            return kind(name)
        except ValueError:
            continue
    raise UnknownSolverError(str(name), [*SolverName, *PeerName])


def make_solver(name: AnyName | str, arm: Arm, **params: Any) -> Solver:
    """Build a solver by name.

    Args:
        name: a :class:`SolverName` or :class:`PeerName` value, e.g. ``"ours"``, ``"ikpy"``
            or ``"pinocchio"``.
        arm: the arm to solve for.
        **params: solver parameters (tolerance, max_iterations, damping, ...).

    Raises:
        UnknownSolverError: no such solver (the message lists them).
        SolverParameterError: an unknown parameter name or an invalid value.
        SolverUnavailableError: a peer whose optional extra is not installed.
    """
    key = solver_name(name)
    valid = solver_parameters(key)
    for param, value in params.items():
        if param not in valid:
            reason = f"it is not a parameter of this solver (valid: {listed(valid)})"
            raise SolverParameterError(key, param, value, reason)
    cls, given, _ = _SOLVERS[key]
    return cls(arm, **{**given, **params})
