"""The bagnold preset at 10, 20, 40 and 80 cells across the layer: bagnold_error and its observed order.

Run from the repository root (it writes runs under OUT, default /tmp/bagnold-convergence, and prints
the Markdown table that docs/kinds.md quotes, and appends it to docs/studies/bagnold_convergence.csv):

    PYTHONPATH=. .venv/bin/python docs/studies/bagnold_convergence.py [OUT [COURANT]]

Each run is the preset as shipped but for numerics.cell_size = h / cells (and its period along the
slope, pile.length, 4 cells) and, if given, numerics.max_courant = COURANT; one run at a time. Each
row of the CSV says the date, the Courant number and the interface stress it ran with.
"""

from __future__ import annotations

import csv
import datetime
import math
import sys
from pathlib import Path

from foampile.case import read_case, write_case
from foampile.openfoam.build import library_path
from foampile.results import post_process
from foampile.run import run_case
from foampile.scene import load_scene

DEPTH = 0.005
CELLS = (10, 20, 40, 80)
CSV = Path(__file__).with_suffix(".csv")


def main(out: Path, courant: str = "auto") -> None:
    library = library_path(build=True, report=lambda m: None)
    rows = []
    for cells in CELLS:
        case = out / f"cells={cells}"
        if not (case / "post" / "summary.json").exists():
            cell = DEPTH / cells
            # The period along the slope stays 4 columns of cells (the flow is uniform along it).
            overrides = [f"numerics.cell_size={cell!r}", f"pile.length={4 * cell!r}"]
            if courant != "auto":
                overrides.append(f"numerics.max_courant={courant}")
            scene = load_scene(preset="bagnold", overrides=overrides)
            write_case(scene, case, library, force=True)
            run_case(case, report=lambda m: None, progress_stream=open("/dev/null", "w"))
        summary = post_process(case, report=lambda m: None)
        resolved = read_case(case)
        rows.append((cells, summary.bagnold_error, summary.surface_speed_m_per_s, summary.t_final_s,
                     summary.time_steps, summary.wall_time_s, resolved.max_courant, resolved.interface_stress))
    print("| cells across h | bagnold_error | observed order | surface speed [m/s] | steady at t [s] | steps | wall [s] |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    previous = None
    new = not CSV.exists()
    with open(CSV, "a", newline="") as stream:
        writer = csv.writer(stream)
        if new:
            writer.writerow(["cells", "bagnold_error", "observed_order", "surface_speed_m_per_s", "steady_at_s",
                             "steps", "wall_s", "date", "max_courant", "interface_stress"])
        today = datetime.date.today().isoformat()
        for cells, error, surface, t, steps, wall, max_courant, interface in rows:
            order = "" if previous is None else f"{math.log(previous / error) / math.log(2):.2f}"
            previous = error
            print(f"| {cells} | {100 * error:.3f} % | {order} | {surface:.5f} | {t:.3f} | {steps} | {wall:.1f} |")
            writer.writerow([cells, f"{error:.6g}", order, f"{surface:.6g}", f"{t:.6g}", steps, f"{wall:.3g}", today,
                             f"{max_courant:g}", interface])


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("/tmp/bagnold-convergence"),
         sys.argv[2] if len(sys.argv) > 2 else "auto")
