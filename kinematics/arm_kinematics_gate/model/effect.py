"""What a kinematic change means at the tool: how far it moves the TCP, and which ranges moved.

Two specs of the same arm (the reviewed one and the MJCF's now, or two revisions of a file)
are evaluated at the same joint values, drawn inside both joint ranges, by the hand FK (numpy
only: specs read from TOML work as well as compiled models). The effect is the largest TCP
displacement and turn over that sample, each refined by a bounded local search from its worst
sample, and where it happens; the ranges that shrank or grew are listed bound by bound.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from arm_kinematics_gate.fk.hand import HandFK
from arm_kinematics_gate.model.diff import Tolerances
from arm_kinematics_gate.model.types import JointType, KinematicSpec
from arm_kinematics_gate.transforms import pose_differences

SAMPLES = 4096
REFINE_STEPS = 30
# The TCP moves, turns, or a range moved, when the gate would call that much a change
# (arm_kinematics_gate.model.diff): below it the words are "does not move / turn" (a pure
# translation edit turns the TCP by 1e-12 rad of FK round-off).
GATE = Tolerances()


@dataclass(frozen=True)
class RangeChange:
    """One joint whose range moved.

    Attributes:
        joint: the joint.
        old: (lower, upper) before [rad or m] (+-inf: unlimited).
        new: (lower, upper) after.
        unit: rad or m.
    """

    joint: str
    old: tuple[float, float]
    new: tuple[float, float]
    unit: str

    @property
    def verdict(self) -> str:
        """``shrank``, ``grew`` or ``moved`` (one bound in, the other out)."""
        inside = self.new[0] >= self.old[0] and self.new[1] <= self.old[1]
        outside = self.new[0] <= self.old[0] and self.new[1] >= self.old[1]
        return "shrank" if inside else "grew" if outside else "moved"

    def __str__(self) -> str:
        lo = self.new[0] - self.old[0]
        hi = self.new[1] - self.old[1]
        return (
            f"joint {self.joint!r} range {self.verdict}: [{self.old[0]:.10g}, {self.old[1]:.10g}] "
            f"-> [{self.new[0]:.10g}, {self.new[1]:.10g}] {self.unit} (lower {lo:+.3g}, "
            f"upper {hi:+.3g})"
        )


@dataclass(frozen=True)
class TcpEffect:
    """The largest effect of a kinematic change on the TCP over joint values in both ranges.

    Attributes:
        position: largest TCP displacement [m].
        position_q: (n,) where it happens [rad or m].
        rotation: largest TCP turn [rad].
        rotation_q: (n,) where it happens.
        samples: configurations sampled (before the local refinement).
        ranges: the joint ranges that moved.
        comparable: False when the two chains have different joints (no common q).
    """

    position: float
    position_q: np.ndarray
    rotation: float
    rotation_q: np.ndarray
    samples: int
    ranges: tuple[RangeChange, ...]
    comparable: bool = True

    @property
    def moves_tcp(self) -> bool:
        """Whether the TCP pose changes by more than the gate's tolerance anywhere in the sample."""
        return self.position > GATE.translation or self.rotation > GATE.rotation

    def __str__(self) -> str:
        ranges = self.ranges if self.comparable else ()
        return "\n".join([f"TCP effect: {self.headline()}", *map(str, ranges)])

    def headline(self) -> str:
        """The effect in a sentence (without the ranges that moved)."""
        if not self.comparable:
            return "not computed, the two chains have different joints"
        moves = _upto("move", self.position, "m", self.position_q, GATE.translation)
        turns = _upto("turn", self.rotation, "rad", self.rotation_q, GATE.rotation)
        return (
            f"the TCP {moves} and {turns} over {self.samples} joint configurations inside "
            "both ranges"
        )

    def to_json(self) -> dict[str, object]:
        """The effect as JSON-ready fields."""
        return {
            "comparable": self.comparable,
            "position_m": self.position,
            "position_q": [float(v) for v in self.position_q],
            "rotation_rad": self.rotation,
            "rotation_q": [float(v) for v in self.rotation_q],
            "samples": self.samples,
            "ranges": [
                {
                    "joint": r.joint,
                    "verdict": r.verdict,
                    "old": [_finite(v) for v in r.old],
                    "new": [_finite(v) for v in r.new],
                    "unit": r.unit,
                }
                for r in self.ranges
            ],
        }


@dataclass(frozen=True, eq=False)
class TcpSample:
    """How far a change moves and turns the TCP at each configuration of a sample.

    Attributes:
        q: (N, n) joint values inside both chains' ranges [rad or m].
        moved: (N,) TCP displacement at each [m].
        turned: (N,) TCP turn at each [rad].
    """

    q: np.ndarray
    moved: np.ndarray
    turned: np.ndarray


