"""A report of one or more runs: an HTML page with its PNG figures beside it, for a colleague.

``write_report(dirs, out)`` takes case folders and sweep folders (``foampile sweep``) and writes
``out/index.html``, one PNG per figure and ``out/results.csv`` (the results table as plain data):

- the final deposits overlaid, with the initial pile and the experiment (like the paper's Figs. 3, 5);
- runout and final height of every case, with the difference to the experiment where one is given;
- snapshots of the grain phase and velocity at three times with the dead zone outlined (Figs. 2, 4);
- the front and the grains' kinetic energy against time, dimensional and normalised;
- for a sweep of the aspect ratio, (l_inf - L)/L and H/h_inf against a with the published laws;
- for a sweep of another number (a friction angle), runout and final height against it.

Every number in the tables is read from the runs' ``post/summary.json`` (or computed from its
values, as (l_inf - L)/L is), never recomputed from the fields; each table cell says where its
number came from in ``data-source``/``data-key`` attributes, which the tests check.
"""

from __future__ import annotations

import csv
import datetime
import json
import math
import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from . import __version__
from .case import ALPHA_FIELD, SCENE_FILE, read_case_scene
from .config import GRAVITY, Scene, scene_from_dict
from .domain import Mesh, mesh_for, resolve, time_scale
from .errors import FoampileError
from .experiments import LAWS, Measurement, fit_power_law, fit_prefactor, law, measurement_for

INDEX = "index.html"
RESULTS_CSV = "results.csv"
GENERATOR = f"foampile {__version__} report"
CM = 100.0
DPI = 110
BULK_ALPHA = 0.5  # a cell is in the grains when alpha > 0.5 (as grainsAtRest counts them)


# ---------------------------------------------------------------------------------------------
# What the report is made of


@dataclass
class Run:
    """One case: where it is, its scene, its summary (None if it was not post-processed) and status."""

    name: str
    case_dir: Path | None
    scene: Scene | None
    summary: dict[str, Any] | None
    status: str
    reason: str = ""
    label: str = ""
    color: str = "C0"
    measurement: Measurement | None = None

    @property
    def has_results(self) -> bool:
        return self.summary is not None and self.case_dir is not None and self.scene is not None


@dataclass
class Collection:
    """The runs of a report, in order, with the keys whose values differ between them."""

    runs: list[Run]
    varied: list[str]
    sweeps: list[dict[str, Any]] = field(default_factory=list)

    @property
    def with_results(self) -> list[Run]:
        return [r for r in self.runs if r.has_results]


