"""Inputs that used to give a traceback or be accepted silently: each is one clear line, a
warning, or (a BOM) simply read.

Scene files that are folders, binaries, not UTF-8 or start with a BOM; a cell size too small to
count its cells; a name with a trailing newline; a key given twice; text that the written
scene.toml must carry back exactly; measured-profile CSVs with a BOM, a decimal comma or another
unit than metres.
"""

from __future__ import annotations

import dataclasses
import os
import resource
import subprocess
import sys
import tomllib
import warnings
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from foampile.errors import ConfigError, FoampileError, FoampileWarning
from foampile.scene import load_scene, read_profile_csv, read_toml, scene_from_dict, scene_to_toml
from foampile.scene.loading import preset_path

CSV = "# citation: a made-up deposit\nx_m,h_m\n0.0,0.05\n0.1,0.03\n0.2,0.0\n"


def one_line(error: pytest.ExceptionInfo[BaseException]) -> str:
    message = str(error.value)
    assert message and "\n" not in message
    return message


# ---------------------------------------------------------------------------------------------
# The mesh-size guard


def test_a_tiny_cell_size_is_refused_in_one_line_without_overflow() -> None:
    with pytest.raises(ConfigError) as error:
        load_scene(preset="case-i", overrides=["numerics.cell_size=1e-200"])  # (1e-300 OpenFOAM reads as 0)
    message = one_line(error)
    assert message.startswith("numerics.cell_size = 1e-200 m gives more than 1e308 cells")
    assert "numerics.max_cells" in message


# ---------------------------------------------------------------------------------------------
# Scene files


def test_a_scene_file_that_is_a_folder_is_named(tmp_path: Path) -> None:
    with pytest.raises(ConfigError) as error:
        read_toml(tmp_path)
    assert one_line(error) == f"scene file {tmp_path} is a folder: give the scene's .toml file"


