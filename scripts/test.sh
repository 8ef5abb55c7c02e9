#!/usr/bin/env bash
# The test suite, from a fresh Debian 12: the same set-up as scripts/main.sh, then pytest
# (unit tests and the real-solver tests on coarse meshes). Extra arguments go to pytest.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/_venv.sh"
cd "$here"
foampile bootstrap
say "running the tests"
# From tests/ so that `foampile` is imported from the installed package, not the checkout.
cd tests && exec python -m pytest -p no:cacheprovider "$@"
