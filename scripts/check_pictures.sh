#!/usr/bin/env bash
# The picture scripts on real plans (ctest pictures): plans a sagittal jump through a window, a
# coronal side-flip and a yaw spin with BIN_DIR/dlc_plan, runs the window jump in the simulator,
# and draws each plan (scripts/plots/plot_plan.py) and the window jump planned against simulated
# (plot_sim_vs_plan.py); fails when a script fails or writes no picture. Needs matplotlib.
#   scripts/check_pictures.sh BIN_DIR WORK
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${1:?usage: check_pictures.sh BIN_DIR WORK}"
work="${2:?usage: check_pictures.sh BIN_DIR WORK}"
rm -rf "$work"
mkdir -p "$work"
for motion in window_jump side_flip yaw_spin; do
  "$bin/dlc_plan" --motion "$motion" --out "$work/$motion.json" >/dev/null
  /usr/bin/python3 "$root/scripts/plots/plot_plan.py" "$work/$motion.json" -o "$work/${motion}_plan.png"
  [ -s "$work/${motion}_plan.png" ] || { echo "check_pictures: no ${motion}_plan.png" >&2; exit 1; }
done
if [ -x "$bin/dlc_sim" ]; then
  "$bin/dlc_sim" run "$work/window_jump.json" --frames 0 --out "$work/sim" >/dev/null
  /usr/bin/python3 "$root/scripts/plots/plot_sim_vs_plan.py" "$work/window_jump.json" \
    "$work/sim/result.json" -o "$work/window_jump_sim_vs_plan.png"
  [ -s "$work/window_jump_sim_vs_plan.png" ] || { echo "check_pictures: no sim_vs_plan" >&2; exit 1; }
fi
echo "check_pictures: ok"
