"""Every bad input is a typed error, shown as one clear line with exit status 2, no traceback.

Each case runs ``arm_kinematics_gate.cli.main`` in this process: an exception other than the ones
the CLI turns into a line would fail the test with its traceback. A few cases also run the real
command in a fresh interpreter, where a traceback would show on stderr.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.cli.main import main
from arm_kinematics_gate.errors import SolverParameterError, TargetError, UnknownSolverError
from arm_kinematics_gate.ik import Target, make_solver
from arm_kinematics_gate.model.spec_file import save_spec
from tests.arms import ARX_L5, CX4_MJCF, CX4_SPEC, OTHER_ARMS, ROOT
from tests.model_edits import shift_body, write_copy

CX4 = str(CX4_MJCF)
CX4_SPEC_ARG = str(CX4_SPEC)
EE = ("--ee", "end_effector")
ZERO = ("0",) * 6
IK = ("ik", CX4, *EE, "0", "0", "0.5")  # a reachable target; the cases add the bad option
QUAT = ("--quat", "1", "0", "0", "0")  # an orientation, making the target a pose


def spec_with_task(tmp_path: Path, task: str) -> str:
    """A copy of the CX4's spec and MJCF in ``tmp_path``, with ``task`` as its task table."""
    shutil.copy(CX4_MJCF, tmp_path / CX4_MJCF.name)
    spec = shutil.copy(CX4_SPEC, tmp_path / "arm.kinematics.toml")
    (tmp_path / "arm.task.toml").write_text(task, encoding="utf-8")
    return str(spec)


def copy_with_reviewed_spec(tmp_path: Path) -> str:
    """A copy of the CX4 MJCF as ``arm.xml``, with a (stand-in) reviewed spec beside it."""
    (tmp_path / "arm.kinematics.toml").write_text("reviewed\n", encoding="utf-8")
    return str(shutil.copy(CX4_MJCF, tmp_path / "arm.xml"))


def write(tmp_path: Path, name: str, text: str) -> str:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return str(path)


def mjcf(tmp_path: Path, body: str) -> str:
    text = f'<mujoco model="tiny"><worldbody>{body}</worldbody></mujoco>'
    return write(tmp_path, "arm.xml", text)


NO_JOINT = '<body name="a"><geom size=".1"/><site name="tip"/></body>'
BALL = '<body name="a"><joint name="b" type="ball"/><geom size=".1"/></body>'
FREE = '<body name="a"><freejoint name="f"/><geom size=".1"/></body>'


def broken_spec(tmp_path: Path, old: str, new: str) -> str:
    text = CX4_SPEC.read_text()
    assert old in text
    return write(tmp_path, "bad.toml", text.replace(old, new, 1))


def other_arm_spec(tmp_path: Path) -> str:
    case = OTHER_ARMS[0]
    path = tmp_path / "ur5e.kinematics.toml"
    save_spec(Arm.load(case.mjcf, case.end_effector).spec, path)
    return str(path)


