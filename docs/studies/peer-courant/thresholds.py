"""The runout of each run's final deposit at several thresholds, read from the run's post/profiles.csv.

Usage: PYTHONPATH=. python docs/studies/peer-courant/thresholds.py OUT.csv LABEL=SWEEP_DIR [...]
(each SWEEP_DIR a post-processed `foampile sweep ... --vary numerics.max_courant=...` folder, LABEL
what the table calls it). It says how well conditioned the runout is on the peer scene: at 1-2 % of
H its contour falls on the front's thin tongue and snout (docs/model.md, "The time step and the
law"). Written: docs/studies/peer-courant/thresholds.csv.
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

from foampile.results import read_final_profile
from foampile.results.deposit import runout

THRESHOLDS = (0.001, 0.002, 0.003, 0.004)  # [m]; the peer scene's H is 0.2 m, its default 1 % of H 2 mm


def main(out: Path, labelled_sweeps: list[str]) -> None:
    header = ["sweep", "case", *(f"runout_at_{t * 1000:g}mm_cm" for t in THRESHOLDS), "height_cm"]
    rows = []
    for labelled in labelled_sweeps:
        label, sweep = labelled.split("=", 1)
        for case in sorted(Path(sweep).glob("*=*")):
            if (case / "post" / "profiles.csv").exists():
                x, h = read_final_profile(case)
                rows.append([label, case.name, *(f"{runout(x, h, t) * 100:.2f}" for t in THRESHOLDS),
                             f"{h.max() * 100:.3f}"])
    with out.open("w", newline="") as f:
        csv.writer(f).writerows([header, *rows])
    for row in [header, *rows]:
        print(", ".join(row))


if __name__ == "__main__":
    main(Path(sys.argv[1]), sys.argv[2:])