@pytest.mark.parametrize("content, offset, byte", [
    (b'name = "caf\xe9"\n', 11, 0xE9),  # Latin-1
    (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR", 0, 0x89),  # a binary
    (b'\xef\xbb\xbfname = "caf\xe9"\n', 14, 0xE9),  # the offset counts the BOM's bytes too
])
def test_a_scene_file_that_is_not_utf8_names_the_byte(tmp_path: Path, content: bytes, offset: int, byte: int) -> None:
    path = tmp_path / "scene.toml"
    path.write_bytes(content)
    with pytest.raises(ConfigError) as error:
        read_toml(path)
    assert one_line(error) == (
        f"scene file {path} is not UTF-8 text (byte 0x{byte:02x} at offset {offset}): save it as UTF-8"
    )


def test_a_scene_file_with_a_bom_is_read(tmp_path: Path) -> None:
    path = tmp_path / "scene.toml"
    path.write_bytes(b'\xef\xbb\xbfname = "bom"\n[pile]\nlength = 0.1\nheight = 0.05\n')
    assert load_scene(path).name == "bom"


# ---------------------------------------------------------------------------------------------
# Names


@pytest.mark.parametrize("name", ["abc\n", "abc\r\n", "abc\n\n"])
def test_a_name_with_a_trailing_newline_is_refused(name: str) -> None:
    with pytest.raises(ConfigError) as error:
        scene_from_dict({"name": name})
    assert one_line(error).startswith(f"name = {name!r} is not allowed")


def test_a_preset_name_with_a_trailing_newline_is_refused() -> None:
    with pytest.raises(ConfigError, match="preset 'case-i\\\\n' does not exist"):
        preset_path("case-i\n")


# ---------------------------------------------------------------------------------------------
# --set


def test_a_key_set_twice_is_refused_naming_both_values() -> None:
    with pytest.raises(ConfigError) as error:
        load_scene(preset="case-i", overrides=["grains.friction_angle=30", "grains.friction_angle = 34"])
    assert one_line(error) == (
        "--set grains.friction_angle is given twice ('30' and '34'): give each key once"
    )


def test_different_keys_and_one_key_once_are_fine() -> None:
    scene = load_scene(preset="case-i", overrides=["grains.friction_angle=30", "grains.density=2500"])
    assert (scene.grains.friction_angle, scene.grains.density) == (30, 2500)


# ---------------------------------------------------------------------------------------------
# scene.toml carries any text back


@pytest.mark.parametrize("text", [
    "caf\u00e9 \U0001F600 (an emoji outside the BMP)", "del\x7f", "bell\x07", "esc\x1b[31m", "nul\x00",
    'quote " and backslash \\', "tab\tnewline\ncr\r", "\u2028\ufeff",
])
def test_scene_toml_reads_back_to_the_same_text(text: str) -> None:
    scene = load_scene(preset="case-i")
    scene = dataclasses.replace(scene, description=text,
                                experiment=dataclasses.replace(scene.experiment, citation=text))
    back = scene_from_dict(tomllib.loads(scene_to_toml(scene)))
    assert (back.description, back.experiment.citation) == (text, text)


@settings(max_examples=300, deadline=None)
@given(st.text(), st.text())
def test_scene_toml_round_trip_for_any_text(description: str, citation: str) -> None:
    scene = load_scene(preset="case-ii")
    scene = dataclasses.replace(scene, description=description,
                                experiment=dataclasses.replace(scene.experiment, citation=citation))
    assert scene_from_dict(tomllib.loads(scene_to_toml(scene))) == scene


# ---------------------------------------------------------------------------------------------
# Measured profiles


def test_a_profile_with_a_bom_is_read(tmp_path: Path) -> None:
    path = tmp_path / "p.csv"
    path.write_bytes(b"\xef\xbb\xbf" + CSV.encode())
    profile = read_profile_csv(path)
    assert profile.citation == "a made-up deposit" and list(profile.h) == [0.05, 0.03, 0.0]


def test_a_decimal_comma_is_refused_naming_the_file_and_line(tmp_path: Path) -> None:
    path = tmp_path / "p.csv"
    path.write_text("x_m,h_m\n0.0,0,05\n0.1,0.03\n")
    with pytest.raises(FoampileError) as error:
        read_profile_csv(path)
    assert one_line(error) == (
        f"experiment profile {path}, line 2: 3 values but the header names 2 columns:"
        " write numbers with a decimal point (0.05, not 0,05)"
    )


def test_a_quoted_decimal_comma_suggests_the_decimal_point(tmp_path: Path) -> None:
    path = tmp_path / "p.csv"
    path.write_text('x_m,h_m\n0.0,"0,05"\n0.1,0.03\n')
    with pytest.raises(FoampileError, match="line 2: expected numbers in x_m and h_m: write numbers with a decimal"):
        read_profile_csv(path)


@pytest.mark.parametrize("rows, column, unit", [
    ("0,5\n10,3\n20,0\n", "h_m", "cm"),  # 5 cm under a 10 cm pile, written as 5
    ("0,50\n100,30\n200,0\n", "h_m", "mm"),
    ("0,0.05\n300,0.03\n600,0\n", "x_m", "mm"),  # x up to 600 "m" beside a 10 cm pile
])
def test_numbers_in_another_unit_are_warned_about(tmp_path: Path, rows: str, column: str, unit: str) -> None:
    path = tmp_path / "p.csv"
    path.write_text("# citation: lab book\nx_m,h_m\n" + rows)
    with pytest.warns(FoampileWarning) as caught:
        load_scene(preset="case-i", overrides=[f"experiment.profile={path}"])  # pile.height = 0.1 m
    message = str(caught[0].message)
    assert f"{column} reaches" in message and f"are they in {unit}?" in message and str(path) in message


def test_a_plausible_profile_gives_no_warning(tmp_path: Path) -> None:
    path = tmp_path / "p.csv"
    path.write_text(CSV)
    with warnings.catch_warnings():
        warnings.simplefilter("error", FoampileWarning)
        load_scene(preset="case-i", overrides=[f"experiment.profile={path}"])


# ---------------------------------------------------------------------------------------------
# A profile that is not a file of some size (issue 19, item 1)


def _setup_with_profile(profile: Path, case: Path) -> subprocess.CompletedProcess[str]:
    """`foampile setup` with the profile attached, in a process that may use at most 1 GB and 60 s:
    reading /dev/zero without limit ends there (MemoryError or timeout), not in the machine's OOM killer."""
    def limit() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))

    return subprocess.run(
        [sys.executable, "-m", "foampile", "setup", "--preset", "case-i", "--set", f"experiment.profile={profile}",
         "--set", "experiment.citation=x", str(case)],
        capture_output=True, text=True, timeout=60, preexec_fn=limit,
    )


@pytest.mark.parametrize("what", ["/dev/zero", "/dev/urandom", "fifo", "folder", "huge"])
def test_a_profile_that_is_no_regular_file_of_some_size_is_one_line(tmp_path: Path, what: str) -> None:
    if what == "fifo":
        profile = tmp_path / "deposit.csv"
        os.mkfifo(profile)  # opening it would block until someone writes
    elif what == "folder":
        profile = tmp_path / "deposits"
        profile.mkdir()
    elif what == "huge":
        profile = tmp_path / "deposit.csv"
        with open(profile, "wb") as stream:
            stream.truncate(20_000_000)  # sparse: no disk used
    else:
        profile = Path(what)
    result = _setup_with_profile(profile, tmp_path / "c")
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"foampile: error: experiment.profile: experiment profile {profile}")
    assert ("larger than 10 MB" if what == "huge" else "is not a regular file") in lines[0]
    assert not (tmp_path / "c").exists()


# ---------------------------------------------------------------------------------------------
# Scenes whose run would end "at rest" without meaning it (issue 19, items 7 and 10)


