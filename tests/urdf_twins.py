"""The URDF twins of the Menagerie arms (tests/models/urdf) and edits of copies of them."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Callable
from pathlib import Path

from arm_kinematics_gate.model.extract import extract_spec, load_model
from arm_kinematics_gate.model.spec_file import relative_mjcf, spec_to_toml
from arm_kinematics_gate.model.twin import Origin, UrdfTwin
from tests.arms import ROOT, THIRD_PARTY

URDF = ROOT / "tests" / "models" / "urdf"
UR5E_URDF = URDF / "ur_description" / "ur5e.urdf"
FER_URDF = URDF / "franka_description" / "fer.urdf"
# franka_description names the Panda's joints fer_joint1..7, Menagerie joint1..7.
PANDA_JOINTS = tuple((f"joint{i}", f"fer_joint{i}") for i in range(1, 8))
# The URDF's base_link is REP-103's, the MJCF's world the UR controller's: pi about z apart.
UR5E_BASE = (0.0, 0.0, 0.0, 0.0, 0.0, math.pi)

JointEdit = Callable[[ET.Element], None]
PANDA = THIRD_PARTY / "franka_emika_panda" / "panda_nohand_kinematic.xml"
# The spec fields naming the Panda's twin to fer_link7 (it matches the MJCF's link7).
PANDA_TWIN_FIELDS = (
    f'urdf = "{FER_URDF}"\nurdf_tip = "fer_link7"\nurdf_joints = {{ '
    + ", ".join(f'{m} = "{u}"' for m, u in PANDA_JOINTS)
    + " }\n"
)


def twin_spec(path: Path, extra: str) -> Path:
    """A spec of the Panda to link7 with ``extra`` top-level fields (a URDF twin's)."""
    spec = extract_spec(load_model(PANDA), "link7")
    text = spec_to_toml(spec, mjcf=relative_mjcf(PANDA, path))
    head, sep, frames = text.partition("\n[[frame]]")
    path.write_text(head + "\n" + extra + sep + frames, encoding="utf-8")
    return path


def panda_twin(
    urdf: Path = FER_URDF, tip: str = "fer_link7", tool: Origin | None = None
) -> UrdfTwin:
    """The Panda's URDF twin (joint names mapped), to ``tip``."""
    return UrdfTwin(urdf=urdf, tip=tip, joints=PANDA_JOINTS, tool=tool)


def edited_urdf(path: Path, joint: str, edit: JointEdit, source: Path = FER_URDF) -> Path:
    """A copy of ``source`` with one joint element edited (through ElementTree, not text)."""
    tree = ET.parse(source)
    # Top-level joints only: a <transmission> names its joint in a <joint> element too.
    (element,) = [j for j in tree.getroot().findall("joint") if j.get("name") == joint]
    edit(element)
    tree.write(path, encoding="unicode")
    return path


def set_child(tag: str, attribute: str, value: str) -> JointEdit:
    """Set ``<tag attribute=value>`` inside a joint (origin xyz/rpy, axis xyz, limit upper)."""

    def edit(joint: ET.Element) -> None:
        child = joint.find(tag)
        if child is None:
            child = ET.SubElement(joint, tag)
        child.set(attribute, value)

    return edit
