"""Fuzzing: the spec loader and the command line meet arbitrary input with typed errors only.

The spec loader gets arbitrary text, arbitrary bytes and mutations of a real spec; the
command line gets argument lists mixing its own vocabulary, numbers and arbitrary text. The
only outcomes allowed are a result, a KinematicsError (for the CLI: an exit status with one
line on stderr) or argparse's exit; anything else fails with its traceback, and every
example runs under an alarm so that a hang fails too.
"""

from __future__ import annotations

import contextlib
import io
import itertools
import json
import math
import shutil
import signal
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any
from unittest import mock

import pytest
from hypothesis import event, given
from hypothesis import strategies as st

import arm_kinematics_gate.verify.run
from arm_kinematics_gate.cli.main import main
from arm_kinematics_gate.errors import SpecFormatError
from arm_kinematics_gate.model.canonical import canonical_spec
from arm_kinematics_gate.model.spec_file import load_spec, spec_from_toml, spec_to_toml
from arm_kinematics_gate.model.types import KinematicSpec
from arm_kinematics_gate.verify.junit import Check, Outcome, SuiteResult
from arm_kinematics_gate.verify.suite import SuiteRun
from tests.arms import CX4_MJCF, CX4_SPEC, OTHER_ARMS

# Far above the slowest legitimate example (an unreachable IK target: 50 restarts, ~1 s).
TIME_LIMIT_S = 30


@contextlib.contextmanager
def time_limit(seconds: float) -> Iterator[None]:
    """Raise TimeoutError in the running test if the block takes longer than ``seconds``."""

    def expire(signum: int, frame: object) -> None:
        raise TimeoutError(f"no result after {seconds} s: the input made it hang")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def parses_or_refuses(text: str) -> None:
    """spec_from_toml either refuses with SpecFormatError or gives a spec that round-trips.

    Round-trips: written and read back, it is its canonical form bit for bit.
    """
    try:
        spec = spec_from_toml(text, source="fuzz.toml")
    except SpecFormatError as exc:
        refusal = str(exc)
    else:
        assert isinstance(spec, KinematicSpec)
        assert spec_from_toml(spec_to_toml(spec)) == canonical_spec(spec)
        return
    assert refusal.startswith("bad kinematic spec 'fuzz.toml' at ")


@given(text=st.text(max_size=300))
def test_spec_parser_survives_arbitrary_text(text: str) -> None:
    """Any text is a spec or a SpecFormatError naming the source."""
    with time_limit(TIME_LIMIT_S):
        parses_or_refuses(text)


def toml_literal(value: Any) -> str:
    """TOML text of a scalar, array or inline table (non-finite floats as nan/inf)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float) and math.isnan(value):
        return "nan"
    if isinstance(value, int | float):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(toml_literal(v) for v in value) + "]"
    return "{" + ", ".join(f"{json.dumps(k)} = {toml_literal(v)}" for k, v in value.items()) + "}"


toml_values = st.recursive(
    st.integers(-(2**70), 2**70) | st.floats() | st.text(max_size=8) | st.booleans(),
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=4), inner, max_size=3)
    ),
    max_leaves=8,
)


@st.composite
def mutated_specs(draw: st.DrawFn) -> str:
    """The committed CX4 spec with a few lines given other values, deleted or doubled."""
    lines = CX4_SPEC.read_text(encoding="utf-8").splitlines()
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(lines) - 1))
        action = draw(st.sampled_from(["value", "delete", "double"]))
        if action == "value" and " = " in lines[i]:
            lines[i] = lines[i].split(" = ")[0] + " = " + toml_literal(draw(toml_values))
        elif action == "delete":
            del lines[i]
        else:
            lines.insert(i, lines[i])
    return "\n".join(lines)


@given(text=mutated_specs())
def test_spec_parser_survives_mutations_of_a_real_spec(text: str) -> None:
    """Wrong types, missing or doubled fields, NaN and huge numbers: SpecFormatError or a spec."""
    with time_limit(TIME_LIMIT_S):
        parses_or_refuses(text)


@pytest.fixture(scope="module")
def fuzz_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A folder for the fuzzed files (module-scoped: hypothesis reruns the test body)."""
    return tmp_path_factory.mktemp("fuzz")


@given(
    data=st.binary(max_size=300)
    | st.tuples(st.integers(0, 2000), st.binary(min_size=1, max_size=8)).map(
        lambda cut: (lambda b: b[: cut[0]] + cut[1] + b[cut[0] :])(CX4_SPEC.read_bytes())
    )
)
def test_spec_loader_survives_arbitrary_bytes(fuzz_dir: Path, data: bytes) -> None:
    """Any file content (binary, broken UTF-8, bytes spliced into a spec) loads or is refused."""
    path = fuzz_dir / "fuzz.toml"
    path.write_bytes(data)
    with time_limit(TIME_LIMIT_S):
        try:
            spec = load_spec(path)
        except SpecFormatError as exc:
            refusal = str(exc)
        else:
            assert spec_from_toml(spec_to_toml(spec)) == canonical_spec(spec)
            return
    assert refusal.startswith(f"bad kinematic spec {str(path)!r} at ")