def _leaves(data: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in data.items():
        if isinstance(value, dict):
            out.update(_leaves(value, f"{prefix}{key}."))
        else:
            out[prefix + key] = value
    return out


def varied_keys(scenes: Sequence[dict[str, Any]]) -> list[str]:
    """Scene keys whose values differ between the runs (their names and descriptions aside)."""
    leaves = [_leaves(s) for s in scenes]
    keys = sorted({k for leaf in leaves for k in leaf} - {"name", "description"})
    return [k for k in keys if len({json.dumps(leaf.get(k)) for leaf in leaves}) > 1]


def _status_of_case(case_dir: Path) -> tuple[str, str]:
    from .runner import read_run_record
    from .sweep import CASE_STATUS_FILE

    status_file = case_dir / CASE_STATUS_FILE
    if status_file.is_file():
        data = json.loads(status_file.read_text())
        return data["status"], data.get("reason", "")
    record = read_run_record(case_dir)
    if record is None:
        return "not run", f"run `foampile run {case_dir}`"
    return record.status, getattr(record, "reason", None) or ""


def _load_case(case_dir: Path, name: str) -> Run:
    from .post import POST_DIR

    if not (case_dir / SCENE_FILE).is_file():
        raise FoampileError(f"{case_dir} is neither a foampile case nor a sweep (no {SCENE_FILE}, no sweep.json)")
    status, reason = _status_of_case(case_dir)
    summary_path = case_dir / POST_DIR / "summary.json"
    summary = json.loads(summary_path.read_text()) if summary_path.is_file() else None
    if summary is None and status == "at_rest":
        reason = f"not post-processed: run `foampile post {case_dir}`"
    # The summary's scene is the one the numbers belong to; the case's scene.json is the same.
    scene = scene_from_dict(summary["scene"]) if summary else read_case_scene(case_dir)
    return Run(name, case_dir, scene, summary, status, reason)


def _load_sweep(sweep_dir: Path) -> tuple[list[Run], dict[str, Any]]:
    from .sweep import RESULTS_FILE, SWEEP_FILE

    plan = json.loads((sweep_dir / SWEEP_FILE).read_text())
    rows: dict[str, dict[str, str]] = {}
    if (sweep_dir / RESULTS_FILE).is_file():
        with open(sweep_dir / RESULTS_FILE, newline="") as stream:
            rows = {row["case"]: row for row in csv.DictReader(stream)}
    runs = []
    for case in plan["cases"]:
        case_dir = sweep_dir / case["name"]
        if case_dir.is_dir() and (case_dir / SCENE_FILE).is_file():
            runs.append(_load_case(case_dir, case["name"]))
        else:  # refused before it was set up; the sweep recorded why
            row = rows.get(case["name"], {})
            runs.append(Run(case["name"], None, None, None, row.get("status", "not run"), row.get("reason", "")))
    return runs, plan


def load_collection(dirs: Sequence[Path]) -> Collection:
    from .sweep import ASPECT_RATIO, SWEEP_FILE

    runs: list[Run] = []
    sweeps = []
    for d in dirs:
        d = Path(d)
        if (d / SWEEP_FILE).is_file():
            sweep_runs, plan = _load_sweep(d)
            many = len(dirs) > 1
            for r in sweep_runs:
                r.name = f"{d.name}/{r.name}" if many else r.name
            runs += sweep_runs
            sweeps.append(plan)
        else:
            runs.append(_load_case(d, d.name))
    if not runs:
        raise FoampileError("nothing to report: no cases in " + ", ".join(map(str, dirs)))
    scenes = [_scene_dict(r) for r in runs if r.scene is not None]
    varied = varied_keys(scenes)
    if any(v["key"] == ASPECT_RATIO for s in sweeps for v in s["vary"]) or {"pile.length", "pile.height"} <= set(varied):
        varied = [ASPECT_RATIO] + [k for k in varied if k not in ("pile.length", "pile.height")]
    collection = Collection(runs, varied, sweeps)
    for i, run in enumerate(runs):
        run.color = f"C{i % 10}"
        run.label = _label(run, varied)
        if run.scene is not None:
            run.measurement = measurement_for(run.scene)
    return collection


def _scene_dict(run: Run) -> dict[str, Any]:
    """The run's whole scene, defaults included: a summary written before a key existed lacks it."""
    from .config import scene_to_dict

    return scene_to_dict(run.scene)  # type: ignore[arg-type]


def scene_value(scene: dict[str, Any], key: str) -> Any:
    """A varied key's value in a scene dict; ``pile.aspect_ratio`` is H/L."""
    if key == "pile.aspect_ratio":
        return scene["pile"]["height"] / scene["pile"]["length"]
    value: Any = scene
    for part in key.split("."):
        value = value[part]
    return value


def _short(key: str) -> str:
    return {"grains.friction_angle": "phi", "pile.aspect_ratio": "a"}.get(key, key.rsplit(".", 1)[-1])


def _label(run: Run, varied: Sequence[str]) -> str:
    if run.scene is None or not varied:
        return run.name
    scene = _scene_dict(run)
    parts = []
    for key in varied:
        value = scene_value(scene, key)
        parts.append(f"{_short(key)} = {value:.4g}" if isinstance(value, float) else f"{_short(key)} = {value}")
    return ", ".join(parts)


# ---------------------------------------------------------------------------------------------
# Reading what post wrote


def read_profiles_csv(case_dir: Path) -> dict[float, tuple[np.ndarray, np.ndarray]]:
    """``post/profiles.csv`` as {time: (x, h)}."""
    from .post import POST_DIR

    data = np.loadtxt(case_dir / POST_DIR / "profiles.csv", delimiter=",", skiprows=1, ndmin=2)
    out = {}
    for t in np.unique(data[:, 0]):
        rows = data[data[:, 0] == t]
        out[float(t)] = (rows[:, 1], rows[:, 2])
    return out


def read_history_csv(case_dir: Path) -> dict[str, np.ndarray] | None:
    """``post/history.csv`` by column, or None if the run recorded no history."""
    from .post import POST_DIR

    path = case_dir / POST_DIR / "history.csv"
    if not path.is_file():
        return None
    with open(path) as stream:
        names = stream.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: data[:, i] for i, name in enumerate(names)}


# ---------------------------------------------------------------------------------------------
# Figures


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig: Any, path: Path) -> str:
    """Write a figure as a 256-colour PNG: a third of the size of matplotlib's, the same to the eye."""
    import io

    from PIL import Image  # matplotlib's own dependency

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=DPI, bbox_inches="tight", pad_inches=0.12)  # every label in
    _pyplot().close(fig)
    buffer.seek(0)
    with Image.open(buffer) as image:
        image.convert("RGB").quantize(colors=256, method=Image.Quantize.MEDIANCUT).save(path, optimize=True)
    return path.name


def _measurements(runs: Sequence[Run]) -> list[Measurement]:
    """The distinct measurements of the runs (a sweep's cases usually share one)."""
    seen, out = set(), []
    for r in runs:
        m = r.measurement
        if m is None:
            continue
        key = (str(m.profile.path) if m.profile else "", m.citation, m.runout_m, m.final_height_m)
        if key not in seen:
            seen.add(key)
            out.append(m)
    return out


