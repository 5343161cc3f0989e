"""A region for the jump check chosen from the arm's own conditioning, and its per-step bound.

Why the bound is a bound. Position-only IK on a straight segment, waypoints ``spacing``
apart; ``J`` is the (3, n) position Jacobian, of rank k (3 for a spatial arm, 2 for a planar
one, whose tool moves in a plane), and ``sigma`` its smallest nonzero singular value. The
minimum-norm joint motion that moves the tool by ``dx`` is ``dq = J^+ dx``, and ``|J^+ dx| <=
|dx| / sigma``. Integrated between two waypoints the joint path is at most ``spacing / sigma``
long (``sigma`` the smallest met on the way) and the step, a chord of it, no longer: with
``sigma >= sigma_min`` on every configuration visited, a step is at most ``spacing /
sigma_min`` [rad], the first-order figure. Our solver's continuity mode takes that step from
the previous waypoint's solution plus:

- second-order effects (``J`` changes within the step): with the limit push off, no step on
  the seven arms of this project's tests exceeded its first-order figure by more than 0.2 %;
- a null-space motion away from the joint limits: each iteration adds ``seed_gain (seed - q)
  + limit_gain repulsion(q)`` projected on the null space, which from ``q = seed`` sums to at
  most ``(limit_gain / seed_gain) |N repulsion(q)|`` per waypoint (``N`` the null-space
  projector; measured: within 5 %). Orthogonal to the minimum-norm step, it adds in
  quadrature; kept under ``push_share`` (30 %) of the first-order figure, it adds at most
  ``sqrt(1 + 0.3^2) - 1 = 4.4 %``.

:attr:`JumpRegion.bound_deg` is the first-order figure plus ``margin`` (10 %): the push's
4.4 %, the second-order effects, and configurations between the surveyed ones whose
``sigma`` dips below the surveyed floor. Only hinge joints are measured, a sub-vector of
``dq``, so the bound holds for them too (with slide joints ``sigma`` mixes m/rad and m/m).

How :func:`find_jump_region` chooses the region, every draw from a seeded generator:

1. Draw configurations inside the joint ranges (clear of each limit by twice the limit
   margin). The rank of ``J`` over the draws says where the tool moves: in 3-D, or (planar
   arms) in the same world axes at every draw; a tool that moves on a curved surface cannot
   follow straight segments, and the search says so. Each draw is settled: moved along its
   self-motion toward the middle of the ranges, its tool point kept, so that the limit push
   starts small. The arm's "reach" is the draws' farthest tool point from the first joint.
2. A candidate is a cube (a square or an edge in the axes a planar tool moves in) centred on
   a draw's tool point, the draw its home. The cube keeps to the arm's side of the base's
   mounting face and clear of the base axis (the first joint's, when it is a hinge), where a
   short tool motion can swing the base half a turn; its home has room for it, to first
   order: no joint reaches the limit margin before the tool does the cube's corner.
3. Survey the cube: a grid of points, each solved from home in continuity mode (as the check
   solves a segment's first waypoint), and random segments walked waypoint by waypoint from
   home. Every solution must converge, keep the limit margin, have ``sigma`` at least
   ``keep`` times the draws' best and a push within its share; every grid solution must lie
   within the bound's reach of home, ``|q - home| <= (1 + margin) |p - p_home| / sigma_min``,
   or it is on another IK branch.
4. The region is the candidate with the highest floor at the largest edge any candidate
   passes, edges shrinking from ``edge`` to ``min_edge`` of the reach, among the ``homes``
   best-conditioned draws with room for each.

Given a box instead (the arm's own ``[[region]]``), the candidates are its centre solved from
the best-conditioned draws and settled, each surveyed as in 3 with no floor to reach.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field, replace
from enum import StrEnum
from functools import cached_property

import numpy as np
import numpy.typing as npt
from scipy.optimize import lsq_linear

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.errors import (
    NoStraightSegmentsError,
    ParameterError,
    RegionNotFoundError,
)
from arm_kinematics_gate.ik import OurSolver, default_seed
from arm_kinematics_gate.ik.result import IKResult
from arm_kinematics_gate.model.types import JointType
from arm_kinematics_gate.trajectory.path import solve_path, straight_line

# Each smaller cube edge tried is this fraction of the previous one.
_EDGE_SHRINK = 0.8
# A singular value below this fraction of the largest is a direction the tool cannot move in.
_RANK_TOLERANCE = 1e-9
# Rounds of moving a home along its self-motion toward the middle of the ranges.
_SETTLE_ROUNDS = 3
# A box's (3,) lowest and highest corners [m].
_Box = tuple[np.ndarray, np.ndarray]


class Rejection(StrEnum):
    """Why a candidate region was turned down."""

    BELOW_BASE = "below the base's mounting face"
    BASE_AXIS = "too near the base axis"
    UNREACHED = "a point not reached from home"
    NEAR_LIMIT = "a solution within the limit margin"
    ILL_CONDITIONED = "sigma below the floor"
    PUSHED = "the limit push above its share"
    OTHER_BRANCH = "a solution on another branch"
    CRAMPED = "no room for the cube before the limit margin"


def _require(owner: object, name: str, ok: Callable[[float], bool], requirement: str) -> None:
    """Raise ParameterError unless the owner's field is a finite number (not a bool), ok."""
    value = getattr(owner, name)
    number = isinstance(value, int | float) and not isinstance(value, bool)
    if not (number and math.isfinite(value) and ok(value)):
        raise ParameterError(name, value, requirement)


