"""One arm loaded once: its compiled model, spec, and the three forward kinematics."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from mujoco import MjModel

from arm_kinematics_gate.fk.hand import HandFK
from arm_kinematics_gate.fk.ikpy_fk import IkpyArm
from arm_kinematics_gate.fk.mujoco_fk import MujocoArm
from arm_kinematics_gate.model.extract import extract_spec, load_model
from arm_kinematics_gate.model.types import KinematicSpec


@dataclass(frozen=True)
class Arm:
    """An MJCF arm with its chain extracted and every FK back end built.

    Attributes:
        mjcf: the MJCF file.
        model: MuJoCo's compiled model.
        spec: the chain from the world to the end effector, extracted from ``model``.
        hand: hand-written numpy FK of ``spec``.
        mujoco: MuJoCo FK and Jacobian of ``spec`` on ``model``.
        ikpy: ikpy chain of ``spec``.
    """

    mjcf: Path
    model: MjModel
    spec: KinematicSpec
    hand: HandFK
    mujoco: MujocoArm
    ikpy: IkpyArm

    @classmethod
    def load(cls, mjcf: str | Path, end_effector: str) -> Arm:
        """Compile ``mjcf`` and extract the chain to ``end_effector`` (site or body name).

        Raises:
            KinematicsError: see :func:`~arm_kinematics_gate.model.extract.load_model` and
                :func:`~arm_kinematics_gate.model.extract.extract_spec`.
        """
        path = Path(mjcf)
        return cls.from_model(load_model(path), end_effector, mjcf=path)

    @classmethod
    def from_model(cls, model: MjModel, end_effector: str, *, mjcf: str | Path = "<model>") -> Arm:
        """The arm of an already compiled model (e.g. from ``MjModel.from_xml_string``).

        Args:
            model: compiled model.
            end_effector: site or body name.
            mjcf: where the model came from, for messages and reports.
        """
        path = Path(mjcf)
        spec = extract_spec(model, end_effector, source=path)
        return cls(
            mjcf=path,
            model=model,
            spec=spec,
            hand=HandFK(spec),
            mujoco=MujocoArm(model, spec),
            ikpy=IkpyArm(spec),
        )
