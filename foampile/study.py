"""Speed against accuracy: one scene at several resolutions and settings, charted one against the other.

Each run's runout, final height and final profile are compared with the most expensive run of the
study (the finest cells, the smallest Courant number), taken as the reference; the error is
plotted against the wall time, the Pareto front (no other run is both cheaper and more accurate)
is marked, and the cheapest run whose runout and final height are within the tolerance of the
reference is named. That run's settings are the ones to use.
"""

from __future__ import annotations

import csv
import itertools
import json
import os
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from .case import write_case
from .config import Scene, load_scene
from .errors import FoampileError
from .post import post_process, read_profiles
from .runner import RunFailed, run_case

STUDY_CSV = "study.csv"
STUDY_PNG = "study.png"
STUDY_JSON = "study.json"


@dataclass(frozen=True)
class Setting:
    cell_size: float
    max_courant: float

    @property
    def name(self) -> str:
        return f"cell_size={self.cell_size:g}_max_courant={self.max_courant:g}"

    def overrides(self) -> list[str]:
        return [
            f"numerics.cell_size={self.cell_size!r}",
            f"numerics.max_courant={self.max_courant!r}",
            f"numerics.max_alpha_courant={self.max_courant!r}",
        ]


@dataclass
class StudyRow:
    cell_size_m: float
    max_courant: float
    status: str
    cells: int | None = None
    steps: int | None = None
    wall_time_s: float | None = None
    runout_m: float | None = None
    final_height_m: float | None = None
    runout_error: float | None = None
    final_height_error: float | None = None
    profile_l1_error: float | None = None
    pareto: bool = False


def profile_l1_distance(x: np.ndarray, h: np.ndarray, x_ref: np.ndarray, h_ref: np.ndarray) -> float:
    """Integral of |h - h_ref| over the reference profile's area: 0 for the same deposit."""
    on_ref = np.interp(x_ref, x, h, right=0.0)
    return float(np.trapezoid(np.abs(on_ref - h_ref), x_ref) / np.trapezoid(h_ref, x_ref))


def pareto_front(costs: Sequence[float], errors: Sequence[float]) -> list[bool]:
    """True for each point that no other point beats in both cost and error."""
    flags = []
    for i, (c, e) in enumerate(zip(costs, errors)):
        dominated = any(
            (c2 <= c and e2 <= e) and (c2 < c or e2 < e) for j, (c2, e2) in enumerate(zip(costs, errors)) if j != i
        )
        flags.append(not dominated)
    return flags


def cheapest_within(rows: Sequence[StudyRow], tolerance: float) -> StudyRow | None:
    """The cheapest run whose runout and final height are both within ``tolerance`` of the reference."""
    good = [
        r for r in rows
        if r.wall_time_s is not None and r.runout_error is not None and r.final_height_error is not None
        and abs(r.runout_error) <= tolerance and abs(r.final_height_error) <= tolerance
    ]
    return min(good, key=lambda r: r.wall_time_s or 0.0, default=None)


def _reference(settings: Sequence[Setting]) -> Setting:
    return min(settings, key=lambda s: (s.cell_size, s.max_courant))