def _require_count(owner: object, minimum: int, *names: str) -> None:
    for name in names:
        value = getattr(owner, name)
        if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
            raise ParameterError(name, value, f"must be an integer >= {minimum}")


@dataclass(frozen=True)
class RegionSearch:
    """Parameters of :func:`find_jump_region` (defaults suit arms of 0.3-1.5 m reach).

    Attributes:
        spacing: distance between waypoints of the checked segments [m].
        margin: fraction added to the first-order bound (see the module docstring).
        push_share: largest null-space limit push, as a fraction of the first-order figure;
            the margin must cover it in quadrature (``sqrt(1 + share^2) <= 1 + margin``).
        edge: largest cube edge tried, as a fraction of the arm's reach.
        min_edge: smallest cube edge tried, as a fraction of the reach.
        limit_margin: fraction of each limited joint's range every surveyed solution keeps
            from either limit (homes are drawn twice as far in).
        axis_clearance: distance the cube keeps from the base axis, as a fraction of the reach.
        keep: the floor must be at least this fraction of the best ``sigma`` of the draws.
        draws: configurations drawn to rank homes by.
        homes: best-ranked draws tried as homes.
        grid: grid points per cube edge solved from home (``grid**3`` in all).
        segments: random segments walked from home in each survey.
        seed: seed of the generator of draws and segments.

    Raises:
        ParameterError: a value outside its range.
    """

    spacing: float = 0.005
    margin: float = 0.10
    push_share: float = 0.3
    edge: float = 0.30
    min_edge: float = 0.15
    limit_margin: float = 0.10
    axis_clearance: float = 0.10
    keep: float = 0.5
    draws: int = 256
    homes: int = 8
    grid: int = 5
    segments: int = 8
    seed: int = 0

    def __post_init__(self) -> None:
        margin, edge = self.margin, self.edge
        _require(self, "spacing", lambda v: v > 0, "must be > 0 [m]")
        _require(self, "margin", lambda v: v >= 0, "must be >= 0")
        share = f"must be >= 0 with sqrt(1 + push_share^2) <= 1 + margin={margin}"
        _require(self, "push_share", lambda v: v >= 0 and math.hypot(1, v) <= 1 + margin, share)
        _require(self, "edge", lambda v: 0 < v <= 1, "must be in (0, 1] (of the reach)")
        below_edge = f"must be in (0, edge={edge}] (of the reach)"
        _require(self, "min_edge", lambda v: 0 < v <= edge, below_edge)
        inside = "must be in [0, 0.25) (homes are drawn twice as far from the limits)"
        _require(self, "limit_margin", lambda v: 0 <= v < 0.25, inside)
        _require(self, "axis_clearance", lambda v: v >= 0, "must be >= 0 (of the reach)")
        _require(self, "keep", lambda v: 0 < v <= 1, "must be in (0, 1]")
        _require_count(self, 1, "draws", "homes")
        if self.homes > self.draws:
            raise ParameterError("homes", self.homes, f"must be <= draws={self.draws}")
        _require_count(self, 2, "grid")
        _require_count(self, 0, "segments", "seed")


