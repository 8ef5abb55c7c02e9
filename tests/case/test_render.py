"""Case rendering from the templates: pure Python, no OpenFOAM."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from foampile.case import read_case, render_case, write_case
from foampile.errors import FoampileError
from support.foam import parse_dictionary_text
from foampile.scene import ResolvedScene, load_scene, mesh_for, resolve

LIBRARY = Path("/cache/lib/libfoampile.so")

EXPECTED_FILES = {
    "0/U", "0/p_rgh", "0/alpha.grains", "constant/transportProperties", "constant/g", "constant/hRef",
    "constant/turbulenceProperties", "system/controlDict", "system/fvSchemes", "system/fvSolution",
    "system/blockMeshDict", "system/setFieldsDict", "system/decomposeParDict", "Allrun", "case.foam", "case.json", "scene.toml",
}


def test_a_case_has_every_file_and_the_scene_values() -> None:
    scene = load_scene(preset="case-i", overrides=["grains.friction_angle=38.75"])
    files = render_case(resolve(scene), LIBRARY)
    assert EXPECTED_FILES <= set(files)
    transport = parse_dictionary_text(files["constant/transportProperties"])
    grains = transport["grains"]
    coefficients = grains["MohrCoulombVonMisesCoeffs"]
    assert grains["transportModel"] == "MohrCoulombVonMises"
    assert float(coefficients["frictionAngle"]) == 38.75
    assert float(coefficients["beta"]) == 0.075
    assert float(transport["sigma"]) == 2e-5
    assert float(transport["air"]["nu"]) == pytest.approx(1e-5)  # 1e-5 Pa s / 1 kg/m^3
    control = parse_dictionary_text(files["system/controlDict"])
    assert control["libs"] == ['"libfoampile.so"'] and control["application"] == "granularInterFoam"
    assert float(control["endTime"]) == scene.numerics.end_time
    mesh = mesh_for(scene)
    assert f"({mesh.nx} {mesh.ny} 1)" in files["system/blockMeshDict"]
    assert "box (-1 -1 -1) (0.2 0.1 1)" in files["system/setFieldsDict"]
    assert "{{" not in "".join(files.values())


@pytest.mark.parametrize("preset", ["case-i", "lube2004-sand"])
def test_case_json_records_the_numbers_the_solver_gets(preset: str) -> None:
    resolved = resolve(load_scene(preset=preset))
    files = render_case(resolved, LIBRARY)
    recorded = json.loads(files["case.json"])
    control = parse_dictionary_text(files["system/controlDict"])
    rest = control["functions"]["grainsAtRest"]
    assert float(control["deltaT"]) == recorded["initial_time_step"]
    assert float(control["maxDeltaT"]) == recorded["max_time_step"]
    assert float(rest["restSpeed"]) == recorded["rest_speed"] and float(rest["checkFrom"]) == recorded["rest_check_from"]
    # Every number is written exactly (one filter); the steps are set to a few digits, as a person
    # would write them, where they are chosen (resolve), not where they are printed.
    assert len(repr(recorded["max_time_step"])) <= 9 and len(repr(recorded["initial_time_step"])) <= 9


def test_a_case_names_the_library_and_solver_by_name_only() -> None:
    """Issue 19, item 19: no file of a case holds the cache's path (it could not move to a node with
    another home); Allrun finds the build by its key below the cache that runs it."""
    for solver in ("granularInterFoam", "interFoam"):
        files = render_case(resolve(load_scene(preset="case-i", overrides=[f"numerics.solver={solver}"])), LIBRARY)
        assert not [name for name, text in files.items() if str(LIBRARY.parent) in text]
        control = parse_dictionary_text(files["system/controlDict"])
        assert control["application"] == solver
        for function in control["functions"].values():
            assert function["libs"] == ['"libfoampile.so"']
        allrun = files["Allrun"]
        assert f"/lib/{LIBRARY.parent.name}}}" in allrun and "FOAMPILE_NATIVE" in allrun
        assert f"\n{solver} > log.{solver} 2>&1\n" in allrun


def test_walls_follow_the_scene() -> None:
    scene = load_scene(preset="case-i", overrides=["walls.back=no_slip", "walls.top=slip"])
    files = render_case(resolve(scene), LIBRARY)
    u = parse_dictionary_text(files["0/U"])["boundaryField"]
    assert u["back"]["type"] == "noSlip"
    assert u["floor"]["type"] == "navierSlip"
    assert float(u["floor"]["slipLength"]) == pytest.approx(0.002)  # the preset's b = 2 mm
    assert "pRefPoint" in files["system/fvSolution"]
    assert "totalPressure" not in files["0/p_rgh"]
    open_top = render_case(resolve(load_scene(preset="case-i")), LIBRARY)
    assert "totalPressure" in open_top["0/p_rgh"]
    assert "pRefPoint" not in open_top["system/fvSolution"]


@pytest.mark.parametrize(
    ("overrides", "preconditioner"),
    [
        ([], "DILU"),
        (["numerics.solver=interFoam"], "DILU"),
        (["numerics.velocity_preconditioner=GAMG"], "GAMG"),
        (["numerics.solver=interFoam", "numerics.velocity_preconditioner=GAMG"], "GAMG"),
        (["numerics.velocity_solver=smoothSolver"], "none"),
    ],
)
def test_the_momentum_solve_is_preconditioned_as_resolved(overrides: list[str], preconditioner: str) -> None:
    resolved = resolve(load_scene(preset="case-i", overrides=overrides))
    assert resolved.velocity_preconditioner == preconditioner
    solvers = parse_dictionary_text(render_case(resolved, LIBRARY)["system/fvSolution"])["solvers"]
    for name in ("Ux", "UFinal"):  # Ux: the first correctors', by the regular expression "U.*"
        if preconditioner == "none":
            assert solvers[name]["solver"] == "smoothSolver" and "preconditioner" not in solvers[name]
            continue
        assert solvers[name]["solver"] == "PBiCGStab"
        given = solvers[name]["preconditioner"]
        if preconditioner == "GAMG":  # a sub-dictionary: one V-cycle per Krylov iteration
            assert (given["preconditioner"], int(given["nVcycles"])) == ("GAMG", 1)
        else:
            assert given == "DILU"


@pytest.mark.parametrize(
    ("overrides", "tolerance"),
    [
        ([], 1e-7),
        (["numerics.velocity_preconditioner=GAMG"], 1e-8),
        (["numerics.velocity_preconditioner=GAMG", "numerics.final_pressure_tolerance=1e-9"], 1e-9),
    ],
)
def test_the_last_pressure_solve_tolerance_follows_the_preconditioner(overrides: list[str], tolerance: float) -> None:
    """docs/model.md, "The grain fraction's bound": GAMG's momentum answers need the last pressure
    solve ten times tighter on a fine mesh; the other pressure solves keep 1e-7 and their relTol."""
    resolved = resolve(load_scene(preset="case-i", overrides=overrides))
    solvers = parse_dictionary_text(render_case(resolved, LIBRARY)["system/fvSolution"])["solvers"]
    assert float(solvers["p_rghFinal"]["tolerance"]) == resolved.final_pressure_tolerance == tolerance
    assert float(solvers["p_rgh"]["tolerance"]) == 1e-7 and float(solvers["p_rghFinal"]["relTol"]) == 0


@pytest.mark.parametrize(
    ("overrides", "bound", "tolerance"),
    [
        ([], None, 1e-7),
        (["numerics.max_step_overshoot=1e-5"], 1e-5, 1e-6),
        (["numerics.max_step_overshoot=1e-5", "numerics.velocity_preconditioner=GAMG"], 1e-5, 1e-7),
    ],
)
def test_the_overshoot_control_is_rendered_only_when_asked(
    overrides: list[str], bound: float | None, tolerance: float
) -> None:
    """numerics.max_step_overshoot: off by default; on, granularInterFoam's PIMPLE dictionary
    carries it and the last pressure solve starts ten times looser than the preconditioner's own,
    which the solver tightens where needed."""
    resolved = resolve(load_scene(preset="case-i", overrides=overrides))
    dictionary = parse_dictionary_text(render_case(resolved, LIBRARY)["system/fvSolution"])
    if bound is None:
        assert "maxStepOvershoot" not in dictionary["PIMPLE"]
    else:
        assert float(dictionary["PIMPLE"]["maxStepOvershoot"]) == bound
    assert float(dictionary["solvers"]["p_rghFinal"]["tolerance"]) == resolved.final_pressure_tolerance
    assert resolved.final_pressure_tolerance == pytest.approx(tolerance)


def test_interfoam_refuses_the_overshoot_control() -> None:
    with pytest.raises(FoampileError, match="max_step_overshoot"):
        load_scene(preset="case-i", overrides=["numerics.solver=interFoam", "numerics.max_step_overshoot=1e-5"])


def test_a_case_recorded_before_the_preconditioner_was_chosen_reads_as_dilu() -> None:
    recorded = resolve(load_scene(preset="case-i")).to_json()
    del recorded["velocity_preconditioner"], recorded["final_pressure_tolerance"]
    old = ResolvedScene.from_json(recorded)
    assert (old.velocity_preconditioner, old.final_pressure_tolerance) == ("DILU", 1e-7)


@pytest.mark.parametrize(("model", "stress", "floor"), [("MohrCoulombVonMises", "mixture", 0.01), ("muI", "bulk", 0.1)])
def test_the_interface_is_rendered_as_resolved_for_each_law(model: str, stress: str, floor: float) -> None:
    resolved = resolve(load_scene(preset="case-i", overrides=[f"rheology.model={model}"]))
    grains = parse_dictionary_text(render_case(resolved, LIBRARY)["constant/transportProperties"])["grains"]
    coefficients = grains[f"{model}Coeffs"]
    assert (coefficients["interfaceStress"], float(coefficients["interfaceAlphaMin"])) == (stress, floor)


def test_a_case_recorded_before_the_interface_was_auto_reads_the_interface_it_ran_with() -> None:
    # Its scene held the interface itself then ("mixture", 0.01 unless it said otherwise).
    for given, expected in (([], ("mixture", 0.01)), (["rheology.interface_stress=bulk"], ("bulk", 0.01))):
        recorded = resolve(load_scene(preset="case-i", overrides=given)).to_json()
        del recorded["interface_stress"], recorded["interface_alpha_min"]
        recorded["scene"]["rheology"]["interface_alpha_min"] = 0.01
        if not given:
            recorded["scene"]["rheology"]["interface_stress"] = "mixture"
        old = ResolvedScene.from_json(recorded)
        assert (old.interface_stress, old.interface_alpha_min) == expected


def test_write_case_refuses_to_overwrite(tmp_path: Path) -> None:
    scene = load_scene(preset="case-ii")
    case = tmp_path / "c"
    write_case(scene, case, LIBRARY)
    assert (case / "Allrun").stat().st_mode & 0o100
    assert read_case(case).scene == scene
    (case / "precious").write_text("result")
    with pytest.raises(FoampileError, match="pass --force"):
        write_case(scene, case, LIBRARY)
    assert (case / "precious").read_text() == "result"
    write_case(load_scene(preset="case-i"), case, LIBRARY, force=True)
    assert not (case / "precious").exists()
    assert read_case(case).name == "case-i"
    assert [p.name for p in tmp_path.iterdir()] == ["c"], "no staging folders left behind"


def test_saved_scene_toml_reads_back(tmp_path: Path) -> None:
    scene = load_scene(preset="case-i", overrides=["grains.friction_angle=30"])
    case = tmp_path / "c"
    write_case(scene, case, LIBRARY)
    assert load_scene(case / "scene.toml") == scene
    assert json.loads((case / "case.json").read_text())["scene"]["grains"]["friction_angle"] == 30


def test_not_a_case(tmp_path: Path) -> None:
    with pytest.raises(FoampileError, match="not a foampile case"):
        read_case(tmp_path)


def test_a_hand_edited_case_json_with_wrong_types_is_one_line(tmp_path: Path) -> None:
    case = tmp_path / "c"
    write_case(load_scene(preset="case-i"), case, LIBRARY)
    data = json.loads((case / "case.json").read_text())
    for where, key, value in (("mesh", "nx", "a"), (None, "bulk_alpha", None), ("limits", "max_speed", True)):
        broken = json.loads(json.dumps(data))
        (broken[where] if where else broken)[key] = value
        (case / "case.json").write_text(json.dumps(broken))
        with pytest.raises(FoampileError, match="case.json cannot be read: the recorded case is incomplete or damaged"):
            read_case(case)
