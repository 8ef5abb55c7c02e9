"""The command line's contract: one-line errors with a non-zero exit, nothing overwritten."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from foampile.cli import main


def test_bad_value_is_one_line_and_creates_nothing(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    case = tmp_path / "c"
    code = main(["setup", "--preset", "case-i", "--set", "grains.friction_angle=93", str(case)])
    err = capsys.readouterr().err
    assert code == 2
    assert err.strip() == (
        "foampile: error: grains.friction_angle = 93 deg is out of range: allowed > 0 and < 90 deg"
    )
    assert not case.exists()


def test_existing_case_is_not_overwritten(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    case = tmp_path / "c"
    case.mkdir()
    (case / "result").write_text("keep me")
    code = main(["setup", "--preset", "case-i", str(case)])
    assert code == 2
    assert "pass --force" in capsys.readouterr().err
    assert (case / "result").read_text() == "keep me"


def test_run_and_post_refuse_a_folder_that_is_not_a_case(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for command in ("run", "post"):
        assert main([command, str(tmp_path)]) == 2
        assert "not a foampile case" in capsys.readouterr().err


def test_no_traceback_from_the_installed_command(tmp_path: Path) -> None:
    result = subprocess.run(
        [sys.executable, "-m", "foampile", "setup", "--preset", "case-i", "--set", "pile.height=-1", str(tmp_path / "c")],
        capture_output=True, text=True,
    )
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_keys_lists_the_scene_format(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["keys"]) == 0
    out = capsys.readouterr().out
    assert "grains.friction_angle" in out and "deg" in out
