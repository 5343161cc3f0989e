"""The field's numeric IK peers behind this package's Solver interface (extra ``[peers]``).

- :mod:`~arm_kinematics_gate.ik.peers.pinocchio_clik`: pinocchio's closed-loop IK as its
  documentation writes it (frame Jacobian, damped least squares, ``pinocchio.integrate``), on
  pinocchio's own model read from the arm's MJCF, with the joint limits;
- :mod:`~arm_kinematics_gate.ik.peers.mink_ik`: mink's differential IK (``mink.solve_ik``: a QP with
  the configuration limits, solved by DAQP, mink's default backend), on the arm's MuJoCo model.

They are solvers like any other (``make_solver("pinocchio", arm)``, ``kinematics ik --solver
mink``): same targets, seeds and tolerances as ours, every answer judged by MuJoCo FK in
:class:`~arm_kinematics_gate.ik.result.Judge`. Without the extra they raise
:class:`~arm_kinematics_gate.errors.SolverUnavailableError`, whose message says what to install; the
benchmarks skip their rows with that message.
"""

from __future__ import annotations

import importlib
from types import ModuleType

from arm_kinematics_gate.errors import SolverUnavailableError
from arm_kinematics_gate.ik.names import PeerName

EXTRA = "peers"

# Import name -> distribution name, per peer solver.
_REQUIRES: dict[PeerName, tuple[tuple[str, str], ...]] = {
    PeerName.PINOCCHIO: (("pinocchio", "pin"),),
    PeerName.MINK: (("mink", "mink"), ("daqp", "daqp")),
}


def import_peer(solver: PeerName, module: str) -> ModuleType:
    """Import a peer's package, or raise SolverUnavailableError naming the extra.

    Args:
        solver: the peer solver that needs it.
        module: the import name (e.g. ``"pinocchio"``).
    """
    package = dict(_REQUIRES[solver]).get(module, module)
    try:
        return importlib.import_module(module)
    except ImportError:
        raise SolverUnavailableError(solver, package, EXTRA) from None


def peer_unavailable(solver: PeerName) -> str | None:
    """Why a peer solver cannot run here (its missing package and how to install it), or None."""
    try:
        for module, _ in _REQUIRES[solver]:
            import_peer(solver, module)
    except SolverUnavailableError as exc:
        return str(exc)
    return None
