#!/usr/bin/env bash
# Which of the paper's stabilisers change the answer or the stability (docs/speed-accuracy.md):
# Case I at its default mesh with the surface tension, alpha, beta and the gravity ramp each varied alone.
# Writes docs/studies/stabilisers/<name>.csv (the sweeps' tables); cases in ${STUDY_WORK:-/tmp/foampile-studies}.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
work="${STUDY_WORK:-/tmp/foampile-studies}/stabilisers"
mkdir -p "$here/stabilisers"
run() {
    local name="$1"; shift
    rm -rf "$work/$name"
    foampile sweep --preset case-i --jobs 1 "$@" "$work/$name" || true  # a failed case is a result here
    cp "$work/$name/sweep.csv" "$here/stabilisers/$name.csv"
}
run surface_tension --vary interface.surface_tension=0,2e-5,2e-3
run alpha --vary rheology.alpha=0,1,10
run beta --vary rheology.beta=0.0075,0.075,0.75
run gravity_ramp --vary numerics.gravity_ramp=0,0.01,0.05
