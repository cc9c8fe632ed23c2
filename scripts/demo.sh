#!/usr/bin/env bash
# The main job on the shipped defaults: plan the demo set and print the results table.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/build/bin/dlc_demo" --out "$root/out" "$@"
