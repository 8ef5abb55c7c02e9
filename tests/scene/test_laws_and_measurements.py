"""The reference data: the published laws as the notes state them, and measured deposits from CSV."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from foampile.case import render_case, write_case
from foampile.errors import ConfigError, FoampileError
from foampile.results import measurement_for, runout
from foampile.scene import (
    LAWS,
    fit_power_law,
    fit_prefactor,
    glass_bead_runout,
    law,
    load_scene,
    read_profile_csv,
    resolve,
    scene_from_dict,
    scene_to_dict,
    scene_to_toml,
)

LIBRARY = Path("/nonexistent/lib.so")  # rendering only: nothing here runs

# A made-up deposit in the format docs/reports.md documents (not a measurement).
PROFILE = """\
# a synthetic deposit for the tests
# citation: Test, A. 2026, synthetic profile
x_m,h_m,note
0.00,0.0950,back wall
0.10,0.0800,
0.20,0.0500,
0.30,0.0100,
0.35,0.0005,
0.40,0.0000,front
"""


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def test_a_profile_csv_is_read_with_its_citation_and_extra_columns_ignored(tmp_path: Path) -> None:
    profile = read_profile_csv(write(tmp_path / "p.csv", PROFILE))
    assert profile.citation == "Test, A. 2026, synthetic profile"
    np.testing.assert_array_equal(profile.x, [0.0, 0.1, 0.2, 0.3, 0.35, 0.4])
    np.testing.assert_array_equal(profile.h, [0.095, 0.08, 0.05, 0.01, 0.0005, 0.0])


@pytest.mark.parametrize(
    "text, message",
    [
        ("x,h\n0,1\n1,0\n", "must name the columns x_m, h_m"),
        ("x_m,h_m\n0,0.1\nabc,0.1\n", "line 3: expected numbers"),
        ("x_m,h_m\n0,0.1\n0.2,0.05\n0.1,0\n", "line 4: x_m must increase"),
        ("x_m,h_m\n0,0.1\n0.1,-0.01\n", "line 3: x_m and h_m must be finite and >= 0"),
        ("x_m,h_m\n0,nan\n0.1,0\n", "line 2: x_m and h_m must be finite"),
        ("x_m,h_m\n0,0.1\n", "at least two rows"),
        ("# only a comment\n", "no header line"),
    ],
)
def test_a_bad_profile_csv_is_refused_naming_the_line(tmp_path: Path, text: str, message: str) -> None:
    with pytest.raises(FoampileError, match=message):
        read_profile_csv(write(tmp_path / "bad.csv", text))


def test_a_profile_says_the_kind_of_scene_it_was_measured_in(tmp_path: Path) -> None:
    assert read_profile_csv(write(tmp_path / "p.csv", PROFILE)).kind is None  # when it does not say
    cone = write(tmp_path / "cone.csv", "# kind: axisymmetric\n" + PROFILE)
    assert read_profile_csv(cone).kind == "axisymmetric"
    with pytest.raises(FoampileError, match="line 1: kind 'cone' is not allowed: choose one of plane, axisymmetric, slot"):
        read_profile_csv(write(tmp_path / "bad.csv", "# kind: cone\n" + PROFILE))
    # A scene of another kind refuses it at load; its own kind takes it.
    with pytest.raises(ConfigError, match="was measured in an axisymmetric scene.*this scene is plane"):
        load_scene(preset="case-i", overrides=[f"experiment.profile={str(cone)!r}"])
    assert load_scene(preset="lube2004-sand", overrides=[f"experiment.profile={str(cone)!r}"]).experiment.profile


def test_a_relative_profile_path_is_resolved_against_the_scene_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    csv_path = write(tmp_path / "scenes" / "data" / "deposit.csv", PROFILE)
    scene_file = write(tmp_path / "scenes" / "pile.toml", '[experiment]\nprofile = "data/deposit.csv"\n')
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)  # the working directory must not matter
    scene = load_scene(scene_file)
    assert scene.experiment.profile == str(csv_path.resolve())


def test_a_relative_profile_path_given_with_set_is_resolved_against_the_working_directory(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    csv_path = write(tmp_path / "deposit.csv", PROFILE)
    monkeypatch.chdir(tmp_path)
    scene = load_scene(preset="case-i", overrides=["experiment.profile=deposit.csv"])
    assert scene.experiment.profile == str(csv_path.resolve())


def test_the_measurement_uses_the_simulations_definitions_of_runout_and_height(tmp_path: Path) -> None:
    csv_path = write(tmp_path / "deposit.csv", PROFILE)
    scene = load_scene(preset="case-i", overrides=[f"experiment.profile={csv_path}"])
    threshold = resolve(scene).runout_threshold  # 1 mm for Case I
    write_case(scene, tmp_path / "c", LIBRARY)
    m = measurement_for(tmp_path / "c", threshold)
    assert m is not None and m.runout_from == "profile" and m.final_height_from == "profile"
    assert threshold == pytest.approx(0.001)
    # h falls from 0.01 at x = 0.30 to 0.0005 at 0.35: 1 mm is crossed at 0.30 + 0.05 * 9/9.5.
    assert m.runout_m == pytest.approx(0.30 + 0.05 * 0.009 / 0.0095)
    assert m.runout_m == runout(np.array([0, 0.1, 0.2, 0.3, 0.35, 0.4]),
                                np.array([0.095, 0.08, 0.05, 0.01, 0.0005, 0.0]), threshold)
    assert m.final_height_m == 0.095
    assert m.citation == "Test, A. 2026, synthetic profile"


def test_given_values_and_citation_override_the_profiles(tmp_path: Path) -> None:
    csv_path = write(tmp_path / "deposit.csv", PROFILE)
    scene = load_scene(preset="case-i", overrides=[
        f"experiment.profile={csv_path}", "experiment.runout=0.33", 'experiment.citation="Lab book 7, p. 3"',
    ])
    write_case(scene, tmp_path / "c", LIBRARY)
    m = measurement_for(tmp_path / "c", resolve(scene).runout_threshold)
    assert m is not None
    assert (m.runout_m, m.runout_from, m.final_height_from) == (0.33, "given", "profile")
    assert m.citation == "Lab book 7, p. 3"


def test_a_scene_without_experiment_has_no_measurement(tmp_path: Path) -> None:
    write_case(load_scene(preset="case-ii"), tmp_path / "c", LIBRARY)
    assert measurement_for(tmp_path / "c", 0.0025) is None


def test_a_measurement_without_citation_is_a_scene_error(tmp_path: Path) -> None:
    csv_path = write(tmp_path / "deposit.csv", PROFILE.replace("# citation: Test, A. 2026, synthetic profile\n", ""))
    with pytest.raises(ConfigError, match="needs a citation"):
        load_scene(preset="case-i", overrides=[f"experiment.profile={csv_path}"])
    with pytest.raises(ConfigError, match="needs a citation"):
        load_scene(preset="case-i", overrides=["experiment.final_height=0.09"])


def test_a_missing_profile_is_a_scene_error_naming_the_key(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"experiment.profile: experiment profile .*missing.csv does not exist"):
        load_scene(preset="case-i", overrides=[f"experiment.profile={tmp_path / 'missing.csv'}"])


def test_the_experiment_survives_the_case_round_trip(tmp_path: Path) -> None:
    csv_path = write(tmp_path / "deposit.csv", PROFILE)
    scene = load_scene(preset="case-i", overrides=[f"experiment.profile={csv_path}", "experiment.runout=0.3"])
    toml_file = write(tmp_path / "again.toml", scene_to_toml(scene))
    assert load_scene(toml_file) == scene
    import json

    files = render_case(resolve(scene), Path("/nonexistent/lib.so"))
    assert scene_from_dict(json.loads(files["case.json"])["scene"]) == scene


def test_a_cases_scene_toml_reproduces_it_after_the_csv_has_moved(tmp_path: Path) -> None:
    csv_path = write(tmp_path / "lab" / "deposit.csv", PROFILE)
    scene = load_scene(preset="case-i", overrides=[f"experiment.profile={csv_path}"])
    write_case(scene, tmp_path / "c", LIBRARY)
    csv_path.rename(tmp_path / "moved.csv")
    again = load_scene(tmp_path / "c" / "scene.toml")  # reads the copy the case keeps
    assert again.experiment.profile == str((tmp_path / "c" / "experiment.csv").resolve())
    write_case(again, tmp_path / "d", LIBRARY)
    assert (tmp_path / "d" / "experiment.csv").read_bytes() == (tmp_path / "c" / "experiment.csv").read_bytes()
    rest = {k: v for k, v in scene_to_dict(again).items() if k != "experiment"}
    assert rest == {k: v for k, v in scene_to_dict(scene).items() if k != "experiment"}


def test_the_glass_bead_laws_are_the_notes_values() -> None:
    # reference-data.md: (l_inf - L)/L ~ 1.2 a for small a and ~ 1.9 a^(2/3) for large a, +/- 20 %.
    assert law("lajeunesse_lube_small_a")(0.5) == pytest.approx(0.6)
    assert law("lajeunesse_lube_large_a")(8.0) == pytest.approx(1.9 * 4.0)
    assert glass_bead_runout(1.0) == pytest.approx(1.2)
    assert glass_bead_runout(12.5) == pytest.approx(1.9 * 12.5 ** (2 / 3))
    crossing = (1.9 / 1.2) ** 3
    assert glass_bead_runout(crossing * 0.999) == pytest.approx(glass_bead_runout(crossing * 1.001), rel=0.01)
    assert all(law(k).prefactor_uncertainty == 0.2 for k in ("lajeunesse_lube_small_a", "lajeunesse_lube_large_a"))


def test_balmforth_kerswell_exponents_and_their_uncertainty() -> None:
    expected = {
        "balmforth_kerswell_wide_runout": (0.9, 0.1), "balmforth_kerswell_narrow_runout": (0.65, 0.05),
        "balmforth_kerswell_wide_height": (0.6, 0.0), "balmforth_kerswell_narrow_height": (0.5, 0.0),
    }
    for key, (exponent, spread) in expected.items():
        lw = law(key)
        assert (lw.exponent, lw.exponent_uncertainty, lw.prefactor) == (exponent, spread, None)
        assert "Balmforth & Kerswell 2005" in lw.citation and lw.firmness == "abstract"
        with pytest.raises(ValueError, match="only the exponent"):
            lw(1.0)
    assert {lw.key for lw in LAWS} >= set(expected)
    assert all(lw.citation for lw in LAWS)


def test_fits_recover_a_known_power_law() -> None:
    a = np.array([0.5, 1.0, 2.0, 5.0, 12.5])
    y = 1.7 * a**0.85
    assert fit_prefactor(0.85, a, y) == pytest.approx(1.7)
    prefactor, exponent = fit_power_law(a, y)
    assert (prefactor, exponent) == (pytest.approx(1.7), pytest.approx(0.85))
    assert fit_prefactor(0.9, a, y) != pytest.approx(1.7)  # a wrong slope gives another level
    assert math.isfinite(fit_prefactor(0.6, a, y))


def test_the_laws_read_as_written_in_the_papers() -> None:
    assert law("lajeunesse_lube_small_a").describe() == "(l_inf - L)/L = 1.2 a (+/- 20 %)"
    assert law("lajeunesse_lube_large_a").describe() == "(l_inf - L)/L = 1.9 a^0.667 (+/- 20 %)"
    assert law("lajeunesse_truncated").describe() == "h_inf = H"
    assert law("balmforth_kerswell_wide_runout").describe() == "(l_inf - L)/L ~ a^(0.9 +/- 0.1) (prefactor not published)"