# Each case: the argument list (built in tmp_path) and the start of the expected message.
CASES: dict[str, tuple[Callable[[Path], list[str]], str]] = {
    "missing file": (
        lambda p: ["fk", str(p / "missing.xml"), *EE, *ZERO],
        "cannot load MJCF '{tmp}/missing.xml': no such file",
    ),
    "directory": (
        lambda p: ["verify", str(p), *EE],
        "cannot load MJCF '{tmp}': is a directory, not an MJCF file",
    ),
    "not XML": (
        lambda p: ["spec", write(p, "notes.xml", "just some text"), *EE],
        "cannot load MJCF '{tmp}/notes.xml': XML parse error",
    ),
    "XML that MuJoCo rejects": (
        lambda p: ["fk", mjcf(p, '<body><joint type="bogus"/></body>'), *EE, "0"],
        "cannot load MJCF '{tmp}/arm.xml': XML Error: invalid keyword: 'bogus' Element 'joint'",
    ),
    "MJCF without joints": (
        lambda p: ["fk", mjcf(p, NO_JOINT), "--ee", "tip", "0"],
        "cannot build a serial chain: no joint between the world and end effector 'tip'",
    ),
    "unknown end effector": (
        lambda p: ["verify", CX4, "--ee", "gripper"],
        "unknown end effector 'gripper'; sites: 'end_effector'; bodies: 'base', 'gripper_mount'",
    ),
    "ball joint on the chain": (
        lambda p: ["ik", mjcf(p, BALL), "--ee", "a", "0", "0", "0"],
        "cannot build a serial chain: joint 'b' in body 'a' is a ball joint; supported: 'hinge'",
    ),
    "free joint on the chain": (
        lambda p: ["fk", mjcf(p, FREE), "--ee", "a", "0"],
        "cannot build a serial chain: joint 'f' in body 'a' is a free joint",
    ),
    "spec that is not TOML": (
        lambda p: ["verify", CX4, *EE, "--spec", write(p, "bad.toml", "[[[")],
        "bad kinematic spec '{tmp}/bad.toml' at file: not valid TOML",
    ),
    "spec lacking a field": (
        lambda p: ["verify", CX4, *EE, "--spec", broken_spec(p, 'model = "cx4_a601c"\n', "")],
        "bad kinematic spec '{tmp}/bad.toml' at top level: missing field 'model'",
    ),
    "spec with a wrong type": (
        lambda p: ["verify", CX4, *EE, "--spec", broken_spec(p, "format = 1", 'format = "1"')],
        "bad kinematic spec '{tmp}/bad.toml' at top level.format: expected int, got str",
    ),
    "spec with a malformed value": (
        lambda p: [
            "verify",
            CX4,
            *EE,
            "--spec",
            broken_spec(p, "axis = [0.0, 0.0, 1.0]", "axis = [0.0, 0.0, 2.0]"),
        ],
        "bad kinematic spec '{tmp}/bad.toml' at frame[1] 'link1'.joint[0] 'j1'.axis: "
        "expected a unit vector, norm is 2.0",
    ),
    "missing spec file": (
        lambda p: ["verify", CX4, *EE, "--spec", str(p / "none.toml")],
        "bad kinematic spec '{tmp}/none.toml' at file: no such file",
    ),
    "spec of another arm": (
        lambda p: ["verify", CX4, *EE, "--spec", other_arm_spec(p)],
        "spec of model 'ur5e' does not fit MuJoCo model 'cx4_a601c': the spec "
        "'{tmp}/ur5e.kinematics.toml' is of another arm",
    ),
    "q of ikpy's full length": (
        lambda p: ["fk", CX4, *EE, *("0",) * 8],
        "bad joint vector: shape (8,), expected (6,) or (N, 6) - pass only the 6 joint values, "
        "not ikpy's full-length vector",
    ),
    "q too short": (
        lambda p: ["fk", CX4, *EE, "0", "0"],
        "bad joint vector: shape (2,), expected (6,)",
    ),
    "q with NaN": (
        lambda p: ["fk", CX4, *EE, *ZERO[:5], "nan"],
        "bad joint vector: non-finite value for j6",
    ),
    "q with inf": (
        lambda p: ["fk", CX4, *EE, "inf", *ZERO[1:]],
        "bad joint vector: non-finite value for j1",
    ),
    "q outside the limits": (
        lambda p: ["fk", CX4, *EE, "0", "1.2", "0", "0", "0", "0"],
        "bad joint vector: outside the joint limits: j2 not in [-2.70526, 1.16937]",
    ),
    "IK seed outside the limits": (
        lambda p: ["ik", CX4, *EE, "-0.18", "-0.3", "0.02", "--seed", "4", *ZERO[1:]],
        "bad joint vector: outside the joint limits: j1 not in [-3.14159, 3.14159]",
    ),
    "IK seed of the wrong length": (
        lambda p: ["ik", CX4, *EE, "-0.18", "-0.3", "0.02", "--seed", "0"],
        "bad joint vector: shape (1,), expected (6,)",
    ),
    "target with NaN": (
        lambda p: ["ik", CX4, *EE, "nan", "0", "0"],
        "bad IK target: position has non-finite values [nan, 0.0, 0.0]",
    ),
    "target with inf": (
        # After "--", as the help says: argparse would take "-inf" for an option.
        lambda p: ["ik", CX4, *EE, "--", "0", "-inf", "0"],
        "bad IK target: position has non-finite values [0.0, -inf, 0.0]",
    ),
    "damping 0": (
        lambda p: [*IK, "--solver", "dls-mujoco", "--damping", "0"],
        "solver 'dls-mujoco': damping=0.0 is invalid, must be a finite number > 0",
    ),
    "negative damping": (
        lambda p: [*IK, "--solver", "dls-numeric", "--damping", "-1"],
        "solver 'dls-numeric': damping=-1.0 is invalid",
    ),
    "max iterations 0": (
        lambda p: [*IK, "--max-iterations", "0"],
        "solver 'ours': max_iterations=0 is invalid, must be an integer >= 1",
    ),
    "tolerance 0": (
        lambda p: [*IK, "--tolerance", "0"],
        "solver 'ours': tolerance=0.0 is invalid, must be a finite number > 0",
    ),
    "parameter the solver does not have": (
        lambda p: [*IK, "--damping", "0.1"],
        "solver 'ours': damping=0.1 is invalid, it is not a parameter of this solver (valid: ",
    ),
    "position for a pose solver": (
        lambda p: [*IK, "--solver", "ikpy-pose"],
        "bad IK target: solver 'ikpy-pose' needs an orientation: give a (4, 4) pose",
    ),
    "pose for an arm without a decomposition": (
        lambda p: [
            "ik",
            str(write_copy(p / "wrist.xml", shift_body("link6", (0, 0, 0.001)))),
            *EE,
            *("0", "0", "0.5", "--quat", "1", "0", "0", "0", "--solver", "analytic"),
        ],
        "no known analytic IK decomposition for arm 'cx4_a601c': kinematic family "
        "6R-Unknown Kinematic Class; use an iterative solver such as 'ours'",
    ),
    "pose for a real arm without a decomposition": (
        lambda p: [
            "ik",
            str(ARX_L5.mjcf),
            *("--ee", ARX_L5.end_effector),
            *("0.3", "0", "0.2", "--quat", "1", "0", "0", "0", "--solver", "analytic"),
        ],
        "no known analytic IK decomposition for arm 'ARX L5': kinematic family 6R-Unknown "
        "Kinematic Class; nearly a pattern EAIK solves, but its tests are exact to round-off",
    ),
    "position for the analytic solver": (
        lambda p: [*IK, "--solver", "analytic"],
        "bad IK target: solver 'analytic' needs an orientation: give a (4, 4) pose",
    ),
    "zero quaternion": (
        lambda p: [*IK, "--quat", "0", "0", "0", "0"],
        "bad IK target: --quat [0.0, 0.0, 0.0, 0.0] has zero length (no rotation)",
    ),
    "NaN in --rpy": (
        lambda p: [*IK, "--rpy", "0", "nan", "0"],
        "bad IK target: --rpy has non-finite values [0.0, nan, 0.0]",
    ),
    "--all of an iterative solver": (
        lambda p: [*IK, *QUAT, "--all", "--solver", "ours"],
        "solver 'ours': all=True is invalid, only the analytic solver lists every branch",
    ),
    "--lock of an iterative solver": (
        lambda p: [*IK, "--lock", "j6=0"],
        "solver 'ours': lock={{'j6': 0.0}} is invalid, it is not a parameter of this solver",
    ),
    "--lock of a joint not on the chain": (
        lambda p: [*IK, *QUAT, "--lock", "j9=0"],
        "solver 'analytic': lock={{'j9': 0.0}} is invalid, 'j9' is not a joint of the chain "
        "(joints: j1, j2, j3, j4, j5, j6)",
    ),
    "--lock of a 6-joint arm": (
        lambda p: [*IK, *QUAT, "--lock", "j6=0"],
        "no known analytic IK decomposition for arm 'cx4_a601c': kinematic family 6R with j6 "
        "locked, 5 free joints; a pose needs six free joints",
    ),
    "unknown solver": (
        lambda p: [*IK, "--solver", "newton"],
        "unknown solver 'newton'; solvers: 'analytic', 'dls-mujoco', 'dls-numeric', 'ikpy', "
        "'ikpy-pose', 'ikpy-regularized', 'mink', 'ours', 'pinocchio'",
    ),
    "output folder that is a file": (
        lambda p: ["verify", CX4_SPEC_ARG, "--output-dir", write(p, "taken", "")],
        "cannot write '{tmp}/taken': File exists",
    ),
    "MJCF without --ee": (
        lambda p: ["fk", CX4, "0"],
        f"the MJCF file {CX4!r} needs its end effector: --ee NAME (or name the arm by its spec",
    ),
    "spec file and --spec": (
        lambda p: ["verify", CX4_SPEC_ARG, "--spec", CX4_SPEC_ARG],
        f"ARM {CX4_SPEC_ARG!r} is a spec file already: drop --spec",
    ),
    "bench --mjcf without --ee": (
        lambda p: ["bench", "--mjcf", CX4, "--output-dir", str(p)],
        f"the MJCF file {CX4!r} needs its end effector: --ee NAME (or name the arm by its spec "
        "file, which names both)",
    ),
    "bench with an unknown end effector": (
        lambda p: ["bench", "--mjcf", CX4, "--ee", "nope", "--quick", "--output-dir", str(p)],
        "unknown end effector 'nope'; sites: 'end_effector'",
    ),
    "init over a reviewed spec": (
        lambda p: ["init", copy_with_reviewed_spec(p), *EE],
        "spec '{tmp}/arm.kinematics.toml' exists already and a reviewed spec is never overwritten",
    ),
    "malformed task table": (
        lambda p: ["trajectories", spec_with_task(p, "format = 1\n[[path]]\nname = 3\n")],
        "bad task table '{tmp}/arm.task.toml' at path[0]: missing or empty 'name'",
    ),
    "spec output into a file's place": (
        lambda p: ["spec", CX4, *EE, "-o", str(Path(write(p, "taken", "")) / "x.toml")],
        "cannot write '{tmp}/taken': File exists",
    ),
}


