"""The runout of each run's final deposit at several thresholds, from the run's post/profiles.csv.

Usage: PYTHONPATH=. python docs/studies/peer-courant/thresholds.py SWEEP_DIR [SWEEP_DIR ...]
(each a `foampile sweep ... --vary numerics.max_courant=...` folder, post-processed). It says how
well conditioned the runout is on the peer scene: at 1-2 % of H its contour falls on the front's
thin tongue and snout (docs/model.md, "The time step and the law").
"""

from __future__ import annotations

import csv
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

from foampile.results.deposit import runout

THRESHOLDS = (0.001, 0.002, 0.003, 0.004)  # [m]; the peer scene's H is 0.2 m, its default 1 % of H 2 mm


def final_profile(profiles: Path) -> tuple[np.ndarray, np.ndarray]:
    by_time: dict[float, list[tuple[float, float]]] = defaultdict(list)
    with profiles.open() as f:
        for row in csv.DictReader(f):
            by_time[float(row["time_s"])].append((float(row["x_m"]), float(row["h_m"])))
    points = sorted(by_time[max(by_time)])
    return np.array([x for x, _ in points]), np.array([h for _, h in points])


def main(sweeps: list[str]) -> None:
    print("sweep, case, " + ", ".join(f"runout at {t * 1000:g} mm [cm]" for t in THRESHOLDS) + ", height [cm]")
    for sweep in sweeps:
        for case in sorted(Path(sweep).glob("*=*")):
            profiles = case / "post" / "profiles.csv"
            if profiles.exists():
                x, h = final_profile(profiles)
                runouts = ", ".join(f"{runout(x, h, t) * 100:.2f}" for t in THRESHOLDS)
                print(f"{sweep}, {case.name}, {runouts}, {h.max() * 100:.3f}")


if __name__ == "__main__":
    main(sys.argv[1:])
