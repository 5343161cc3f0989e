"""The field's numeric IK peers behind this package's Solver interface (extra ``[peers]``).

pinocchio's closed-loop IK (:mod:`~arm_kinematics_gate.ik.peers.pinocchio_clik`) and mink's
differential IK (:mod:`~arm_kinematics_gate.ik.peers.mink_ik`) are solvers like any other
(``make_solver("pinocchio", arm)``, ``kinematics ik --solver mink``): same targets, seeds and
tolerances as ours, every answer judged by MuJoCo FK. Without the extra they raise
:class:`~arm_kinematics_gate.errors.SolverUnavailableError`, whose message says what to install;
the benchmarks skip their rows with that message.
"""

from __future__ import annotations

import importlib
from types import ModuleType

from arm_kinematics_gate.errors import SolverUnavailableError
from arm_kinematics_gate.ik.names import PeerName

EXTRA = "peers"

# Per peer solver: import name -> distribution name.
_REQUIRES: dict[PeerName, dict[str, str]] = {
    PeerName.PINOCCHIO: {"pinocchio": "pin"},
    PeerName.MINK: {"mink": "mink", "daqp": "daqp"},
}


def import_peer(solver: PeerName, module: str) -> ModuleType:
    """Import a peer's package, or raise SolverUnavailableError naming the extra.

    Args:
        solver: the peer solver that needs it.
        module: the import name (e.g. ``"pinocchio"``).
    """
    try:
        return importlib.import_module(module)
    except ImportError:
        raise SolverUnavailableError(solver, _REQUIRES[solver].get(module, module), EXTRA) from None


def peer_unavailable(solver: PeerName) -> str | None:
    """Why a peer solver cannot run here (its missing package and how to install it), or None."""
    try:
        for module in _REQUIRES[solver]:
            import_peer(solver, module)
    except SolverUnavailableError as exc:
        return str(exc)
    return None