def run_study(
    base: Scene,
    base_overrides: Sequence[str],
    settings: Sequence[Setting],
    out_dir: Path,
    *,
    preset: str | None,
    config: Path | None,
    tolerance: float,
    report: Callable[[str], None] = print,
) -> dict:
    """Run every setting serially (wall times are only comparable one run at a time), then compare."""
    from .native import library_path

    out_dir.mkdir(parents=True, exist_ok=True)
    library = library_path(report=report)
    cases: dict[Setting, Path] = {}
    scenes = {s: load_scene(config, preset=preset, overrides=[*base_overrides, *s.overrides()]) for s in settings}
    rows: dict[Setting, StudyRow] = {}
    for setting in sorted(settings, key=lambda s: (-s.cell_size, -s.max_courant)):
        scene = scenes[setting]
        case = out_dir / setting.name
        if not (case / "scene.json").is_file():
            write_case(scene, case, library)
        report(f"study: {setting.name}")
        row = StudyRow(setting.cell_size, setting.max_courant, status="at_rest")
        try:
            with open(os.devnull, "w") as quiet:
                record = run_case(case, report=lambda m: None, progress_stream=quiet)
            summary = post_process(case, report=lambda m: None)
            row.cells, row.steps, row.wall_time_s = record.cells, record.steps, record.wall_time_s
            row.runout_m, row.final_height_m = summary["runout_m"], summary["final_height_m"]
        except RunFailed as failed:
            row.status = failed.record.status
            row.wall_time_s = failed.record.wall_time_s
        rows[setting] = row
        cases[setting] = case
        report(f"study: {setting.name}: {row.status}, wall {row.wall_time_s or 0:.1f} s")

    reference = _reference(settings)
    ref_row = rows[reference]
    if ref_row.status != "at_rest":
        raise FoampileError(f"the reference run {reference.name} failed ({ref_row.status}): nothing to compare with")
    ref_profiles = read_profiles(cases[reference], scenes[reference])
    for setting, row in rows.items():
        if row.status != "at_rest":
            continue
        assert row.runout_m is not None and row.final_height_m is not None
        row.runout_error = row.runout_m / ref_row.runout_m - 1.0  # type: ignore[operator]
        row.final_height_error = row.final_height_m / ref_row.final_height_m - 1.0  # type: ignore[operator]
        profiles = read_profiles(cases[setting], scenes[setting])
        row.profile_l1_error = profile_l1_distance(
            profiles.x, profiles.heights[-1], ref_profiles.x, ref_profiles.heights[-1]
        )
    compared = [r for r in rows.values() if r.profile_l1_error is not None and r is not ref_row]
    flags = pareto_front([r.wall_time_s or 0.0 for r in compared], [_worst_error(r) for r in compared])
    for row, flag in zip(compared, flags):
        row.pareto = flag
    ordered = sorted(rows.values(), key=lambda r: (-r.cell_size_m, -r.max_courant))
    choice = cheapest_within([r for r in ordered if r is not ref_row], tolerance)
    _write_csv(out_dir / STUDY_CSV, ordered)
    result = {
        "scene": base.name,
        "date": time.strftime("%Y-%m-%d"),
        "reference": asdict(ref_row),
        "tolerance": tolerance,
        "cheapest_within_tolerance": asdict(choice) if choice else None,
    }
    (out_dir / STUDY_JSON).write_text(json.dumps(result, indent=2) + "\n")
    plot_study(out_dir / STUDY_PNG, ordered, ref_row, choice, tolerance, base.name)
    if choice:
        report(
            f"study: cheapest within {100 * tolerance:g} % of the reference: cell size {choice.cell_size_m:g} m,"
            f" max Courant {choice.max_courant:g} ({choice.wall_time_s:.1f} s wall against"
            f" {ref_row.wall_time_s:.1f} s)"
        )
    else:
        report(f"study: no run is within {100 * tolerance:g} % of the reference")
    report(f"study: {out_dir / STUDY_CSV}, {out_dir / STUDY_PNG}")
    return result


def _worst_error(row: StudyRow) -> float:
    return max(abs(row.runout_error or 0.0), abs(row.final_height_error or 0.0), row.profile_l1_error or 0.0)


def _write_csv(path: Path, rows: Sequence[StudyRow]) -> None:
    with open(path, "w", newline="") as stream:
        writer = csv.DictWriter(stream, list(asdict(rows[0])))
        writer.writeheader()
        writer.writerows(asdict(r) for r in rows)


def plot_study(
    path: Path, rows: Sequence[StudyRow], reference: StudyRow, choice: StudyRow | None, tolerance: float, title: str
) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    compared = [r for r in rows if r.profile_l1_error is not None and r is not reference]
    fig, ax = plt.subplots(figsize=(7.5, 4.5), dpi=120)
    floor = 1e-4  # errors of zero cannot sit on log axes
    for key, label, marker in (
        ("runout_error", "runout", "o"),
        ("final_height_error", "final height", "s"),
        ("profile_l1_error", "profile (L1)", "^"),
    ):
        ax.scatter([r.wall_time_s for r in compared], [max(abs(getattr(r, key)), floor) for r in compared],
                   marker=marker, label=label, alpha=0.8)
    front = sorted((r for r in compared if r.pareto), key=lambda r: r.wall_time_s or 0.0)
    ax.plot([r.wall_time_s for r in front], [max(_worst_error(r), floor) for r in front], "k--", lw=1,
            label="Pareto front (worst of the three)")
    for r in compared:
        ax.annotate(f"{r.cell_size_m * 1000:g} mm, Co {r.max_courant:g}", (r.wall_time_s, max(_worst_error(r), floor)),
                    fontsize=6, xytext=(3, 3), textcoords="offset points")
    ax.axhline(tolerance, color="C3", lw=1, ls=":", label=f"tolerance {100 * tolerance:g} %")
    if choice:
        ax.scatter([choice.wall_time_s], [max(_worst_error(choice), floor)], s=160, facecolors="none",
                   edgecolors="C3", lw=2, label="cheapest within tolerance")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time to rest [s] (serial)")
    ax.set_ylabel("relative error against the reference")
    ax.set_title(f"{title}: reference {reference.cell_size_m * 1000:g} mm, Co {reference.max_courant:g}"
                 f" ({reference.wall_time_s:.0f} s)", fontsize=10)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def settings_grid(cell_sizes: Sequence[float], max_courants: Sequence[float]) -> list[Setting]:
    return [Setting(c, k) for c, k in itertools.product(cell_sizes, max_courants)]
