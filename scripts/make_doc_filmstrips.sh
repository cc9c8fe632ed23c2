#!/usr/bin/env bash
# Regenerates the simulator filmstrips in docs/img (docs/simulator.md): each motion at its default
# target, seed 1, planned with the shipped library and run by dlc_sim with 6 frames.
#   scripts/make_doc_filmstrips.sh [BIN_DIR=build/bin]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bin="${1:-build/bin}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for motion in backflip front_jump two_leg_jump vertical_jump; do
  "$bin/dlc_plan" --motion "$motion" --seed 1 --out "$work/$motion.json" >/dev/null
  "$bin/dlc_sim" run "$work/$motion.json" --frames 6 --out "$work/$motion" >/dev/null
  cp "$work/$motion/filmstrip.png" "docs/img/${motion}_sim.png.tmp"
  mv "docs/img/${motion}_sim.png.tmp" "docs/img/${motion}_sim.png"
  echo "docs/img/${motion}_sim.png"
done
