"""The arms this project's own tests use: the CX4-A601C and the Menagerie arms beside it."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from arm_kinematics_gate.model.task import TaskTarget, load_task

ROOT = Path(__file__).resolve().parent.parent
CX4_MJCF = ROOT / "models" / "cx4_a601c_simulation.xml"
CX4_SPEC = ROOT / "models" / "cx4_a601c.kinematics.toml"
CX4_TASK = ROOT / "models" / "cx4_a601c.task.toml"
CX4_EE = "end_effector"
# A pinned copy of the CX4 for claims about its exact text (tests/models/README.md).
CX4_PINNED = ROOT / "tests" / "models" / "cx4_a601c_simulation.xml"
THIRD_PARTY = ROOT / "tests" / "models" / "third_party"


@dataclass(frozen=True)
class MenagerieArm:
    """An MJCF file and the end effector to check on it."""

    mjcf: Path
    end_effector: str

    @property
    def id(self) -> str:
        """Test id: file stem and end effector."""
        return f"{self.mjcf.stem}:{self.end_effector}"


# A real 6R arm with no known analytic IK decomposition: its file writes two 180-degree turns to
# six digits, which tilts joint3's axis 7.3e-6 rad off joint2's (tests/test_analytic.py).
ARX_L5 = MenagerieArm(THIRD_PARTY / "arx_l5" / "arx_l5_kinematic.xml", "link6")

# The Menagerie arms the extractor must handle untouched (their traps: tests/models/...).
OTHER_ARMS = (
    MenagerieArm(THIRD_PARTY / "universal_robots_ur5e" / "ur5e_kinematic.xml", "attachment_site"),
    MenagerieArm(
        THIRD_PARTY / "franka_emika_panda" / "panda_nohand_kinematic.xml", "attachment_site"
    ),
    MenagerieArm(THIRD_PARTY / "franka_emika_panda" / "panda_kinematic.xml", "hand"),
    MenagerieArm(THIRD_PARTY / "ufactory_lite6" / "lite6_kinematic.xml", "attachment_site"),
    MenagerieArm(
        THIRD_PARTY / "ufactory_lite6" / "lite6_gripper_narrow_kinematic.xml", "end_effector"
    ),
    MenagerieArm(THIRD_PARTY / "trossen_vx300s" / "vx300s.xml", "pinch"),
    ARX_L5,
)

# Arms from outside Menagerie, of the kinds real repositories hold (their README says which).
PUSHER = MenagerieArm(THIRD_PARTY / "gymnasium_pusher" / "pusher_v5.xml", "tips_arm")
REACHER = MenagerieArm(THIRD_PARTY / "dm_control_reacher" / "reacher.xml", "finger")
MANIPULATOR = MenagerieArm(THIRD_PARTY / "dm_control_manipulator" / "manipulator.xml", "pinch")
JACO = MenagerieArm(THIRD_PARTY / "kinova_jaco" / "jaco_arm.xml", "wristsite")
_BIMANUAL = THIRD_PARTY / "gym_aloha_bimanual" / "bimanual_viperx_transfer_cube.xml"
ALOHA_LEFT = MenagerieArm(_BIMANUAL, "vx300s_left/gripper_link")
ALOHA_RIGHT = MenagerieArm(_BIMANUAL, "vx300s_right/gripper_link")
SO101 = MenagerieArm(THIRD_PARTY / "so101" / "so101_new_calib_kinematic.xml", "gripperframe")
SO_ARM100 = MenagerieArm(THIRD_PARTY / "trs_so_arm100" / "so_arm100_kinematic.xml", "Fixed_Jaw")
SO_ARM100_SCENE = MenagerieArm(THIRD_PARTY / "trs_so_arm100" / "scene_kinematic.xml", "Fixed_Jaw")
REAL_ARMS = (
    PUSHER,
    REACHER,
    MANIPULATOR,
    JACO,
    ALOHA_LEFT,
    ALOHA_RIGHT,
    SO101,
    SO_ARM100,
    SO_ARM100_SCENE,
)

# The CX4 and every Menagerie arm as (test id, MJCF, end effector): the gate's self-tests.
GATE_ARMS = (("cx4", CX4_MJCF, CX4_EE), *((a.id, a.mjcf, a.end_effector) for a in OTHER_ARMS))


def cx4_pick() -> TaskTarget:
    """The CX4 task table's PICK: its position and its gripper-down rotation."""
    return load_task(CX4_TASK).target("pick")
