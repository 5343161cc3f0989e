"""Figures of a verification report, drawn with matplotlib's Agg canvas into PNG bytes.

Each figure gets its own ``FigureCanvasAgg``: the backend is chosen explicitly per figure, so
nothing here calls ``matplotlib.use`` or touches pyplot's global state, and importing this
module has no side effect. Drawing needs no display.
"""

from __future__ import annotations

import io
import json
import warnings
from collections.abc import Sequence
from typing import cast

import numpy as np
import numpy.typing as npt
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from mpl_toolkits.mplot3d.axes3d import Axes3D

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.model.types import JointType, KinematicSpec
from arm_kinematics_gate.verify.junit import JUMP_PATH_PROPERTY, Check

DPI = 100


def sample_pose(spec: KinematicSpec) -> np.ndarray:
    """(n,) middle of every joint's range [rad or m]; 0 for an unlimited joint."""
    lower, upper = spec.finite_bounds()  # symmetric stand-ins for unlimited joints: middle 0
    return (lower + upper) / 2


def chain_figure(arm: Arm, q: npt.ArrayLike) -> Figure:
    """The ikpy chain drawn at joint values ``q`` (n,), with MuJoCo's end effector marked.

    The ikpy drawing (``Chain.plot``) and MuJoCo's end-effector point are independent FKs; at
    round-off agreement the marker sits on the chain's last node.
    """
    q = arm.spec.check_q(q).reshape(arm.spec.n_joints)
    fig = Figure(figsize=(6.4, 6.4), dpi=DPI)
    FigureCanvasAgg(fig)
    ax = cast(Axes3D, fig.add_subplot(projection="3d"))
    with warnings.catch_warnings():
        # ikpy passes the chain's colour to scatter() as ``c``; matplotlib warns that an RGB
        # tuple could be read as values to colour-map. It is one colour, drawn as meant.
        warnings.filterwarnings(
            "ignore",
            message=r"\*c\* argument looks like a single numeric RGB",
            category=UserWarning,
        )
        arm.ikpy.chain.plot(arm.ikpy.to_full(q), ax)
    tcp = arm.mujoco.position(q)
    ax.scatter([tcp[0]], [tcp[1]], [tcp[2]], marker="*", s=200, color="red", label="MuJoCo TCP")
    nodes = arm.ikpy.chain.forward_kinematics(arm.ikpy.to_full(q), full_kinematics=True)
    points = np.vstack([[0.0, 0.0, 0.0], np.array(nodes)[:, :3, 3], tcp])
    _equal_axes(ax, points)
    degrees = ", ".join(
        f"{np.degrees(v):.0f}" if j.type is JointType.HINGE else f"{v:.3g} m"
        for v, j in zip(q, arm.spec.joints, strict=True)
    )
    ax.set_title(f"{arm.spec.model}: ikpy chain at q = ({degrees}) deg")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.legend(loc="upper left")
    return fig


def joint_path_figure(path_q: npt.ArrayLike, spec: KinematicSpec) -> Figure:
    """Joint values along a trajectory: one line per joint over the waypoint index.

    Args:
        path_q: (m, n) joint values at m waypoints [rad or m].
        spec: the chain (joint names and types).

    Returns:
        The figure; hinges are drawn in degrees, slides in millimetres.
    """
    q = np.atleast_2d(spec.check_q(path_q))
    fig = Figure(figsize=(8.0, 4.5), dpi=DPI)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    steps = np.arange(q.shape[0])
    for column, joint in enumerate(spec.joints):
        hinge = joint.type is JointType.HINGE
        values = np.degrees(q[:, column]) if hinge else 1000 * q[:, column]
        ax.plot(steps, values, marker=".", label=f"{joint.name} [{'deg' if hinge else 'mm'}]")
    units = sorted({"deg" if j.type is JointType.HINGE else "mm" for j in spec.joints})
    ax.set_xlabel("waypoint")
    ax.set_ylabel(f"joint value [{' or '.join(units)}]")
    ax.set_title(f"{spec.model}: joint values along the jump-test path")
    ax.grid(True, alpha=0.3)
    # Outside the axes: inside, the legend hides some of the lines it names.
    ax.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize="small")
    fig.subplots_adjust(right=0.8)
    return fig


def recorded_path(checks: Sequence[Check], n_joints: int) -> np.ndarray | None:
    """The (m, n) waypoints the first check recorded as :data:`JUMP_PATH_PROPERTY`, or None.

    A value that is not a JSON list of n-vectors is ignored (a plot is not a check).
    """
    for check in checks:
        value = check.get(JUMP_PATH_PROPERTY)
        if value is None:
            continue
        try:
            q = np.asarray(json.loads(value), dtype=float)
        except (ValueError, TypeError):
            continue
        if q.ndim == 2 and q.shape[0] > 0 and q.shape[1] == n_joints:
            return q
    return None


def png_bytes(fig: Figure) -> bytes:
    """The figure rendered as a PNG."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    return buffer.getvalue()


def _equal_axes(ax: Axes3D, points: np.ndarray) -> None:
    """Same scale on x, y and z, so link lengths and angles look true."""
    low, high = points.min(axis=0), points.max(axis=0)
    centre = (low + high) / 2
    # 10 % margin; 1 mm floor so a degenerate (single-point) drawing still has axes.
    half = 1.1 * max(float(np.max(high - low)) / 2, 1e-3)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
