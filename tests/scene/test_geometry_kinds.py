"""The three kinds of scene (plane, axisymmetric, slot): their keys, validation, meshes and the
resolved values that follow from the kind. Pure Python."""

from __future__ import annotations

import math

import pytest

from foampile.errors import ConfigError
from foampile.scene import AUTO, estimate_runout, law, load_scene, mesh_for, resolve
from foampile.scene.laws import axisymmetric_runout, laws_for
from foampile.scene.schema import WEDGE_ANGLE

SLOT = ["geometry.kind=slot", "geometry.slot_width=0.02"]
AXI = ["geometry.kind=axisymmetric"]


def test_plane_is_the_default_and_needs_no_geometry_key() -> None:
    scene = load_scene(preset="case-i")
    assert scene.geometry.kind == "plane"
    resolved = resolve(scene)
    assert resolved.record_scale is None and resolved.side_wall is None and resolved.wall_friction is None
    assert resolved.grain_volume == pytest.approx(0.2 * 0.1)
    mesh = resolved.mesh
    assert (mesh.nz, mesh.dz, mesh.wedge_angle) == (1, 0.0, 0.0)


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (["geometry.slot_width=0.02"], "geometry.slot_width applies to geometry.kind = slot only (this scene is plane)"),
        (["geometry.slot_model=wall_friction"], "geometry.slot_model applies to geometry.kind = slot only"),
        ([*AXI, "geometry.slot_cells=8"], "geometry.slot_cells applies to geometry.kind = slot only (this scene is axisymmetric)"),
        (["geometry.wall_friction=0.3"], "geometry.wall_friction applies to geometry.kind = slot only"),
        (["walls.side=no_slip"], "walls.side applies to geometry.kind = slot only"),
        ([*AXI, "walls.back=no_slip"], "an axisymmetric scene has no back wall (x = 0 is its axis)"),
        (["geometry.kind=slot"], "geometry.slot_width = 0 m is out of range for a slot: allowed > 0 and < the domain's length (0.448 m)"),
        (["geometry.kind=slot", "geometry.slot_width=0.5"], "geometry.slot_width = 0.5 m is out of range for a slot"),
        (["geometry.kind=slot", "geometry.slot_width=-0.01"], "geometry.slot_width = -0.01 m is out of range: allowed >= 0 m"),
        ([*SLOT, "geometry.slot_cells=3"], "geometry.slot_cells = 3 is not allowed: give an even number"),
        ([*SLOT, "geometry.slot_cells=0"], "geometry.slot_cells = 0 is out of range: allowed >= 2 and <= 400"),
        ([*SLOT, "geometry.wall_friction=-1"], "geometry.wall_friction = -1 is out of range: allowed >= 0 and <= 2"),
        ([*SLOT, "geometry.slot_model=wall"], "geometry.slot_model = 'wall' is not allowed: choose one of resolved, wall_friction"),
        (["geometry.kind=cylinder"], "geometry.kind = 'cylinder' is not allowed: choose one of plane, axisymmetric, slot"),
        (["geometry.wedge_angle=10"], "unknown key geometry.wedge_angle"),  # the wedge angle is fixed
    ],
)
def test_geometry_keys_are_validated_in_one_line(overrides: list[str], message: str) -> None:
    with pytest.raises(ConfigError) as error:
        load_scene(preset="case-i", overrides=overrides)
    assert message in str(error.value)
    assert "\n" not in str(error.value)


def test_the_slot_width_is_checked_against_the_domain_it_lives_in() -> None:
    load_scene(preset="case-i", overrides=["geometry.kind=slot", "geometry.slot_width=0.4", "domain.length=0.5"])
    with pytest.raises(ConfigError, match=r"< the domain's length \(0.3 m\)"):
        load_scene(preset="case-i", overrides=["geometry.kind=slot", "geometry.slot_width=0.4", "domain.length=0.3"])


def test_an_axisymmetric_column_is_a_wedge_sized_by_lube_et_al() -> None:
    scene = load_scene(preset="case-i", overrides=AXI)
    mesh = mesh_for(scene)
    assert mesh.wedge_angle == WEDGE_ANGLE and mesh.nz == 1
    # The domain's radius from Lube et al. 2004 at a = 0.5: (r - r0)/r0 = 1.24 a.
    assert estimate_runout(scene.pile, "axisymmetric") == pytest.approx(0.2 * (1 + 0.62))
    assert mesh.length >= 0.2 * 1.62 * scene.domain.runout_margin - mesh.dx
    resolved = resolve(scene)
    # The pile is a cylinder of radius L and height H; the record is per whole revolution.
    assert resolved.grain_volume == pytest.approx(math.pi * 0.2**2 * 0.1)
    assert resolved.record_scale == pytest.approx(math.pi / math.tan(math.radians(WEDGE_ANGLE / 2)))
    # The wedge mesh's cells are exact rings: the pile's share of it times the factor is pi L^2 H.
    wedge = 0.2**2 * mesh.wedge_half_tan * 0.1
    assert wedge * resolved.record_scale == pytest.approx(resolved.grain_volume)


