"""The canonical form of a spec: the same kinematics always give the same reviewed text.

An MJCF can say one thing many ways (``quat`` or ``-quat``, an axis of any length, degrees or
radians, ``euler`` or ``xyaxes``), and MuJoCo's compiler resolves them all to a frame, but
not to the same floats: each route leaves its own round-off, a few units in the 16th digit.
The reviewed spec file must change exactly when the kinematics do, so every value is written
in one form (:func:`canonical_spec`):

- **Rounded to 1e-12** (:data:`DECIMALS` places; metres, radians, unit components): far
  below the gate's 1e-9 tolerance (:class:`~arm_kinematics_gate.model.diff.Tolerances`), so no
  kinematic change is hidden, and far above the compiler's round-off (at most 9.2e-16 over
  the rewrites the self-tests generate on seven arms), so that round-off never shows. Values
  an MJCF writes as decimals with up to 12 places come back as written (``0.176``,
  ``-3.141593``). A value within round-off of a rounding boundary (``k + 0.5`` units of
  1e-12) can still round either way, so two rewrites' texts can differ there: for a value
  that is no such decimal (a component of ``quat="1 1 0 0"`` normalised), about 2e-4 odds.
- **Shortest exact float**: the rounded value is written with ``repr``, the shortest text
  that reads back to the same float, so the file round-trips bit for bit.
- **No negative zero**: ``-0.0`` is written ``0.0``.
- **Unit vectors**: quaternions and joint axes are normalised (MuJoCo's compiler already
  normalises them; a hand-made spec may not be), then rounded.
- **Quaternion sign rule** (:func:`fix_sign`): ``q`` and ``-q`` are the same rotation; the
  canonical one has ``w > 0``, or, when ``w`` is 0, its first non-zero of ``x, y, z``
  positive. The writer applies it after rounding, so a ``w`` of round-off size (a half turn
  written as ``euler``) cannot decide the sign of the text.

Joint axes keep their sign: reversing a hinge's axis reverses the joint, a kinematic change.
The extractor applies the sign rule to the compiled (unrounded) quaternions as well, so the
spec it returns shows every rotation with the sign its file will have; it rounds nothing, so
the FKs built from it keep MuJoCo's exact values.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable

from arm_kinematics_gate.model.types import Frame, KinematicSpec, Quat, Vec3, quat, vec3

# Decimal places every spec value is rounded to: a 1e-12 grid (see the module docstring).
DECIMALS = 12
# A vector on the DECIMALS grid whose norm is this close to 1 is canonical already and not
# normalised again. Rounding a unit vector to DECIMALS places moves its norm by at most 1e-12
# (4 components of at most 5e-13 each, weighted by components summing to at most 2), plus the
# norm's own round-off (1e-15), so a canonical vector read back is never renormalised, and
# canonical_spec(canonical_spec(s)) == canonical_spec(s). Every other vector is normalised.
UNIT_SLACK = 1e-12 + 1e-15


def rounded(value: float) -> float:
    """``value`` rounded to :data:`DECIMALS` places, never ``-0.0``.

    Raises:
        ValueError: ``value`` is not finite.
    """
    if not math.isfinite(value):
        raise ValueError(f"cannot write non-finite {value!r} to a spec")
    # Python's round() of a float to n places is correctly rounded; + 0.0 turns -0.0 into 0.0.
    return round(float(value), DECIMALS) + 0.0


def unit(values: Iterable[float]) -> tuple[float, ...]:
    """``values`` scaled to unit length, unless it is canonical already.

    Canonical: on the 1e-12 grid and unit within :data:`UNIT_SLACK` (what rounding a unit
    vector leaves).

    Raises:
        ValueError: the vector is zero or not finite.
    """
    vector = tuple(float(v) for v in values)
    norm = math.sqrt(math.fsum(v * v for v in vector))
    if not (math.isfinite(norm) and norm > 0):
        raise ValueError(f"cannot make a unit vector of {vector!r}")
    if abs(norm - 1.0) <= UNIT_SLACK and all(v == rounded(v) for v in vector):
        return vector
    return tuple(v / norm for v in vector)


def fix_sign(q: Iterable[float]) -> Quat:
    """The quaternion of the same rotation whose sign follows the rule.

    ``w > 0``; when ``w`` is 0, the first non-zero of ``x, y, z`` is positive. Exact: only
    negates (and writes zeros as ``0.0``).

    Args:
        q: (4,) quaternion (w, x, y, z).
    """
    values = [float(v) for v in q]
    leading = next((v for v in values if v != 0), 0.0)
    sign = -1.0 if leading < 0 else 1.0
    return quat(sign * v + 0.0 for v in values)


def canonical_quat(q: Iterable[float]) -> Quat:
    """A rotation's canonical quaternion: unit, rounded, then the sign rule."""
    return fix_sign([rounded(v) for v in unit(q)])


def canonical_axis(axis: Iterable[float]) -> Vec3:
    """A joint axis's canonical form: unit and rounded (its sign is kept)."""
    return vec3(rounded(v) for v in unit(axis))


def canonical_vec3(values: Iterable[float]) -> Vec3:
    """A position [m] with every component rounded."""
    return vec3(rounded(v) for v in values)


def canonical_frame(frame: Frame) -> Frame:
    """A frame with its pose and its joints' axes, anchors, ranges and references canonical."""
    return dataclasses.replace(
        frame,
        translation=canonical_vec3(frame.translation),
        rotation=canonical_quat(frame.rotation),
        joints=tuple(
            dataclasses.replace(
                j,
                axis=canonical_axis(j.axis),
                anchor=canonical_vec3(j.anchor),
                range=None if j.range is None else (rounded(j.range[0]), rounded(j.range[1])),
                reference=rounded(j.reference),
            )
            for j in frame.joints
        ),
    )


def canonical_spec(spec: KinematicSpec) -> KinematicSpec:
    """The spec with every value in canonical form (what its spec file holds).

    Idempotent; differs from ``spec`` by at most 5e-13 per value (plus the normalisation of
    a non-unit quaternion or axis), so the gate sees no change between the two.

    Raises:
        ValueError: a value is not finite, or a quaternion or axis is zero.
    """
    return dataclasses.replace(spec, frames=tuple(canonical_frame(f) for f in spec.frames))