def plot_final_profiles(path: Path, collection: Collection) -> str:
    """Every run's final deposit over its initial pile, and the experiments."""
    plt = _pyplot()
    runs = collection.with_results
    piles = {(r.scene.pile.length, r.scene.pile.height) for r in runs}  # type: ignore[union-attr]
    x_max = max(max(r.summary["runout_m"], r.scene.pile.length) for r in runs) * CM  # type: ignore[index,union-attr]
    h_max = max(r.scene.pile.height for r in runs) * CM  # type: ignore[union-attr]
    ratio = h_max / x_max  # equal axes: the figure takes the shape of what it shows
    fig, ax = plt.subplots(figsize=(9, max(3.2, 7.5 * ratio + 1.2)) if ratio < 0.6 else (max(5.5, 6.0 / ratio + 2.5), 7.0))
    if len(piles) == 1:
        (L, H), = piles
        ax.fill([0, L * CM, L * CM, 0], [0, 0, H * CM, H * CM], color="0.88", label="initial pile")
    for r in runs:
        profiles = read_profiles_csv(r.case_dir)  # type: ignore[arg-type]
        x, h = profiles[max(profiles)]
        if len(piles) > 1:
            L, H = r.scene.pile.length * CM, r.scene.pile.height * CM  # type: ignore[union-attr]
            ax.plot([0, L, L], [H, H, 0], color=r.color, lw=0.8, ls=":")
        note = "" if r.status == "at_rest" else f" ({r.status})"
        ax.plot(x * CM, h * CM, color=r.color, lw=1.8, label=f"{r.label}{note}")
        ax.plot([r.summary["runout_m"] * CM], [0], marker="|", ms=12, color=r.color)  # type: ignore[index]
    for i, m in enumerate(_measurements(runs)):
        marker = ["o", "s", "^", "D"][i % 4]
        label = f"experiment: {_short_citation(m.citation)}"
        if m.profile is not None:
            ax.plot(m.profile.x * CM, m.profile.h * CM, "k" + marker, ms=3.5, mfc="none", label=label)
        else:
            if m.runout_m is not None:
                ax.plot([m.runout_m * CM], [0], "kv", ms=8, label=label + " (runout)")
            if m.final_height_m is not None:
                ax.axhline(m.final_height_m * CM, color="k", ls="--", lw=0.8, label=label + " (height)")
    if len(piles) > 1:
        ax.plot([], [], color="0.3", lw=0.8, ls=":", label="initial piles (dotted)")
    ax.set_xlim(0, x_max * 1.08)
    ax.set_ylim(0, h_max * 1.08)
    ax.set_aspect("equal")
    ax.set_xlabel("x [cm] (from the back wall)")
    ax.set_ylabel("h [cm]")
    ax.set_title("Final deposits; ticks on the floor mark each runout")
    ax.legend(fontsize=7.5, loc="upper right")
    fig.tight_layout()
    return _save(fig, path)


def _short_citation(citation: str, limit: int = 60) -> str:
    return citation if len(citation) <= limit else citation[: limit - 3] + "..."


def snapshot_times(time_names: Sequence[str], rest_since: float | None) -> list[str]:
    """Three written times like the paper's: early in the collapse, half way to rest, the end.

    The early one is the first written after t = 0; half way is the written time nearest to half
    the time to rest (or half the last time, if the run never came to rest).
    """
    names = [t for t in time_names if float(t) > 0]
    if len(names) <= 3:
        return names
    last = float(names[-1])
    middle_target = 0.5 * (rest_since if rest_since is not None else last)
    middle = min(names[1:-1], key=lambda t: abs(float(t) - middle_target))
    return [names[0], middle, names[-1]]


@dataclass(frozen=True)
class Snapshot:
    time: float
    alpha: np.ndarray  # [ny, nx]
    ux: np.ndarray
    uy: np.ndarray

    @property
    def speed(self) -> np.ndarray:
        return np.hypot(self.ux, self.uy)

    def dead_zone(self, threshold: float) -> np.ndarray:
        """Cells in the grains moving slower than ``threshold``."""
        return (self.alpha > BULK_ALPHA) & (self.speed < threshold)


def read_snapshot(case_dir: Path, time_name: str, mesh: Mesh) -> Snapshot:
    from .export import read_cell_fields

    fields = read_cell_fields(case_dir, time_name, mesh, names=[ALPHA_FIELD, "U"])
    shape = (mesh.ny, mesh.nx)  # cells are numbered x fastest (blockMesh)
    u = fields["U"]
    return Snapshot(float(time_name), fields[ALPHA_FIELD].reshape(shape), u[:, 0].reshape(shape), u[:, 1].reshape(shape))


