"""A report of one or more runs: an HTML page with its PNG figures beside it, for a colleague.

``write_report(dirs, out)`` takes case folders and sweep folders (``foampile sweep``) and writes
``out/index.html``, one PNG per figure and ``out/results.csv`` (the results table as plain data):

- the final deposits overlaid, with the initial pile and the experiment (like the paper's Figs. 3, 5);
- runout and final height of every case, with the difference to the experiment where one is given;
- snapshots of the grain phase and velocity at three times with the dead zone outlined (Figs. 2, 4);
- the front and the grains' kinetic energy against time, dimensional and normalised;
- for a sweep of the aspect ratio, (l_inf - L)/L and H/h_inf against a with the published laws;
- for a sweep of another number (a friction angle), runout and final height against it;
- for a study, its speed-accuracy chart.
"""

from __future__ import annotations

import csv
import datetime
import json
import shutil
from pathlib import Path
from typing import Any, Callable, Sequence

from .._version import __version__
from ..errors import FoampileError
from ..scene import LAWS
from ..studies import ASPECT_RATIO, STUDY_CSV, STUDY_JSON, STUDY_PNG, SweepPlan, setting_label
from .collection import Collection, Run, load_collection, scene_dict, scene_value
from .figures import (Figure, aspect_kind, distinct_measurements, plot_aspect_ratio, plot_final_profiles, plot_history,
                      plot_trend)
from .fit_section import best_cases, fit_command, fit_figures
from .snapshots import plot_snapshots
from .tables import results_table, write_results_csv

INDEX = "index.html"
RESULTS_CSV = "results.csv"
GENERATOR = f"foampile {__version__} report"


def _template() -> Any:
    import jinja2

    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(Path(__file__).resolve().parent)),
        autoescape=True, undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True,
    )
    return env.get_template("report.html.j2")


def _sweep_command(plan: SweepPlan, folder: str) -> str:
    base = f"--preset {plan.base_preset}" if plan.base_preset else str(plan.base_config)
    sets = "".join(f" --set {s}" for s in plan.sets)
    vary = "".join(f" --vary {v['key']}={','.join(f'{x:g}' if isinstance(x, float) else str(x) for x in v['values'])}"
                   for v in plan.vary)
    keep = f" --keep {plan.keep}" if any(v["key"] == ASPECT_RATIO for v in plan.vary) else ""
    ranks = f" --np {plan.ranks}" if plan.ranks > 1 else ""
    return f"foampile sweep {base}{sets}{vary}{keep} --jobs {plan.jobs}{ranks} {folder}"


def _prepare_output(out_dir: Path) -> None:
    """Create the report folder, or clear the figures of an earlier report there; refuse any other folder."""
    if out_dir.exists() and any(out_dir.iterdir()):
        index = out_dir / INDEX
        if not index.is_file() or GENERATOR.split(" ")[0] not in index.read_text(errors="replace")[:2000]:
            raise FoampileError(f"{out_dir} exists and is not a foampile report: choose another -o folder")
        for old in list(out_dir.glob("*.png")) + [out_dir / RESULTS_CSV]:
            old.unlink(missing_ok=True)
    out_dir.mkdir(parents=True, exist_ok=True)


def _safe_file_name(name: str) -> str:
    return "".join(c if c.isalnum() or c in "._=-" else "_" for c in name)


