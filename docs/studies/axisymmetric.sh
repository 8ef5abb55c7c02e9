#!/usr/bin/env bash
# Axisymmetric columns (docs/model.md, "Three kinds of scene"; docs/figures/axisymmetric-aspect-ratio/):
#   cells    the preset lube2004-sand (a = 1, r_0 = 9.7 cm) at 9.7, 7, 5 and 2.5 mm cells: how the
#            runout radius and the final height converge (the band of tests/results/test_axisymmetric.py);
#   aspect   columns of radius r_0 = 4 cm (8 cells of 5 mm across it: coarse, to keep the sweep cheap)
#            at a = 0.5 to 20, the cylinder's radius kept (--keep length, as the experiments fill one
#            cylinder to several heights), against Lube et al. 2004 and Lajeunesse et al. 2004;
#            its report goes to docs/figures/axisymmetric-aspect-ratio/.
# Serial, one case at a time, with the default Courant-limited steps (max_courant 0.25); the tables
# get each case's time steps and interFoam's CPU time as columns; cases in ${STUDY_WORK:-/tmp/foampile-studies}/axisymmetric.
#   docs/studies/axisymmetric.sh [PHASE ...]
set -euo pipefail
studies="$(cd "$(dirname "$0")" && pwd)"
here="$studies/axisymmetric"
figures="$studies/../figures/axisymmetric-aspect-ratio"
work="${STUDY_WORK:-/tmp/foampile-studies}/axisymmetric"
mkdir -p "$here" "$work"
# A sweep's sweep.csv, plus the steps each case took (its post/summary.json) and interFoam's CPU time.
table() {
    python3 - "$1" "$2" <<'PY'
import csv, json, sys
from pathlib import Path
sweep, out = Path(sys.argv[1]), Path(sys.argv[2])
with open(sweep / "sweep.csv", newline="") as stream:
    rows = list(csv.DictReader(stream))
for row in rows:
    summary = sweep / row["case"] / "post" / "summary.json"
    row["steps"] = json.loads(summary.read_text()).get("time_steps") if summary.is_file() else ""
    log = sweep / row["case"] / "log.interFoam"
    times = [line.split()[2] for line in log.read_text().splitlines() if line.startswith("ExecutionTime")] \
        if log.is_file() else []
    row["cpu_time_s"] = times[-1] if times else ""  # interFoam's own CPU time: less load-dependent
with open(out, "w", newline="") as stream:
    writer = csv.DictWriter(stream, list(rows[0]) if rows else ["case"])
    writer.writeheader()
    writer.writerows(rows)
PY
}
for phase in ${@:-cells aspect}; do
    case "$phase" in
        cells)
            rm -rf "$work/cells"
            foampile sweep --preset lube2004-sand --jobs 1 --vary numerics.cell_size=0.01,0.007,0.005,0.0025 \
                "$work/cells" || true
            table "$work/cells" "$here/cells.csv" ;;
        aspect)
            rm -rf "$work/aspect"
            foampile sweep --preset lube2004-sand --jobs 1 --set pile.length=0.04 --set pile.height=0.04 \
                --vary pile.aspect_ratio=0.5,1,2,3,5,10,20 --keep length "$work/aspect" || true
            table "$work/aspect" "$here/aspect.csv"
            rm -rf "$work/aspect-report"
            foampile report "$work/aspect" -o "$work/aspect-report" \
                --title "Axisymmetric columns (r_0 = 4 cm, 5 mm cells) against the aspect ratio"
            mkdir -p "$figures"
            cp "$work/aspect-report"/index.html "$work/aspect-report"/results.csv "$work/aspect-report"/*.png "$figures/"
            cp "$work/aspect/sweep.csv" "$figures/" ;;
        *) echo "unknown phase $phase" >&2; exit 2 ;;
    esac
done