def _centres_to_walls(grid: np.ndarray, mesh: Mesh) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cell-centre values extended by their nearest cell to the walls, so contours close there."""
    x = np.concatenate([[0.0], (np.arange(mesh.nx) + 0.5) * mesh.dx, [mesh.length]])
    y = np.concatenate([[0.0], (np.arange(mesh.ny) + 0.5) * mesh.dy, [mesh.height]])
    return x, y, np.pad(grid.astype(float), 1, mode="edge")


def plot_snapshots(path: Path, run: Run, dead_zone_speed: float | None) -> tuple[str, list[float], float]:
    """Grain phase, velocity vectors and the dead zone at three times; returns (file, times, threshold)."""
    from .post import written_times

    plt = _pyplot()
    scene, case_dir = run.scene, run.case_dir
    assert scene is not None and case_dir is not None
    mesh = mesh_for(scene)
    threshold = dead_zone_speed if dead_zone_speed is not None else resolve(scene).rest_speed
    names = snapshot_times(written_times(case_dir), run.summary.get("rest_since_s") if run.summary else None)
    snaps = [read_snapshot(case_dir, t, mesh) for t in names]
    x_edges = np.arange(mesh.nx + 1) * mesh.dx * CM
    y_edges = np.arange(mesh.ny + 1) * mesh.dy * CM
    xc = (np.arange(mesh.nx) + 0.5) * mesh.dx
    yc = (np.arange(mesh.ny) + 0.5) * mesh.dy
    x_max = min(mesh.length, 1.1 * max(run.summary["runout_m"], scene.pile.length)) * CM  # type: ignore[index]
    y_max = min(mesh.height, 1.05 * scene.pile.height) * CM
    # One arrow scale for all three times: the fastest grain of the three gets three cells of arrow.
    fastest = max(float(np.max(s.speed[s.alpha > BULK_ALPHA], initial=0.0)) for s in snaps) or 1.0
    stride = max(1, round(max(x_max / CM, y_max / CM) / 28 / mesh.dx))
    arrow_cm = 3 * stride * mesh.dx * CM
    # Tall scenes (Case II) side by side, flat ones (Case I) one above the other, as in the paper.
    ratio = y_max / x_max
    side_by_side = ratio > 0.5
    n = len(snaps)
    if side_by_side:
        panel_w = 3.4
        fig, axes = plt.subplots(1, n, figsize=(panel_w * n + 1.4, min(9.0, panel_w * ratio + 1.9)),
                                 squeeze=False, sharey=True, layout="constrained")
        panels = list(axes[0, :])
    else:
        fig, axes = plt.subplots(n, 1, figsize=(8.5, n * (6.2 * ratio + 0.75) + 0.8), squeeze=False,
                                 sharex=True, layout="constrained")
        panels = list(axes[:, 0])
    tau = time_scale(scene.pile)
    for ax, snap in zip(panels, snaps):
        mesh_image = ax.pcolormesh(x_edges, y_edges, snap.alpha, cmap="YlOrBr", vmin=0, vmax=1, shading="flat")
        grains = snap.alpha > BULK_ALPHA
        sel = np.zeros_like(grains)
        sel[::stride, ::stride] = True
        sel &= grains
        X, Y = np.meshgrid(xc * CM, yc * CM)
        arrows = ax.quiver(X[sel], Y[sel], snap.ux[sel], snap.uy[sel], angles="xy", scale_units="xy",
                           scale=fastest / arrow_cm, width=0.004 if side_by_side else 0.0025, color="k")
        cx, cy, alpha_walls = _centres_to_walls(snap.alpha, mesh)
        ax.contour(cx * CM, cy * CM, alpha_walls, levels=[BULK_ALPHA], colors="0.25", linewidths=0.8)
        dead = snap.dead_zone(threshold)
        if dead.any():
            _, _, dead_walls = _centres_to_walls(dead, mesh)
            ax.contour(cx * CM, cy * CM, dead_walls, levels=[0.5], colors="C3", linewidths=1.8)
        moving = float(np.max(snap.speed[grains], initial=0.0))
        ax.set_title(f"t = {snap.time:.3g} s = {snap.time / tau:.2f} sqrt(H/g)\npeak speed {moving:.2f} m/s,"
                     f" dead zone {100 * dead.sum() / max(1, grains.sum()):.0f} % of the grains", fontsize=8)
        ax.set_xlim(0, x_max)
        ax.set_ylim(0, y_max)
        ax.set_aspect("equal")
        if side_by_side or ax is panels[-1]:
            ax.set_xlabel("x [cm]")
        if not side_by_side or ax is panels[0]:
            ax.set_ylabel("y [cm]")
    fig.colorbar(mesh_image, ax=panels, shrink=0.8, label="grain fraction alpha")
    panels[0].quiverkey(arrows, 0.03, 0.02, fastest, f"{fastest:.2f} m/s (fastest grain of the three)",
                        labelpos="E", coordinates="figure", fontproperties={"size": 8})
    fig.suptitle(f"{run.label}: grains (colour), velocity (arrows), dead zone |u| < {threshold:.3g} m/s (red)",
                 fontsize=10)
    return _save(fig, path), [s.time for s in snaps], threshold


def plot_history(path: Path, collection: Collection) -> str:
    """Front and kinetic energy against time: dimensional (top) and normalised (bottom)."""
    plt = _pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(10, 7))
    for r in collection.with_results:
        history = read_history_csv(r.case_dir)  # type: ignore[arg-type]
        if history is None:
            continue
        pile = r.scene.pile  # type: ignore[union-attr]
        t = history["time_s"]
        tau = time_scale(pile)
        # The energy scale: the pile's initial potential energy per metre of depth, rho g L H^2 / 2.
        energy_scale = r.scene.grains.density * GRAVITY * pile.length * pile.height**2 / 2  # type: ignore[union-attr]
        ke = np.maximum(history["kinetic_energy_J_per_m"], 1e-12)
        kw = {"color": r.color, "lw": 1.4, "label": r.label}
        axes[0, 0].plot(t, history["front_m"] * CM, **kw)
        axes[0, 1].semilogy(t, ke, **kw)
        axes[1, 0].plot(t / tau, history["front_m"] / pile.length, **kw)
        axes[1, 1].semilogy(t / tau, ke / energy_scale, **kw)
        if r.summary and r.summary.get("rest_since_s") is not None:
            for ax, scale in ((axes[0, 0], 1.0), (axes[0, 1], 1.0), (axes[1, 0], tau), (axes[1, 1], tau)):
                ax.axvline(r.summary["rest_since_s"] / scale, color=r.color, ls=":", lw=0.8)
    axes[0, 0].set(xlabel="t [s]", ylabel="front x_f [cm]", title="front (farthest cell with alpha > 0.5)")
    axes[0, 1].set(xlabel="t [s]", ylabel="kinetic energy [J/m]", title="grains' kinetic energy")
    axes[1, 0].set(xlabel="t / sqrt(H/g)", ylabel="x_f / L", title="front, normalised")
    axes[1, 1].set(xlabel="t / sqrt(H/g)", ylabel="E_k / (rho g L H^2 / 2)", title="kinetic energy, normalised")
    for ax in axes.ravel():
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7.5)
    fig.suptitle("dotted: the time each run came to rest", fontsize=9)
    fig.tight_layout()
    return _save(fig, path)


@dataclass(frozen=True)
class AspectFit:
    runout_exponent: float | None
    height_exponent: float | None
    points: int


def _aspect_points(runs: Sequence[Run]) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[Run]]:
    """a, (l_inf - L)/L and H/h_inf of the runs, from their summaries."""
    rows = [r for r in runs if r.has_results]
    a = np.array([r.summary["scene"]["pile"]["height"] / r.summary["scene"]["pile"]["length"] for r in rows])  # type: ignore[index]
    runout = np.array([normalised_runout(r.summary) for r in rows])  # type: ignore[arg-type]
    height = np.array([height_ratio(r.summary) for r in rows])  # type: ignore[arg-type]
    return a, runout, height, rows


def _plain_log_ticks(ax: Any) -> None:
    """Log axes labelled 0.5, 1, 2, 5 rather than 5 x 10^-1: the ranges here span a decade or two."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(LogLocator(base=10, subs=(1.0, 1.5, 2.0, 3.0, 5.0, 7.0)))
        axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        axis.set_minor_formatter(NullFormatter())


