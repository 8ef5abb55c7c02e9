"""Benchmark 8: foampile against its peer OpenFOAM-muI on the peer's own scene made 2D, CPU and wall.

    python benchmarks/peer.py --peer-case /work/peer/case-5mm --peer-case /work/peer/case-2.5mm
                              [--peer-steps 1e-3,5e-4,2.5e-4 ...] [--caps 2,100 ...] [--courant 1,0.5 ...]
                              [--repeats 3] [--repeat-below 60] [--work-dir DIR]

(--peer-steps, --caps and --courant: once for every case, or once per --peer-case, in its order.)

The peer is OpenFOAM-muI (a mu(I) viscosity library for stock interFoam), its tutorial
BalmforthKerswell_01_muI made 2D as benchmarks/scenes/peer-2d.toml describes it (a 6 x 20 cm column
in a 0.6 x 0.3 m box, one cell thick, its own settings otherwise: Co 1, no momentum predictor, 3
correctors, its cap of 1e3 m^2/s). This script never builds or prepares the peer: each
--peer-case is a case prepared outside the repository (mesh and setFields done, the library named
in its controlDict), and its cell size is the mesh's. For each one, serially and in one invocation:

- the peer at its defaults to its end time (1 s), then with its step capped (maxDeltaT, each of
  --peer-steps) in a copy of the case;
- foampile on peer-2d.toml at the same cell size, granularInterFoam at its defaults, with
  rheology.viscosity_cap each of --caps, to rest or to the peer's end time, at its default Courant
  numbers times each of --courant (max_courant and max_alpha_courant alike).

For every run: steps, the solver's wall time and its CPU time (the log's last ExecutionTime),
runout and height at the end (foampile: at rest, or at t = 1 s if it does not rest by then),
defined as foampile's post does (h(x) = the column integral of the grain fraction, runout = the
farthest x where h >= 1 % of H, height = max h), the grain volume error and the peak grain speed
over cells with alpha > 0.5. Each code is judged converged in time the same way: a setting is
time-converged when its runout and height are within 1 % of its code's smallest step at that cell
size and cap (the peer's smallest maxDeltaT, foampile's smallest Courant number), and its
cheapest time-converged setting is what its converged answer costs (when that is the smallest step
itself, its convergence is not shown). Printed as a table and appended to results/peer.csv, with
the ratios measured in this run: foampile's CPU (and wall) over the peer's default, and over the
peer's cheapest time-converged setting. Issue 16, goal 3: caps 2 and 100, foampile's cheapest
time-converged setting (shown converged, at rest) at most 1x the peer's default CPU and at most
0.3x its converged CPU.

Runs that cost less than --repeat-below CPU seconds are repeated, --repeats runs in all, in rounds
over every such setting (so that the load of this shared machine drifts over both codes alike), and
the median CPU and wall time are quoted. CPU time is the figure to compare: other people's runs
inflate the wall time. The script exits non-zero, naming the run, if any run fails (a creeping
foampile run is a result, not a failure: its deposit is measured at the end time and its status
says so).
"""

from __future__ import annotations

import argparse
import math
import shutil
import statistics
import sys
import tempfile
from pathlib import Path

import numpy as np
from _common import append, edit, run_scene

from foampile.errors import FoampileError
from foampile.openfoam import files
from foampile.openfoam.tools import ToolFailed, run_tool
from foampile.results import post_process
from foampile.results.deposit import column_centres, column_heights, runout
from foampile.scene import BULK_ALPHA, Mesh, load_scene, resolve

SCENE = Path(__file__).resolve().parent / "scenes" / "peer-2d.toml"
TOLERANCE = 0.01  # time-converged: runout and height within 1 % of the finer answer
GOAL_CAPS = (2.0, 100.0)  # issue 16, goal 3
GOAL_DEFAULT, GOAL_CONVERGED = 1.0, 0.3


class BenchmarkError(Exception):
    """A run that failed or a case that is not what this benchmark measures."""


# --------------------------------------------------------------------------------------------
# The peer