def write_report(
    dirs: Sequence[Path],
    out_dir: Path,
    *,
    title: str | None = None,
    dead_zone_speed: float | None = None,
    experiment: Path | None = None,
    citation: str = "",
    report: Callable[[str], None] = print,
) -> Path:
    """Write ``out_dir/index.html``, its figures and ``results.csv``; returns the HTML's path.

    ``experiment`` (a CSV of x_m, h_m with ``citation`` or its own citation line) is compared with
    every run in place of the measurements attached to the cases.
    """
    out_dir = Path(out_dir)
    collection = load_collection([Path(d) for d in dirs], experiment, citation)
    runs = collection.with_results
    if not runs:
        raise FoampileError("no run to report has results: " + "; ".join(f"{r.name}: {r.status}" for r in collection.runs))
    _prepare_output(out_dir)

    figures: list[Figure] = []
    figures.append(Figure(plot_final_profiles(out_dir / "final_profiles.png", collection), "Final deposits",
                          "The deposit thickness h(x) (column integral of the grain fraction) at the end of each run, "
                          "over the initial pile, with the experiment where one is attached to the scene. "
                          "Each tick on the floor is that run's runout (h above the runout threshold)."))
    trend_keys = [k for k in collection.varied if k != ASPECT_RATIO
                  and all(isinstance(scene_value(scene_dict(r), k), (int, float)) for r in runs)]
    aspect_fit = None
    if ASPECT_RATIO in collection.varied and len({round(r.scene.pile.aspect_ratio, 9) for r in runs}) >= 2:  # type: ignore[union-attr]
        file, aspect_fit = plot_aspect_ratio(out_dir / "aspect_ratio.png", collection)
        fitted = (f"Fitted to these {aspect_fit.points} runs: (l_inf - L)/L ~ a^{aspect_fit.runout_exponent:.2f}"
                  + (f", H/h_inf ~ a^{aspect_fit.height_exponent:.2f} (a >= 1)." if aspect_fit.height_exponent is not None else "."))
        if aspect_kind(runs) == "axisymmetric":
            about = ("Axisymmetric columns (L = r_0, the cylinder's radius; l_inf = r_inf, the deposit's radius), "
                     "log axes. Lube et al. (2004): (r_inf - r_0)/r_0 = 1.24 a below a = 1.7 and 1.6 a^(1/2) above, "
                     "with a +/- 20 % band, each branch where it applies; their height law h_inf/r_0 = 0.88 a^(1/6) "
                     "and Lajeunesse et al.'s (2004) plateau h_inf/r_0 = 0.74 above a = 0.74, drawn as H/h_inf; "
                     "below a = 0.74 the summit is untouched, h_inf = H. Lajeunesse et al.'s runout regimes "
                     "(linear below a of about 3, a^(1/2) above) are drawn with the level fitted to these runs "
                     "and compare slopes only.")
        else:
            about = ("Log axes. Glass-bead laws (Lajeunesse et al. 2005, Lube et al. 2005) with their +/- 20 % band "
                     "in the range of a where each applies; Balmforth & Kerswell (2005) published only exponents "
                     "(wide channel: 0.9 +/- 0.1 and 0.6; narrow slot: 0.65 +/- 0.05 and 0.5), so their lines "
                     "are drawn with the level fitted to these runs and compare slopes only; shaded: the "
                     "exponent's stated uncertainty.")
        figures.append(Figure(file, "Runout and height against the aspect ratio", f"{about} {fitted}"))
    if len(runs) >= 2 and len(trend_keys) == 1:
        key = trend_keys[0]
        figures.append(Figure(plot_trend(out_dir / "trend.png", collection, key), f"Runout and final height against {key}",
                              "Each point is one run's summary; the dashed lines are the experiment, where given."))
    figures.append(Figure(plot_history(out_dir / "front_and_energy.png", collection), "Front and kinetic energy",
                          "Top: dimensional. Bottom: normalised, x_f/L against t/sqrt(H/g), and the kinetic energy over "
                          "the pile's initial potential energy rho g L H^2 / 2 (per metre of depth; of the whole "
                          "cylinder, rho g pi L^2 H^2 / 2, for an axisymmetric column). The front is the "
                          "farthest cell in the grains (alpha > 0.5) at every time step, from post/history.csv; it runs "
                          "ahead of the runout, which counts only a deposit thicker than the runout threshold."))
    figures += _study_figures([Path(d) for d in dirs], out_dir)
    figures += fit_figures([Path(d) for d in dirs], out_dir, report)
    for r in _snapshot_runs(runs, [Path(d) for d in dirs]):
        file, times, threshold = plot_snapshots(out_dir / f"snapshots_{_safe_file_name(r.name)}.png", r, dead_zone_speed)
        figures.append(Figure(file, f"Snapshots: {r.label}",
                              f"Grain fraction (colour), grain velocity (arrows, one scale for the three times) and the "
                              f"dead zone: grains (alpha > 0.5) slower than {threshold:.3g} m/s, outlined in red, at the "
                              f"written times t = {', '.join(f'{t:.3g}' for t in times)} s: early in the collapse, half way "
                              "to rest and the end, as in the paper's Figs. 2 and 4."))
        report(f"report: figures of {r.name}")

    header, rows = results_table(collection)
    write_results_csv(out_dir / RESULTS_CSV, header, rows)
    measurements = distinct_measurements(collection.runs)
    versions = sorted({str(r.summary.openfoam_version) for r in runs})  # type: ignore[union-attr]
    title = title or _default_title(collection)
    html = _template().render(
        title=title, generator=GENERATOR, generated=datetime.datetime.now().strftime("%Y-%m-%d %H:%M"),
        openfoam_versions=", ".join(versions), header=header, rows=rows, figures=figures,
        commands=[fit_command(d) or _sweep_command(plan, str(d)) for d, plan in collection.sweeps],
        runs=collection.runs, varied=collection.varied, measurements=measurements,
        laws=[(lw, lw.describe()) for lw in LAWS if lw.kind in _law_kinds(runs)], threshold_note=_threshold_note(runs),
        results_csv=RESULTS_CSV,
    )
    index = out_dir / INDEX
    index.write_text(html)
    return index


def _snapshot_runs(runs: Sequence[Run], dirs: Sequence[Path]) -> list[Run]:
    """Every run, but of a fit only its best: the others are the search's way there."""
    best = best_cases(dirs)
    return [r for r in runs if r.case_dir is None or r.case_dir.parent not in best
            or r.case_dir.name in best[r.case_dir.parent]]