def plot_aspect_ratio(path: Path, collection: Collection) -> tuple[str, AspectFit]:
    """(l_inf - L)/L and H/h_inf against a, log axes, with the published laws."""
    plt = _pyplot()
    a, runout, height, rows = _aspect_points(collection.runs)
    span = np.geomspace(a.min() / 1.6, a.max() * 1.6, 200)
    fig, (ax_l, ax_h) = plt.subplots(1, 2, figsize=(11, 6.4))
    at_rest = np.array([r.status == "at_rest" for r in rows])
    for ax, y in ((ax_l, runout), (ax_h, height)):
        ax.loglog(a[at_rest], y[at_rest], "o", color="C0", ms=7, label="these runs", zorder=5)
        if (~at_rest).any():
            ax.loglog(a[~at_rest], y[~at_rest], "o", mfc="none", color="C0", ms=7, label="not at rest", zorder=5)
    # Glass beads: Lajeunesse/Lube, each branch where it applies, +/- 20 %.
    for key, color in (("lajeunesse_lube_small_a", "C2"), ("lajeunesse_lube_large_a", "C1")):
        lw = law(key)
        inside = span[(span >= lw.a_range[0]) & (span <= lw.a_range[1])]
        if inside.size:
            ax_l.loglog(inside, lw(inside), color=color, lw=1.5, label=f"{lw.describe()}, {lw.label}")
            ax_l.fill_between(inside, lw(inside) * (1 - lw.prefactor_uncertainty),
                              lw(inside) * (1 + lw.prefactor_uncertainty), color=color, alpha=0.15)
    fit = AspectFit(None, None, int(a.size))
    pivot = math.exp(float(np.mean(np.log(a)))) if a.size else 1.0
    if len(np.unique(a)) >= 2:  # a slope needs two aspect ratios at least
        _, runout_exp = fit_power_law(a, runout)
        ax_l.loglog(span, fit_power_law(a, runout)[0] * span**runout_exp, "C0:", lw=1,
                    label=f"fit to these runs: slope {runout_exp:.2f}")
        tall = a >= 1.0  # the truncated deposits (a < 0.7) keep h_inf = H and do not follow a power law
        height_exp = fit_power_law(a[tall], height[tall])[1] if len(np.unique(a[tall])) >= 2 else None
        if height_exp is not None:
            ax_h.loglog(span, fit_power_law(a[tall], height[tall])[0] * span**height_exp, "C0:", lw=1,
                        label=f"fit to these runs (a >= 1): slope {height_exp:.2f}")
        fit = AspectFit(runout_exp, height_exp, int(a.size))
        # Balmforth & Kerswell published exponents only: their lines are drawn through these runs.
        for ax, y, keys, sel in (
            (ax_l, runout, ("balmforth_kerswell_wide_runout", "balmforth_kerswell_narrow_runout"), np.ones_like(tall)),
            (ax_h, height, ("balmforth_kerswell_wide_height", "balmforth_kerswell_narrow_height"), tall),
        ):
            if len(np.unique(a[sel.astype(bool)])) < 2:
                continue
            for key, style in zip(keys, ("--", "-.")):
                lw = law(key)
                c = fit_prefactor(lw.exponent, a[sel], y[sel])
                spread = f" +/- {lw.exponent_uncertainty:g}" if lw.exponent_uncertainty else ""
                ax.loglog(span, c * span**lw.exponent, color="k", ls=style, lw=1,
                          label=f"{lw.label} (B&K 2005): slope {lw.exponent:g}{spread}, level fitted to these runs")
                if lw.exponent_uncertainty:
                    lo = c * pivot**lw.exponent * (span / pivot) ** (lw.exponent - lw.exponent_uncertainty)
                    hi = c * pivot**lw.exponent * (span / pivot) ** (lw.exponent + lw.exponent_uncertainty)
                    ax.fill_between(span, np.minimum(lo, hi), np.maximum(lo, hi), color="k", alpha=0.06)
    truncated = law("lajeunesse_truncated")
    inside = span[span <= truncated.a_range[1]]
    if inside.size:
        ax_h.loglog(inside, truncated(inside), color="C2", lw=2, label="h_inf = H for a < 0.7 (Lajeunesse 2005)")
    for m_run in rows:
        m = m_run.measurement
        if m is None:
            continue
        a_m = m_run.scene.pile.aspect_ratio  # type: ignore[union-attr]
        if m.runout_m is not None:
            ax_l.loglog([a_m], [(m.runout_m - m_run.scene.pile.length) / m_run.scene.pile.length], "ks", mfc="none")  # type: ignore[union-attr]
        if m.final_height_m is not None:
            ax_h.loglog([a_m], [m_run.scene.pile.height / m.final_height_m], "ks", mfc="none")  # type: ignore[union-attr]
    ax_l.set(xlabel="a = H/L", ylabel="(l_inf - L) / L", title="normalised runout")
    ax_h.set(xlabel="a = H/L", ylabel="H / h_inf", title="height ratio")
    for ax in (ax_l, ax_h):
        _plain_log_ticks(ax)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14))  # below: the points stay visible
    fig.tight_layout()
    return _save(fig, path), fit


