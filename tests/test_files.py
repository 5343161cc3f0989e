"""Reports, plots and specs are written atomically: the old file or the whole new one."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from arm_kinematics_gate.errors import OutputError
from arm_kinematics_gate.files import ensure_dir, write_atomic


def test_text_and_bytes_are_written_whole(tmp_path: Path) -> None:
    """Text lands as UTF-8 and bytes as they are, with no temporary file left beside them."""
    write_atomic(tmp_path / "a.md", "ünïcode\n")
    write_atomic(tmp_path / "b.png", b"\x89PNG\r\n")
    assert (tmp_path / "a.md").read_bytes() == "ünïcode\n".encode()
    assert (tmp_path / "b.png").read_bytes() == b"\x89PNG\r\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.md", "b.png"]


@pytest.mark.parametrize(
    ("failure", "raised", "message"),
    [
        (PermissionError(13, "Permission denied"), OutputError, r"report\.md'?: Permission denied"),
        (KeyboardInterrupt(), KeyboardInterrupt, None),
    ],
    ids=["OSError", "interrupt"],
)
def test_failed_write_keeps_the_old_file_and_removes_the_temporary(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    failure: BaseException,
    raised: type[BaseException],
    message: str | None,
) -> None:
    """A failed rename (OutputError naming the file) or an interrupt leaves the old file whole."""
    target = tmp_path / "report.md"
    target.write_text("old report\n")

    def fail(src: str, dst: str) -> None:
        raise failure

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(raised, match=message):
        write_atomic(target, "new report\n")
    assert target.read_text() == "old report\n"
    assert [p.name for p in tmp_path.iterdir()] == ["report.md"]


def test_missing_folders_are_created(tmp_path: Path) -> None:
    """Writing into a folder that does not exist yet creates it, and returns the path."""
    target = tmp_path / "a" / "b" / "report.md"
    assert write_atomic(target, "x") == target
    assert target.read_text() == "x"


def test_unwritable_target_is_an_output_error_naming_the_file(tmp_path: Path) -> None:
    """A file where the folder should be, or a folder where the file should be: OutputError."""
    (tmp_path / "file").write_text("x")
    with pytest.raises(OutputError, match="file"):
        write_atomic(tmp_path / "file" / "report.md", "x")
    (tmp_path / "folder").mkdir()
    with pytest.raises(OutputError, match="folder"):
        write_atomic(tmp_path / "folder", "x")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file", "folder"]


def test_new_files_get_the_umask_mode_and_replaced_files_keep_theirs(tmp_path: Path) -> None:
    """A new file is 0666 less the umask (not mkstemp's 0600); a replaced file keeps its mode."""
    umask = os.umask(0o022)
    try:
        write_atomic(tmp_path / "new.md", "x")
        old = tmp_path / "old.md"
        old.write_text("x")
        old.chmod(0o640)
        write_atomic(old, "y")
    finally:
        os.umask(umask)
    assert stat.S_IMODE((tmp_path / "new.md").stat().st_mode) == 0o644
    assert stat.S_IMODE(old.stat().st_mode) == 0o640


def test_output_folder_is_created_and_a_file_in_its_place_is_refused(tmp_path: Path) -> None:
    """ensure_dir makes missing parents; a regular file where the folder should be is an error."""
    assert ensure_dir(tmp_path / "a" / "b").is_dir()
    (tmp_path / "file").write_text("x")
    with pytest.raises(OutputError, match="file"):
        ensure_dir(tmp_path / "file")
