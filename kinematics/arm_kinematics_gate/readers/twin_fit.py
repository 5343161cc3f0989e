"""A URDF twin's constant base and tool transforms, fitted for ``kinematics init`` and snapped.

A twin's frames often differ from the MJCF's by a constant transform: its root link is not the
MJCF's world (REP-103's base_link against a controller's), or its tip link is turned from the
end effector (a quarter turn between a URDF's tool frame and an MJCF site). The comparison
already fits both when the twin disagrees (:func:`~arm_kinematics_gate.readers.measure.measure`);
``init`` writes them as ``urdf_base``/``urdf_tool``, each snapped to the clean value within the
twin's tolerance of it (a whole quarter turn, the fewest decimals), provided the twin then agrees
with MuJoCo, and says so in a comment above each, for the user to review.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.model.sampling import uniform_configs
from arm_kinematics_gate.model.spec_file import relative_mjcf
from arm_kinematics_gate.model.twin import Origin, TwinFields, UrdfTwin
from arm_kinematics_gate.readers.chain import Tolerance, xyz_rpy
from arm_kinematics_gate.readers.measure import ReaderReport, measure
from arm_kinematics_gate.readers.reference import MujocoReference
from arm_kinematics_gate.readers.text import describe_transform, is_rotation
from arm_kinematics_gate.readers.urdf import IkpyUrdfReading
from arm_kinematics_gate.transforms import rotation_angle

# Configurations the twin is compared at (a fixed sample, as the readers' proofs).
SAMPLES = 64
_QUARTER = math.pi / 2


def twin_fields(arm: Arm, twin: UrdfTwin, spec_path: Path) -> tuple[TwinFields, list[str]]:
    """The spec fields of a twin, with the base and tool transforms it needs fitted.

    Args:
        arm: the arm as MuJoCo reads it.
        twin: the twin as given (its ``base`` and ``tool`` are fitted anew).
        spec_path: the spec file the fields go into (``urdf`` is written relative to it).

    Returns:
        The fields, and lines telling the user what was fitted and whether the twin agrees.

    Raises:
        UrdfError, ReaderMismatchError: the URDF is unreadable or its joints do not match.
    """
    reference = MujocoReference(arm)
    q = uniform_configs(arm.spec, np.random.default_rng(0), SAMPLES)
    twin = replace(twin, base=None, tool=None)
    report = measure(IkpyUrdfReading(arm, twin), reference, q)
    notes: tuple[tuple[str, str], ...] = ()
    fit = report.fit
    if fit is not None and fit.fits:
        for snap in (True, False):  # snapped if the twin still agrees so, else as fitted
            base, tool = (
                _snapped(m, report.tolerance) if snap else m for m in (fit.base, fit.tool)
            )
            candidate = replace(twin, base=_origin(base), tool=_origin(tool))
            checked = measure(IkpyUrdfReading(arm, candidate), reference, q)
            if checked.agrees:
                how = "snapped to the clean value within tolerance" if snap else "as fitted"
                fitted = (("urdf_base", base, candidate.base), ("urdf_tool", tool, candidate.tool))
                notes = tuple(
                    (key, f"fitted by kinematics init: {describe_transform(m)}, {how}; review it")
                    for key, m, value in fitted
                    if value is not None
                )
                twin, report = candidate, checked
                break
    fields = TwinFields(relative_mjcf(twin.urdf, spec_path), twin, notes)
    return fields, [*(f"{key}: {note}" for key, note in notes), _verdict(report, spec_path)]


def _verdict(report: ReaderReport, spec_path: Path) -> str:
    """Whether the twin (with its fitted transforms) agrees with MuJoCo, for the terminal."""
    tol = report.tolerance
    to = f"to {tol.position:g} m, {tol.rotation:g} rad"
    worst = f"worst {report.worst_position:.3g} m, {report.worst_rotation:.3g} rad"
    if report.agrees:
        return f"the URDF twin agrees with the MJCF {to} ({worst})"
    return (
        f"the URDF twin does NOT agree with the MJCF {to} ({worst}), beyond a constant base and "
        f"tool transform: `kinematics readers {spec_path}` says where; an exporter that rounds "
        "declares what it keeps with --tolerance M RAD"
    )


def _snapped(pose: np.ndarray, tol: Tolerance) -> np.ndarray:
    """The (4, 4) transform snapped where within tolerance: whole quarter turns, few decimals."""
    out = pose.copy()
    clean = np.round(pose[:3, :3])
    if is_rotation(clean) and float(rotation_angle(clean, pose[:3, :3])) <= tol.rotation:
        out[:3, :3] = clean
    # Each component within half the tolerance: the three together stay within it.
    out[:3, 3] = [_fewest_decimals(float(v), tol.position / 2) for v in pose[:3, 3]]
    return out


def _fewest_decimals(value: float, tolerance: float) -> float:
    """``value`` rounded to the fewest decimals that stay within ``tolerance`` of it."""
    # + 0.0: no negative zero.
    return (
        next((r for d in range(17) if abs((r := round(value, d)) - value) <= tolerance), value)
        + 0.0
    )


def _origin(pose: np.ndarray) -> Origin | None:
    """A (4, 4) transform as x y z roll pitch yaw [m, rad]; None for the identity."""
    if np.array_equal(pose, np.eye(4)):
        return None
    x, y, z, *rpy = xyz_rpy(pose)
    # A whole quarter turn written as the float nearest it, not its round-off.
    roll, pitch, yaw = (
        round(a / _QUARTER) * _QUARTER if abs(a - round(a / _QUARTER) * _QUARTER) < 1e-12 else a
        for a in rpy
    )
    return (x, y, z, roll, pitch, yaw)
