# Sourced by scripts/main.sh and scripts/test.sh: a virtual environment in .venv with foampile
# installed from this checkout (not editable, so that what runs is what a user's `pip install`
# gets: the wheel with its templates and C++ sources).
say() { printf '[setup] %s\n' "$*"; }
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="${FOAMPILE_VENV:-$here/.venv}"
if [ ! -x "$venv/bin/python" ]; then
    say "creating the Python environment $venv"
    python3 -m venv "$venv"
fi
# Reinstall only when the package's sources changed since the last install.
stamp="$venv/.foampile-installed"
digest="$(cd "$here" && find pyproject.toml foampile templates openfoam_src -type f ! -name '*.pyc' -print0 \
          | sort -z | xargs -0 sha256sum | sha256sum | cut -c1-16)"
if [ "$(cat "$stamp" 2>/dev/null)" != "$digest" ]; then
    say "installing foampile and its dependencies into $venv"
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check --upgrade pip
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check --force-reinstall --no-deps "$here"
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check "$here[test]"
    echo "$digest" > "$stamp"
else
    say "foampile is installed and up to date in $venv"
fi
export PATH="$venv/bin:$PATH"
# Keep matplotlib's cache out of the user's home.
export MPLCONFIGDIR="${MPLCONFIGDIR:-$venv/.matplotlib}"
