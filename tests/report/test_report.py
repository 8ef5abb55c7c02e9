"""Sweep + report end to end with the real solver at a tiny size (Case I at 10 mm cells).

What is checked, and why:
- the report's files are all there, its figures are not blank and it needs nothing from outside;
- every number in its table is traceable to a run's post/summary.json (or to the attached
  experiment) and printed from it, and the table follows summary.json when that changes;
- physics: a steeper friction angle shortens the runout and raises the deposit (the paper's
  Figs. 3 and 5; reference-data.md), and (l_inf - L)/L grows with the aspect ratio;
- the dead zone is what it says: at the first snapshot part of the grains move faster than the
  threshold, at rest none does;
- it renders in a real browser (headless Chromium), with its figures visible.
"""

from __future__ import annotations

import csv
import json
import math
import os
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest

from foampile.case import read_case
from foampile.report import read_snapshot, snapshot_times
from foampile.results import written_times

pytestmark = pytest.mark.openfoam

TINY = ["--set", "numerics.cell_size=0.01"]
PHIS = ("30", "38.75")
# A made-up "measured" deposit, to exercise the experiment columns (not data from any paper).
EXPERIMENT = """\
# citation: synthetic deposit for foampile's tests
x_m,h_m
0.00,0.0970
0.10,0.0900
0.20,0.0550
0.30,0.0120
0.34,0.0000
"""