def tcp_sample(
    old: KinematicSpec,
    new: KinematicSpec,
    *,
    samples: int = SAMPLES,
    rng: np.random.Generator | None = None,
) -> TcpSample:
    """The TCP's displacement and turn between two chains of the same joints, sampled.

    Args:
        old: the spec before.
        new: the spec after (the same joint names as ``old``).
        samples: joint configurations to draw inside both ranges.
        rng: the generator to draw them with (default: a fixed seed, :func:`tcp_effect`'s).
    """
    rng = rng or np.random.default_rng(0)
    lower, upper = _common_bounds(old, new)
    q = rng.uniform(lower, upper, size=(samples, old.n_joints))
    a, b = HandFK(old).forward(q), HandFK(new).forward(q)
    return TcpSample(q, *pose_differences(a, b))


def tcp_effect(
    old: KinematicSpec,
    new: KinematicSpec,
    *,
    samples: int = SAMPLES,
    rng: np.random.Generator | None = None,
) -> TcpEffect:
    """The effect on the TCP of changing ``old`` into ``new``.

    Args:
        old: the spec before (e.g. the reviewed one).
        new: the spec after.
        samples: joint configurations to draw inside both ranges.
        rng: the generator to draw them with (default: a fixed seed, so the figure is
            reproducible).

    Returns:
        The effect; ``comparable`` is False when the joints' names differ.
    """
    ranges = _range_changes(old, new)
    zero = np.zeros(old.n_joints)
    if old.joint_names != new.joint_names:
        return TcpEffect(0.0, zero, 0.0, zero, 0, ranges, comparable=False)
    sample = tcp_sample(old, new, samples=samples, rng=rng)
    bounds = list(zip(*_common_bounds(old, new), strict=True))
    before, after = HandFK(old).forward, HandFK(new).forward

    def largest(k: int, values: np.ndarray) -> tuple[float, np.ndarray]:
        """The largest gap ``k`` (0: moved [m], 1: turned [rad]), refined from its worst sample."""
        start = sample.q[int(np.argmax(values))]
        result = minimize(
            lambda x: -float(pose_differences(before(x[None]), after(x[None]))[k][0]),
            start,
            method="L-BFGS-B",
            bounds=bounds,
            # A refinement of the sample's worst, not a global search: a few dozen steps suffice.
            options={"maxiter": REFINE_STEPS, "maxfun": 10 * REFINE_STEPS},
        )
        best = float(-result.fun)
        if best > float(values.max()):
            return best, np.asarray(result.x)
        return float(values.max()), start

    position, rotation = largest(0, sample.moved), largest(1, sample.turned)
    return TcpEffect(*position, *rotation, samples, ranges)


def _common_bounds(old: KinematicSpec, new: KinematicSpec) -> tuple[np.ndarray, np.ndarray]:
    """Sampling bounds inside both ranges (the old ones where the two do not overlap)."""
    lo_old, hi_old = old.finite_bounds()
    lo_new, hi_new = new.finite_bounds()
    lower, upper = np.maximum(lo_old, lo_new), np.minimum(hi_old, hi_new)
    apart = lower > upper
    return np.where(apart, lo_old, lower), np.where(apart, hi_old, upper)


def _range_changes(old: KinematicSpec, new: KinematicSpec) -> tuple[RangeChange, ...]:
    out, names = [], new.joint_names
    for k, joint in enumerate(old.joints):
        if joint.name not in names:
            continue
        m = names.index(joint.name)
        before = (float(old.lower[k]), float(old.upper[k]))
        after = (float(new.lower[m]), float(new.upper[m]))
        with np.errstate(invalid="ignore"):
            gaps = [0.0 if a == b else abs(a - b) for a, b in zip(before, after, strict=True)]
        if max(gaps) > GATE.range:
            unit = "rad" if joint.type is JointType.HINGE else "m"
            out.append(RangeChange(joint.name, before, after, unit))
    return tuple(out)


def _upto(verb: str, value: float, unit: str, q: np.ndarray, tolerance: float) -> str:
    """``moves up to 0.1 m (at q = [...])``, or ``does not move`` within the gate's tolerance."""
    if value > tolerance:
        return f"{verb}s up to {value:.3g} {unit} (at q = [{', '.join(f'{v:.4g}' for v in q)}])"
    return f"does not {verb}"


def _finite(value: float) -> float | None:
    return value if np.isfinite(value) else None
