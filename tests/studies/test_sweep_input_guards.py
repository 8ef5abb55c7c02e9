"""Sweep inputs that used to be accepted silently or give a traceback: values equal as numbers,
a point's override of a --set key, and a damaged sweep.json."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from foampile.errors import ConfigError, FoampileError
from foampile.studies import Base, parse_vary, read_plan


@pytest.mark.parametrize("values, named", [
    ("30,30.0,3e1", "30, 30.0 and 3e1"),
    ("30,34,30.0", "30 and 30.0"),
    ("slip,\"slip\"", 'slip and "slip"'),
    ("30,30", "30 and 30"),
])
def test_values_equal_as_values_are_refused_naming_them(values: str, named: str) -> None:
    with pytest.raises(ConfigError) as error:
        parse_vary(f"grains.friction_angle={values}")
    assert str(error.value) == (
        f"--vary grains.friction_angle: a value is repeated ({named} are the same value): give each once"
    )


def test_distinct_values_and_a_bool_beside_a_number_are_kept() -> None:
    assert parse_vary("grains.friction_angle=30,30.5,3e2").values == (30, 30.5, 300.0)
    assert parse_vary("interface.semi_implicit=true,false").values == (True, False)


def test_a_points_value_replaces_a_set_of_the_same_key() -> None:
    # The scene refuses a key given twice; a sweep point is meant to override its base.
    base = Base(preset="case-i", sets=("grains.friction_angle=30", "grains.density=2500"))
    scene = base.load(["grains.friction_angle=38"])
    assert (scene.grains.friction_angle, scene.grains.density) == (38, 2500)


@pytest.mark.parametrize("content", [
    "{bad", "", "[]", '{"a": 1}',
    json.dumps({"base_config": None, "base_preset": "case-i", "sets": [], "vary": "x", "keep": "area", "jobs": 1}),
    json.dumps({"base_config": None, "base_preset": "case-i", "sets": [], "vary": [], "keep": "area", "jobs": 1,
                "cases": [{"name": "../elsewhere", "values": {}}]}),
    json.dumps({"base_config": None, "base_preset": "case-i", "sets": [], "vary": [], "keep": "area", "jobs": 1,
                "cases": [{"name": 3}]}),
])
def test_a_damaged_sweep_json_is_one_line_naming_it(tmp_path: Path, content: str) -> None:
    (tmp_path / "sweep.json").write_text(content)
    with pytest.raises(FoampileError) as error:
        read_plan(tmp_path)
    message = str(error.value)
    assert "\n" not in message
    assert message.startswith(f"{tmp_path / 'sweep.json'} is damaged or not a sweep's record")


def test_a_sweep_json_that_is_not_text_is_one_line(tmp_path: Path) -> None:
    (tmp_path / "sweep.json").write_bytes(b"\xff\xfe\x00{")
    with pytest.raises(FoampileError, match="sweep.json is damaged or not a sweep's record"):
        read_plan(tmp_path)


# ---------------------------------------------------------------------------------------------
# What a sweep used to ignore silently, and what its dry run let pass (issue 19, item 16)


def _sweep(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str]:
    from foampile.cli import main

    code = main(["sweep", "--preset", "case-i", *args])
    return code, capsys.readouterr().err.strip()


@pytest.mark.parametrize("args, says", [
    (["--jobs", "100"], "--jobs 100 x --np 1 = 100 cores, more than the"),
    (["--jobs", "2", "--np", "2"], "--jobs 2 x --np 2 = 4 cores, more than the"),
    (["--set", "grains.friction_angle=34"], "--set grains.friction_angle is also varied (--vary grains.friction_angle)"),
    (["--keep", "height"], "--keep height applies to a --vary pile.aspect_ratio sweep only"),
])
def test_the_dry_run_refuses_what_the_sweep_refuses(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                    args: list[str], says: str) -> None:
    from foampile.run.parallel import usable_cores

    if "--jobs" in args and usable_cores() >= 4:
        pytest.skip("a machine of 4 cores or more runs these")
    for dry in (["--dry-run"], []):
        code, err = _sweep(capsys, "--vary", "grains.friction_angle=30,38", *args, *dry, str(tmp_path / "s"))
        assert code == 2 and says in err and len(err.splitlines()) == 1, err
    assert not (tmp_path / "s").exists()


def test_wall_friction_given_to_a_resolved_slot_is_said(recwarn: pytest.WarningsRecorder) -> None:
    from foampile.errors import FoampileWarning
    from foampile.scene import load_scene

    load_scene(preset="mui-slot", overrides=["geometry.slot_model=resolved", "geometry.wall_friction=0.3"])
    said = [str(w.message) for w in recwarn if issubclass(w.category, FoampileWarning)]
    assert said == ["geometry.wall_friction = 0.3 applies to geometry.slot_model = wall_friction: this resolved"
                    " slot meshes its side walls and ignores it"]
