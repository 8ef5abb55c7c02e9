"""Rendering each kind of scene (plane, axisymmetric, resolved and wall-friction slots): pure Python."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from foampile.case import render_case
from support.foam import parse_dictionary_text
from foampile.scene import load_scene, resolve

LIBRARY = Path("/cache/lib/libfoampile.so")


def render(preset: str, *overrides: str) -> dict[str, str]:
    return render_case(resolve(load_scene(preset=preset, overrides=list(overrides))), LIBRARY)


def patches(text: str) -> dict:
    return parse_dictionary_text(text)["boundaryField"]


def test_a_plane_case_has_no_fvoptions_and_per_metre_records() -> None:
    files = render("case-i")
    assert "constant/fvOptions" not in files
    assert "scale" not in parse_dictionary_text(files["system/controlDict"])["functions"]["grainsAtRest"]
    assert set(patches(files["0/U"])) == {"back", "floor", "far", "top", "frontAndBack"}


def test_an_axisymmetric_case_is_a_wedge_about_the_axis() -> None:
    files = render("lube2004-sand")
    block = files["system/blockMeshDict"]
    assert "hex (0 1 2 3 0 4 5 3)" in block, "the axis is a collapsed edge of the block"
    assert block.count("type wedge;") == 2 and "axis" in block and "back " not in block
    half = math.tan(math.radians(2.5))
    mesh = resolve(load_scene(preset="lube2004-sand")).mesh
    assert f"({mesh.length} 0 {mesh.length * half})" in block
    for field in ("0/U", "0/p_rgh", "0/alpha.grains"):
        boundary = patches(files[field])
        assert boundary["axis"]["type"] == "empty"
        assert boundary["wedgeFront"]["type"] == boundary["wedgeBack"]["type"] == "wedge"  # one regex entry
        assert "back" not in boundary and "frontAndBack" not in boundary
    assert '"(floor|far)"' in files["0/p_rgh"]
    record = parse_dictionary_text(files["system/controlDict"])["functions"]["grainsAtRest"]
    assert float(record["scale"]) == pytest.approx(math.pi / half)
    # The pile: every cell with its centre inside the cylinder r < L, y < H.
    assert "box (-1 -1 -1) (0.097 0.097 1)" in files["system/setFieldsDict"]


def test_a_resolved_slot_meshes_half_its_width_with_a_symmetry_plane() -> None:
    files = render("mui-slot", "walls.side=no_slip")
    block = files["system/blockMeshDict"]
    mesh = resolve(load_scene(preset="mui-slot")).mesh
    assert f"({mesh.nx} {mesh.ny} 2)" in block
    assert "type symmetryPlane;" in block and "frontAndBack" not in block
    assert "(0 0 0.01)" in block  # z from 0 (the side wall) to W/2
    u = patches(files["0/U"])
    assert u["side"]["type"] == "noSlip"  # walls.side, here not the floor's
    assert u["floor"]["type"] == "navierSlip"
    assert u["middle"]["type"] == "symmetryPlane"
    assert '"(back|floor|far|side)"' in files["0/p_rgh"]
    record = parse_dictionary_text(files["system/controlDict"])["functions"]["grainsAtRest"]
    assert float(record["scale"]) == pytest.approx(100.0)  # 2/W: per metre of width
    assert "constant/fvOptions" not in files
    default = patches(render("mui-slot")["0/U"])
    assert default["side"]["type"] == "navierSlip"  # auto: as the floor


def test_a_wall_friction_slot_is_plane_with_the_side_walls_in_fvoptions() -> None:
    files = render("mui-slot", "geometry.slot_model=wall_friction", "geometry.wall_friction=0.3")
    assert "frontAndBack" in files["system/blockMeshDict"] and "symmetryPlane" not in files["system/blockMeshDict"]
    options = parse_dictionary_text(files["constant/fvOptions"])["sideWalls"]
    assert options["type"] == "sideWallFriction"
    assert f'"{LIBRARY}"' in options["libs"]
    coeffs = options["sideWallFrictionCoeffs"]
    assert float(coeffs["width"]) == 0.02 and float(coeffs["muW"]) == 0.3
    assert coeffs["alpha"] == "alpha.grains" and coeffs["p"] == "p"
    assert float(coeffs["speed"]) == pytest.approx(0.01 * math.sqrt(9.81 * 0.2))
    assert "{{" not in "".join(files.values())
