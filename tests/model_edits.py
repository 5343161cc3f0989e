"""Edits of a copy of the CX4 model through ``mujoco.MjSpec`` (never by rewriting XML text).

Each edit is made by meaning, relative to whatever form the model is written in: a turn is
composed with the element's orientation as MuJoCo resolves it (quat, euler, axisangle, ...),
a limit or reference is shifted in the model's own angle unit, an offset is added to the
element's own. None assumes the model's text.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import mujoco
import numpy as np

from arm_kinematics_gate.model.extract import extract_spec
from arm_kinematics_gate.model.types import KinematicSpec
from tests.arms import CX4_MJCF
from tests.gate_rewrites import angle_unit, axis_quat, quat_mul, rotation_of, set_quat

Edit = Callable[[mujoco.MjSpec], None]


def shift_body(name: str, delta: tuple[float, float, float]) -> Edit:
    def edit(s: mujoco.MjSpec) -> None:
        s.body(name).pos = s.body(name).pos + np.asarray(delta)

    return edit


def shift_site(name: str, delta: tuple[float, float, float]) -> Edit:
    def edit(s: mujoco.MjSpec) -> None:
        s.site(name).pos = s.site(name).pos + np.asarray(delta)

    return edit


def turn_body(name: str, angle_deg: float, axis: tuple[float, float, float]) -> Edit:
    """Turn a body about ``axis`` (in its own frame), whatever form its orientation has."""

    def edit(s: mujoco.MjSpec) -> None:
        body = s.body(name)
        turn = axis_quat(np.asarray(axis, float), math.radians(angle_deg))
        set_quat(body, quat_mul(rotation_of(s, body), turn))

    return edit


def shift_limit(joint: str, *, upper: bool, delta_rad: float) -> Edit:
    """Move one end of a hinge's range by ``delta_rad``, in the model's own angle unit."""

    def edit(s: mujoco.MjSpec) -> None:
        limits = np.array(s.joint(joint).range, dtype=float)
        limits[int(upper)] += delta_rad * angle_unit(s)
        s.joint(joint).range = limits

    return edit


def shift_reference(joint: str, delta_rad: float) -> Edit:
    """Move a hinge's ``ref`` by ``delta_rad``, in the model's own angle unit."""

    def edit(s: mujoco.MjSpec) -> None:
        s.joint(joint).ref += delta_rad * angle_unit(s)

    return edit


def set_attr(kind: str, name: str, attr: str, value: object) -> Edit:
    def edit(s: mujoco.MjSpec) -> None:
        setattr(getattr(s, kind)(name), attr, value)

    return edit


def written_in_degrees() -> bool:
    """Whether the CX4 model writes its angles in degrees (MJCF's default) or radians."""
    return bool(edited().compiler.degree)


def lose_angle_unit(s: mujoco.MjSpec) -> None:
    # As if the file lost (or gained) its <compiler angle>: every angle is read in the other
    # unit, unconverted.
    s.compiler.degree = not s.compiler.degree


def delete_site(s: mujoco.MjSpec) -> None:
    s.delete(s.site("end_effector"))


def add_visual_geom(s: mujoco.MjSpec) -> None:
    geom = s.body("link3").add_geom()
    geom.name = "decoration"
    geom.type = mujoco.mjtGeom.mjGEOM_SPHERE
    geom.size = [0.03, 0, 0]
    geom.pos = [-0.1, 0, 0.02]
    geom.contype = 0
    geom.conaffinity = 0
    geom.group = 2


def edited(edit: Edit | None = None) -> mujoco.MjSpec:
    spec = mujoco.MjSpec.from_file(str(CX4_MJCF))
    if edit is not None:
        edit(spec)
    return spec


def edited_spec(edit: Edit) -> KinematicSpec:
    return extract_spec(edited(edit).compile(), "end_effector")


def write_copy(path: Path, edit: Edit | None = None) -> Path:
    path.write_text(edited(edit).to_xml(), encoding="utf-8")
    return path


def edit_in_place(mjcf: Path, edit: Edit) -> None:
    """Apply an edit to an MJCF file through MjSpec and save it over itself at full precision.

    ``savecompiled = False``: MuJoCo writes the authored form with every float exact (its
    default writes 6 significant digits, itself a kinematic change).
    """
    spec = mujoco.MjSpec.from_file(str(mjcf))
    spec.compiler.savecompiled = False
    edit(spec)
    mjcf.write_text(spec.to_xml(), encoding="utf-8")
