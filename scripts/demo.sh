#!/usr/bin/env bash
# The main job on the shipped defaults: plan the demo set, simulate it, draw the pictures.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
status=0
build/bin/dlc_demo --out out "$@" || status=$?
if [ -x /usr/bin/python3 ] && /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  mkdir -p out/pictures
  for plan in out/plans/*.json; do
    name="$(basename "$plan" .json)"
    scripts/plots/plot_plan.py "$plan" -o "out/pictures/${name}_plan.png" >/dev/null
  done
  scripts/plots/plot_cspace.py -o out/pictures/cspace.png >/dev/null
  echo "pictures: out/pictures/*_plan.png (forces, joints, torques), out/pictures/cspace.png," \
       "out/sim/*/filmstrip.png (simulated jumps)"
fi
exit "$status"
