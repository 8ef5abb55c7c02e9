#!/usr/bin/env bash
# The main job on a fresh Debian 12: install what is missing (OpenFOAM, headers, the viscosity
# library, Python packages), then run the seed paper's Case I to rest and post-process it.
# Idempotent: a second run finds everything in place and the case already run.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/_venv.sh"
cd "$here"
foampile demo --preset "${1:-case-i}" "runs/${1:-case-i}"