def foampile(*args: str) -> subprocess.CompletedProcess[str]:
    result = subprocess.run([sys.executable, "-m", "foampile", *args], capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, f"foampile {' '.join(args)}:\n{result.stdout}\n{result.stderr}"
    return result


@pytest.fixture(scope="module")
def friction_sweep(tmp_path_factory: pytest.TempPathFactory, library: Path) -> Path:
    root = tmp_path_factory.mktemp("report")
    (root / "deposit.csv").write_text(EXPERIMENT)
    out = root / "phi"
    foampile("sweep", "--preset", "case-i", *TINY, "--set", f"experiment.profile={root / 'deposit.csv'}",
             "--vary", f"grains.friction_angle={','.join(PHIS)}", str(out))
    return out


@pytest.fixture(scope="module")
def friction_report(friction_sweep: Path) -> Path:
    out = friction_sweep.parent / "phi-report"
    foampile("report", str(friction_sweep), "-o", str(out))
    return out


@pytest.fixture(scope="module")
def aspect_sweep(tmp_path_factory: pytest.TempPathFactory, library: Path) -> Path:
    out = tmp_path_factory.mktemp("report") / "a"
    foampile("sweep", "--preset", "case-i", *TINY, "--vary", "pile.aspect_ratio=0.5,2", "--keep", "area", str(out))
    return out


class Page(HTMLParser):
    """The results table's cells (attributes and text), and every src/href of the page."""

    def __init__(self) -> None:
        super().__init__()
        self.cells: list[tuple[dict[str, str], str]] = []
        self.links: list[str] = []
        self._cell: dict[str, str] | None = None
        self._text = ""
        self._in_results = False

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = {k: v or "" for k, v in attrs}
        if tag == "table" and a.get("id") == "results":
            self._in_results = True
        if tag == "td" and self._in_results:
            self._cell, self._text = a, ""
        for key in ("src", "href"):
            if key in a:
                self.links.append(a[key])

    def handle_endtag(self, tag: str) -> None:
        if tag == "td" and self._cell is not None:
            self.cells.append((self._cell, self._text.strip()))
            self._cell = None
        if tag == "table":
            self._in_results = False

    def handle_data(self, data: str) -> None:
        if self._cell is not None:
            self._text += data


def parse(index: Path) -> Page:
    page = Page()
    page.feed(index.read_text())
    return page


def summary_of(sweep: Path, case: str) -> dict:
    return json.loads((sweep / case / "post" / "summary.json").read_text())


def lookup(data: dict, dotted: str):
    for part in dotted.split("."):
        data = data[part]
    return data


def derived(summary: dict, key: str) -> float:
    """The normalised columns, computed here independently of foampile.report."""
    L, H = summary["scene"]["pile"]["length"], summary["scene"]["pile"]["height"]
    return {
        "normalised_runout": (summary["runout_m"] - L) / L,
        "height_ratio": H / summary["final_height_m"],
        "normalised_rest_time": summary["time_to_rest_s"] / math.sqrt(H / 9.81),
        "cell_size": summary["cell_size_m"][0],
        "aspect_ratio": H / L,
    }[key]


def check_table(index: Path, sweep: Path, experiment: dict[str, float] | None = None) -> int:
    """Every number of the table traced to its source and printed from it; returns how many."""
    checked = 0
    for attrs, text in parse(index).cells:
        css = attrs.get("class", "")
        if css in ("name", "reason", "citation") or "empty" in css:
            continue
        assert any(ch.isdigit() for ch in text), (attrs, text)
        source, key, case = attrs["data-source"], attrs["data-key"], attrs["data-case"]
        summary = summary_of(sweep, case)
        value = float(attrs["data-value"])
        if source == "summary":
            expected = lookup(summary, key)
        elif source == "summary-derived":
            expected = derived(summary, key)
        elif source == "experiment":
            assert experiment is not None
            expected = experiment[key]
        elif source == "difference":
            assert experiment is not None
            expected = (summary[key] - experiment[key]) / experiment[key]
        else:
            raise AssertionError(f"unknown data-source {source!r}")
        assert value == pytest.approx(expected, rel=1e-12, abs=1e-15), (attrs, expected)
        assert text == format(expected * float(attrs["data-scale"]), attrs["data-format"]), (attrs, text)
        checked += 1
    return checked


def experiment_values() -> dict[str, float]:
    # EXPERIMENT's h falls from 12 mm at x = 0.30 m to 0 at 0.34 m: Case I's runout threshold,
    # 1 % of H = 1 mm, is crossed 11/12 of the way; its largest h is 97 mm.
    return {"runout_m": 0.30 + 0.04 * 11 / 12, "final_height_m": 0.097}


def test_the_sweep_table_holds_every_case_and_matches_the_summaries(friction_sweep: Path) -> None:
    with open(friction_sweep / "sweep.csv", newline="") as stream:
        rows = list(csv.DictReader(stream))
    assert [r["case"] for r in rows] == [f"friction_angle={p}" for p in PHIS]
    for row in rows:
        s = summary_of(friction_sweep, row["case"])
        assert row["status"] == "at_rest"
        assert float(row["grains.friction_angle"]) == s["scene"]["grains"]["friction_angle"]
        for column, key in (("runout_m", "runout_m"), ("final_height_m", "final_height_m"),
                            ("time_to_rest_s", "time_to_rest_s"), ("wall_time_s", "wall_time_s")):
            assert float(row[column]) == s[key]


def test_runout_falls_and_height_rises_with_the_friction_angle(friction_sweep: Path) -> None:
    low, high = (summary_of(friction_sweep, f"friction_angle={p}") for p in PHIS)
    assert low["runout_m"] > high["runout_m"] * 1.03  # measured: 39.6 cm against 35.9 cm
    assert low["final_height_m"] < high["final_height_m"]


def test_the_report_has_its_files_and_needs_nothing_from_outside(friction_report: Path) -> None:
    import matplotlib.image

    page = parse(friction_report / "index.html")
    expected = {"final_profiles.png", "trend.png", "front_and_energy.png", "results.csv",
                *(f"snapshots_friction_angle={p}.png" for p in PHIS)}
    assert expected <= set(page.links)
    for link in page.links:
        assert "//" not in link and not link.startswith("/"), link  # relative: the folder moves as a whole
        assert (friction_report / link).is_file(), link
    for png in friction_report.glob("*.png"):
        image = matplotlib.image.imread(png)[..., :3]
        assert image.std() > 0.05, f"{png.name} is blank"
        assert (image.min(axis=2) < 0.9).mean() > 0.02, f"{png.name} has almost nothing drawn"
    html = (friction_report / "index.html").read_text()
    assert "synthetic deposit for foampile&#39;s tests" in html
    # The command that reproduces the sweep, with its jobs; the thresholds of every run.
    assert "--vary grains.friction_angle=30,38.75 --jobs 2" in html and "1 mm for every run" in html


def test_every_number_in_the_table_comes_from_the_runs_or_the_experiment(friction_report: Path,
                                                                          friction_sweep: Path) -> None:
    checked = check_table(friction_report / "index.html", friction_sweep, experiment_values())
    # Per case: friction angle, runout, height, 2 ratios, rest time and its ratio, cell size, wall
    # time, volume error, and 4 experiment columns.
    assert checked == len(PHIS) * 14
    with open(friction_report / "results.csv", newline="") as stream:
        rows = list(csv.DictReader(stream))
    for row in rows:
        summary = summary_of(friction_sweep, row["case"])
        assert float(row["runout l_inf [cm]"]) == pytest.approx(100 * summary["runout_m"], rel=1e-12)
        assert float(row["grain volume error"]) == summary["grain_volume_error"]


def test_the_table_follows_summary_json(friction_sweep: Path, tmp_path: Path) -> None:
    case = tmp_path / "edited"
    shutil.copytree(friction_sweep / f"friction_angle={PHIS[0]}", case)
    path = case / "post" / "summary.json"
    summary = json.loads(path.read_text())
    summary.update(runout_m=0.271828, final_height_m=0.0314159)
    path.write_text(json.dumps(summary))
    foampile("report", str(case), "-o", str(tmp_path / "r"))
    texts = {(a.get("data-key"), a.get("data-source")): t for a, t in parse(tmp_path / "r" / "index.html").cells}
    assert texts[("runout_m", "summary")] == "27.18"
    assert texts[("final_height_m", "summary")] == "3.14"
    check_table(tmp_path / "r" / "index.html", tmp_path, experiment_values())


def test_the_dead_zone_is_part_of_the_pile_early_and_all_of_it_at_rest(friction_sweep: Path) -> None:
    case = friction_sweep / f"friction_angle={PHIS[0]}"
    resolved = read_case(case)
    summary = summary_of(friction_sweep, case.name)
    times = snapshot_times(written_times(case), summary["time_to_rest_s"])
    assert times[0] == "0.05" and times[-1] == written_times(case)[-1] and len(times) == 3
    threshold = resolved.rest_speed
    early, end = (read_snapshot(case, t, resolved) for t in (times[0], times[-1]))
    grains_early = (early.alpha > 0.5).sum()
    assert 0.2 * grains_early < early.dead_zone(threshold).sum() < 0.95 * grains_early
    assert end.dead_zone(threshold).sum() == (end.alpha > 0.5).sum()


def test_an_aspect_ratio_report_compares_with_the_laws(aspect_sweep: Path, tmp_path: Path) -> None:
    out = tmp_path / "r"
    foampile("report", str(aspect_sweep), "-o", str(out))
    assert (out / "aspect_ratio.png").is_file()
    assert not (out / "trend.png").exists()
    assert check_table(out / "index.html", aspect_sweep) == 2 * 10  # a, and the 9 result columns
    low, high = (summary_of(aspect_sweep, f"aspect_ratio={a}") for a in ("0.5", "2"))
    assert derived(high, "normalised_runout") > 2 * derived(low, "normalised_runout")
    assert derived(high, "height_ratio") > derived(low, "height_ratio")
    html = (out / "index.html").read_text()
    assert "Balmforth &amp; Kerswell 2005" in html and "Lajeunesse" in html


def test_the_experiment_is_kept_in_the_case_so_moving_its_csv_breaks_nothing(friction_sweep: Path,
                                                                             tmp_path: Path) -> None:
    sweep = tmp_path / "phi"
    shutil.copytree(friction_sweep, sweep)
    original = friction_sweep.parent / "deposit.csv"
    moved = tmp_path / "elsewhere.csv"
    shutil.copyfile(original, moved)
    original.rename(friction_sweep.parent / "deposit.csv.moved")
    try:
        foampile("report", str(sweep), "-o", str(tmp_path / "r"))
    finally:
        (friction_sweep.parent / "deposit.csv.moved").rename(original)
    check_table(tmp_path / "r" / "index.html", sweep, experiment_values())


def test_a_measurement_can_be_attached_after_the_run_or_given_to_the_report(friction_sweep: Path,
                                                                         tmp_path: Path) -> None:
    case = tmp_path / "case"
    shutil.copytree(friction_sweep / f"friction_angle={PHIS[0]}", case)
    for name in ("experiment.json", "experiment.csv"):
        (case / name).unlink()
    later = tmp_path / "later.csv"
    later.write_text("x_m,h_m\n0.0,0.0950\n0.30,0.0110\n0.32,0.0\n")  # no citation line: given below
    foampile("post", str(case), "--experiment", str(later), "--citation", "Lab book 9")
    foampile("report", str(case), "-o", str(tmp_path / "r"))
    values = {"runout_m": 0.30 + 0.02 * 10 / 11, "final_height_m": 0.095}
    assert check_table(tmp_path / "r" / "index.html", tmp_path, values) == 13  # one case: no varied column
    assert "Lab book 9" in (tmp_path / "r" / "index.html").read_text()
    # Given to the report, it replaces what the cases have attached, for every run.
    foampile("report", str(friction_sweep), "-o", str(tmp_path / "r2"), "--experiment", str(later),
             "--citation", "Lab book 9")
    assert check_table(tmp_path / "r2" / "index.html", friction_sweep, values) == len(PHIS) * 14
    failed = subprocess.run([sys.executable, "-m", "foampile", "report", str(case), "-o", str(tmp_path / "r3"),
                             "--experiment", str(later)], capture_output=True, text=True)
    assert failed.returncode == 2 and "needs a citation" in failed.stderr


def test_a_folder_that_is_not_a_report_is_not_overwritten(friction_sweep: Path, tmp_path: Path) -> None:
    (tmp_path / "notes.txt").write_text("keep")
    result = subprocess.run([sys.executable, "-m", "foampile", "report", str(friction_sweep), "-o", str(tmp_path)],
                            capture_output=True, text=True)
    assert result.returncode == 2 and "is not a foampile report" in result.stderr
    assert (tmp_path / "notes.txt").read_text() == "keep"


def test_a_measurement_of_no_deposit_is_one_line_and_leaves_no_folder(friction_sweep: Path, tmp_path: Path) -> None:
    zeros = tmp_path / "zeros.csv"
    zeros.write_text("# citation: nothing\nx_m,h_m\n0,0\n0.1,0\n0.2,0\n")
    out = tmp_path / "r"
    result = subprocess.run([sys.executable, "-m", "foampile", "report", str(friction_sweep), "--experiment", str(zeros),
                             "-o", str(out)], capture_output=True, text=True)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert result.stderr.strip().endswith("h_m is 0 on every row, which is no deposit")
    assert not out.exists()
    # A deposit thinner than the runout threshold everywhere has a runout of 0: no relative difference.
    thin = tmp_path / "thin.csv"
    thin.write_text("# citation: a film\nx_m,h_m\n0,0.0005\n0.1,0.0002\n0.2,0\n")
    foampile("report", str(friction_sweep), "--experiment", str(thin), "-o", str(out))
    assert "runout vs experiment" in (out / "index.html").read_text()


def test_a_report_that_fails_half_way_leaves_no_half_folder(friction_sweep: Path, tmp_path: Path,
                                                              monkeypatch: pytest.MonkeyPatch) -> None:
    import foampile.report.page as page
    from foampile.errors import FoampileError
    from foampile.report import write_report

    out = tmp_path / "r"

    def fails(*args: object, **kwargs: object) -> str:
        raise FoampileError("a figure failed")

    monkeypatch.setattr(page, "plot_history", fails)  # after the first figures are written
    with pytest.raises(FoampileError):
        write_report([friction_sweep], out, report=lambda m: None)
    assert not out.exists() and not [p for p in tmp_path.iterdir() if p.name.startswith(".")]
    monkeypatch.undo()
    write_report([friction_sweep], out, report=lambda m: None)  # the retry is not blocked
    (out / "my-notes.txt").write_text("keep")
    write_report([friction_sweep], out, report=lambda m: None)  # a second report in its place keeps the user's file
    assert (out / "index.html").is_file() and (out / "my-notes.txt").read_text() == "keep"


def screenshot(index: Path, tmp_path: Path, name: str) -> np.ndarray:
    import matplotlib.image

    shot = tmp_path / f"{name}.png"
    profile = tmp_path / f"{name}-profile"
    subprocess.run(
        ["chromium", "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         f"--user-data-dir={profile}", f"--screenshot={shot}", "--window-size=1200,3000", index.as_uri()],
        capture_output=True, text=True, timeout=120, env={**os.environ, "HOME": str(tmp_path)}, check=True,
    )
    return matplotlib.image.imread(shot)[..., :3]


def coloured_fraction(image: np.ndarray) -> float:
    """Pixels with a clear hue: the page itself is grey on white, so they come from the figures."""
    return float(((image.max(axis=2) - image.min(axis=2)) > 0.25).mean())


@pytest.mark.skipif(shutil.which("chromium") is None,
                    reason="chromium is not installed (scripts/test.sh installs it: apt-get install chromium)")
def test_the_report_renders_in_a_browser_with_its_figures(friction_report: Path, tmp_path: Path) -> None:
    image = screenshot(friction_report / "index.html", tmp_path, "report")
    assert image.std() > 0.1, "the page is blank"
    # The same page without its figures: what the check below would see if they did not load.
    bare = tmp_path / "bare"
    shutil.copytree(friction_report, bare)
    for png in bare.glob("*.png"):
        png.unlink()
    without = screenshot(bare / "index.html", tmp_path, "bare")
    assert coloured_fraction(image) > 0.01  # measured: 2.4 % for this report, 0.12 % without its figures
    assert coloured_fraction(without) < 0.1 * coloured_fraction(image)
