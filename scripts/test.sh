#!/usr/bin/env bash
# The test suite, from a fresh Debian 12: the same set-up as scripts/main.sh, then pytest
# (unit tests and the real-solver tests on coarse meshes). Extra arguments go to pytest.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/_venv.sh"
cd "$here"
foampile bootstrap
# Two tests need Debian packages beyond OpenFOAM, installed once: the report's browser test
# (chromium) and the cluster test, which starts a one-node Slurm here (slurm-wlm, munge). Without
# them (no root, no network) those tests are skipped and say why.
need=()
command -v chromium >/dev/null 2>&1 || need+=(chromium)
command -v slurmctld >/dev/null 2>&1 || need+=(slurm-wlm)
command -v munged >/dev/null 2>&1 || need+=(munge)
if [ ${#need[@]} -gt 0 ]; then
    say "installing ${need[*]} (Debian's packages) for the browser and cluster tests"
    if [ "$(id -u)" -eq 0 ]; then sudo=(); else sudo=(sudo); fi
    if ! { "${sudo[@]}" apt-get update -qq \
           && DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq "${need[@]}" >/dev/null; }; then
        say "could not install ${need[*]}; the tests that need them will be skipped"
    fi
else
    say "chromium and slurm are installed"
fi
say "running the tests"
# From tests/ so that `foampile` is imported from the installed package, not the checkout.
cd tests && exec python -m pytest -p no:cacheprovider "$@"
