"""The figure of docs/fit.md's Case II answer: the three fits (runout, height, both) over one axis.

    python docs/fit/case_ii_figure.py RUNOUT_FIT HEIGHT_FIT JOINT_FIT docs/figures/fit-case-ii/case_ii_fits.png

Top: every run of the three fits (the same scene, so one curve each), the runout's and the final
height's relative error against phi: they cross zero at different angles, which is why no phi
matches both. Bottom: each fit's misfit against phi, with its answer and interval. Every number
is read from the three fits' fit.json.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from foampile.results.figures import pyplot

KEY = "grains.friction_angle"
LABELS = {"runout_m": "runout", "final_height_m": "final height"}


def main() -> None:
    *folders, out = sys.argv[1:]
    records = [json.loads((Path(f) / "fit.json").read_text()) for f in folders]
    plt = pyplot()
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7.5, 7), dpi=120, sharex=True)
    errors: dict[str, dict[float, float]] = {}
    for record in records:
        for e in record["evaluations"]:
            for quantity, error in e["cases"][0]["errors"].items():
                errors.setdefault(quantity, {})[e["values"][KEY]] = 100 * error
    for n, (quantity, points) in enumerate(sorted(errors.items(), reverse=True)):
        phis = sorted(points)
        top.plot(phis, [points[p] for p in phis], marker="os"[n], ms=4, lw=1.2, label=f"{LABELS[quantity]} vs its target")
    top.axhline(0, color="k", lw=0.8)
    top.set_ylabel("model vs target [%]")
    top.legend(fontsize=8)
    top.set_title("Case II at 4 mm cells: targets from the paper's statements (runout of phi = 34, height 6 % above)",
                  fontsize=9)
    for n, (record, name) in enumerate(zip(records, ("runout only", "height only", "runout and height"))):
        evaluations = sorted(record["evaluations"], key=lambda e: e["values"][KEY])
        color = f"C{n + 2}"
        bottom.plot([e["values"][KEY] for e in evaluations], [100 * e["misfit"] for e in evaluations], marker="o",
                    ms=3.5, lw=1.2, color=color, label=f"{name}: phi = {record['best'][KEY]:g} deg ({record['runs']} runs)")
        low, high = record["interval"][KEY]
        bottom.axvspan(low, high, color=color, alpha=0.15)
        bottom.axvline(record["best"][KEY], color=color, ls=":", lw=1)
    bottom.set_xlabel("grains.friction_angle [deg]")
    bottom.set_ylabel("misfit [%]")
    bottom.set_ylim(bottom=0)
    bottom.legend(fontsize=8)
    fig.tight_layout()
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out)
    print(out)


if __name__ == "__main__":
    main()
