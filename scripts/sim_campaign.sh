#!/usr/bin/env bash
# Plans N seeded random targets per motion (uniform over each motion's range) and runs each plan in
# the simulator; prints one line per jump and a landed-rate summary per motion.
#   scripts/sim_campaign.sh [N=10] [OUT_DIR=build/sim_campaign] [extra dlc_plan flags...]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
n="${1:-10}"
out="${2:-build/sim_campaign}"
shift $(($# > 2 ? 2 : $#))
extra=("$@")
mkdir -p "$out"
# motion  x-range  z-range  apex-range (empty: not an apex motion)
ranges=(
  "front_jump 0.2 0.8 0.2 0.35 - -"
  "rear_jump -0.5 -0.1 0.2 0.35 - -"
  "vertical_jump 0 0 0.2 0.35 0.4 0.8"
  "backflip -0.3 0.1 0.2 0.3 - -"
  "two_leg_jump -0.2 0.2 0.4 0.55 - -"
)
uniform() { awk -v seed="$1" -v lo="$2" -v hi="$3" 'BEGIN { srand(seed); printf "%.4f", lo + (hi - lo) * rand() }'; }
for spec in "${ranges[@]}"; do
  read -r motion x0 x1 z0 z1 a0 a1 <<<"$spec"
  landed=0
  for i in $(seq 1 "$n"); do
    args=(--motion "$motion" --seed "$i" --z "$(uniform $((i * 3 + 1)) "$z0" "$z1")")
    [ "$x0" != "$x1" ] && args+=(--x "$(uniform $((i * 3)) "$x0" "$x1")")
    [ "$a0" != "-" ] && args+=(--apex "$(uniform $((i * 3 + 2)) "$a0" "$a1")")
    plan="$out/${motion}_$i.json"
    build/bin/dlc_plan "${args[@]}" ${extra[@]+"${extra[@]}"} --out "$plan" >/dev/null || true
    result="$(build/bin/dlc_sim run "$plan" --frames 0 --out "$out/${motion}_$i" || true)"
    verdict="$(grep '^landed' <<<"$result" | sed 's/^landed *//')"
    err="$(grep '^landing error' <<<"$result" | awk '{print $3}')"
    case "$verdict" in yes*) landed=$((landed + 1)) ;; esac
    printf '%-14s %-45s landing error %s m  %s\n' "$motion" "${args[*]:2}" "$err" "$verdict"
  done
  printf '== %s: %d of %d landed\n' "$motion" "$landed" "$n"
done
