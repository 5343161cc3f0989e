"""``kinematics ik --batch FILE``: a file of targets in, one CSV row per target's answer out.

The file is a ``.npy`` array or a CSV file (a first line of column names and lines starting
with ``#`` are skipped), as ``ik --help`` says. Pose targets with the analytic solver go through
its batch path (:meth:`~arm_kinematics_gate.ik.analytic.AnalyticSolver.solve_many`, judged by
the hand FK once it equals MuJoCo's, rows near a tolerance by MuJoCo; the output's first comment
line says which); any other solver solves the targets one by one, judged by MuJoCo FK.
"""

from __future__ import annotations

import io
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from arm_kinematics_gate.errors import FileFormatError
from arm_kinematics_gate.ik import AnalyticSolver, IKResult, Solver, Target
from arm_kinematics_gate.model.types import KinematicSpec
from arm_kinematics_gate.transforms import homogeneous, quat_to_matrix

# Numbers per row: a position, or a position and a quaternion w x y z.
POSITION_COLUMNS = 3
POSE_COLUMNS = 7


class TargetFileError(FileFormatError):
    """A file of IK targets (``kinematics ik --batch``) is unreadable or malformed."""

    kind = "target file"


def read_targets(path: str | Path) -> tuple[np.ndarray, np.ndarray | None]:
    """Positions (N, 3) [m] and rotations (N, 3, 3), or None for position targets.

    Raises:
        TargetFileError: unreadable, not numeric, a row of another width, a zero quaternion.
    """
    source = Path(path)
    try:
        values = np.load(source, allow_pickle=False) if source.suffix == ".npy" else _csv(source)
    except (OSError, ValueError) as exc:
        raise TargetFileError(
            source, "reading it", str(exc).strip() or type(exc).__name__
        ) from None
    values = np.asarray(values, dtype=float)
    if values.ndim == 3 and values.shape[1:] == (4, 4):
        return values[:, :3, 3], values[:, :3, :3]
    if values.ndim != 2 or values.shape[1] not in (POSITION_COLUMNS, POSE_COLUMNS):
        raise TargetFileError(
            source,
            f"shape {values.shape}",
            "expected rows of 3 numbers (x y z [m]) or 7 (x y z qw qx qy qz), or (N, 4, 4) poses",
        )
    if values.shape[1] == POSITION_COLUMNS:
        return values, None
    quaternions = values[:, 3:]
    norms = np.linalg.norm(quaternions, axis=1)
    if not (norms >= 1e-12).all():  # NaN fails too
        row = int(np.flatnonzero(~(norms >= 1e-12))[0])
        raise TargetFileError(source, f"row {row}", "the quaternion has zero length (or NaN)")
    return values[:, :3], quat_to_matrix(quaternions)  # normalised there


def _csv(source: Path) -> np.ndarray:
    """The numbers of a CSV file (N, k); a first line of column names is skipped."""
    text = source.read_text(encoding="utf-8")
    lines = [line for line in text.splitlines() if line.strip() and not line.startswith("#")]
    if lines and not _numeric(lines[0]):
        lines = lines[1:]
    if not lines:
        return np.zeros((0, POSITION_COLUMNS))
    return np.loadtxt(io.StringIO("\n".join(lines)), delimiter=",", ndmin=2)


def _numeric(line: str) -> bool:
    """Whether a CSV line is all numbers (not a line of column names)."""
    try:
        [float(cell) for cell in line.split(",")]
    except ValueError:
        return False
    return True


def solve_batch(
    solver: Solver,
    positions: np.ndarray,
    rotations: np.ndarray | None,
    seed: np.ndarray | None,
) -> tuple[Iterable[IKResult], str]:
    """Every target's answer, and the FK that judged them (``"mujoco"`` or ``"hand"``).

    Pose targets with the analytic solver take its batch path; anything else is solved one
    target at a time.
    """
    if rotations is not None and isinstance(solver, AnalyticSolver):
        batch = solver.solve_many(homogeneous(rotations, positions), seed)
        return batch, batch.judged_by
    if rotations is None:
        targets = [Target(p) for p in positions]
    else:
        targets = [Target(p, r) for p, r in zip(positions, rotations, strict=True)]
    return [solver.solve(t, seed) for t in targets], "mujoco"


def batch_csv(spec: KinematicSpec, solver: str, judged_by: str, results: Iterable[IKResult]) -> str:
    """The answers as CSV: a comment naming the solver and FK, a header, one row per target."""
    names = ",".join(spec.joint_names)
    lines = [
        f"# solver {solver}, judged by {'MuJoCo' if judged_by == 'mujoco' else 'the hand'} FK",
        f"row,converged,error_m,orientation_error_rad,within_bounds,{names}",
    ]
    for index, result in enumerate(results):
        orientation = "" if result.orientation_error is None else f"{result.orientation_error:.17g}"
        q = ",".join(f"{v:.17g}" for v in result.q)
        lines.append(
            f"{index},{str(result.converged).lower()},{result.position_error:.17g},"
            f"{orientation},{str(result.within_bounds).lower()},{q}"
        )
    return "\n".join(lines) + "\n"
