"""The stability map of the axisymmetric cones (issue 23): the two cones of
tests/results/test_axisymmetric.py, 5 cm high, their slope at 20 deg (below the friction angle: it
must hold) and 50 deg (above: it must fail), run to rest by the runner over the viscosity cap, the
maximum Courant number and the cell size, with the shipped law (bi_viscous) and with mu(I) under the
cap regularisation; each run classified by the runner, and each judged by the test's criteria.

    PYTHONPATH=. .venv/bin/python docs/studies/cones.py [--jobs 2] [--quick] [--former]

Writes docs/studies/stability/cones-<law>.csv and .png (--former: cones-former.csv, issue 17's
failing settings); cases in
${STUDY_WORK:-/tmp/foampile-studies}/stability/cones.

A run already in the work folder (its run.json) is read again, not re-run: remove the folder to
re-make the map with other code. The 20 deg cone's "holds" is judged from 2 sqrt(H/g) to where the
runner stopped it at rest (the test watches to t = 0.5 s), its grain volume error against its first
written volume.

A cone is no rectangle, so the runner is told what it starts from: setFields is given nothing to
fill (the cone is already in 0/alpha.grains), and the recorded grain volume, against which the runner
watches for drift, is the cone's as its cells sample it (per whole revolution, as the record is).
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import itertools
import json
import os
import shutil
import subprocess
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1] / "tests"))

from support.verification import Heap, heap_alpha, heap_motion, write_heap  # noqa: E402

from foampile import RunFailed, library_path, load_scene, post_process, read_case, read_history, run_case  # noqa: E402
from foampile.atomic import write_json  # noqa: E402
from foampile.case import CASE_FILE  # noqa: E402
from foampile.openfoam import files  # noqa: E402
from foampile.results import read_profiles  # noqa: E402
from foampile.results.deposit import column_centres, deposit_volume  # noqa: E402

CONE = 0.05  # [m] the cones' height, as the test's
# The test's scene without its short end time: here each run goes to rest (or to 2 s).
SCENE = [
    "geometry.kind=axisymmetric",
    f"pile.height={CONE}",
    "pile.length=0.05",
    "domain.length=0.2",
    "domain.height=0.065",
    "numerics.end_time=2",
]
LAWS = {"bi_viscous": [], "muI-cap": ["rheology.model=muI", "rheology.regularisation=cap"]}
# --former: where issue 17's work crashed or moved on these cones (the bulk interface under the
# shipped law, and the paper's law), at the caps and meshes it did.
FORMER = {
    "bi_viscous-bulk": ["rheology.interface_stress=bulk"],
    "bi_viscous-bulk-0.1": ["rheology.interface_stress=bulk", "rheology.interface_alpha_min=0.1"],
    "paper": ["rheology.regularisation=paper"],
}
LAWS.update(FORMER)
SLOPES = (20.0, 50.0)
CAPS = (2, 10, 100, 1000, 10000)
COURANTS = (0.25, 0.5, 1.0)  # granularInterFoam accepts at most 1
CELLS = (0.005, 0.004, 0.0025)  # 4 mm: the test's (the preset's)
COLUMNS = [
    "case",
    "law",
    "cone",
    "slope_deg",
    "rheology.viscosity_cap",
    "numerics.max_courant",
    "numerics.cell_size",
    "status",
    "verdict",
    "peak_speed_after_m_per_s",
    "drop_m",
    "runout_m",
    "final_height_m",
    "time_to_rest_s",
    "t_final_s",
    "time_steps",
    "cpu_time_s",
    "grain_volume_error",
    "reason",
]


def cone_volume(case: Path, heap: Heap) -> float:
    """The cone as the cells sample it, per whole revolution (a wedge cell's volume is its angle
    times r dr dy: 2 pi r dx dy per revolution)."""
    mesh = read_case(case).mesh
    columns = heap_alpha(heap, mesh).reshape(mesh.ny, mesh.nx).sum(axis=0) * mesh.dy
    return deposit_volume(column_centres(mesh), columns, mesh)


def run_cone(work: Path, law: str, slope: float, cap: float, courant: float, cell: float) -> dict[str, object]:
    name = f"{law}-slope{slope:g}-cap{cap:g}-co{courant:g}-dx{1000 * cell:g}mm"
    case = work / name
    overrides = [
        *SCENE,
        *LAWS[law],
        f"rheology.viscosity_cap={cap:g}",
        f"numerics.max_courant={courant:g}",
        f"numerics.cell_size={cell:g}",
    ]
    heap = Heap(height=CONE, slope=slope)
    row: dict[str, object] = {
        "case": name,
        "law": law,
        "cone": f"{slope:g} deg, {1000 * cell:g} mm",
        "slope_deg": slope,
        "rheology.viscosity_cap": cap,
        "numerics.max_courant": courant,
        "numerics.cell_size": cell,
    }
    if (case / "run.json").is_file():
        status = json.loads((case / "run.json").read_text())
    else:
        if case.exists():
            shutil.rmtree(case)
        write_heap(case, load_scene(preset="case-i", overrides=overrides), library_path(), heap)
        files.set_entries(case / "system" / "setFieldsDict", {"defaultFieldValues": [], "regions": []})
        resolved = dataclasses.replace(read_case(case), grain_volume=cone_volume(case, heap))
        write_json(case / CASE_FILE, resolved.to_json())
        try:
            run_case(case, report=lambda message: None, progress_stream=open(os.devnull, "w"))
        except RunFailed:
            pass
        status = json.loads((case / "run.json").read_text())
    row.update(
        status=status["status"],
        reason=status.get("reason") or "",
        t_final_s=status.get("simulated_time_s"),
        time_to_rest_s=status.get("time_to_rest_s"),
        time_steps=status.get("steps"),
        cpu_time_s=status.get("cpu_time_s"),
    )
    try:
        history = read_history(case)
        resolved = read_case(case)
        heights = read_profiles(case, resolved).heights
    except Exception as error:  # a crash before the first write leaves nothing to read
        row["verdict"] = f"unread ({type(error).__name__})"
        return row
    if not history or status["status"] != "at_rest":
        # The test's criteria are about a run that ended; a failed one is judged by its status alone.
        return row
    motion = heap_motion(history, heights, CONE)
    volume = history["grain_volume_m2"]
    if slope < resolved.scene.grains.friction_angle:
        verdict = "holds" if motion.holds else "moves"
    else:
        verdict = "fails" if motion.fails else "stands"
    row.update(
        verdict=verdict,
        peak_speed_after_m_per_s=motion.peak_after,
        drop_m=motion.drop,
        grain_volume_error=float(volume[-1] / volume[0] - 1),
    )
    if status["status"] == "at_rest":
        try:
            summary = post_process(case, report=lambda message: None)
            row.update(runout_m=summary.runout_m, final_height_m=summary.final_height_m)
        except Exception as error:
            row["reason"] = f"post: {str(error).splitlines()[0]}"
    return row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--quick", action="store_true", help="only Courant 0.5 and 5 mm cells")
    parser.add_argument(
        "--former",
        action="store_true",
        help="issue 17's failing settings instead (caps 10 and 100, Courant 0.5, 5 and 4 mm)",
    )
    args = parser.parse_args()
    work = Path(os.environ.get("STUDY_WORK", "/tmp/foampile-studies")) / "stability" / "cones"
    work.mkdir(parents=True, exist_ok=True)
    library_path(build=True)
    laws = list(FORMER) if args.former else [law for law in LAWS if law not in FORMER]
    caps, courants, cells = ((10, 100), (0.5,), (0.005, 0.004)) if args.former else (CAPS, COURANTS, CELLS)
    if args.quick:
        courants, cells = (0.5,), (0.005,)
    points = list(itertools.product(laws, SLOPES, caps, courants, cells))
    rows = []
    with ProcessPoolExecutor(args.jobs) as pool:
        futures = [pool.submit(run_cone, work, *point) for point in points]
        for point, future in zip(points, futures):
            try:
                row = future.result()
            except Exception as error:  # a case that could not be set up or meshed is a row too
                law, slope, cap, courant, cell = point
                row = {
                    "case": f"{law}-slope{slope:g}-cap{cap:g}-co{courant:g}-dx{1000 * cell:g}mm",
                    "law": law,
                    "status": "error",
                    "reason": str(error).splitlines()[0] if str(error) else type(error).__name__,
                }
            rows.append(row)
            print(
                ", ".join(
                    f"{k}={row.get(k)}"
                    for k in ("case", "status", "verdict", "peak_speed_after_m_per_s", "drop_m", "cpu_time_s")
                ),
                flush=True,
            )
    tables = {"former": laws} if args.former else {law: [law] for law in laws}
    suffix = "-quick" if args.quick else ""  # a quick pass never replaces the map
    for name, members in tables.items():
        out = HERE / "stability" / f"cones-{name}{suffix}.csv"
        with open(out, "w", newline="") as stream:
            writer = csv.DictWriter(stream, COLUMNS)
            writer.writeheader()
            writer.writerows(row for row in rows if row["law"] in members)
        print("wrote", out)
        if args.former:
            continue
        subprocess.run(
            [
                sys.executable,
                str(HERE / "stability_map.py"),
                str(out),
                "numerics.max_courant",
                "rheology.viscosity_cap",
                "--facet",
                "cone",
                "--title",
                f"the cones, {name}: cap x max Courant",
                "-o",
                str(out.with_suffix(".png")),
            ],
            check=True,
        )


if __name__ == "__main__":
    main()
