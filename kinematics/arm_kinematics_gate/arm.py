"""One arm loaded once: its compiled model, its chain, its reviewed spec and the three FKs."""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property
from pathlib import Path

from mujoco import MjModel

from arm_kinematics_gate.config import ArmConfig
from arm_kinematics_gate.errors import SpecFormatError
from arm_kinematics_gate.fk.hand import HandFK
from arm_kinematics_gate.fk.ikpy_fk import IkpyArm
from arm_kinematics_gate.fk.mujoco_fk import MujocoArm
from arm_kinematics_gate.model.extract import extract_spec, load_model
from arm_kinematics_gate.model.spec_file import SpecFile, read_spec_file
from arm_kinematics_gate.model.types import KinematicSpec


@dataclass(frozen=True)
class Arm:
    """An MJCF arm compiled by MuJoCo, its chain extracted; each FK back end built on first use.

    Attributes:
        mjcf: the MJCF file.
        model: MuJoCo's compiled model.
        spec: the chain from the world to the end effector, extracted from ``model``.
        reviewed: the reviewed spec file the arm was configured by, or None.
        name: the arm's short name (test ids and reports carry it); the MJCF's stem by default.
    """

    mjcf: Path
    model: MjModel
    spec: KinematicSpec
    reviewed: SpecFile | None = None
    name: str = ""

    def __post_init__(self) -> None:
        if not self.name:
            object.__setattr__(self, "name", self.mjcf.stem)

    @cached_property
    def hand(self) -> HandFK:
        """Hand-written numpy FK of ``spec``."""
        return HandFK(self.spec)

    @cached_property
    def mujoco(self) -> MujocoArm:
        """MuJoCo FK and Jacobian of ``spec`` on ``model``."""
        return MujocoArm(self.model, self.spec)

    @cached_property
    def ikpy(self) -> IkpyArm:
        """ikpy chain of ``spec``."""
        return IkpyArm(self.spec)

    @classmethod
    def load(cls, mjcf: str | Path, end_effector: str) -> Arm:
        """Compile ``mjcf`` and extract the chain to ``end_effector`` (site or body name).

        Raises:
            KinematicsError: the MJCF does not compile, or names no such serial chain.
        """
        return cls.from_model(load_model(Path(mjcf)), end_effector, mjcf=mjcf)

    @classmethod
    def from_model(cls, model: MjModel, end_effector: str, *, mjcf: str | Path = "<model>") -> Arm:
        """The arm of an already compiled model (e.g. from ``MjModel.from_xml_string``).

        Args:
            model: compiled model.
            end_effector: site or body name.
            mjcf: where the model came from, for messages and reports.
        """
        path = Path(mjcf)
        return cls(path, model, extract_spec(model, end_effector, source=path))

    @classmethod
    def configured(cls, config: ArmConfig) -> Arm:
        """The arm a configuration names: its spec file read, its MJCF compiled, its chain.

        The MJCF and end effector are the configuration's, else the spec file's.

        Raises:
            SpecFormatError: the spec file is missing or malformed, or names no MJCF file.
            KinematicsError: see :meth:`load`.
        """
        reviewed = None if config.spec is None else read_spec_file(config.spec)
        mjcf = config.mjcf or (None if reviewed is None else reviewed.mjcf)
        if mjcf is None:
            # Only a spec can leave the MJCF open: an arm without one names its MJCF.
            raise SpecFormatError(
                str(config.spec),
                "mjcf",
                f"arm {config.name!r}: the spec names no MJCF file; regenerate it with "
                "`kinematics init MJCF --ee NAME --force` or pass --mjcf",
            )
        end_effector = config.end_effector or (reviewed.spec.end_effector if reviewed else "")
        return replace(cls.load(mjcf, end_effector), reviewed=reviewed, name=config.name)