def plot_trend(path: Path, collection: Collection, key: str) -> str:
    """Runout and final height against one numeric varied key (the paper's friction-angle study)."""
    plt = _pyplot()
    rows = [r for r in collection.with_results]
    x = np.array([float(scene_value(_scene_dict(r), key)) for r in rows])
    order = np.argsort(x)
    runout = np.array([r.summary["runout_m"] for r in rows]) * CM  # type: ignore[index]
    height = np.array([r.summary["final_height_m"] for r in rows]) * CM  # type: ignore[index]
    fig, (ax_l, ax_h) = plt.subplots(1, 2, figsize=(10, 3.8))
    ax_l.plot(x[order], runout[order], "o-", color="C0", label="these runs")
    ax_h.plot(x[order], height[order], "o-", color="C0", label="these runs")
    for m in _measurements(rows):
        if m.runout_m is not None:
            ax_l.axhline(m.runout_m * CM, color="k", ls="--", lw=1, label=f"experiment: {_short_citation(m.citation, 40)}")
        if m.final_height_m is not None:
            ax_h.axhline(m.final_height_m * CM, color="k", ls="--", lw=1, label=f"experiment: {_short_citation(m.citation, 40)}")
    unit = " [deg]" if key == "grains.friction_angle" else ""
    ax_l.set(xlabel=f"{key}{unit}", ylabel="runout l_inf [cm]", title="runout")
    ax_h.set(xlabel=f"{key}{unit}", ylabel="final height h_inf [cm]", title="final height")
    for ax in (ax_l, ax_h):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7.5)
    fig.tight_layout()
    return _save(fig, path)


# ---------------------------------------------------------------------------------------------
# The results table


def normalised_runout(summary: dict[str, Any]) -> float:
    L = summary["scene"]["pile"]["length"]
    return (summary["runout_m"] - L) / L


def height_ratio(summary: dict[str, Any]) -> float:
    return summary["scene"]["pile"]["height"] / summary["final_height_m"]


def normalised_rest_time(summary: dict[str, Any]) -> float | None:
    if summary.get("rest_since_s") is None:
        return None
    return summary["rest_since_s"] / math.sqrt(summary["scene"]["pile"]["height"] / GRAVITY)


@dataclass(frozen=True)
class Cell:
    """One table cell: its text and where its number came from (``data-*`` attributes)."""

    text: str
    attrs: dict[str, str] = field(default_factory=dict)
    css: str = "num"


def _number(value: float | None, source: str, key: str, case: str, scale: float = 1.0, fmt: str = ".3g") -> Cell:
    if value is None:
        return Cell("", {}, "num empty")
    return Cell(format(value * scale, fmt), {
        "data-source": source, "data-key": key, "data-case": case,
        "data-value": repr(float(value)), "data-scale": repr(scale), "data-format": fmt,
    })


def _difference(model: float | None, measured: float | None, key: str, case: str) -> Cell:
    """(model - measured) / measured in %, both numbers named so the cell can be checked."""
    if model is None or measured is None:
        return Cell("", {}, "num empty")
    value = (model - measured) / measured
    return Cell(format(100 * value, "+.1f"), {
        "data-source": "difference", "data-key": key, "data-case": case,
        "data-value": repr(value), "data-scale": "100.0", "data-format": "+.1f",
    })


def _key_header(key: str) -> str:
    """A varied key with its unit, e.g. 'grains.friction_angle [deg]'."""
    from .config import describe_keys

    if key == "pile.aspect_ratio":
        return "a = H/L"
    units = {k: unit.split(" (")[0] for k, _, unit, _ in describe_keys()}
    unit = units.get(key, "")
    return f"{key} [{unit}]" if unit and not unit.startswith("(") else key