def test_the_axisymmetric_runout_law_has_two_branches() -> None:
    assert axisymmetric_runout(1.0) == pytest.approx(1.24)
    assert axisymmetric_runout(4.0) == pytest.approx(3.2)
    # They meet at a = 1.7 within about 1 % (2.108 and 2.086).
    assert axisymmetric_runout(1.7 - 1e-9) == pytest.approx(axisymmetric_runout(1.7), rel=0.011)
    assert law("lube2004_height")(2.0) == pytest.approx(2.0 / (0.88 * 2.0 ** (1 / 6)))  # H/h = a / (0.88 a^(1/6))
    assert law("lajeunesse2004_height")(2.0) == pytest.approx(2.0 / 0.74)
    assert {lw.kind for lw in laws_for("axisymmetric")} == {"axisymmetric"}
    assert {lw.kind for lw in laws_for("slot")} == {"plane"}  # a slot is compared with the channel laws
    assert law("lube2004_small_a").describe() == "(r_inf - r_0)/r_0 = 1.24 a (+/- 20 %)"
    assert law("lube2004_height").describe() == "h_inf/r_0 = 0.88 a^(1/6) for a > 0.74"


def test_a_resolved_slot_is_half_its_width_deep() -> None:
    scene = load_scene(preset="mui-slot")
    assert (scene.geometry.kind, scene.geometry.slot_model, scene.geometry.slot_width) == ("slot", "resolved", 0.02)
    resolved = resolve(scene)
    mesh = resolved.mesh
    assert (mesh.nz, mesh.dz) == (2, pytest.approx(0.005))  # 4 cells across the width, 2 meshed
    assert mesh.thickness == pytest.approx(0.01)
    assert mesh.cells == mesh.nx * mesh.ny * 2
    assert resolved.record_scale == pytest.approx(2 / 0.02)  # per metre of width
    assert resolved.grain_volume == pytest.approx(0.06 * 0.2)
    assert resolved.side_wall == "partial_slip"  # as the floor
    # The step bound and the pressure correctors count the spacing across the slot too.
    fine = resolve(load_scene(preset="mui-slot", overrides=["geometry.slot_cells=8", "numerics.solver=interFoam"]))
    assert fine.max_time_step == pytest.approx(fine.max_courant * 0.0025 / (0.5 * (9.81 * 0.2) ** 0.5), rel=1e-3)
    assert fine.pressure_correctors == 10  # 0.025 m / 2.5 mm
    assert resolve(load_scene(preset="mui-slot", overrides=["walls.side=no_slip"])).side_wall == "no_slip"


def test_a_wall_friction_slot_is_the_plane_mesh_with_the_side_walls_friction() -> None:
    scene = load_scene(preset="mui-slot", overrides=["geometry.slot_model=wall_friction"])
    resolved = resolve(scene)
    mesh = resolved.mesh
    assert (mesh.nz, mesh.dz) == (1, 0.0)
    assert resolved.record_scale is None  # per metre of depth = of width
    wf = resolved.wall_friction
    assert wf is not None and wf.width == 0.02
    assert wf.mu_w == pytest.approx(0.38)  # "auto": the grains' mu_s
    assert wf.speed == pytest.approx(0.01 * math.sqrt(9.81 * 0.2))
    given = resolve(load_scene(preset="mui-slot", overrides=["geometry.slot_model=wall_friction",
                                                             "geometry.wall_friction=0.25"]))
    assert given.wall_friction is not None and given.wall_friction.mu_w == 0.25
    slip = resolve(load_scene(preset="mui-slot", overrides=["geometry.slot_model=wall_friction", "walls.side=slip"]))
    assert slip.wall_friction is not None and slip.wall_friction.mu_w == 0.0
    paper = resolve(load_scene(preset="case-i", overrides=[*SLOT, "geometry.slot_model=wall_friction"]))
    assert paper.wall_friction is not None
    assert paper.wall_friction.mu_w == pytest.approx(math.sin(math.radians(34.0)))


@pytest.mark.filterwarnings("ignore:geometry.wall_friction = 0.3 applies to")  # said for the resolved one
def test_a_slot_study_may_set_both_models_keys() -> None:
    # One study runs the same slot with either model: each model's own keys are accepted for both
    # (the resolved slot says it ignores wall_friction: tests/studies/test_sweep_input_guards.py).
    for model in ("resolved", "wall_friction"):
        scene = load_scene(preset="mui-slot", overrides=[f"geometry.slot_model={model}", "geometry.slot_cells=8",
                                                         "geometry.wall_friction=0.3"])
        assert scene.geometry.slot_cells == 8 and scene.geometry.wall_friction == 0.3


def test_case_json_of_a_case_from_before_the_kinds_reads() -> None:
    from foampile.scene import ResolvedScene

    data = resolve(load_scene(preset="case-i")).to_json()
    for key in ("record_scale", "side_wall", "wall_friction"):
        data.pop(key)
    for key in ("nz", "dz", "wedge_angle"):
        data["mesh"].pop(key)
    data["scene"].pop("geometry")
    old = ResolvedScene.from_json(data)
    assert old.mesh.nz == 1 and old.scene.geometry.kind == "plane" and old.record_scale is None
    assert old.scene.geometry.wall_friction == AUTO


@pytest.mark.parametrize("preset, overrides, words", [
    ("case-i", [], "0.448 x 0.116 m box, 112 x 29 = 3248 cells of 4 mm"),
    ("lube2004-sand", [], "a 5 deg wedge of 0.306 m radius x 0.112 m (axisymmetric), 60 x 22 = 1320 cells of 5.11 mm"),
    ("mui-slot", ["geometry.slot_model=resolved"], "0.6 x 0.23 x 0.01 m box (half of a slot), 120 x 46 x 2 = 11040 cells of 5 mm"),
    ("mui-slot", ["geometry.slot_model=wall_friction"], "0.6 x 0.23 m box (slot, wall_friction), 120 x 46 = 5520 cells of 5 mm"),
])
def test_the_box_is_described_for_each_kind(preset: str, overrides: list[str], words: str) -> None:
    scene = load_scene(preset=preset, overrides=overrides)
    assert mesh_for(scene).describe(scene.geometry.kind) == words