@dataclass(frozen=True, eq=False)
class JumpRegion:
    """A Cartesian box where straight segments may not make the joints jump, and the bound.

    Attributes:
        arm: the arm it belongs to (MJCF file and end effector), for messages.
        lower: (3,) lowest corner of the box [m], world frame.
        upper: (3,) highest corner of the box [m]; equal to ``lower`` along the world axes a
            planar tool cannot move along.
        home: (n,) configuration [rad or m] whose IK branch the box belongs to; its tool
            point is inside the box (the centre, for a region found by the search).
        sigma_min: smallest nonzero singular value of the position Jacobian over the survey
            [m/rad].
        push: largest null-space motion per waypoint the solver's limit push adds over the
            survey [rad].
        spacing: distance between waypoints [m].
        margin: fraction added to the first-order bound.
        samples: configurations surveyed.
        size: (3,) edge lengths of the box [m].

    Raises:
        ParameterError: a box with no extent, sigma_min or spacing not > 0, push or
            margin < 0.
    """

    arm: str
    lower: np.ndarray
    upper: np.ndarray
    home: np.ndarray
    sigma_min: float
    push: float
    spacing: float
    margin: float
    samples: int
    size: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        lower, upper = _box(self.lower, self.upper)
        _require(self, "sigma_min", lambda v: v > 0, "must be > 0 [m/rad]")
        _require(self, "push", lambda v: v >= 0, "must be >= 0 [rad]")
        _require(self, "spacing", lambda v: v > 0, "must be > 0 [m]")
        _require(self, "margin", lambda v: v >= 0, "must be >= 0")
        home, size = np.asarray(self.home, float), upper - lower
        for name, value in (("lower", lower), ("upper", upper), ("home", home), ("size", size)):
            object.__setattr__(self, name, value)

    @property
    def first_order_deg(self) -> float:
        """``spacing / sigma_min``: the largest minimum-norm step [deg]."""
        return math.degrees(self.spacing / self.sigma_min)

    @property
    def bound_deg(self) -> float:
        """Largest allowed norm of one step's hinge motion [deg]: first order plus margin."""
        return self.first_order_deg * (1 + self.margin)

    @property
    def box(self) -> str:
        """The box as text: ``x [lo, hi] y [lo, hi] z [lo, hi]`` [m]."""
        return _box_text(self.lower, self.upper)

    @property
    def statement(self) -> str:
        """One line: where the box is, its conditioning and how the bound follows from it."""
        home = ", ".join(f"{v:.1f}" for v in np.degrees(self.home))
        mm = f"{self.spacing * 1e3:g} mm"
        return (
            f"{self.arm}: box {self.box} m on the IK branch of home q = [{home}] deg; smallest "
            f"position-Jacobian singular value {self.sigma_min:.4f} m/rad over {self.samples} "
            f"configurations, so a {mm} minimum-norm step moves the joints by at most {mm} / "
            f"{self.sigma_min:.4f} m/rad = {self.first_order_deg:.2f} deg to first order; "
            f"bound {self.bound_deg:.2f} deg with a {self.margin:.0%} margin for second-order "
            f"effects and the solver's null-space push from the limits (at most "
            f"{math.degrees(self.push):.2f} deg a step here, added in quadrature)"
        )


def _box(lower: npt.ArrayLike, upper: npt.ArrayLike) -> _Box:
    lo, hi = np.asarray(lower, float), np.asarray(upper, float)
    # Flat along an axis is a box still: a planar tool's region has no depth.
    if lo.shape != (3,) or hi.shape != (3,) or not (np.all(lo <= hi) and np.any(lo < hi)):
        need = "need (3,) corners, lower <= upper, apart along some axis"
        raise ParameterError("lower, upper", (lower, upper), need)
    return lo, hi


