#!/usr/bin/env bash
# Re-makes the studies behind the presets' defaults (docs/speed-accuracy.md): each writes
# study.csv, study.png and study.json into docs/studies/NAME/; the case folders are left in
# ${STUDY_WORK:-/tmp/foampile-studies} for inspection. Serial runs on this machine take
# the wall times quoted in the docs (2 cores, shared).
#   docs/studies/run.sh [NAME ...]     NAME in: case-i-cells case-ii-cells case-i-courant
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
work="${STUDY_WORK:-/tmp/foampile-studies}"
study() {
    local name="$1"; shift
    rm -rf "$work/$name"
    foampile study "$@" "$work/$name"
    mkdir -p "$here/$name"
    cp "$work/$name"/study.{csv,png,json} "$here/$name/"
}
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(case-i-cells case-ii-cells case-i-courant)
for name in "${names[@]}"; do
    case "$name" in
        case-i-cells) study "$name" --preset case-i --cell-sizes 0.01,0.0067,0.005,0.004,0.0033,0.0025,0.002 ;;
        case-ii-cells) study "$name" --preset case-ii --cell-sizes 0.005,0.004,0.0033,0.0025,0.002,0.0017 ;;
        case-i-courant) study "$name" --preset case-i --cell-sizes 0.005,0.0033 --max-courant 0.25,0.5,1 ;;
        *) echo "unknown study $name" >&2; exit 2 ;;
    esac
done
