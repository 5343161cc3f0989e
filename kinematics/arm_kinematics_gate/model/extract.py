"""Extract a :class:`~arm_kinematics_gate.model.types.KinematicSpec` from any MJCF serial arm.

MuJoCo's compiler is the only MJCF reader: default classes, angle units, ``euler``/``axisangle``
frames and unnormalised quaternions are all resolved by ``mujoco.MjModel`` before we look.
Rotations follow the quaternion sign rule of :mod:`arm_kinematics_gate.model.canonical` (``q`` and
``-q`` are one rotation; the extractor keeps the one with ``w > 0``), so a body written with
a negated quaternion gives the same spec; values are otherwise MuJoCo's, unrounded.
The extractor walks the compiled model from the end effector up to the world; branches off
that path (gripper fingers, cameras, other objects) are simply not visited.
"""

from __future__ import annotations

import re
from pathlib import Path

import mujoco

from arm_kinematics_gate.errors import (
    AmbiguousEndEffectorError,
    ModelLoadError,
    UnknownEndEffectorError,
    UnsupportedChainError,
)
from arm_kinematics_gate.model.canonical import fix_sign
from arm_kinematics_gate.model.types import Frame, FrameKind, Joint, JointType, KinematicSpec, vec3

_JOINT_TYPES = {
    mujoco.mjtJoint.mjJNT_HINGE: JointType.HINGE,
    mujoco.mjtJoint.mjJNT_SLIDE: JointType.SLIDE,
}
_OBJECTS = {FrameKind.BODY: mujoco.mjtObj.mjOBJ_BODY, FrameKind.SITE: mujoco.mjtObj.mjOBJ_SITE}


def load_model(path: str | Path) -> mujoco.MjModel:
    """Compile an MJCF file.

    Args:
        path: MJCF file; meshes and includes resolve relative to it, as MuJoCo does.

    Raises:
        ModelLoadError: the file is missing, a directory, or MuJoCo rejects it (its message is
            kept).
    """
    p = Path(path)
    if not p.exists():
        raise ModelLoadError(p, "no such file")
    if p.is_dir():
        raise ModelLoadError(p, "is a directory, not an MJCF file")
    try:
        return mujoco.MjModel.from_xml_path(str(p))
    except ValueError as exc:
        raise ModelLoadError(p, str(exc) or "MuJoCo rejected the file") from None


def model_name(model: mujoco.MjModel) -> str:
    """The ``<mujoco model="...">`` name of a compiled model."""
    raw = bytes(model.names)
    return raw[: raw.index(b"\0")].decode()


def resolve_end_effector(
    model: mujoco.MjModel, end_effector: str, *, source: str | Path | None = None
) -> tuple[FrameKind, int]:
    """Find the end effector by name: a site or a body (prefix ``site:`` / ``body:`` to choose).

    Returns:
        The kind and MuJoCo id of the end effector.

    Raises:
        UnknownEndEffectorError: no such site or body (the message lists those that exist).
        AmbiguousEndEffectorError: the name is both a site and a body and has no prefix.
    """
    prefix, sep, rest = end_effector.partition(":")
    if sep and prefix in {k.value for k in FrameKind}:
        kinds, name = [FrameKind(prefix)], rest
    else:
        kinds, name = list(FrameKind), end_effector
    ids = {kind: element_id(model, _OBJECTS[kind], name) for kind in kinds}
    # Body 0 is the world, never an end effector.
    found = [(k, i) for k, i in ids.items() if i >= 0 and not (k is FrameKind.BODY and i == 0)]
    if not found:
        site, body = mujoco.mjtObj.mjOBJ_SITE, mujoco.mjtObj.mjOBJ_BODY
        raise UnknownEndEffectorError(
            end_effector,
            sites=[element_name(model, site, i) for i in range(model.nsite)],
            bodies=[element_name(model, body, i) for i in range(1, model.nbody)],
            source=source,
        )
    if len(found) > 1:
        raise AmbiguousEndEffectorError(name)
    return found[0]


_KINDS = {
    mujoco.mjtObj.mjOBJ_BODY: "body",
    mujoco.mjtObj.mjOBJ_JOINT: "joint",
    mujoco.mjtObj.mjOBJ_SITE: "site",
}


