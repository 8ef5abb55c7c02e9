"""Results of a run: free-surface profiles, runout, final height, grain volume, the rest record.

The phase field is read at every written time (fluidfoam reads serial and decomposed cases alike)
and integrated over each column of the blockMesh box: h(x) = sum_j alpha(x, y_j) dy_j. The
runout is the farthest x where h exceeds a threshold (``post.runout_threshold``, by default 1 % of
the pile height): a continuum model grows a thin film of grains that creeps ahead of the real
front (in it there is no pressure, hence no yield stress), and that film must not count.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from .atomic import write_atomically, write_json
from .case import ALPHA_FIELD, read_case_scene
from .case import written_times as case_written_times
from .config import Scene, scene_to_dict
from .domain import Mesh, mesh_for, resolve
from .errors import FoampileError
from .openfoam import openfoam_version
from .runner import read_run_record

POST_DIR = "post"
HISTORY_FILE = Path("postProcessing") / "grainsAtRest" / "0" / "grainsAtRest.dat"


@dataclass(frozen=True)
class Profiles:
    """h(x) at each written time: ``heights[k, i]`` at ``times[k]`` and column centre ``x[i]``."""

    times: np.ndarray
    x: np.ndarray
    heights: np.ndarray
    grain_volumes: np.ndarray  # [m^2] per metre of depth, at each time


def written_times(case_dir: Path) -> list[str]:
    """The written times that hold the phase field (of processor0 for a decomposed case), in order."""
    return case_written_times(case_dir, ALPHA_FIELD)


def _read_alpha(case_dir: Path, time_name: str) -> np.ndarray:
    from fluidfoam import readscalar  # imported here: it prints on import and is slow to load

    return np.asarray(readscalar(str(case_dir), time_name, ALPHA_FIELD, verbose=False), dtype=float)


def column_heights(alpha: np.ndarray, mesh: Mesh) -> np.ndarray:
    """h(x_i) = sum_j alpha_ij dy for a blockMesh box (cells numbered x fastest)."""
    if alpha.size != mesh.cells:
        raise FoampileError(
            f"the phase field has {alpha.size} values but the scene's mesh has {mesh.cells} cells:"
            " the case was changed after setup"
        )
    return alpha.reshape(mesh.ny, mesh.nx).sum(axis=0) * mesh.dy


def read_profiles(case_dir: Path, scene: Scene) -> Profiles:
    mesh = mesh_for(scene)
    names = written_times(case_dir)
    if not names:
        raise FoampileError(f"{case_dir} has no written phase field: run `foampile run {case_dir}` first")
    heights = np.array([column_heights(_read_alpha(case_dir, t), mesh) for t in names])
    x = (np.arange(mesh.nx) + 0.5) * mesh.dx
    return Profiles(
        times=np.array([float(t) for t in names]),
        x=x,
        heights=heights,
        grain_volumes=heights.sum(axis=1) * mesh.dx,
    )


def runout(x: np.ndarray, h: np.ndarray, threshold: float) -> float:
    """The farthest x where h(x) >= threshold, interpolated linearly between column centres.

    Measured from the back wall (x = 0). Columns beyond the first gap below the threshold are
    ignored, so that detached film or spray ahead of the deposit does not count.
    """
    above = h >= threshold
    if not above.any():
        return 0.0
    first_gap = np.flatnonzero(~above[np.argmax(above):])
    last = (np.argmax(above) + first_gap[0] - 1) if first_gap.size else len(h) - 1
    if last + 1 >= len(h):
        return float(x[last])
    h0, h1 = h[last], h[last + 1]
    return float(x[last] + (x[last + 1] - x[last]) * (h0 - threshold) / (h0 - h1))


def read_history(case_dir: Path) -> dict[str, np.ndarray]:
    """The grainsAtRest record of every time step: time, kinetic energy, volume, peak speed, front."""
    path = case_dir / HISTORY_FILE
    if not path.is_file():
        return {}
    data = np.loadtxt(path, comments="#", ndmin=2)
    names = ["time_s", "kinetic_energy_J_per_m", "grain_volume_m2", "peak_speed_m_per_s", "front_m", "at_rest"]
    # A run continued from a later time appends to a new file; keep the latest record per time.
    _, keep = np.unique(data[:, 0], return_index=True)
    data = data[keep]
    return {name: data[:, i] for i, name in enumerate(names)}


def summarise(case_dir: Path, scene: Scene, profiles: Profiles, history: dict[str, np.ndarray]) -> dict[str, Any]:
    resolved = resolve(scene)
    mesh = mesh_for(scene)
    final = profiles.heights[-1]
    initial_volume = scene.pile.length * scene.pile.height
    record = read_run_record(case_dir)
    at_rest = bool(history and history["at_rest"][-1] > 0)
    back_wall = profiles.heights[:, 0]
    summary: dict[str, Any] = {
        "runout_m": runout(profiles.x, final, resolved.runout_threshold),
        "final_height_m": float(final.max()),
        "back_wall_height_m": float(back_wall[-1]),
        "t_final_s": float(profiles.times[-1]),
        "at_rest": at_rest,
        "rest_since_s": record.rest_since_s if record else None,
        "grain_volume_error": float(profiles.grain_volumes[-1] / initial_volume - 1.0),
        "runout_threshold_m": resolved.runout_threshold,
        "rest_speed_m_per_s": resolved.rest_speed,
        "final_peak_speed_m_per_s": float(history["peak_speed_m_per_s"][-1]) if history else None,
        "far_wall_reached": bool(final[-1] >= resolved.runout_threshold),
        "cells": mesh.cells,
        "cell_size_m": [mesh.dx, mesh.dy],
        "domain_m": [mesh.length, mesh.height],
        "wall_time_s": record.wall_time_s if record else None,
        "time_steps": record.steps if record else None,
        "openfoam_version": openfoam_version(),
        "scene": scene_to_dict(scene),
    }
    return summary


def _write_profiles_csv(path: Path, profiles: Profiles) -> None:
    with open(path, "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(["time_s", "x_m", "h_m"])
        for t, h in zip(profiles.times, profiles.heights):
            writer.writerows((f"{t:.6g}", f"{x:.6g}", f"{v:.6g}") for x, v in zip(profiles.x, h))


def _write_history_csv(path: Path, history: dict[str, np.ndarray]) -> None:
    with open(path, "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(list(history))
        writer.writerows(zip(*(np.char.mod("%.6g", v) for v in history.values())))


def plot_final_profile(path: Path, scene: Scene, profiles: Profiles, summary: dict[str, Any]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cm = 100.0
    L, H = scene.pile.length, scene.pile.height
    fig, ax = plt.subplots(figsize=(8, 3.6), dpi=120)
    ax.fill([0, L * cm, L * cm, 0], [0, 0, H * cm, H * cm], color="0.85", label="initial pile")
    ax.plot(profiles.x * cm, profiles.heights[-1] * cm, color="C0", lw=2,
            label=f"deposit, t = {summary['t_final_s']:.3g} s" + ("" if summary["at_rest"] else " (not at rest)"))
    ax.axvline(summary["runout_m"] * cm, color="C3", ls="--", lw=1,
               label=f"runout {summary['runout_m'] * cm:.1f} cm (h > {summary['runout_threshold_m'] * 1000:.2g} mm)")
    ax.set_xlabel("x [cm]")
    ax.set_ylabel("h [cm]")
    ax.set_xlim(0, profiles.x[-1] * cm + 0.5 * (profiles.x[1] - profiles.x[0]) * cm)
    ax.set_ylim(0, H * cm * 1.1)
    ax.set_aspect("equal")
    ax.set_title(f"{scene.name}: final height {summary['final_height_m'] * cm:.1f} cm,"
                 f" runout {summary['runout_m'] * cm:.1f} cm, phi = {scene.grains.friction_angle:g} deg")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, format="png")
    plt.close(fig)


def post_process(case_dir: Path, report: Callable[[str], None] = print) -> dict[str, Any]:
    """Write ``post/profiles.csv``, ``history.csv``, ``summary.json``, ``final_profile.png`` and ``vtk/``."""
    case_dir = Path(case_dir)
    scene = read_case_scene(case_dir)
    profiles = read_profiles(case_dir, scene)
    history = read_history(case_dir)
    summary = summarise(case_dir, scene, profiles, history)
    out = case_dir / POST_DIR
    out.mkdir(exist_ok=True)
    write_atomically(out / "profiles.csv", lambda p: _write_profiles_csv(p, profiles))
    if history:
        write_atomically(out / "history.csv", lambda p: _write_history_csv(p, history))
    write_atomically(out / "final_profile.png", lambda p: plot_final_profile(p, scene, profiles, summary))
    from .export import VTK_DIR, export_vtk  # fields and free surface for ParaView (meshio)

    export_vtk(case_dir, scene, written_times(case_dir), out / VTK_DIR)
    write_json(out / "summary.json", summary)
    report(
        f"post: runout {summary['runout_m'] * 100:.1f} cm, final height {summary['final_height_m'] * 100:.1f} cm,"
        f" t = {summary['t_final_s']:g} s, {'at rest' if summary['at_rest'] else 'NOT at rest'},"
        f" grain volume error {summary['grain_volume_error']:+.2e} -> {out}"
    )
    return summary
