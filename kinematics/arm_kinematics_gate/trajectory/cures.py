"""The chapter's cures for wrist jumps, measured side by side on the same paths.

Methods: position-only ikpy, ikpy full pose (orientation held at the first waypoint's),
ikpy regularisation at several weights, the chapter's DLS seeded waypoint to waypoint, our
solver's continuity mode, and the analytic solver on the full-pose path holding one branch (as
a robot controller holds its configuration flags). Paths: a reference path (the chapter's, for
the CX4) at a few points, the same path every 5 mm, and random 5-30 cm segments in a
well-conditioned box. Each path is solved from the default seed, each waypoint seeded with the
previous solution; every waypoint is judged by MuJoCo's FK. On an arm with a known
decomposition every row also says where its solutions switch analytic branch
(:mod:`arm_kinematics_gate.trajectory.branches`): a wrist flip, not a large move on one branch.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial

import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.errors import NoDecompositionError, ParameterError
from arm_kinematics_gate.ik import (
    IKPY_REGULARIZATION,
    AnalyticSolver,
    IKResult,
    SolverName,
    Target,
    make_solver,
)
from arm_kinematics_gate.trajectory.branches import StepKind, hold_branch, label_branches
from arm_kinematics_gate.trajectory.path import joint_jumps, solve_path, straight_line

SPACING = 0.005
SUCCESS_TOLERANCE = 1e-6
SEGMENT_LENGTH = (0.05, 0.30)  # [m]
CONTINUITY = "ours, continuity mode"
ANALYTIC = "analytic, full pose (orientation held), branch held"


@dataclass(frozen=True)
class Method:
    """One way of solving a path.

    Attributes:
        label: row label in the report.
        solve: ``(arm, waypoints (m, 3)) -> results``.
    """

    label: str
    solve: Callable[[Arm, np.ndarray], tuple[IKResult, ...]]


@dataclass(frozen=True)
class PathSet:
    """Paths measured together as one column group.

    Attributes:
        label: column group label.
        paths: each path's (m, 3) waypoints [m].
    """

    label: str
    paths: tuple[np.ndarray, ...]


@dataclass(frozen=True)
class Row:
    """Jump and accuracy figures of one method on one set of paths (worst over the set).

    Attributes:
        method: method label.
        paths: path-set label.
        max_joint_deg: largest single-joint change of any step [deg].
        max_norm_deg: largest step norm [deg].
        mean_norm_deg: mean step norm over all steps [deg].
        worst_error_m: largest TCP error at any waypoint [m] (MuJoCo FK).
        success: fraction of waypoints within 1e-6 m, inside the limits.
        switches: per path, the steps k -> k + 1 that switch analytic branch; None when
            the arm has no known decomposition.
        unlabelled: steps with a solution on no analytic branch (a singular configuration).
        unavailable: why the method cannot run on this arm (its figures are NaN), or "".
    """

    method: str
    paths: str
    max_joint_deg: float
    max_norm_deg: float
    mean_norm_deg: float
    worst_error_m: float
    success: float
    switches: tuple[tuple[int, ...], ...] | None = None
    unlabelled: int = 0
    unavailable: str = ""


def _seeded(
    name: SolverName, **params: float | bool
) -> Callable[[Arm, np.ndarray], tuple[IKResult, ...]]:
    return lambda arm, waypoints: solve_path(make_solver(name, arm, **params), waypoints)


def _holding_orientation(arm: Arm, waypoints: np.ndarray, analytic: bool) -> tuple[IKResult, ...]:
    """The full-pose path, the first point solved by position and its orientation held on all.

    Solved by ikpy's full-pose IK (the orientation constraint cure) or, from the same first
    configuration, on one analytic branch as long as it stays inside the limits (then
    NoDecompositionError on an arm without a decomposition).
    """
    first = make_solver(SolverName.IKPY, arm).solve(waypoints[0])
    held = arm.mujoco.forward(first.q)[:3, :3]
    targets = [Target(p, held) for p in waypoints]
    if analytic:
        return hold_branch(AnalyticSolver(arm), targets, first.q)
    return (first, *solve_path(make_solver(SolverName.IKPY_POSE, arm), targets[1:], first.q))


def methods() -> tuple[Method, ...]:
    """The cures compared, in report order."""
    return (
        Method("ikpy position-only", _seeded(SolverName.IKPY)),
        Method("ikpy full pose (orientation held)", partial(_holding_orientation, analytic=False)),
        *(
            Method(
                f"ikpy regularised ({weight:g})",
                _seeded(SolverName.IKPY_REGULARIZED, regularization=weight),
            )
            for weight in (IKPY_REGULARIZATION, 1e-4, 1e-3, 1e-2)
        ),
        Method(
            "DLS mj_jacSite, seeded (tol 1e-6)",
            _seeded(SolverName.DLS_MUJOCO, tolerance=SUCCESS_TOLERANCE),
        ),
        Method("ours, default mode, seeded", _seeded(SolverName.OURS)),
        Method(CONTINUITY, _seeded(SolverName.OURS, continuity=True)),
        Method(ANALYTIC, partial(_holding_orientation, analytic=True)),
    )


# The methods drawn side by side on one path: the chapter's jump, our cure, the analytic one.
COMPARED = ("ikpy position-only", CONTINUITY, ANALYTIC)


def compared_paths(
    arm: Arm, waypoints: npt.ArrayLike, ours: npt.ArrayLike | None = None
) -> list[tuple[str, np.ndarray]]:
    """The joint values of the compared methods along one path (the plots' series).

    Args:
        arm: the arm.
        waypoints: (m, 3) the path's points [m].
        ours: (m, n) our continuity mode's joint values along it as a check recorded them (from
            the check's own seed), drawn instead of solving again; None to solve.

    Returns:
        (label, (m, n) joint values) per method in :data:`COMPARED` order; the analytic one
        only where the arm has a known decomposition.
    """
    points = np.asarray(waypoints, dtype=float)
    solve = {m.label: m.solve for m in methods()}
    series = []
    for label in COMPARED:
        if ours is not None and label == CONTINUITY:
            series.append((label, np.asarray(ours, dtype=float)))
            continue
        try:
            series.append((label, np.array([r.q for r in solve[label](arm, points)])))
        except NoDecompositionError:
            continue
    return series


def path_sets(
    start: npt.ArrayLike,
    end: npt.ArrayLike,
    points: int,
    box: tuple[npt.ArrayLike, npt.ArrayLike] | None,
    segments: int,
    rng: np.random.Generator,
) -> tuple[PathSet, ...]:
    """A reference path sampled coarsely (as the chapter did), every 5 mm, and random segments.

    Args:
        start: (3,) first point of the reference path [m].
        end: (3,) last point of the reference path [m].
        points: number of points of its coarse sampling (the chapter's: 5).
        box: (3,) lower and upper corners of the box random segments stay in [m] (None
            when there are no segments).
        segments: number of random 5-30 cm segments.
        rng: generator for the random segments.

    Raises:
        ParameterError: segments but no box.
    """
    a, b = np.asarray(start, float), np.asarray(end, float)
    coarse = a + np.linspace(0.0, 1.0, points)[:, None] * (b - a)
    if box is None and segments:
        raise ParameterError("segments", segments, "random segments need a box")
    pairs = random_segments(box, segments, rng) if box is not None else []
    randoms = tuple(straight_line(p, q, SPACING) for p, q in pairs)
    return (
        PathSet(f"reference path, {points} points", (coarse,)),
        PathSet("reference path, every 5 mm", (straight_line(a, b, SPACING),)),
        *([PathSet(f"{segments} random segments, every 5 mm", randoms)] if randoms else []),
    )


def random_segments(
    box: tuple[npt.ArrayLike, npt.ArrayLike], count: int, rng: np.random.Generator
) -> list[tuple[np.ndarray, np.ndarray]]:
    """``count`` straight segments, 5-30 cm long, with both ends inside an axis-aligned box.

    Ends are drawn uniformly in the box and pairs of the wrong length redrawn.

    Args:
        box: (3,) lower and (3,) upper corners [m].
        count: number of segments (>= 0).
        rng: the generator.

    Raises:
        ParameterError: the corners are not ordered, or the box cannot hold a 5 cm segment.
    """
    lower, upper = (np.asarray(c, float) for c in box)
    corners = [float(v) for v in (*lower, *upper)]
    if not np.all(upper > lower):
        raise ParameterError("box", corners, "each upper corner must exceed the lower")
    if np.linalg.norm(upper - lower) < SEGMENT_LENGTH[0]:
        raise ParameterError("box", corners, "its diagonal is shorter than 5 cm")
    segments: list[tuple[np.ndarray, np.ndarray]] = []
    # A box holding a 5 cm diagonal accepts a fair share of pairs; the cap only stops a
    # degenerate box (a diagonal just over 5 cm) from spinning for ever.
    for _ in range(10_000 * max(count, 1)):
        if len(segments) == count:
            break
        p, q = rng.uniform(lower, upper), rng.uniform(lower, upper)
        if SEGMENT_LENGTH[0] <= np.linalg.norm(q - p) <= SEGMENT_LENGTH[1]:
            segments.append((p, q))
    else:
        raise ParameterError("box", corners, "too small for 5-30 cm segments")
    return segments


def measure(arm: Arm, method: Method, paths: PathSet) -> Row:
    """Solve every path of a set with a method and summarise the worst figures.

    A method that needs the analytic decomposition gives an ``unavailable`` row on an arm
    without one; the branch switches of the others are then None.
    """
    try:
        solved = [method.solve(arm, waypoints) for waypoints in paths.paths]
    except NoDecompositionError as exc:
        nan = float("nan")
        return Row(method.label, paths.label, nan, nan, nan, nan, nan, unavailable=str(exc))
    path_qs = [[r.q for r in results] for results in solved]
    jumps = [joint_jumps(arm.spec, path_q) for path_q in path_qs]
    norms = [norm for j in jumps for norm in j.norm_deg]
    errors = [
        float(np.linalg.norm(arm.mujoco.position(result.q) - point))
        for results, waypoints in zip(solved, paths.paths, strict=True)
        for result, point in zip(results, waypoints, strict=True)
    ]
    every = [result for results in solved for result in results]
    ok = [e <= SUCCESS_TOLERANCE and r.within_bounds for e, r in zip(errors, every, strict=True)]
    try:
        analytic = AnalyticSolver(arm)
    except NoDecompositionError:
        branches = None
    else:
        branches = [label_branches(analytic, path_q) for path_q in path_qs]
    return Row(
        method=method.label,
        paths=paths.label,
        max_joint_deg=max(j.max_joint_deg for j in jumps),
        max_norm_deg=float(np.max(norms)),
        mean_norm_deg=float(np.mean(norms)),
        worst_error_m=max(errors),
        success=float(np.mean(ok)),
        switches=None if branches is None else tuple(b.switches for b in branches),
        unlabelled=sum(b.steps.count(StepKind.UNLABELLED) for b in branches or ()),
    )


def switch_text(row: Row) -> str:
    """The report's branch-switch cell: where a single path switches, how often a set does."""
    if row.switches is None:
        return "n/a (no known decomposition)"
    total = sum(len(s) for s in row.switches)
    if len(row.switches) == 1:
        steps = row.switches[0]
        text = (
            "none" if not steps else f"{total} (step {', '.join(f'{k}->{k + 1}' for k in steps)})"
        )
    else:
        paths = sum(bool(s) for s in row.switches)
        text = f"{total} on {paths} of {len(row.switches)} paths"
    return text + (f"; {row.unlabelled} steps unlabelled" if row.unlabelled else "")


def render_cures(arm: Arm, rows: Sequence[Row], plot: str | None = None) -> str:
    """The rows as a Markdown report; ``plot``, a PNG beside it, is shown after the introduction."""
    lines = [
        f"# Wrist-jump cures on {arm.spec.model} ({arm.mjcf.name}, end effector "
        f"{arm.spec.end_effector!r})",
        "",
        "Each path is solved from the default seed, every waypoint seeded with the previous "
        "solution. A step's jump is its largest single-joint change (and, as the chapter "
        "measures it, the norm of the change). Errors are MuJoCo FK distances to the waypoint; "
        f"success = waypoints within {SUCCESS_TOLERANCE:g} m and inside the joint limits. "
        "Branch switches are the steps whose two solutions lie on different analytic IK "
        "branches (a wrist flip or an elbow change, not a large move on one branch); a step is "
        "unlabelled when a solution lies on no branch (a singular configuration). The "
        "analytic row holds one branch as a controller would: a joint that reaches the end of "
        "its range is wound back by a whole turn (a step near 360 deg) rather than the arm "
        "switching branch. Generated by `kinematics trajectories`.",
    ]
    if plot is not None:
        caption = "Joint values along the reference path: position-only ikpy, ours and the "
        caption += "analytic branch held, each one's largest step marked"
        lines += ["", f"![{caption}]({plot})"]
    for label in dict.fromkeys(r.paths for r in rows):
        lines += [
            "",
            f"## {label}",
            "",
            "| method | max joint step [deg] | max step norm [deg] | mean step norm [deg] "
            "| worst TCP error [m] | success | branch switches |",
            "|---|---:|---:|---:|---:|---:|---|",
        ]
        lines += [
            f"| {r.method} | — | — | — | — | — | n/a: {r.unavailable} |"
            if r.unavailable
            else f"| {r.method} | {r.max_joint_deg:.2f} | {r.max_norm_deg:.2f} | "
            f"{r.mean_norm_deg:.2f} | {r.worst_error_m:.1e} | {100 * r.success:.0f} % | "
            f"{switch_text(r)} |"
            for r in rows
            if r.paths == label
        ]
    return "\n".join(lines) + "\n"
