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
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from .atomic import write_json
from .case import read_case_scene
from .errors import FoampileError
from .post import read_profiles
from .sweep import (
    RESULTS_FILE,
    SWEEP_FILE,
    Axis,
    Base,
    CaseResult,
    Point,
    SweepPlan,
    format_result,
    prepare_cases,
    read_result,
    run_one_case,
    write_results_csv,
)

STUDY_CSV = "study.csv"
STUDY_PNG = "study.png"
STUDY_JSON = "study.json"


@dataclass(frozen=True)
class Setting:
    cell_size: float
    max_courant: float

    @property
    def name(self) -> str:
        return f"cell_size={self.cell_size:g},max_courant={self.max_courant:g}"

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
    base: Base,
    settings: Sequence[Setting],
    out_dir: Path,
    *,
    tolerance: float,
    report: Callable[[str], None] = print,
) -> dict:
    """Run every setting, serially (wall times are only comparable one run at a time), then compare.

    The study folder is a sweep folder (sweep.json, sweep.csv, one case per setting), so that
    `foampile report` shows its cases like any sweep's, and a rerun continues where it stopped.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ordered = sorted(settings, key=lambda s: (-s.cell_size, -s.max_courant))
    points = [Point(s.name, {"numerics.cell_size": s.cell_size, "numerics.max_courant": s.max_courant},
                    tuple(s.overrides())) for s in ordered]
    ready, invalid = prepare_cases(base, points, out_dir, force=False, report=report)
    for result in invalid:
        report(f"study: {result.name}: {result.reason}")
    axes = [Axis("numerics.cell_size", tuple(sorted({s.cell_size for s in settings}, reverse=True)), ()),
            Axis("numerics.max_courant", tuple(sorted({s.max_courant for s in settings}, reverse=True)), ())]
    plan = SweepPlan(
        base_config=str(base.config.resolve()) if base.config else None, base_preset=base.preset,
        sets=list(base.sets), vary=[{"key": a.key, "values": list(a.values)} for a in axes],
        keep="area", jobs=1, cases=[{"name": p.name, "values": p.values} for p in points],
    )
    write_json(out_dir / SWEEP_FILE, asdict(plan))

    results: dict[str, CaseResult] = {r.name: r for r in invalid}
    for point, case_dir in ready:
        report(f"study: {point.name}")
        run_one_case(case_dir)
        results[point.name] = read_result(point, case_dir)
        report(f"study: {format_result(results[point.name])}")
    write_results_csv(out_dir / RESULTS_FILE, axes, [results[p.name] for p in points])

    rows = {s: _row(s, results[s.name]) for s in ordered}
    reference = _reference(settings)
    ref_row = rows[reference]
    if ref_row.status != "at_rest":
        raise FoampileError(f"the reference run {reference.name} failed ({ref_row.status}): nothing to compare with")
    ref_case = out_dir / reference.name
    ref_profiles = read_profiles(ref_case, read_case_scene(ref_case))
    for setting, row in rows.items():
        if row.status != "at_rest":
            continue
        row.runout_error = row.runout_m / ref_row.runout_m - 1.0  # type: ignore[operator]
        row.final_height_error = row.final_height_m / ref_row.final_height_m - 1.0  # type: ignore[operator]
        case = out_dir / setting.name
        profiles = read_profiles(case, read_case_scene(case))
        row.profile_l1_error = profile_l1_distance(
            profiles.x, profiles.heights[-1], ref_profiles.x, ref_profiles.heights[-1]
        )
    compared = [r for r in rows.values() if r.profile_l1_error is not None and r is not ref_row]
    flags = pareto_front([r.wall_time_s or 0.0 for r in compared], [_worst_error(r) for r in compared])
    for row, flag in zip(compared, flags):
        row.pareto = flag
    table = list(rows.values())
    choice = cheapest_within([r for r in table if r is not ref_row], tolerance)
    _write_csv(out_dir / STUDY_CSV, table)
    result = {
        "scene": base.load().name,
        "date": time.strftime("%Y-%m-%d"),
        "reference": asdict(ref_row),
        "tolerance": tolerance,
        "cheapest_within_tolerance": asdict(choice) if choice else None,
    }
    (out_dir / STUDY_JSON).write_text(json.dumps(result, indent=2) + "\n")
    plot_study(out_dir / STUDY_PNG, table, ref_row, choice, tolerance, result["scene"])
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


def _row(setting: Setting, result: CaseResult) -> StudyRow:
    s = result.summary if result.status == "at_rest" else None
    return StudyRow(
        setting.cell_size, setting.max_courant, result.status,
        cells=s["cells"] if s else None, steps=s["time_steps"] if s else None,
        wall_time_s=s["wall_time_s"] if s else None,
        runout_m=s["runout_m"] if s else None, final_height_m=s["final_height_m"] if s else None,
    )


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