@pytest.mark.parametrize("case", list(CASES))
def test_bad_input_is_one_typed_line_and_exit_2(
    case: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The command prints one line naming the problem on stderr, nothing else, and exits 2."""
    build, message = CASES[case]
    status = main(build(tmp_path))
    out, err = capsys.readouterr()
    assert (status, out) == (2, "")
    (line,) = err.splitlines()
    assert line.startswith("kinematics: error: " + message.format(tmp=tmp_path)), line


ARGUMENT_ERRORS = {
    "no command": ([], "kinematics: error: the following arguments are required: COMMAND"),
    "unknown command": (["plot"], "kinematics: error: argument COMMAND: invalid choice: 'plot'"),
    "q not a number": (["fk", CX4, *EE, "zero"], "kinematics fk: error: argument Q: invalid float"),
    "target of the wrong shape": (
        ["ik", CX4, *EE, "0.1", "0.2"],
        "kinematics ik: error: the following arguments are required: Z",
    ),
    "bad profile": (
        ["verify", CX4, *EE, "--profile", "fast"],
        "kinematics verify: error: argument --profile: invalid choice: 'fast'",
    ),
    "both --quat and --rpy": (
        ["ik", CX4, *EE, "0", "0", "0.5", *QUAT, "--rpy", "0", "0", "0"],
        "kinematics ik: error: argument --rpy: not allowed with argument --quat",
    ),
    "--lock without a value": (
        ["ik", CX4, *EE, "0", "0", "0.5", "--lock", "j6"],
        "kinematics ik: error: argument --lock: expected NAME=VALUE, got 'j6'",
    ),
    "bad worker count": (
        ["verify", CX4, *EE, "-n", "two"],
        "kinematics verify: error: argument -n: expected auto, logical or a count, got 'two'",
    ),
}


@pytest.mark.parametrize("case", list(ARGUMENT_ERRORS))
def test_argument_errors_are_one_line_naming_help_and_exit_2(
    case: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """Argparse's usage block is replaced by one line that points to --help."""
    argv, message = ARGUMENT_ERRORS[case]
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    out, err = capsys.readouterr()
    assert (exit_info.value.code, out) == (2, "")
    (line,) = err.splitlines()
    assert line.startswith(message), line
    assert line.endswith("--help)")


@pytest.mark.parametrize(
    "target",
    [np.zeros(4), np.zeros((3, 3)), np.eye(4)[:3], [[1.0, 2.0], [3.0, 4.0]], "a b c", [0.1, 0.2]],
    ids=["(4,)", "(3, 3)", "(3, 4)", "(2, 2)", "text", "(2,)"],
)
def test_target_of_the_wrong_shape_is_a_target_error(arm: Arm, target: object) -> None:
    """Targets that are not a position (3,) or a pose (4, 4) raise TargetError naming the shape."""
    with pytest.raises(TargetError, match=r"expected a position \(3,\) \[m\], a pose \(4, 4\)"):
        make_solver("ours", arm).solve(target)


def test_target_beyond_a_kilometre_is_a_target_error(arm: Arm) -> None:
    """A finite but absurd target is refused (the CLI fuzz found 1.3e154 m overflowing a norm)."""
    with pytest.raises(TargetError, match="farther than 1000 m from the origin"):
        make_solver("ours", arm).solve([0.0, 0.0, 1.3407807929942597e154])


def test_pose_target_with_an_improper_rotation_is_a_target_error() -> None:
    """A (4, 4) pose whose rotation part is a reflection is refused."""
    pose = np.diag([1.0, 1.0, -1.0, 1.0])
    with pytest.raises(TargetError, match="not a proper rotation matrix"):
        Target.parse(pose)


@pytest.mark.parametrize(
    ("name", "params", "message"),
    [
        ("dls-mujoco", {"damping": 0.0}, "damping=0.0 is invalid"),
        ("dls-numeric", {"max_iterations": 0}, "max_iterations=0 is invalid"),
        ("ours", {"tolerance": -1e-9}, "tolerance=-1e-09 is invalid"),
        ("ours", {"max_iterations": 2.5}, "max_iterations=2.5 is invalid"),
        ("ikpy", {"tolerance": float("nan")}, "tolerance=nan is invalid"),
        ("ours", {"max_restarts": 1.5}, "max_restarts=1.5 is invalid, must be an integer"),
        ("ikpy-regularized", {"regularization": 0.0}, "regularization=0.0 is invalid"),
        ("ikpy", {"damping": 0.1}, "damping=0.1 is invalid, it is not a parameter of this solver"),
    ],
)
def test_bad_solver_parameters_are_solver_parameter_errors(
    arm: Arm, name: str, params: dict[str, float], message: str
) -> None:
    """Damping <= 0, counts < 1 or non-integer, tolerance <= 0 or NaN, unknown names: refused."""
    with pytest.raises(SolverParameterError, match=message):
        make_solver(name, arm, **params)


def test_unknown_solver_name_lists_the_solvers(arm: Arm) -> None:
    """An unknown solver name raises UnknownSolverError with the valid names."""
    with pytest.raises(UnknownSolverError, match="'levenberg'; solvers: 'analytic', 'dls-mujoco'"):
        make_solver("levenberg", arm)


def test_the_installed_command_prints_no_traceback() -> None:
    """In a fresh interpreter too, bad input gives one stderr line and exit 2."""
    message = "kinematics: error: unknown end effector 'nope'; sites: 'end_effector'"
    result = subprocess.run(
        [sys.executable, "-m", "arm_kinematics_gate", "verify", CX4, "--ee", "nope"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert (result.returncode, result.stdout) == (2, "")
    (line,) = result.stderr.splitlines()
    assert line.startswith(message), line
