"""A case without 0/ (nor any later time) is one clear line, before any tool starts."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from foampile.case import write_case
from foampile.errors import FoampileError
from foampile.openfoam.install import OpenFOAMInstall
from foampile.run import runner
from foampile.scene import load_scene


def test_a_case_without_0_is_refused_before_any_tool(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    case = tmp_path / "c"
    write_case(load_scene(preset="case-i"), case, Path("/nonexistent/lib.so"))
    shutil.rmtree(case / "0")
    monkeypatch.setattr(runner, "require_openfoam", lambda: OpenFOAMInstall("v1912", "", Path("/usr/share/openfoam")))

    def no_tool(*args: object, **kwargs: object) -> float:
        raise AssertionError("no tool may start")

    monkeypatch.setattr(runner, "run_tool", no_tool)
    with pytest.raises(FoampileError) as error:
        runner.run_case(case, report=lambda message: None)
    assert str(error.value) == (
        f"{case} has no 0/ folder (the initial fields) nor any later time to start from:"
        " set the case up again with `foampile setup --force`"
    )