# The CLI runs in a fresh temporary folder per example with copies of its inputs, named
# relatively; arbitrary text carries no "/", so nothing is read or written outside it.
INPUTS = {
    "arm.xml": CX4_MJCF,
    "ur5e.xml": OTHER_ARMS[0].mjcf,
    "arm.toml": CX4_SPEC,
    "notes.txt": OTHER_ARMS[0].mjcf.parent / "LICENSE",
}
VOCABULARY = (
    *("spec", "verify", "fk", "ik", "--"),
    *("--ee", "-o", "--output", "--spec", "--profile", "-n", "--output-dir", "--json"),
    *("--allow-out-of-range", "--solver", "--seed", "--tolerance", "--max-iterations"),
    *("--damping", "--help", "-h"),
    *INPUTS,
    *("missing.xml", "folder", "end_effector", "attachment_site", "site:end_effector"),
    *("body:gripper_mount", "body:world", "ci", "dev", "thorough", "auto", "0", "2"),
    *("ours", "ikpy", "dls-mujoco", "dls-numeric", "ikpy-pose", "ikpy-regularized"),
)


def mostly(common: st.SearchStrategy[Any], rare: st.SearchStrategy[Any]) -> st.SearchStrategy[Any]:
    """``common`` about three times in four, else ``rare`` (a plain ``|`` is closer to 50/50)."""
    return st.integers(0, 3).flatmap(lambda pick: common if pick else rare)


# Mostly inside every joint range of the CX4 (|q| <= 1 rad), else any float at all
# (hypothesis favours extremes: NaN, inf, 1e308, subnormals).
numbers = mostly(st.floats(-1, 1).map(lambda v: f"{v:.4f}"), st.floats().map(repr))
text = st.text(st.characters(exclude_characters="/\0", exclude_categories=("Cs",)), max_size=8)
tokens = st.sampled_from(VOCABULARY) | numbers | text


def option(name: str, values: st.SearchStrategy[list[str]]) -> st.SearchStrategy[list[str]]:
    """``[name, *values]`` or nothing."""
    return st.just([]) | values.map(lambda v: [name, *v])


def one(values: st.SearchStrategy[str]) -> st.SearchStrategy[list[str]]:
    return values.map(lambda v: [v])


def numbers_of(*sizes: int) -> st.SearchStrategy[list[str]]:
    return (st.sampled_from(sizes) | st.integers(0, 8)).flatmap(
        lambda k: st.lists(numbers, min_size=k, max_size=k)
    )


def joined(*parts: st.SearchStrategy[list[str]]) -> st.SearchStrategy[list[str]]:
    """The argument lists drawn from each strategy, one after the other."""
    return st.tuples(*parts).map(lambda lists: list(itertools.chain.from_iterable(lists)))


SOLVERS = ["ours", "ikpy", "dls-mujoco", "dls-numeric", "ikpy-pose", "newton"]
COMMAND_TAILS = {
    "spec": option("-o", one(st.sampled_from(["out.toml", "folder", "arm.xml"]) | text)),
    "verify": joined(
        option("--spec", one(st.sampled_from(["arm.toml", "notes.txt", "missing.toml"]))),
        option("--profile", one(st.sampled_from(["ci", "dev", "fast"]))),
        option("-n", one(st.sampled_from(["auto", "2", "0", "-1", "x"]))),
        option("--output-dir", one(st.sampled_from(["folder", "arm.xml", "new"]))),
    ),
    "fk": joined(
        numbers_of(6),
        option("--json", st.just([])),
        option("--allow-out-of-range", st.just([])),
    ),
    "ik": joined(
        numbers_of(3),
        option("--solver", one(st.sampled_from(SOLVERS))),
        option("--seed", numbers_of(6)),
        option("--tolerance", one(numbers)),
        option("--max-iterations", one(st.sampled_from(["5", "1", "0", "2.5"]))),
        option("--damping", one(numbers)),
        option("--json", st.just([])),
    ),
}


@st.composite
def command_lines(draw: st.DrawFn) -> list[str]:
    """A command in its grammar (arm file, end effector, its arguments), sometimes with noise."""
    command = draw(st.sampled_from(sorted(COMMAND_TAILS)))
    mjcf = draw(mostly(st.just("arm.xml"), st.sampled_from([*INPUTS, "missing.xml", "folder"])))
    ee = draw(mostly(st.just("end_effector"), st.sampled_from(["site:end_effector", "x", ""])))
    argv = [command, mjcf, "--ee", ee, *draw(COMMAND_TAILS[command])]
    if not draw(mostly(st.just(True), st.just(False))):
        argv.insert(draw(st.integers(0, len(argv))), draw(tokens))
    return argv


argv_lists = st.lists(tokens, max_size=12) | command_lines()


def no_suite(**kwargs: Any) -> SuiteRun:
    """Stand-in for the suite run: the fuzz is about argument handling, not the checks."""
    check = Check("tests.test_spec_gate", "test_gate", Outcome.PASSED, 0.0)
    return SuiteRun(("pytest",), 0, "1 passed", SuiteResult((check,), 0.0))


@given(argv=argv_lists)
def test_cli_survives_arbitrary_arguments(argv: list[str]) -> None:
    """Any argument list ends in an exit status; status 2 comes with exactly one stderr line."""
    out, err = io.StringIO(), io.StringIO()
    with tempfile.TemporaryDirectory() as tmp:
        for name, source in INPUTS.items():
            shutil.copyfile(source, Path(tmp) / name)
        (Path(tmp) / "folder").mkdir()
        with (
            time_limit(TIME_LIMIT_S),
            contextlib.chdir(tmp),
            contextlib.redirect_stdout(out),
            contextlib.redirect_stderr(err),
            mock.patch.object(arm_kinematics_gate.verify.run, "run_suite", no_suite),
        ):
            try:
                status: object = main(argv)
            except SystemExit as exc:
                # argparse: 0 after --help, 2 for an argument error.
                status = {0: "help", 2: 2}.get(exc.code, exc.code)
    event(f"exit status {status}")
    assert status in ("help", 0, 1, 2, 3), status
    if status == 2:
        (line,) = err.getvalue().splitlines()
        assert line.startswith("kinematics"), line
