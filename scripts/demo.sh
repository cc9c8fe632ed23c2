#!/usr/bin/env bash
# The main job on the shipped defaults: plan the demo set and print the results table.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build/bin/dlc_demo --out out "$@"
