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
# SCENE: the base scene's arguments (the maps before issue 23 are all Case I's).
map() {
    local name="$1" x="$2" y="$3" facet="$4" title="$5"; shift 5
    rm -rf "$work/$name"
    # shellcheck disable=SC2086
    foampile sweep ${SCENE:---preset case-i} --jobs "${JOBS:-1}" "$@" "$work/$name" || true  # failed cases are the point of a map
    cp "$work/$name/sweep.csv" "$here/stability/$name.csv"
    python "$here/stability_map.py" "$here/stability/$name.csv" "$x" "$y" --facet "$facet" \
        --title "$title" -o "$here/stability/$name.png"
}
names="${*:-beta-courant alpha-cells mui-cap-courant shipped-cap-courant shipped-scenes}"
# The shipped law (bi_viscous, issue 23) over its cap, 2 to 10^6 m^2/s (the schema's bound), on Case I,
# and over 2-10^4 m^2/s on the other scenes the issue names: each scene a map of its own.
caps="2,10,100,1000,10000,100000,1000000"
scene_caps="2,100,1000,10000"
peer="$here/../../benchmarks/scenes/peer-2d.toml"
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
            --vary rheology.viscosity_cap=2,100,1000,10000 --vary numerics.max_courant=0.25,0.5,1 \
            --vary numerics.cell_size=0.005,0.0033 ;;
        shipped-cap-courant) map "$name" numerics.max_courant rheology.viscosity_cap numerics.cell_size \
            "the shipped law (bi_viscous), Case I: cap x max Courant x cell size" \
            --vary rheology.viscosity_cap=$caps --vary numerics.max_courant=0.25,0.5,1 \
            --vary numerics.cell_size=0.005,0.0025 ;;
        shipped-scenes)
            for scene in ${SCENES:-case-ii peer axisymmetric slot}; do  # SCENES: some of them
                case "$scene" in
                    case-ii) SCENE="--preset case-ii" ;;
                    peer) SCENE="$peer --set numerics.end_time=1.5" ;;
                    axisymmetric) SCENE="--preset case-i --set geometry.kind=axisymmetric --set numerics.cell_size=0.005" ;;
                    slot) SCENE="--preset mui-slot" ;;
                esac
                SCENE="$SCENE" map "shipped-$scene" numerics.max_courant rheology.viscosity_cap "" \
                    "the shipped law's cap, $scene: cap x max Courant" \
                    --vary rheology.viscosity_cap=$scene_caps --vary numerics.max_courant=0.5,1
            done ;;
        *) echo "unknown map $name" >&2; exit 2 ;;
    esac
done