def results_table(collection: Collection) -> tuple[list[str], list[list[Cell]]]:
    """Header and rows of the results table; every number is from a summary.json or an experiment."""
    with_experiment = any(r.measurement is not None for r in collection.runs)
    header = ["case", *[_key_header(k) for k in collection.varied], "status", "runout l_inf [cm]", "final height h_inf [cm]",
              "(l_inf - L)/L", "H/h_inf", "time to rest [s]", "t_rest / sqrt(H/g)", "wall time [s]",
              "grain volume error"]
    if with_experiment:
        header += ["measured l_inf [cm]", "runout vs experiment [%]", "measured h_inf [cm]",
                   "height vs experiment [%]", "experiment"]
    rows = []
    for r in collection.runs:
        s = r.summary
        row = [Cell(r.name, {}, "name")]
        for key in collection.varied:
            if s is None:
                row.append(Cell("", {}, "num empty"))
            elif key == "pile.aspect_ratio":
                row.append(_number(scene_value(s["scene"], key), "summary-derived", "aspect_ratio", r.name, fmt=".4g"))
            else:
                try:
                    value = scene_value(s["scene"], key)
                except KeyError:  # a run from before the key existed: it ran with the default
                    row.append(Cell(f"default {scene_value(_scene_dict(r), key)}", {}, "text"))
                    continue
                row.append(_number(float(value), "summary", f"scene.{key}", r.name, fmt=".6g")
                           if isinstance(value, (int, float)) and not isinstance(value, bool) else Cell(str(value), {}, "text"))
        row.append(Cell(r.status + (f": {r.reason}" if r.reason and r.status != "at_rest" else ""), {}, "reason"))
        if s is None:
            row += [Cell("", {}, "num empty") for _ in range(8)]
        else:
            row += [
                _number(s["runout_m"], "summary", "runout_m", r.name, CM, ".2f"),
                _number(s["final_height_m"], "summary", "final_height_m", r.name, CM, ".2f"),
                _number(normalised_runout(s), "summary-derived", "normalised_runout", r.name),
                _number(height_ratio(s), "summary-derived", "height_ratio", r.name),
                _number(s.get("rest_since_s"), "summary", "rest_since_s", r.name, fmt=".3f"),
                _number(normalised_rest_time(s), "summary-derived", "normalised_rest_time", r.name, fmt=".2f"),
                _number(s.get("wall_time_s"), "summary", "wall_time_s", r.name, fmt=".1f"),
                _number(s["grain_volume_error"], "summary", "grain_volume_error", r.name, fmt=".1e"),
            ]
        if with_experiment:
            m = r.measurement
            runout = s["runout_m"] if s else None
            height = s["final_height_m"] if s else None
            row += [
                _number(m.runout_m if m else None, "experiment", "runout_m", r.name, CM, ".2f"),
                _difference(runout, m.runout_m if m else None, "runout_m", r.name),
                _number(m.final_height_m if m else None, "experiment", "final_height_m", r.name, CM, ".2f"),
                _difference(height, m.final_height_m if m else None, "final_height_m", r.name),
                Cell(_short_citation(m.citation, 50) if m else "", {}, "citation"),
            ]
        rows.append(row)
    return header, rows


def write_results_csv(path: Path, header: Sequence[str], rows: Sequence[Sequence[Cell]]) -> None:
    """The table as plain data, in the header's units: full precision where a cell has a number."""

    def value(cell: Cell) -> str:
        if "data-value" not in cell.attrs:
            return cell.text
        return repr(float(cell.attrs["data-value"]) * float(cell.attrs["data-scale"]))

    with open(path, "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(header)
        writer.writerows([value(c) for c in row] for row in rows)


# ---------------------------------------------------------------------------------------------
# The page


@dataclass
class Figure:
    file: str
    title: str
    caption: str


def _template() -> Any:
    import jinja2

    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(Path(__file__).resolve().parent)),
        autoescape=True, undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True,
    )
    return env.get_template("report.html.j2")