@pytest.mark.parametrize("override, start", [
    ("rest.check_from=100", "rest.check_from = 100 s must be before numerics.end_time = 1.5 s"),
    ("numerics.end_time=1e-5", "numerics.end_time = 1e-05 s is shorter than the first time step (0.000202 s)"),
    ("numerics.gravity_ramp=100", "numerics.gravity_ramp = 100 s must end before the rest is checked"),
    ("rest.speed=100", "rest.speed = 100 m/s is out of range for this pile: allowed < 0.248 m/s"),
    ("post.runout_threshold=1", "post.runout_threshold = 1 m is out of range for this pile: allowed < 0.05 m"),
    ("grains.density=0.5", "grains.density = 0.5 kg/m^3 must exceed air.density = 1 kg/m^3"),
    ("air.density=5000", "grains.density = 2600 kg/m^3 must exceed air.density = 5000 kg/m^3"),
])
def test_a_scene_that_could_not_mean_at_rest_is_one_line(override: str, start: str) -> None:
    with pytest.raises(ConfigError) as error:
        load_scene(preset="case-i", overrides=[override])
    assert one_line(error).startswith(start)


def test_the_defaults_and_the_papers_ramp_pass() -> None:
    load_scene(preset="case-i", overrides=["numerics.gravity_ramp=0.01", "rest.check_from=0.5", "rest.speed=0.1"])


def test_a_rejected_profile_is_quoted_back_only_in_part(tmp_path: Path) -> None:
    path = tmp_path / "environ"
    path.write_bytes(b"SECRET_TOKEN=abc123\x00HOME=/root\x00" + b"PATH=/usr/bin:" * 40)
    with pytest.raises(FoampileError) as error:
        read_profile_csv(path)
    message = one_line(error)
    quoted = message.split("; it has ", 1)[1]
    assert len(quoted) <= 60 and quoted.endswith("...") and "\x00" not in message


# ---------------------------------------------------------------------------------------------
# What granularInterFoam's coupling cannot do (issue 16): each refused in one line


@pytest.mark.parametrize("override, start", [
    ("numerics.momentum_predictor=false", "numerics.momentum_predictor = false is allowed with numerics.solver ="
                                           " interFoam only"),
    ("numerics.outer_correctors=2", "numerics.outer_correctors = 2 is out of range for numerics.solver ="
                                     " granularInterFoam: allowed <= 1"),
    ("numerics.max_courant=2", "numerics.max_courant = 2 is out of range for numerics.solver = granularInterFoam:"
                                " allowed <= 1"),
    ("numerics.max_alpha_courant=1.5", "numerics.max_alpha_courant = 1.5 is out of range"),
    ("numerics.max_courant_all_cells=1.5", "numerics.max_courant_all_cells = 1.5 is out of range: allowed > 0 and <= 1"),
    # The coupling's own settings are granularInterFoam's: interFoam refuses them rather than ignore them.
    ("numerics.solver=interFoam numerics.viscous_pressure=1", "numerics.viscous_pressure = 1 is a setting of"
                                                               " numerics.solver = granularInterFoam: interFoam does"
                                                               " not use it"),
    ("numerics.solver=interFoam numerics.courant_cells=all", "numerics.courant_cells = 'all' is a setting of"
                                                              " numerics.solver = granularInterFoam"),
    # A preconditioner is PBiCGStab's: smoothSolver would ignore it, so it is refused.
    ("numerics.velocity_solver=smoothSolver numerics.velocity_preconditioner=GAMG",
     "numerics.velocity_preconditioner = 'GAMG' preconditions PBiCGStab: numerics.velocity_solver = 'smoothSolver'"
     " takes none"),
    ("numerics.velocity_solver=smoothSolver numerics.velocity_preconditioner=DILU",
     "numerics.velocity_preconditioner = 'DILU' preconditions PBiCGStab"),
])
def test_what_the_coupling_cannot_do_is_one_line(override: str, start: str) -> None:
    with pytest.raises(ConfigError) as error:
        load_scene(preset="case-i", overrides=override.split())
    assert one_line(error).startswith(start)


@pytest.mark.parametrize("overrides", [
    ["numerics.pressure_correctors=4"],
    # Odd counts diverged with the rotational correction at its whole Jacobi estimate; at half of it
    # 1 and 3 come to rest (issue 23, docs/model.md), so they are no longer refused.
    ["numerics.pressure_correctors=3"],
    ["numerics.pressure_correctors=1"],
    ["numerics.pressure_correctors=3", "numerics.solver=interFoam"],
    ["numerics.viscous_pressure=1", "numerics.courant_cells=all", "numerics.extrapolate_pressure=false"],
    ["numerics.momentum_predictor=false", "numerics.solver=interFoam"],
    ["numerics.max_courant=1", "numerics.max_alpha_courant=1"],
    ["numerics.max_courant=2", "numerics.solver=interFoam"],
    ["numerics.velocity_solver=smoothSolver"],
    ["numerics.velocity_preconditioner=GAMG", "numerics.solver=interFoam"],
])
def test_what_the_coupling_can_do_passes(overrides: list[str]) -> None:
    load_scene(preset="case-i", overrides=overrides)
