"""Case rendering from the templates: pure Python, no OpenFOAM."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from foampile.case import read_case_scene, render_case, write_case
from foampile.config import load_scene
from foampile.domain import mesh_for
from foampile.errors import FoampileError

LIBRARY = Path("/cache/lib/libfoampile.so")

EXPECTED_FILES = {
    "0/U", "0/p_rgh", "0/alpha.grains", "constant/transportProperties", "constant/g", "constant/hRef",
    "constant/turbulenceProperties", "system/controlDict", "system/fvSchemes", "system/fvSolution",
    "system/blockMeshDict", "system/setFieldsDict", "system/decomposeParDict", "Allrun", "case.foam", "scene.json", "scene.toml",
}


def entry(text: str, key: str) -> str:
    match = re.search(rf"^\s*{re.escape(key)}\s+([^;]+);", text, re.MULTILINE)
    assert match, f"no entry {key}"
    return match.group(1).strip()


def test_a_case_has_every_file_and_the_scene_values() -> None:
    scene = load_scene(preset="case-i", overrides=["grains.friction_angle=38.75"])
    files = render_case(scene, LIBRARY)
    assert EXPECTED_FILES <= set(files)
    transport = files["constant/transportProperties"]
    assert entry(transport, "transportModel") == "MohrCoulombVonMises"
    assert float(entry(transport, "frictionAngle")) == 38.75
    assert float(entry(transport, "beta")) == 0.075
    assert float(entry(transport, "sigma")) == 2e-5
    assert float(entry(transport, "nu")) == pytest.approx(1e-5)  # 1e-5 Pa s / 1 kg/m^3
    control = files["system/controlDict"]
    assert str(LIBRARY) in entry(control, "libs")
    assert float(entry(control, "endTime")) == scene.numerics.end_time
    mesh = mesh_for(scene)
    assert f"({mesh.nx} {mesh.ny} 1)" in files["system/blockMeshDict"]
    assert "box (-1 -1 -1) (0.2 0.1 1)" in files["system/setFieldsDict"]
    assert "{{" not in "".join(files.values())


def test_walls_follow_the_scene() -> None:
    scene = load_scene(preset="case-i", overrides=["walls.back=no_slip", "walls.top=slip"])
    files = render_case(scene, LIBRARY)
    u = files["0/U"]
    back = re.search(r"back\s*\{([^}]*)\}", u).group(1)
    floor = re.search(r"floor\s*\{([^}]*)\}", u).group(1)
    assert "noSlip" in back
    assert "navierSlip" in floor
    assert float(entry(floor, "slipLength")) == pytest.approx(0.002)  # the preset's b = 2 mm
    assert "pRefPoint" in files["system/fvSolution"]
    assert "totalPressure" not in files["0/p_rgh"]
    open_top = render_case(load_scene(preset="case-i"), LIBRARY)
    assert "totalPressure" in open_top["0/p_rgh"]
    assert "pRefPoint" not in open_top["system/fvSolution"]


def test_write_case_refuses_to_overwrite(tmp_path: Path) -> None:
    scene = load_scene(preset="case-ii")
    case = write_case(scene, tmp_path / "c", LIBRARY)
    assert (case / "Allrun").stat().st_mode & 0o100
    assert read_case_scene(case) == scene
    (case / "precious").write_text("result")
    with pytest.raises(FoampileError, match="pass --force"):
        write_case(scene, case, LIBRARY)
    assert (case / "precious").read_text() == "result"
    write_case(load_scene(preset="case-i"), case, LIBRARY, force=True)
    assert not (case / "precious").exists()
    assert read_case_scene(case).name == "case-i"
    assert [p.name for p in tmp_path.iterdir()] == ["c"], "no staging folders left behind"


def test_saved_scene_toml_reads_back(tmp_path: Path) -> None:
    scene = load_scene(preset="case-i", overrides=["grains.friction_angle=30"])
    case = write_case(scene, tmp_path / "c", LIBRARY)
    assert load_scene(case / "scene.toml") == scene
    assert json.loads((case / "scene.json").read_text())["grains"]["friction_angle"] == 30


def test_not_a_case(tmp_path: Path) -> None:
    with pytest.raises(FoampileError, match="not a foampile case"):
        read_case_scene(tmp_path)