def _sweep_command(plan: dict[str, Any], folder: str) -> str:
    base = f"--preset {plan['base_preset']}" if plan.get("base_preset") else str(plan.get("base_config"))
    sets = "".join(f" --set {s}" for s in plan.get("sets", []))
    vary = "".join(f" --vary {v['key']}={','.join(f'{x:g}' if isinstance(x, float) else str(x) for x in v['values'])}"
                   for v in plan["vary"])
    keep = f" --keep {plan['keep']}" if any(v["key"] == "pile.aspect_ratio" for v in plan["vary"]) else ""
    return f"foampile sweep {base}{sets}{vary}{keep} {folder}"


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
    report: Callable[[str], None] = print,
) -> Path:
    """Write ``out_dir/index.html``, its figures and ``results.csv``; returns the HTML's path."""
    out_dir = Path(out_dir)
    collection = load_collection([Path(d) for d in dirs])
    runs = collection.with_results
    if not runs:
        raise FoampileError("no run to report has results: " + "; ".join(f"{r.name}: {r.status}" for r in collection.runs))
    _prepare_output(out_dir)

    figures: list[Figure] = []
    figures.append(Figure(plot_final_profiles(out_dir / "final_profiles.png", collection), "Final deposits",
                          "The deposit thickness h(x) (column integral of the grain fraction) at the end of each run, "
                          "over the initial pile, with the experiment where one is attached to the scene. "
                          "Each tick on the floor is that run's runout (h above the runout threshold)."))
    trend_keys = [k for k in collection.varied if k != "pile.aspect_ratio"
                  and all(isinstance(scene_value(_scene_dict(r), k), (int, float)) for r in runs)]
    aspect_fit = None
    if "pile.aspect_ratio" in collection.varied and len({round(r.scene.pile.aspect_ratio, 9) for r in runs}) >= 2:  # type: ignore[union-attr]
        file, aspect_fit = plot_aspect_ratio(out_dir / "aspect_ratio.png", collection)
        fitted = (f"Fitted to these {aspect_fit.points} runs: (l_inf - L)/L ~ a^{aspect_fit.runout_exponent:.2f}"
                  + (f", H/h_inf ~ a^{aspect_fit.height_exponent:.2f} (a >= 1)." if aspect_fit.height_exponent is not None else "."))
        figures.append(Figure(file, "Runout and height against the aspect ratio",
                              "Log axes. Glass-bead laws (Lajeunesse et al. 2005, Lube et al. 2005) with their +/- 20 % band "
                              "in the range of a where each applies; Balmforth & Kerswell (2005) published only exponents "
                              "(wide channel: 0.9 +/- 0.1 and 0.6; narrow slot: 0.65 +/- 0.05 and 0.5), so their lines "
                              "are drawn with the level fitted to these runs and compare slopes only; shaded: the "
                              f"exponent's stated uncertainty. {fitted}"))
    if len(runs) >= 2 and len(trend_keys) == 1:
        key = trend_keys[0]
        figures.append(Figure(plot_trend(out_dir / "trend.png", collection, key), f"Runout and final height against {key}",
                              "Each point is one run's summary; the dashed lines are the experiment, where given."))
    figures.append(Figure(plot_history(out_dir / "front_and_energy.png", collection), "Front and kinetic energy",
                          "Top: dimensional. Bottom: normalised, x_f/L against t/sqrt(H/g), and the kinetic energy over "
                          "the pile's initial potential energy rho g L H^2 / 2 (per metre of depth). The front is the "
                          "farthest cell in the grains (alpha > 0.5) at every time step, from post/history.csv; it runs "
                          "ahead of the runout, which counts only a deposit thicker than the runout threshold."))
    figures += _study_figures([Path(d) for d in dirs], out_dir)
    for r in runs:
        file, times, threshold = plot_snapshots(out_dir / f"snapshots_{_safe_file_name(r.name)}.png", r, dead_zone_speed)
        figures.append(Figure(file, f"Snapshots: {r.label}",
                              f"Grain fraction (colour), grain velocity (arrows, one scale for the three times) and the "
                              f"dead zone: grains (alpha > 0.5) slower than {threshold:.3g} m/s, outlined in red, at the "
                              f"written times t = {', '.join(f'{t:.3g}' for t in times)} s: early in the collapse, half way "
                              "to rest and the end, as in the paper's Figs. 2 and 4."))
        report(f"report: figures of {r.name}")

    header, rows = results_table(collection)
    write_results_csv(out_dir / RESULTS_CSV, header, rows)
    measurements = _measurements(collection.runs)
    first = runs[0]
    versions = sorted({str(r.summary.get("openfoam_version")) for r in runs})  # type: ignore[union-attr]
    title = title or _default_title(collection)
    html = _template().render(
        title=title, generator=GENERATOR, generated=datetime.datetime.now().strftime("%Y-%m-%d %H:%M"),
        openfoam_versions=", ".join(versions), header=header, rows=rows, figures=figures,
        commands=[_sweep_command(p, str(d)) for p, d in zip(collection.sweeps, [d for d in dirs if (Path(d) / "sweep.json").is_file()])],
        runs=collection.runs, varied=collection.varied, measurements=measurements,
        laws=[(lw, lw.describe()) for lw in LAWS], threshold_note=_threshold_note(first),
        results_csv=RESULTS_CSV,
    )
    index = out_dir / INDEX
    index.write_text(html)
    return index


def _study_figures(dirs: Sequence[Path], out_dir: Path) -> list[Figure]:
    """The speed-against-accuracy chart of each `foampile study` folder among ``dirs``."""
    from .study import STUDY_JSON, STUDY_PNG

    figures = []
    for d in dirs:
        if not (d / STUDY_JSON).is_file():
            continue
        study = json.loads((d / STUDY_JSON).read_text())
        file = f"study_{_safe_file_name(d.name)}.png"
        shutil.copyfile(d / STUDY_PNG, out_dir / file)
        ref, choice = study["reference"], study["cheapest_within_tolerance"]
        named = (f"The cheapest run within {100 * study['tolerance']:g} % of the reference in runout and final height: "
                 f"{1000 * choice['cell_size_m']:g} mm cells, max Courant {choice['max_courant']:g}, "
                 f"{choice['wall_time_s']:.1f} s." if choice else
                 f"No run is within {100 * study['tolerance']:g} % of the reference.")
        figures.append(Figure(file, f"Speed against accuracy: {d.name}",
                              f"Each run's error in runout, final height and profile (L1) against the reference "
                              f"({1000 * ref['cell_size_m']:g} mm, max Courant {ref['max_courant']:g}, "
                              f"{ref['wall_time_s']:.1f} s), against its wall time to rest; the dashed line is the "
                              f"Pareto front. {named}"))
    return figures


def _default_title(collection: Collection) -> str:
    names = sorted({r.scene.name for r in collection.runs if r.scene is not None})
    if collection.varied:
        return f"{', '.join(names)}: sweep of {', '.join(collection.varied)}"
    return f"{', '.join(names)}: {collection.runs[0].name}"


def _threshold_note(run: Run) -> str:
    s = run.summary or {}
    return (f"runout: the farthest x where the deposit is thicker than post.runout_threshold (here "
            f"{1000 * s.get('runout_threshold_m', float('nan')):.3g} mm for {run.name}, 1 % of H by default); "
            f"at rest: the peak grain speed stays below rest.speed ({s.get('rest_speed_m_per_s', float('nan')):.3g} m/s "
            "for that run) for rest.duration; time to rest is when that began (docs/model.md).")

