"""A "measured" deposit made by foampile: a run's final h(x) with relative normal noise, as a profile CSV.

    python docs/fit/noisy_deposit.py CASE OUT.csv [--noise 0.02] [--seed 18]

Each h is multiplied by 1 + noise N(0, 1) (a fixed seed, so the file is made again to the digit);
the CSV says where it came from, and the kind of scene, as docs/reports.md describes.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from foampile.case import read_case
from foampile.results import read_final_profile


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("case", type=Path)
    parser.add_argument("out", type=Path)
    parser.add_argument("--noise", type=float, default=0.02)
    parser.add_argument("--seed", type=int, default=18)
    args = parser.parse_args()
    scene = read_case(args.case).scene
    x, h = read_final_profile(args.case)
    noisy = np.maximum(h * (1 + args.noise * np.random.default_rng(args.seed).standard_normal(h.size)), 0.0)
    args.out.write_text(
        f"# citation: foampile, {scene.name} at {1000 * scene.numerics.cell_size:g} mm cells, phi ="
        f" {scene.grains.friction_angle:g} deg, {100 * args.noise:g} % noise (seed {args.seed})\n"
        f"# kind: {scene.geometry.kind}\nx_m,h_m\n" + "".join(f"{a:.6g},{b:.6g}\n" for a, b in zip(x, noisy)))
    print(f"{args.out}: {len(x)} points")


if __name__ == "__main__":
    main()
