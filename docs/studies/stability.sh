#!/usr/bin/env bash
# The stability maps of docs/speed-accuracy.md: Case I swept over the regularisation, alpha, the
# cell size, the maximum Courant number and the pressure correctors; each run classified by the runner.
# Writes docs/studies/stability/<map>.csv and .png; cases in ${STUDY_WORK:-/tmp/foampile-studies}.
# With the default solver, granularInterFoam; the maps of stock interFoam (issue 11) are kept as
# stability/interFoam-<map>.* (made with `--set numerics.solver=interFoam` and its own counts).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
work="${STUDY_WORK:-/tmp/foampile-studies}/stability"
mkdir -p "$here/stability"
map() {
    local name="$1" x="$2" y="$3" facet="$4" title="$5"; shift 5
    rm -rf "$work/$name"
    foampile sweep --preset case-i --jobs 1 "$@" "$work/$name" || true  # failed cases are the point of a map
    cp "$work/$name/sweep.csv" "$here/stability/$name.csv"
    python "$here/stability_map.py" "$here/stability/$name.csv" "$x" "$y" --facet "$facet" \
        --title "$title" -o "$here/stability/$name.png"
}
names="${*:-beta-courant alpha-cells mui-cap-courant}"
for name in $names; do
    case "$name" in
        beta-courant) map "$name" numerics.max_courant rheology.beta numerics.pressure_correctors \
            "MohrCoulombVonMises, 4 mm: beta x max Courant x pressure correctors" \
            --set rheology.regularisation=paper \
            --vary rheology.beta=0.0075,0.075,0.75 --vary numerics.max_courant=0.25,0.5,1,2 \
            --vary 'numerics.pressure_correctors="auto",4' ;;
        alpha-cells) map "$name" numerics.max_courant rheology.alpha numerics.cell_size \
            "MohrCoulombVonMises: alpha x max Courant x cell size" \
            --set rheology.regularisation=paper \
            --vary rheology.alpha=0,1,10 --vary numerics.max_courant=0.5,2 --vary numerics.cell_size=0.005,0.0033 ;;
        mui-cap-courant) map "$name" numerics.max_courant rheology.viscosity_cap numerics.cell_size \
            "mu(I) (glass beads), cap regularisation: cap x max Courant x cell size" \
            --set rheology.model=muI --set rheology.regularisation=cap --set domain.runout_margin=2 \
            --vary rheology.viscosity_cap=2,100,1000 --vary numerics.max_courant=0.25,0.5,1,2 \
            --vary numerics.cell_size=0.005,0.0033 ;;
        *) echo "unknown map $name" >&2; exit 2 ;;
    esac
done