def element_name(model: mujoco.MjModel, obj: mujoco.mjtObj, index: int) -> str:
    """A body, joint or site's MJCF name; ``<kind index>`` for an unnamed one.

    The synthetic names are stable for a given model, so specs, diffs and errors can point at
    unnamed elements, and :func:`element_id` finds them again.
    """
    return mujoco.mj_id2name(model, obj, index) or f"<{_KINDS[obj]} {index}>"


def element_id(model: mujoco.MjModel, obj: mujoco.mjtObj, name: str) -> int:
    """The id of a body, joint or site by name or synthetic name, or -1 if there is none."""
    found = int(mujoco.mj_name2id(model, obj, name))
    if found >= 0:
        return found
    match = re.fullmatch(rf"<{_KINDS[obj]} (\d+)>", name)
    count = {"body": model.nbody, "joint": model.njnt, "site": model.nsite}[_KINDS[obj]]
    if match and int(match[1]) < count and not mujoco.mj_id2name(model, obj, int(match[1])):
        return int(match[1])
    return -1


def extract_spec(
    model: mujoco.MjModel, end_effector: str, *, source: str | Path | None = None
) -> KinematicSpec:
    """Extract the serial chain from the world to an end effector.

    Args:
        model: compiled MuJoCo model.
        end_effector: site or body name (``site:NAME`` / ``body:NAME`` when both exist).
        source: the MJCF file, named in error messages.

    Returns:
        The spec, frames ordered from the world's child to the end effector.

    Raises:
        UnknownEndEffectorError, AmbiguousEndEffectorError: see :func:`resolve_end_effector`.
        UnsupportedChainError: a ball or free joint on the path, or no joint at all.
    """
    kind, obj_id = resolve_end_effector(model, end_effector, source=source)
    frames: list[Frame] = []
    if kind is FrameKind.SITE:
        frames.append(
            Frame(
                name=element_name(model, mujoco.mjtObj.mjOBJ_SITE, obj_id),
                kind=FrameKind.SITE,
                translation=vec3(model.site_pos[obj_id]),
                rotation=fix_sign(model.site_quat[obj_id]),
            )
        )
        body = int(model.site_bodyid[obj_id])
    else:
        body = obj_id
    while body != 0:
        frames.append(_body_frame(model, body, source))
        body = int(model.body_parentid[body])
    frames.reverse()
    spec = KinematicSpec(
        model=model_name(model), end_effector=frames[-1].name, frames=tuple(frames)
    )
    if spec.n_joints == 0:
        raise UnsupportedChainError(
            f"no joint between the world and end effector {spec.end_effector!r} "
            f"in model {spec.model!r}",
            source=source,
        )
    return spec


def _body_frame(model: mujoco.MjModel, body: int, source: str | Path | None) -> Frame:
    name = element_name(model, mujoco.mjtObj.mjOBJ_BODY, body)
    joints = []
    start = int(model.body_jntadr[body])
    for jid in range(start, start + int(model.body_jntnum[body])):
        jtype = mujoco.mjtJoint(int(model.jnt_type[jid]))
        jname = element_name(model, mujoco.mjtObj.mjOBJ_JOINT, jid)
        if jtype not in _JOINT_TYPES:
            raise UnsupportedChainError(
                f"joint {jname!r} in body {name!r} is a "
                f"{jtype.name.removeprefix('mjJNT_').lower()} joint",
                supported=[t.value for t in JointType],
                source=source,
            )
        lo, hi = (float(v) for v in model.jnt_range[jid])
        joints.append(
            Joint(
                name=jname,
                type=_JOINT_TYPES[jtype],
                axis=vec3(model.jnt_axis[jid]),
                anchor=vec3(model.jnt_pos[jid]),
                range=(lo, hi) if model.jnt_limited[jid] else None,
                reference=float(model.qpos0[model.jnt_qposadr[jid]]),
            )
        )
    return Frame(
        name=name,
        kind=FrameKind.BODY,
        translation=vec3(model.body_pos[body]),
        rotation=fix_sign(model.body_quat[body]),
        joints=tuple(joints),
    )
