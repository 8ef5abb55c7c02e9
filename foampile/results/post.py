"""``foampile post``: a run's fields -> profiles, history, summary, the deposit's figure and VTK files.

Every written time is read once (fluidfoam reads serial and decomposed cases alike): its phase
field gives h(x) = sum_j alpha(x, y_j) dy_j, and all its fields go to the VTK export.
"""

from __future__ import annotations

import csv
import warnings
from pathlib import Path
from typing import Callable

import numpy as np

from ..atomic import write_atomically
from ..case import ALPHA_FIELD, attach, case_lock, read_case
from ..case.experiment import PROFILE_COPY
from ..errors import FoampileError, FoampileWarning, RunError
from ..openfoam import files
from ..run import RunRecord, Status, read_run_record
from ..scene import ALPHA_TOLERANCE, ResolvedScene
from .bed import moving_depth
from .deposit import plane_average
from .figures import plot_final_profile
from .profiles import Profiles, read_history, require_written_times
from .steady_layer import VELOCITY_PROFILE_CSV, layer_profile, write_velocity_profile
from .summary import POST_DIR, Summary, summarise, write_summary
from .vtk import VTK_DIR, VtkExport

ACROSS_CSV = "profiles_across.csv"
# post's line names the film beyond the runout from this share of the grains on (all of it beyond
# the runout: mu(I)'s mixture left 1.6 % on OpenFOAM-muI's scene and 1.2 % in its slot; its bulk
# 0.3-0.6 %, the shipped law's presets 0.01-0.25 %; measured 2026-12-24).
TAIL_SAID = 0.01