def _percent(value: object) -> str:
    return "" if value in (None, "") else f"{100 * float(value):+.1f}"  # type: ignore[arg-type]


def _study_table(study_csv: Path) -> list[list[str]]:
    """What each setting of a study costs and how far it is from the reference: the model-choice table."""
    with open(study_csv, newline="") as stream:
        rows = list(csv.DictReader(stream))
    table = [["setting", "status", "cells", "wall time [s]", "cost vs reference", "runout error [%]",
              "height error [%]", "profile L1 [%]"]]
    reference = min((r for r in rows if r.get("wall_time_s") and r.get("runout_error") not in (None, "")
                     and float(r["runout_error"]) == 0 and float(r["profile_l1_error"] or 1) == 0),
                    key=lambda r: float(r["wall_time_s"]), default=None)
    ref_time = float(reference["wall_time_s"]) if reference else None
    for r in rows:
        setting = setting_label(float(r["cell_size_m"]), float(r["max_courant"]), r.get("variant") or "")
        wall = float(r["wall_time_s"]) if r.get("wall_time_s") else None
        table.append([
            setting + (" (reference)" if r is reference else ""), r["status"], r.get("cells") or "",
            f"{wall:.1f}" if wall is not None else "",
            f"{wall / ref_time:.2g}x" if wall is not None and ref_time else "",
            _percent(r.get("runout_error")), _percent(r.get("final_height_error")),
            "" if r.get("profile_l1_error") in (None, "") else f"{100 * float(r['profile_l1_error']):.1f}",
        ])
    return table


def _study_figures(dirs: Sequence[Path], out_dir: Path) -> list[Figure]:
    """The speed-against-accuracy chart of each `foampile study` folder among ``dirs``, with its table."""
    figures = []
    for d in dirs:
        if not (d / STUDY_JSON).is_file():
            continue
        study = json.loads((d / STUDY_JSON).read_text())
        file = f"study_{_safe_file_name(d.name)}.png"
        shutil.copyfile(d / STUDY_PNG, out_dir / file)
        ref, choice = study["reference"], study["cheapest_within_tolerance"]

        def setting(row: dict) -> str:
            variant = f", {row['variant']}" if row.get("variant") else ""
            return f"{1000 * row['cell_size_m']:g} mm cells, max Courant {row['max_courant']:g}{variant}"

        named = (f"The cheapest run within {100 * study['tolerance']:g} % of the reference in runout and final height: "
                 f"{setting(choice)}, {choice['wall_time_s']:.1f} s." if choice else
                 f"No run is within {100 * study['tolerance']:g} % of the reference.")
        figures.append(Figure(file, f"Speed against accuracy: {d.name}",
                              f"Each run's error in runout, final height and profile (L1) against the reference "
                              f"({setting(ref)}, {ref['wall_time_s']:.1f} s), against its wall time to rest; the dashed "
                              f"line is the Pareto front. {named} The table: what each setting costs (serial wall time "
                              "to rest) and how far it is from the reference (study.csv).",
                              _study_table(d / STUDY_CSV) if (d / STUDY_CSV).is_file() else None))
    return figures


def _law_kinds(runs: Sequence[Run]) -> set[str]:
    """The kinds of law the runs are compared with: axisymmetric ones for axisymmetric columns,
    the plane (channel) ones for plane scenes and slots."""
    return {"axisymmetric" if r.summary and r.summary.kind == "axisymmetric" else "plane" for r in runs}


def _default_title(collection: Collection) -> str:
    names = sorted({r.scene.name for r in collection.runs if r.scene is not None})
    if collection.varied:
        return f"{', '.join(names)}: sweep of {', '.join(collection.varied)}"
    return f"{', '.join(names)}: {collection.runs[0].name}"


def _grouped(runs: Sequence[Run], value: Callable[[Run], float], unit: str, scale: float) -> str:
    """'1 mm (all runs)' or '1 mm (a, b), 2.5 mm (c)': each distinct value with the runs it is for."""
    groups: dict[str, list[str]] = {}
    for r in runs:
        groups.setdefault(f"{scale * value(r):.3g} {unit}", []).append(r.name)
    if len(groups) == 1:
        return f"{next(iter(groups))} for every run"
    return ", ".join(f"{text} ({', '.join(names)})" for text, names in groups.items())


def _threshold_note(runs: Sequence[Run]) -> str:
    runout = _grouped(runs, lambda r: r.summary.runout_threshold_m, "mm", 1000.0)  # type: ignore[union-attr]
    rest = _grouped(runs, lambda r: r.summary.rest_speed_m_per_s, "m/s", 1.0)  # type: ignore[union-attr]
    return (f"runout: the farthest x where the deposit is thicker than post.runout_threshold ({runout}; 1 % of H "
            f"by default); time to rest: from then on the peak grain speed stayed below rest.speed ({rest}); the "
            "run itself stopped rest.duration later (docs/model.md).")