def _box_text(lower: np.ndarray, upper: np.ndarray) -> str:
    return " ".join(
        f"{axis} [{lo:.3f}, {hi:.3f}]" for axis, lo, hi in zip("xyz", lower, upper, strict=True)
    )


def _svd(arm: Arm, q: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The position Jacobian's SVD at q (n,): (3, k), (k,) [m/rad], (k, n); k = min(3, n)."""
    _, jac = arm.mujoco.jacobian(q)
    return np.linalg.svd(jac[:3], full_matrices=False)


def arm_label(arm: Arm) -> str:
    """The arm's MJCF file and end effector, as messages name it."""
    return f"{arm.mjcf.name} ({arm.spec.end_effector_kind.value} {arm.spec.end_effector!r})"


def _unreached(result: IKResult) -> Rejection | None:
    return None if result.converged else Rejection.UNREACHED


def _ill_conditioned(sigma: float, floor: float) -> Rejection | None:
    """ILL_CONDITIONED when sigma [m/rad] is not positive or is below the floor."""
    return Rejection.ILL_CONDITIONED if sigma <= 0 or sigma < floor else None


def _tried(search: RegionSearch) -> str:
    return f"{search.draws} configurations drawn (seed {search.seed})"


def _motion(arm: Arm, search: RegionSearch, draws: np.ndarray) -> tuple[int, np.ndarray]:
    """The Jacobian's largest rank over the draws (k, n), (3,) 1 on each axis the tool moves on.

    Raises NoStraightSegmentsError when the tool does not move, or moves in fewer than three
    dimensions that are not the same world axes at every draw (a curved surface, or a plane
    not normal to a world axis).
    """
    spans = []
    for q in draws:
        left, values, _ = _svd(arm, q)
        rank = int(np.count_nonzero(values > _RANK_TOLERANCE * values[0]))
        spans.append((rank, left[:, :rank]))
    rank = max(r for r, _ in spans)
    if rank == 3:
        return 3, np.ones(3)
    projectors = [u @ u.T for r, u in spans if r == rank]
    moves = np.round(np.diag(projectors[0]))
    if rank == 0 or not all(
        np.allclose(p, np.diag(moves), rtol=0, atol=_RANK_TOLERANCE) for p in projectors
    ):
        raise NoStraightSegmentsError(
            arm_label(arm),
            f"the position Jacobian has rank {rank} at the {_tried(search)}, spanning "
            "directions that are not the same world axes at each: the tool cannot follow "
            "straight segments in an axis-aligned box",
        )
    return rank, moves


@dataclass(frozen=True)
class _Base:
    """Where the arm stands: the first joint's axis and the base's mounting face.

    ``anchor`` (3,) is a point on the first joint's axis [m], ``axis`` (3,) its unit axis
    from the mounting face to the arm; the face is the plane through the base body's origin,
    normal to the axis, ``height`` [m] below the anchor (0: unknown, no face).
    """

    anchor: np.ndarray
    axis: np.ndarray
    hinge: bool
    height: float

    @classmethod
    def of(cls, arm: Arm) -> _Base:
        spec = arm.spec
        # Nothing moves the chain's first joint: its world axis is the same at every q.
        anchors, axes = arm.mujoco.joint_axes(default_seed(spec))
        origin = np.array(spec.frames[0].translation)  # the world's child, placed in the world
        height = float((anchors[0] - origin) @ axes[0])
        axis = axes[0] if height >= 0 else -axes[0]
        return cls(anchors[0], axis, spec.joints[0].type is JointType.HINGE, abs(height))

    def below_face(self, lower: np.ndarray, upper: np.ndarray) -> Rejection | None:
        """BELOW_BASE when the box reaches below the mounting face (when there is one)."""
        # The box's lowest point along the axis is a corner; the face is `height` below the anchor.
        lowest = np.minimum(self.axis * lower, self.axis * upper).sum() - self.axis @ self.anchor
        return Rejection.BELOW_BASE if self.height > 1e-9 and lowest < -self.height else None

    def near_axis(self, lower: np.ndarray, upper: np.ndarray, clearance: float) -> Rejection | None:
        """BASE_AXIS when a hinge base's axis passes within clearance [m] of the box."""
        if not self.hinge:
            return None
        project = np.eye(3) - np.outer(self.axis, self.axis)  # onto the plane normal to it
        # A flat box's fixed coordinates are no variables of the least-squares problem.
        free = upper > lower
        rest = project @ self.anchor - project[:, ~free] @ lower[~free]
        nearest = lower.copy()
        nearest[free] = lsq_linear(project[:, free], rest, bounds=(lower[free], upper[free])).x
        gap = np.linalg.norm(project @ (nearest - self.anchor))
        return Rejection.BASE_AXIS if gap < clearance else None


@dataclass(frozen=True)
class _Miss:
    """A candidate turned down: why, and how many survey solutions it passed first."""

    why: Rejection
    passed: int = 0


@dataclass(frozen=True, eq=False)
class _Home:
    """A candidate home: a draw settled, its tool point, sigma [m/rad] and room [m]."""

    q: np.ndarray
    point: np.ndarray
    sigma: float
    room: float


def measure_region(
    arm: Arm,
    lower: npt.ArrayLike,
    upper: npt.ArrayLike,
    home: npt.ArrayLike,
    search: RegionSearch | None = None,
) -> JumpRegion:
    """The conditioning floor and bound of a given box on the IK branch of a given home.

    Args:
        arm: the arm.
        lower: (3,) lowest corner [m].
        upper: (3,) highest corner [m] (equal to ``lower`` along axes a planar tool cannot
            move along).
        home: (n,) configuration the box is solved from [rad or m], its tool point inside
            the box (so the straight line from it to any point of the box stays inside).
        search: the survey's parameters, and the draws that find the tool's rank (the fields
            that rank homes and size cubes are not used).

    Raises:
        ParameterError: not a box, or home's tool point outside it.
        JointVectorError: home is not a joint vector of the arm inside its limits.
        RegionNotFoundError: a point not reached, or a solution near a limit, singular,
            pushed beyond its share or on another branch.
        NoStraightSegmentsError: the tool cannot follow straight segments (a subclass).
    """
    box = _box(lower, upper)
    q = arm.spec.check_q(home, within_limits=True).reshape(arm.spec.n_joints)
    tool = arm.mujoco.position(q)
    if not np.all((tool >= box[0]) & (tool <= box[1])):
        raise ParameterError(
            "home", q.tolist(), f"its tool point {tool.tolist()} is not in the box"
        )
    found = _Finder(arm, search or RegionSearch()).survey(q, box, 0.0)
    if isinstance(found, _Miss):
        raise RegionNotFoundError(arm_label(arm), f"the given box has {found.why.value}")
    return found


def find_jump_region(
    arm: Arm,
    search: RegionSearch | None = None,
    *,
    box: tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
) -> JumpRegion:
    """Choose the jump check's region for any arm from its own conditioning.

    Args:
        arm: the arm.
        search: the search's parameters (defaults: :class:`RegionSearch`).
        box: (3,) lowest and highest corners [m] of a box to use instead of a cube (the
            arm's own region): only a home for it is searched.

    Returns:
        The best-conditioned cube at the largest edge any home passes; with a box, the box
        on the home that gives it the highest floor.

    Raises:
        ParameterError: the box is not a box.
        RegionNotFoundError: no home passes at any edge (the message names the arm, what was
            tried, why it failed and the candidate that came nearest).
        NoStraightSegmentsError: the tool cannot follow straight segments (a subclass).
    """
    finder = _Finder(arm, search or RegionSearch())
    if box is not None:
        given = _box(*box)
        chosen = finder.choose(finder.centred(given), 0.0)
        if chosen is not None:
            return chosen
        raise finder.not_found(given)
    for edge in finder.edges:
        if (chosen := finder.choose(finder.cubes(edge), finder.needed)) is not None:
            return chosen
    raise finder.not_found()


# A home and its box, or why there is none.
_Candidate = tuple[_Home, _Box] | Rejection


class _Finder:
    """One search: the draws, the rules that judge homes, boxes and solutions, the rejections."""

    def __init__(self, arm: Arm, search: RegionSearch) -> None:
        self.arm, self.search, self.label, self.base = arm, search, arm_label(arm), _Base.of(arm)
        # The check's solver: the push is measured for the gains it uses.
        self.solver = OurSolver(arm, continuity=True)
        spec = arm.spec
        span = spec.upper - spec.lower  # inf for unlimited joints: they stay unbounded
        inset = np.where(np.isfinite(span), search.limit_margin * np.nan_to_num(span), 0.0)
        self.lower, self.upper = spec.lower + inset, spec.upper - inset
        # Unlimited joints have no middle to settle toward.
        self.limited = np.isfinite(spec.lower) & np.isfinite(spec.upper)
        self.middle = np.mean(spec.finite_bounds(), axis=0)
        # Drawn clear of each limit by twice the margin.
        lower, upper = spec.finite_bounds()
        rng = np.random.default_rng(search.seed)
        draws = rng.uniform(lower + 2 * inset, upper - 2 * inset, (search.draws, spec.n_joints))
        self.draws = draws
        self.rank, self.moves = _motion(arm, search, draws)
        self._homes: dict[int, _Home] = {}
        self.rejections: Counter[Rejection] = Counter()
        self.nearest: tuple[_Miss, np.ndarray, _Box] | None = None

    # The ranking, reach and edges serve the search for homes, not measure_region's survey.
    @cached_property
    def _sigmas(self) -> np.ndarray:
        return np.array([self.conditioning(q)[0] for q in self.draws])

    @cached_property
    def ranked(self) -> np.ndarray:
        """(k, n) the draws, best-conditioned first."""
        return self.draws[np.argsort(-self._sigmas, kind="stable")]

    @cached_property
    def best(self) -> float:
        """The draws' best sigma [m/rad]."""
        return float(self._sigmas.max())

    @cached_property
    def needed(self) -> float:
        """The sigma a region must beat [m/rad]: ``keep`` times the best."""
        return self.search.keep * self.best

    @cached_property
    def reach(self) -> float:
        """The draws' farthest tool point from the base anchor [m]."""
        points = np.array([self.arm.mujoco.position(q) for q in self.draws])
        return float(np.max(np.linalg.norm(points - self.base.anchor, axis=1)))

    @cached_property
    def edges(self) -> list[float]:
        """The cube edges to try [m], from ``edge`` down to ``min_edge`` of the reach."""
        search, edges = self.search, []
        edge = search.edge * self.reach
        while edge >= search.min_edge * self.reach * (1 - 1e-9):
            edges.append(edge)
            edge *= _EDGE_SHRINK
        return edges

    def conditioning(self, q: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
        """Sigma [m/rad], the (rank,) nonzero singular values, their (rank, n) right vectors."""
        _, values, rows = _svd(self.arm, q)
        return float(values[self.rank - 1]), values[: self.rank], rows[: self.rank]

    def measure(self, q: np.ndarray) -> tuple[float, float]:
        """Sigma [m/rad] and the null-space push per waypoint [rad] at q."""
        sigma, _, rows = self.conditioning(q)
        solver = self.solver
        push = solver.limit_gain * solver.repulsion(q)
        null_push = push - rows.T @ (rows @ push)
        return sigma, float(np.linalg.norm(null_push)) / solver.seed_gain

    def pushed(self, push: float, floor: float) -> Rejection | None:
        """PUSHED when a push [rad] is above its share of ``spacing / floor`` (0: not judged)."""
        too_far = floor > 0 and push > self.search.push_share * self.search.spacing / floor
        return Rejection.PUSHED if too_far else None

    def home(self, q: np.ndarray) -> _Home:
        """A candidate home: q (n,) settled, its tool point, sigma and room.

        Settling moves q along its self-motion toward the ranges' middle, its tool point kept,
        only while the limit push at q is above half its share of q's own first-order
        figure: a home so settled starts the push small, and one that needs none stays put.
        The room is how far [m] the tool moves before a joint reaches the limit margin, to
        first order: each joint's clearance over the norm of its row of ``J^+`` [rad/m].
        """
        point, spec = self.arm.mujoco.position(q), self.arm.spec
        for _ in range(_SETTLE_ROUNDS):
            sigma, push = self.measure(q)
            if not self.pushed(push, 2 * sigma):  # twice the floor: half the share
                break
            rows = self.conditioning(q)[2]
            towards = np.where(self.limited, self.middle - q, 0.0)
            seed = np.clip(q + towards - rows.T @ (rows @ towards), spec.lower, spec.upper)
            result = self.solver.solve(point, seed)
            if not result.converged:
                break
            q = result.q
        sigma, values, rows = self.conditioning(q)
        room = 0.0  # singular: no room in some direction
        if sigma > 0:
            rate = np.linalg.norm(rows.T / values, axis=1)
            clearance = np.minimum(q - self.lower, self.upper - q)  # inf for unlimited joints
            no_rate = np.full_like(rate, np.inf)
            room = float(np.divide(clearance, rate, out=no_rate, where=rate > 0).min())
        return _Home(q, self.arm.mujoco.position(q), sigma, room)

    def judge_solution(self, result: IKResult, floor: float) -> Rejection | tuple[float, float]:
        """One solution by the rules in turn: why it fails, or its sigma and push."""
        if rejection := _unreached(result):
            return rejection
        if not np.all((result.q >= self.lower) & (result.q <= self.upper)):
            return Rejection.NEAR_LIMIT
        sigma, push = self.measure(result.q)
        return _ill_conditioned(sigma, floor) or self.pushed(push, floor) or (sigma, push)

    def solutions(self, home: np.ndarray, box: _Box, grid: np.ndarray) -> Iterator[IKResult]:
        """The grid's points solved from home, then random segments walked from home."""
        search, lower, upper = self.search, *box
        for point in grid:
            yield self.solver.solve(point, home)
        # The same unit-cube segments for every box: a survey depends on the box alone.
        rng = np.random.default_rng(search.seed)
        for ends in rng.random((search.segments, 2, 3)):
            start, end = lower + ends * (upper - lower)
            yield from solve_path(self.solver, straight_line(start, end, search.spacing), home)

    def survey(self, home: np.ndarray, box: _Box, floor: float) -> JumpRegion | _Miss:
        """The box surveyed from home, rejected once a sigma is below ``floor`` [m/rad]."""
        # The grid's points [m], farthest from home's tool point first, and their distances.
        count, centre = self.search.grid, self.arm.mujoco.position(home)
        axes = [np.linspace(lo, hi, count if hi > lo else 1) for lo, hi in zip(*box, strict=True)]
        grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
        grid = grid[np.argsort(-np.linalg.norm(grid - centre, axis=1), kind="stable")]
        distance = np.linalg.norm(grid - centre, axis=1)
        accepted: list[tuple[np.ndarray, float, float]] = []
        for result in self.solutions(home, box, grid):
            if isinstance(judged := self.judge_solution(result, floor), Rejection):
                return _Miss(judged, len(accepted))
            accepted.append((result.q, *judged))
        solutions, sigmas, pushes = zip(*accepted, strict=True)
        region = JumpRegion(
            arm=self.label,
            lower=box[0],
            upper=box[1],
            home=home,
            sigma_min=min(sigmas),
            push=max(pushes),
            spacing=self.search.spacing,
            margin=self.search.margin,
            samples=len(solutions),
        )
        why = self.pushed(region.push, region.sigma_min)  # at the survey's own floor
        if why is None:  # a grid solution farther from home than the bound allows
            moved = np.linalg.norm(np.array(solutions[: len(grid)]) - region.home, axis=1)
            allowed = (1 + self.search.margin) * distance / region.sigma_min
            why = Rejection.OTHER_BRANCH if np.any(moved > allowed) else None
        return region if why is None else _Miss(why, len(accepted))

    def cubes(self, edge: float) -> Iterator[_Candidate]:
        """The best homes with room for a cube of this edge (then without), and their cubes."""
        half = edge / 2 * self.moves
        roomy: list[_Home] = []
        cramped: list[_Home] = []
        for index, q in enumerate(self.ranked):
            if index not in self._homes:  # settled once, for every edge
                self._homes[index] = self.home(q)
            home = self._homes[index]
            (roomy if home.room >= np.linalg.norm(half) else cramped).append(home)
            if len(roomy) == self.search.homes:
                break
        for home in [*roomy, *cramped][: self.search.homes]:
            yield home, (home.point - half, home.point + half)

    def centred(self, box: _Box) -> Iterator[_Candidate]:
        """The box's centre solved from the best draws, settled, its room not judged."""
        solver = OurSolver(self.arm)
        for seed in self.ranked[: self.search.homes]:
            result = solver.solve((box[0] + box[1]) / 2, seed)
            home = _unreached(result) or replace(self.home(result.q), room=math.inf)
            yield home if isinstance(home, Rejection) else (home, box)

    def judge(self, candidate: _Candidate, floor: float) -> JumpRegion | _Miss:
        """A candidate by the rules in turn, the costly survey last."""
        if isinstance(candidate, Rejection):
            return _Miss(candidate)
        home, box = candidate
        rejection = (
            (Rejection.CRAMPED if home.room < np.linalg.norm(box[1] - box[0]) / 2 else None)
            or _ill_conditioned(home.sigma, floor)  # the home is below the floor to beat
            or self.base.below_face(*box)
            or self.base.near_axis(*box, self.search.axis_clearance * self.reach)
        )
        return _Miss(rejection) if rejection else self.survey(home.q, box, floor)

    def choose(self, candidates: Iterator[_Candidate], needed: float) -> JumpRegion | None:
        """The region with the highest floor, each beating ``needed`` [m/rad], or None."""
        best: JumpRegion | None = None
        for candidate in candidates:
            floor = needed if best is None else max(needed, best.sigma_min)
            found = self.judge(candidate, floor)
            if isinstance(found, JumpRegion):
                best = found
                continue
            self.rejections[found.why] += 1
            if not isinstance(candidate, Rejection) and (
                self.nearest is None or found.passed > self.nearest[0].passed
            ):
                self.nearest = (found, candidate[0].q, candidate[1])
        return best

    def not_found(self, box: _Box | None = None) -> RegionNotFoundError:
        """The error when no home passed: what was tried, every rejection, the nearest miss."""
        search = self.search
        homes = f"the {search.homes} best-conditioned of {_tried(search)}"
        if box is None:
            edges = ", ".join(f"{e:.3f}" for e in self.edges)
            axes = ", ".join(axis for axis, moves in zip("xyz", self.moves, strict=True) if moves)
            flat = "" if self.rank == 3 else f" in {axes} (the axes the tool moves along)"
            tried = (
                f"tried as homes {homes}, settled, those with room for the cube first, for "
                f"cubes of edge {edges} m{flat} (reach {self.reach:.3f} m), needing "
                f"sigma >= {self.needed:.4f} m/rad ({search.keep:g} x the best, {self.best:.4f})"
            )
        else:
            tried = (
                f"tried as homes the centre of the box {_box_text(*box)} m solved from each of "
                f"{homes}, settled"
            )
        reasons = ", ".join(f"{n} {why.value}" for why, n in self.rejections.most_common())
        text = f"{tried}; rejected: {reasons or 'none'}"
        if self.nearest is not None:
            miss, home, (lower, upper) = self.nearest
            degrees = ", ".join(f"{v:.1f}" for v in np.degrees(home))
            text += (
                f"; nearest miss: box {_box_text(lower, upper)} m on home q = [{degrees}] deg, "
                f"{miss.passed} survey solutions passed, then {miss.why.value}"
            )
        return RegionNotFoundError(self.label, text)
