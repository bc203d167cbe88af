#!/usr/bin/env bash
# The wheel outside a checkout: build it, install it (not editable) into a fresh venv and, from an
# empty folder, run the built-in examples the way a user would. Catches files read relative to the
# source tree and records that name the install location.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

python -m pip wheel --no-deps -q -w "$work/dist" "$repo"
python -m venv "$work/venv"
"$work/venv/bin/pip" install -q -c "$repo/constraints.txt" "$work"/dist/extretarget-*.whl
mkdir "$work/empty"
cd "$work/empty"
PATH="$work/venv/bin:$PATH"

# the package imported is the installed one, not the checkout
python -c "import extretarget, sys; p = extretarget.__file__; print(p); sys.exit(not p.startswith('$work/venv/'))"
extretarget --version
extretarget examples ex
extretarget execute ex/demos/grasping.yaml ex/scenes/grasping_test.yaml --push learned -o trial.json
extretarget report run ex/scenes/suites/smoke.yaml --workers 2 --out smoke
extretarget report show smoke
if grep -rl -e "$work/venv" -e site-packages trial.json smoke; then
  echo "wheel check: the files above name the install location" >&2
  exit 1
fi
echo "wheel check passed"
