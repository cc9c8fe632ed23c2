#!/usr/bin/env bash
# Plans N seeded random targets per catalogue motion (uniform over each motion's documented range,
# drawn by dlc_plan --random-target, platform motions on their own terrain) and runs each plan in
# the simulator; prints one line per jump and a landed-rate summary per motion.
#   scripts/sim_campaign.sh [N=10] [OUT_DIR=build/sim_campaign] [extra dlc_plan flags...]
#   MOTIONS="side_jump side_flip" scripts/sim_campaign.sh 20    # a subset
#   SIM_FLAGS="--landing-hold 0.05" scripts/sim_campaign.sh 20  # extra dlc_sim run flags
#   FIRST=41 scripts/sim_campaign.sh 40   # targets 41-80: a held-out set after tuning on 1-40
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
n="${1:-10}"
first="${FIRST:-1}"
out="${2:-build/sim_campaign}"
shift $(($# > 2 ? 2 : $#))
extra=("$@")
mkdir -p "$out"
motions="${MOTIONS:-$(build/bin/dlc_plan --list-motions)}"
for motion in $motions; do
  landed=0
  for i in $(seq "$first" $((first + n - 1))); do
    plan="$out/${motion}_$i.json"
    target="$(build/bin/dlc_plan --motion "$motion" --random-target "$i" --seed "$i" \
      ${extra[@]+"${extra[@]}"} --force --out "$plan" | grep '^target' | sed 's/^target *//' || true)"
    result="$(build/bin/dlc_sim run "$plan" --frames 0 ${SIM_FLAGS:-} --out "$out/${motion}_$i" || true)"
    verdict="$(grep '^landed' <<<"$result" | sed 's/^landed *//')"
    err="$(grep '^landing error' <<<"$result" | awk '{print $3}')"
    case "$verdict" in yes*) landed=$((landed + 1)) ;; esac
    printf '%-18s %-62s landing error %s m  %s\n' "$motion" "$target" "$err" "$verdict"
  done
  printf '== %s: %d of %d landed\n' "$motion" "$landed" "$n"
done
