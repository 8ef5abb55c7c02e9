"""docs/python.md runs as written: its Python cells, one after the other in one namespace, in an
empty folder, with the real solver (the example's runs are 540 cells, a few seconds each)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

DOC = Path(__file__).resolve().parent.parent / "docs" / "python.md"

pytestmark = pytest.mark.openfoam


def cells() -> list[str]:
    return re.findall(r"^```python\n(.*?)^```", DOC.read_text(), flags=re.S | re.M)


def test_the_python_page_runs_as_written(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, library: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    assert len(cells()) == 6
    monkeypatch.chdir(tmp_path)
    namespace: dict[str, object] = {}
    for number, cell in enumerate(cells(), start=1):
        exec(compile(cell, f"{DOC.name}, cell {number}", "exec"), namespace)
    said = capsys.readouterr().out
    assert "grains.friction_angle = 93 deg is out of range: allowed > 0 and < 90 deg" in said
    assert "0.225 x 0.06 m box, 45 x 12 = 540 cells of 5 mm" in said
    assert namespace["record"].status == "at_rest" and namespace["summary"].at_rest  # type: ignore[attr-defined]
    assert (tmp_path / "deposit.png").stat().st_size > 10_000
    assert (tmp_path / "runs" / "phi" / "sweep.csv").is_file()
    assert (tmp_path / "runs" / "report" / "index.html").is_file()