def peer_geometry(case: Path) -> tuple[Mesh, str, float]:
    """The peer case's uniform 2D mesh as foampile's Mesh (x along the floor, "y" the vertical, as
    foampile's post reads it), its phase field's name and its grains' viscosity cap (nuMax); refused
    unless the cells are numbered as foampile's reader assumes (x fastest, then up)."""
    if files.case_application(case) != "interFoam":
        raise BenchmarkError(f"{case}: its controlDict runs {files.case_application(case)}, not interFoam")
    if not files.has_mesh(case):
        raise BenchmarkError(f"{case} has no mesh: prepare it (blockMesh, setFields) first")
    transport = files.read_dictionary(case / "constant" / "transportProperties")
    phases = transport.get("phases")
    if not phases:
        raise BenchmarkError(f"{case}/constant/transportProperties names no phases")
    alpha = f"alpha.{phases[0]}"
    grains = transport[phases[0]]
    cap = grains.get(f"{grains['transportModel']}Coeffs", {}).get("nuMax")
    if cap is None:
        raise BenchmarkError(f"{case}: the grains' law {grains['transportModel']} has no nuMax (not OpenFOAM-muI's muI?)")
    gravity = np.array(str(files.read_dictionary(case / "constant" / "g")["value"]).strip("()").split(), dtype=float)
    up = int(np.argmax(np.abs(gravity)))
    centres = files.cell_centres(case).T  # (3, cells)
    thin = [axis for axis in range(3) if axis != up and np.ptp(centres[axis]) < 1e-12]
    if len(thin) != 1:
        raise BenchmarkError(f"{case} is not one cell thick with gravity along an axis")
    along = 3 - up - thin[0]
    xs, vs = np.unique(centres[along].round(9)), np.unique(centres[up].round(9))
    dx, dv = (float(f"{d:.12g}") for d in (xs[1] - xs[0], vs[1] - vs[0]))  # 0.005, not 0.004999999999999999
    mesh = Mesh(dx=dx, dy=dv, nx=len(xs), ny=len(vs))
    index = np.arange(mesh.cells)
    expected_x = (index % mesh.nx + 0.5) * dx
    expected_v = (index // mesh.nx + 0.5) * dv
    if centres.shape[1] != mesh.cells or not (np.allclose(centres[along], expected_x, atol=1e-9)
                                              and np.allclose(centres[up], expected_v, atol=1e-9)):
        raise BenchmarkError(f"{case}: the mesh is not a uniform box from the origin numbered x fastest, then up")
    return mesh, alpha, float(cap)


def deposit(case: Path, time_name: str, mesh: Mesh, alpha_name: str, threshold: float) -> dict:
    """Runout, height, grain volume and peak grain speed of a plain case at one written time, as
    foampile's post measures them."""
    fields = files.read_cell_fields(case, time_name, mesh.cells, [alpha_name, "U"])  # checked against the mesh
    alpha, speed = fields[alpha_name], np.linalg.norm(fields["U"], axis=1)
    h = column_heights(alpha, mesh)
    grains = alpha > BULK_ALPHA
    return {"runout_m": runout(column_centres(mesh), h, threshold), "height_m": float(h.max()),
            "grain_area_m2": float(h.sum() * mesh.dx),
            "peak_speed_m_per_s": float(speed[grains].max()) if grains.any() else 0.0}


def copy_case(source: Path, dest: Path) -> Path:
    """The prepared case's 0/, constant/ and system/ (nothing it may have run since)."""
    dest.mkdir(parents=True)
    for part in ("0", "constant", "system"):
        if not (source / part).is_dir():
            raise BenchmarkError(f"{source} has no {part}/: not a prepared case")
        shutil.copytree(source / part, dest / part, symlinks=True)
    return dest


def run_peer(source: Path, case: Path, max_dt: float | None, mesh: Mesh, alpha: str, threshold: float,
             scene_area: float) -> dict:
    copy_case(source, case)
    control = case / "system" / "controlDict"
    shipped = files.read_dictionary(control)
    end_time = float(shipped["endTime"])
    if max_dt is not None:
        edit(case, "system/controlDict", {"maxDeltaT": max_dt, "deltaT": min(float(shipped["deltaT"]), max_dt)})
    try:
        wall = run_tool(case, ["interFoam"])
    except ToolFailed as failed:
        last_line = (failed.tail.strip().splitlines() or ["(empty log)"])[-1]
        return {"status": "crashed", "reason": f"interFoam exited with code {failed.code} in {case}: {last_line}"}
    cost = files.solver_cost(case / "log.interFoam")
    last = files.written_times(case, alpha)[-1]
    if not math.isclose(float(last), end_time, rel_tol=1e-6):
        return {"status": "crashed", "reason": f"interFoam ended at t = {last} s, not at its end time {end_time:g} s"}
    row = {"status": "ok", "solver": "interFoam", "max_courant": float(shipped["maxCo"]), "steps": cost.steps,
           "wall_s": round(wall, 2), "cpu_s": round(cost.cpu_time_s, 2), "t_final_s": float(last),
           **deposit(case, last, mesh, alpha, threshold)}
    row["volume_error"] = row.pop("grain_area_m2") / scene_area - 1
    return row


# --------------------------------------------------------------------------------------------
# foampile


def run_foampile(case: Path, overrides: list[str]) -> dict:
    record = run_scene(load_scene(SCENE, overrides=overrides), case)
    solver = files.case_application(case)
    cost = files.solver_cost(case / f"log.{solver}")
    row = {"status": str(record.status), "solver": solver, "steps": record.steps,
           "wall_s": round(record.tools.get(solver, record.wall_time_s), 2), "cpu_s": round(cost.cpu_time_s, 2),
           "t_final_s": record.simulated_time_s, "time_to_rest_s": record.time_to_rest_s}
    if not record.status.has_deposit:
        row["reason"] = record.reason
        return row
    summary = post_process(case, report=lambda m: None)
    row.update(runout_m=summary.runout_m, height_m=summary.final_height_m,
               peak_speed_m_per_s=summary.final_peak_speed_m_per_s, volume_error=summary.grain_volume_error)
    return row


# --------------------------------------------------------------------------------------------
# Settings, rounds of repeats, comparisons, the table


class Setting:
    """One run of the benchmark: what is recorded of it (``meta``) and how to run it again (``run(i)``)."""

    def __init__(self, meta: dict, run):
        self.meta, self.run, self.runs = meta, run, []

    def summary(self) -> dict:
        """The median-CPU run's row (its deposit, steps, status), with the median and every CPU and
        wall time; the first failed run's row if one failed."""
        failed = [r for r in self.runs if "runout_m" not in r]
        if failed:
            return {**self.meta, **failed[0], "repeats": len(self.runs)}
        row = dict(sorted(self.runs, key=lambda r: r["cpu_s"])[len(self.runs) // 2])
        if len({(r["steps"], r["runout_m"], r["height_m"]) for r in self.runs}) > 1:
            print(f"  warning: {self.meta['run']}: the repeats differ in steps or deposit "
                  f"{[(r['steps'], r['runout_m'], r['height_m']) for r in self.runs]} (the median-CPU run's are quoted)")
        return {**self.meta, **row, "repeats": len(self.runs),
                "cpu_median_s": statistics.median(r["cpu_s"] for r in self.runs),
                "wall_median_s": statistics.median(r["wall_s"] for r in self.runs),
                "cpu_runs_s": " ".join(f"{r['cpu_s']:g}" for r in self.runs),
                "wall_runs_s": " ".join(f"{r['wall_s']:g}" for r in self.runs)}


def run_rounds(settings: list[Setting], repeats: int, repeat_below: float) -> list[dict]:
    """Every setting once, then rounds of the cheap ones (first run under ``repeat_below`` CPU
    seconds) until each has ``repeats`` runs: one after the other, so that the load of this shared
    machine drifts over all settings alike rather than over one code's block of runs."""
    for round_ in range(repeats):
        for setting in settings:
            if round_ and not (setting.runs and "runout_m" in setting.runs[0] and setting.runs[0]["cpu_s"] < repeat_below):
                continue
            row = setting.run(round_)
            setting.runs.append(row)
            print(f"  [{round_ + 1}] {setting.meta['run']}: {row['status']}" + (
                f", {row['steps']} steps, CPU {row['cpu_s']:.2f} s, wall {row['wall_s']:.2f} s, t = {row['t_final_s']:.3f} s,"
                f" runout {100 * row['runout_m']:.2f} cm, height {100 * row['height_m']:.2f} cm,"
                f" peak speed {row['peak_speed_m_per_s']:.2g} m/s" if "runout_m" in row else f": {row.get('reason')}"),
                flush=True)
    return [setting.summary() for setting in settings]


def within(row: dict, reference: dict) -> tuple[float, float]:
    return row["runout_m"] / reference["runout_m"] - 1, row["height_m"] / reference["height_m"] - 1


def converged(row: dict, reference: dict) -> bool:
    return all(abs(d) <= TOLERANCE for d in within(row, reference))


def time_ladder(group: list[dict], refinement) -> tuple[dict | None, dict]:
    """One code's settings at one cell size and cap, from its default to its smallest step: mark each
    (that ran) against the finest (``refinement``: smaller is finer), print the differences, and
    return its cheapest time-converged setting (None if the finest failed) and the finest."""
    finest = min(group, key=refinement)
    if "runout_m" not in finest:
        return None, finest
    for r in (r for r in group if "runout_m" in r):
        r["time_reference"] = finest["run"]
        r["runout_vs_finest"], r["height_vs_finest"] = (round(d, 5) for d in within(r, finest))
        r["time_converged"] = converged(r, finest)
        if r is not finest:
            print(f"  {r['run']} against {finest['run']}: runout {100 * r['runout_vs_finest']:+.2f} %,"
                  f" height {100 * r['height_vs_finest']:+.2f} %")
    cheapest = min((r for r in group if r.get("time_converged")), key=lambda r: r["cpu_median_s"])
    only = " (the smallest step itself: its convergence is not shown)" if cheapest is finest else ""
    print(f"  cheapest time-converged: {cheapest['run']}, CPU {cheapest['cpu_median_s']:.2f} s{only}")
    return cheapest, finest


def compare(rows: list[dict], cell: float) -> list[str]:
    """Add to the rows of one cell size each code's time convergence and foampile's ratios to the
    peer; print them; return issue 16's goal-3 verdicts."""
    nan = math.nan
    peer = [r for r in rows if r["code"] == "OpenFOAM-muI"]
    default = next((r for r in peer if r["max_delta_t_s"] is None and "runout_m" in r), None)
    peer_converged, _ = time_ladder(peer, lambda r: math.inf if r["max_delta_t_s"] is None else r["max_delta_t_s"])
    verdicts = []
    for cap in dict.fromkeys(r["viscosity_cap"] for r in rows if r["code"] == "foampile"):
        group = [r for r in rows if r["code"] == "foampile" and r["viscosity_cap"] == cap]
        for fp in (r for r in group if "runout_m" in r):
            if default:
                fp["cpu_vs_peer_default"] = round(fp["cpu_median_s"] / default["cpu_median_s"], 3)
                fp["wall_vs_peer_default"] = round(fp["wall_median_s"] / default["wall_median_s"], 3)
            if peer_converged:
                fp["peer_converged_setting"] = peer_converged["run"]
                fp["cpu_vs_peer_converged"] = round(fp["cpu_median_s"] / peer_converged["cpu_median_s"], 3)
                fp["wall_vs_peer_converged"] = round(fp["wall_median_s"] / peer_converged["wall_median_s"], 3)
                fp["runout_vs_peer_converged"], fp["height_vs_peer_converged"] = (
                    round(d, 4) for d in within(fp, peer_converged))
            print(f"  {fp['run']} ({fp['status']}): CPU / peer default {fp.get('cpu_vs_peer_default', nan):.2f}x"
                  f" (wall {fp.get('wall_vs_peer_default', nan):.2f}x); CPU / peer converged"
                  f" ({fp.get('peer_converged_setting')}) {fp.get('cpu_vs_peer_converged', nan):.2f}x"
                  f" (wall {fp.get('wall_vs_peer_converged', nan):.2f}x); against it runout"
                  f" {100 * fp.get('runout_vs_peer_converged', nan):+.1f} %, height {100 * fp.get('height_vs_peer_converged', nan):+.1f} %")
        best, finest = time_ladder(group, lambda r: r["max_courant"])
        if cap not in GOAL_CAPS:
            continue
        if best is None:
            verdicts.append(f"{cell * 1000:g} mm, cap {cap:g}: NOT met ({finest['run']} failed: {finest.get('reason')})")
            continue
        shown = best is not finest
        met = (shown and best["status"] == "at_rest" and best.get("cpu_vs_peer_default", math.inf) <= GOAL_DEFAULT
               and best.get("cpu_vs_peer_converged", math.inf) <= GOAL_CONVERGED)
        verdicts.append(f"{cell * 1000:g} mm, cap {cap:g}: {'met' if met else 'NOT met'} (foampile's cheapest"
                        f" time-converged setting {best['run']}{'' if shown else ' (not shown converged)'},"
                        f" {best['status']}: {best.get('cpu_vs_peer_default', nan):.2f}x the peer's default CPU"
                        f" (<= {GOAL_DEFAULT:g}), {best.get('cpu_vs_peer_converged', nan):.2f}x the CPU of the peer's"
                        f" {peer_converged['run'] if peer_converged else '(none)'} (<= {GOAL_CONVERGED:g}))")
    return verdicts


def convergence(row: dict) -> str:
    """The table's word for a row's time convergence: against the finest of its code's settings."""
    if "time_converged" not in row:
        return ""
    if row["time_reference"] == row["run"]:
        return "finest"
    return "yes" if row["time_converged"] else "no"


def table(rows: list[dict]) -> str:
    head = ("cell", "run", "status", "steps", "CPU [s]", "wall [s]", "runs", "t end [s]", "runout [cm]",
            "height [cm]", "converged", "peak speed [m/s]", "vol. err")
    lines = [head]
    for r in rows:
        ok = "runout_m" in r
        lines.append((
            f"{r['cell_m'] * 1000:g} mm", r["run"], r["status"], str(r.get("steps", "")),
            f"{r['cpu_median_s']:.2f}" if ok else "", f"{r['wall_median_s']:.2f}" if ok else "", str(r["repeats"]),
            f"{r['t_final_s']:.3f}" if ok else "", f"{100 * r['runout_m']:.2f}" if ok else "",
            f"{100 * r['height_m']:.2f}" if ok else "", convergence(r), f"{r['peak_speed_m_per_s']:.2g}" if ok else "",
            f"{r['volume_error']:.1e}" if ok else str(r.get("reason", ""))[:60]))
    widths = [max(len(line[i]) for line in lines) for i in range(len(head))]
    return "\n".join("  ".join(cell.ljust(w) for cell, w in zip(line, widths)).rstrip() for line in lines)


def settings_for(source: Path, root: Path, steps: list[float], caps: list[float],
                 courant: list[float]) -> tuple[float, list[Setting]]:
    """The runs at the peer case's cell size, after checking that the case and foampile's scene
    describe the same column on the same mesh."""
    mesh, alpha, peer_cap = peer_geometry(source)
    cell = mesh.dx
    if not math.isclose(mesh.dx, mesh.dy, rel_tol=1e-6):
        raise BenchmarkError(f"{source}: cells of {mesh.dx:g} x {mesh.dy:g} m, not square")
    overrides = [f"numerics.cell_size={cell!r}", "numerics.end_time=1.0"]
    resolved = resolve(load_scene(SCENE, overrides=overrides))
    if not math.isclose(resolved.mesh.dx, mesh.dx, rel_tol=1e-6) or (resolved.mesh.nx, resolved.mesh.ny) != (mesh.nx, mesh.ny):
        raise BenchmarkError(f"foampile's mesh of peer-2d.toml at {cell:g} m is {resolved.mesh.nx} x {resolved.mesh.ny}"
                             f" cells of {resolved.mesh.dx:g} m; the peer's {mesh.nx} x {mesh.ny}")
    pile = resolved.scene.pile
    threshold, area = resolved.runout_threshold, pile.length * pile.height
    start = deposit(source, "0", mesh, alpha, threshold)
    if not (math.isclose(start["height_m"], pile.height, rel_tol=1e-6)
            and math.isclose(start["runout_m"], pile.length, abs_tol=mesh.dx)):
        raise BenchmarkError(f"{source}: the column at t = 0 is {start['runout_m']:g} x {start['height_m']:g} m,"
                             f" not peer-2d.toml's {pile.length:g} x {pile.height:g} m (setFields not run?)")
    print(f"== {cell * 1000:g} mm: {mesh.cells} cells; peer case {source} (its cap {peer_cap:g} m^2/s)", flush=True)
    tag, base = f"{cell * 1000:g}mm", {"cell_m": cell, "cells": mesh.cells}
    settings = []
    for max_dt in [None, *steps]:
        label = "default" if max_dt is None else f"dt{max_dt:g}"
        settings.append(Setting(
            {**base, "code": "OpenFOAM-muI", "run": "peer default" if max_dt is None else f"peer maxDeltaT {max_dt:g}",
             "max_delta_t_s": max_dt, "viscosity_cap": peer_cap, "peer_case": str(source)},
            lambda i, max_dt=max_dt, label=label: run_peer(source, root / f"peer-{tag}-{label}-{i}", max_dt, mesh,
                                                           alpha, threshold, area)))
    for cap in caps:
        for factor in courant:
            more = [f"rheology.viscosity_cap={cap!r}"]
            if factor != 1:
                more += [f"numerics.max_courant={resolved.max_courant * factor!r}",
                         f"numerics.max_alpha_courant={resolved.max_alpha_courant * factor!r}"]
            name = f"foampile cap {cap:g}" + ("" if factor == 1 else f" Co x{factor:g}")
            settings.append(Setting(
                {**base, "code": "foampile", "run": name, "viscosity_cap": cap,
                 "max_courant": resolved.max_courant * factor, "courant_factor": factor},
                lambda i, more=more, name=f"fp-{tag}-cap{cap:g}-co{factor:g}": run_foampile(root / f"{name}-{i}",
                                                                                            [*overrides, *more])))
    return cell, settings


def per_case(given: list[str], cases: int, option: str) -> list[list[float]]:
    """An option given once (for every case) or once per case, each a comma-separated list of numbers."""
    if len(given) not in (1, cases):
        raise ValueError(f"{option} given {len(given)} times: give it once, or once per --peer-case ({cases})")
    lists = [[float(v) for v in text.split(",") if v.strip()] for text in given]
    return lists * cases if len(lists) == 1 else lists


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--peer-case", action="append", required=True, type=Path,
                        help="a prepared OpenFOAM-muI case (repeat for each cell size); it is copied, never changed")
    parser.add_argument("--peer-steps", action="append",
                        help="the peer's capped steps (maxDeltaT) [s], comma-separated: once for every case, or once"
                             " per --peer-case in the same order (default 1e-3,5e-4,2.5e-4)")
    parser.add_argument("--caps", action="append",
                        help="foampile's rheology.viscosity_cap values [m^2/s], once or once per --peer-case (default 2,100)")
    parser.add_argument("--courant", action="append",
                        help="foampile's Courant numbers as factors of its default (max_courant and max_alpha_courant),"
                             " once or once per --peer-case (default 1,0.5)")
    parser.add_argument("--repeats", type=int, default=3, help="runs of each cheap setting; medians are quoted")
    parser.add_argument("--repeat-below", type=float, default=60.0,
                        help="repeat only the settings whose first run took less CPU than this [s]")
    parser.add_argument("--work-dir", type=Path, help="keep the runs here (default: a temporary folder, removed)")
    args = parser.parse_args()
    cases = len(args.peer_case)
    try:
        steps = per_case(args.peer_steps or ["1e-3,5e-4,2.5e-4"], cases, "--peer-steps")
        caps = per_case(args.caps or ["2,100"], cases, "--caps")
        courant = per_case(args.courant or ["1,0.5"], cases, "--courant")
    except ValueError as error:
        parser.error(str(error))
    if not all(steps):
        parser.error("--peer-steps needs at least one step per case: the smallest is the peer's reference")
    if not all(courant) or not all(f > 0 for factors in courant for f in factors):
        parser.error("--courant needs positive factors, at least one per case")
    if args.repeats < 1:
        parser.error("--repeats must be at least 1")
    if args.work_dir and args.work_dir.exists() and any(args.work_dir.iterdir()):
        parser.error(f"--work-dir {args.work_dir} is not empty")

    rows: list[dict] = []
    verdicts: list[str] = []
    with tempfile.TemporaryDirectory() as tmp:
        root = args.work_dir or Path(tmp)
        plans = [settings_for(source.resolve(), root, *plan)  # every case checked first
                 for source, *plan in zip(args.peer_case, steps, caps, courant)]
        for cell, settings in plans:
            print(f"== {cell * 1000:g} mm: running", flush=True)
            summaries = run_rounds(settings, args.repeats, args.repeat_below)
            verdicts += compare(summaries, cell)
            rows += summaries
            print(f"  appended to {append('peer', summaries)}", flush=True)  # each cell size as it ends

    print()
    print(table(rows))
    print("\nissue 16, goal 3 (converged and at rest; at most 1x the peer's default CPU, at most 0.3x its cheapest"
          " time-converged setting's):")
    for verdict in verdicts:
        print(f"  {verdict}")
    failed = [r for r in rows if "runout_m" not in r]
    for r in failed:
        print(f"FAILED: {r['cell_m'] * 1000:g} mm {r['run']}: {r['status']}: {r.get('reason')}", file=sys.stderr)
    if failed:
        sys.exit(1)


if __name__ == "__main__":
    try:
        main()
    except (BenchmarkError, FoampileError) as error:
        sys.exit(f"peer.py: {error}")