def _write_profiles_csv(path: Path, profiles: Profiles) -> None:
    with open(path, "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(["time_s", "x_m", "h_m"])
        for t, h in zip(profiles.times, profiles.heights):
            writer.writerows((f"{t:.6g}", f"{x:.6g}", f"{v:.6g}") for x, v in zip(profiles.x, h))


def _write_across_csv(path: Path, profiles: Profiles) -> None:
    """A resolved slot's h(x) of each layer of cells across its width, z from the side wall."""
    with open(path, "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(["time_s", "z_m", "x_m", "h_m"])
        for t, layers in zip(profiles.times, profiles.across):
            for z, h in zip(profiles.z, layers):
                writer.writerows((f"{t:.6g}", f"{z:.6g}", f"{x:.6g}", f"{v:.6g}") for x, v in zip(profiles.x, h))


def _write_history_csv(path: Path, history: dict[str, np.ndarray]) -> None:
    with open(path, "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(list(history))
        writer.writerows(zip(*(np.char.mod("%.6g", v) for v in history.values())))


def post_process(
    case_dir: Path, report: Callable[[str], None] = print, *, experiment: Path | None = None, citation: str = ""
) -> Summary:
    """Write ``post/profiles.csv``, ``history.csv``, ``summary.json``, ``final_profile.png`` and ``vtk/``.

    ``experiment`` (a CSV of a measured deposit) is attached to the case first, replacing any
    earlier measurement: reports of the case compare with it from then on.
    """
    case_dir = Path(case_dir)
    resolved = read_case(case_dir)
    with case_lock(case_dir, "post"):
        if experiment is not None:
            attach(case_dir, experiment, citation, pile=resolved.scene.pile)
            report(f"post: attached {experiment} to {case_dir} (a copy is kept as {PROFILE_COPY})")
        return _post(case_dir, resolved, report)


def check_fields(case_dir: Path, time_name: str, fields: dict[str, np.ndarray]) -> None:
    """Refuse fields that no sound run writes, naming the time and the file: a missing phase field
    or velocity, a NaN or infinity, a grain fraction outside [0, 1] by more than ALPHA_TOLERANCE."""
    where = files.data_root(case_dir) / time_name
    for name in (ALPHA_FIELD, "U"):
        if name not in fields:
            raise FoampileError(f"{where} has no {name}: the run wrote it in part; run it again from the time before")
    for name, values in fields.items():
        if not np.isfinite(values).all():
            raise FoampileError(f"{where / name} holds a NaN or an infinity")
    alpha = fields[ALPHA_FIELD]
    if alpha.min() < -ALPHA_TOLERANCE or alpha.max() > 1 + ALPHA_TOLERANCE:
        raise FoampileError(
            f"{where / ALPHA_FIELD}: the grain fraction spans {alpha.min():.4g} to {alpha.max():.4g},"
            f" outside [0, 1] by more than {ALPHA_TOLERANCE:g}: the file was altered, or the run lost"
            ' boundedness (docs/model.md, "The grain fraction\'s bound")'
        )


def _check_against_record(
    case_dir: Path, record: RunRecord | None, names: list[str], history: dict[str, np.ndarray]
) -> None:
    """Refuse what run.json contradicts: a run it records whose step-by-step record is gone; warn of
    a last written time earlier than the one the run ended at (a time folder removed since)."""
    if record is None:
        return
    if not history and record.steps > 0:
        raise FoampileError(
            f"{case_dir / 'postProcessing' / files.GRAINS_AT_REST} is missing, but run.json records a run of"
            f" {record.steps} steps ({record.status}): without the step-by-step record there is no history nor"
            " time to rest; restore it, or set the case up again and rerun it"
        )
    last = float(names[-1])
    if record.status.has_deposit and last < record.simulated_time_s * (1 - 1e-6):
        warnings.warn(
            f"{case_dir}: run.json says the run ended at t = {record.simulated_time_s:g} s, but the last written time"
            f" is t = {names[-1]} s (a time folder was removed?): the deposit reported is the one at t = {names[-1]} s",
            FoampileWarning,
            stacklevel=3,
        )


# What a failed run did, as post's line says it.
_FAILED_WORDS = {
    Status.DIVERGED: "diverged",
    Status.VOLUME_DRIFT: "lost its grain volume (volume_drift)",
    Status.FAR_WALL: "reached the far wall (far_wall)",
    Status.CRASHED: "crashed",
}


def failed_run(case_dir: Path, record: RunRecord, state: str, summary: Summary | None = None) -> RunError:
    """The one line post says of a run that failed: when and how, and what its numbers are (those of
    its last written state, ``state``: the initial pile, or a state before the failure; no deposit)."""
    what = _FAILED_WORDS.get(record.status, f"failed ({record.status})")
    pile = float(state) == 0.0
    numbers = (
        ""
        if summary is None
        else (
            f": runout {summary.runout_m * 100:.1f} cm, final height {summary.final_height_m * 100:.1f} cm are"
            f" {'the pile as set up' if pile else 'of that state'}"
        )
    )
    return RunError(
        f"{case_dir}: the run {what} at t = {record.simulated_time_s:g} s ({record.reason}); post/ holds its last"
        f" written state, t = {state} s{' (the initial pile)' if pile else ''}, not a deposit{numbers}"
    )


def _post(case_dir: Path, resolved: ResolvedScene, report: Callable[[str], None]) -> Summary:
    names = require_written_times(case_dir)
    record = read_run_record(case_dir)
    if record is None or record.status.has_deposit:
        return _measure(case_dir, resolved, names, record, report)
    # A failed run: its last written state is written out for inspection (ParaView, the figure), and
    # said for what it is; the command exits as a failed run does.
    try:
        summary = _measure(case_dir, resolved, names, record, lambda message: None)
    except FoampileError as error:  # its written state may be the failure's own (a NaN)
        raise RunError(
            f"{failed_run(case_dir, record, names[-1])}; and that state is unreadable: {str(error).splitlines()[0]}"
        ) from None
    raise failed_run(case_dir, record, names[-1], summary)


def _measure(
    case_dir: Path, resolved: ResolvedScene, names: list[str], record: RunRecord | None, report: Callable[[str], None]
) -> Summary:
    mesh = resolved.mesh
    history = read_history(case_dir)
    if record is None or record.status.has_deposit:
        _check_against_record(case_dir, record, names, history)
    out = case_dir / POST_DIR
    out.mkdir(exist_ok=True)
    alphas = []
    scene = resolved.scene
    eroded = 0.0
    with VtkExport(out / VTK_DIR, mesh, resolved.bulk_alpha) as export:
        for name in names:
            fields = files.read_cell_fields(case_dir, name, mesh.cells)
            check_fields(case_dir, name, fields)
            alphas.append(fields[ALPHA_FIELD])
            if scene.bed.thickness > 0:
                eroded = max(
                    eroded,
                    moving_depth(
                        fields[ALPHA_FIELD],
                        fields["U"],
                        mesh,
                        scene.pile.length,
                        scene.bed.thickness,
                        resolved.rest_speed,
                        resolved.bulk_alpha,
                    ),
                )
            # A resolved slot is exported as its (x, y) plane, averaged across the width.
            export.add(name, {key: plane_average(values, mesh) for key, values in fields.items()})
    profiles = Profiles.from_alpha(names, alphas, mesh)
    layer = layer_profile(resolved, fields["U"]) if scene.geometry.periodic else None
    summary = summarise(resolved, profiles, history, record, eroded_depth=eroded, layer=layer)
    if layer is not None:
        write_atomically(out / VELOCITY_PROFILE_CSV, lambda p: write_velocity_profile(p, layer))
    write_atomically(out / "profiles.csv", lambda p: _write_profiles_csv(p, profiles))
    if profiles.z.size:
        write_atomically(out / ACROSS_CSV, lambda p: _write_across_csv(p, profiles))
    if history:
        write_atomically(out / "history.csv", lambda p: _write_history_csv(p, history))
    write_atomically(out / "final_profile.png", lambda p: plot_final_profile(p, resolved.scene, profiles, summary))
    write_summary(case_dir, summary)
    spread = (
        ""
        if summary.width_spread_m is None or summary.runout_spread_m is None
        else f" (across the width: h within {summary.width_spread_m * 100:.2g} cm, runout within"
        f" {summary.runout_spread_m * 100:.2g} cm)"
    )
    if summary.layer_said is not None:
        report(f"post: {summary.layer_said} -> {out}")
        return summary
    bed = (
        ""
        if summary.eroded_depth_m is None
        else f" above the bed (eroded depth {summary.eroded_depth_m * 1000:.2g} mm)"
    )
    # A film ahead of the deposit, below the runout's threshold, is said where it holds a share worth a look.
    tail = summary.tail_fraction or 0.0
    film = f" ({100 * tail:.1f} % of the grains beyond it, in a film below the threshold)" if tail >= TAIL_SAID else ""
    report(
        f"post: {'runout radius' if summary.kind == 'axisymmetric' else 'runout'} {summary.runout_m * 100:.1f} cm{bed}"
        f"{film}{summary.far_wall_note}{spread},"
        f" final height {summary.final_height_m * 100:.1f} cm,"
        f" t = {summary.t_final_s:g} s, {summary.ending},"
        f" grain volume error {summary.grain_volume_error:+.2e} -> {out}"
    )
    return summary
