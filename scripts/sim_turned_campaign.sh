#!/usr/bin/env bash
# Jumps in a turned plane ("jumping in any direction"): N seeded random targets per motion, the
# jump plane turned by a heading drawn uniformly from [-H, H] rad and the distance and landing
# height drawn uniformly from the motion's range (u, z), planned with dlc_plan --x --y and run in
# the simulator. Prints one line per jump and a landed-rate summary per motion ("landed" counts
# every jump the controller played, infeasible plans within the motor limits too).
# The motions' documented range.turn is 0.35 rad; a larger H probes beyond it (--beyond-range).
#   scripts/sim_turned_campaign.sh [N=10] [OUT_DIR=build/sim_turned] [H=0.35]
#   MOTIONS="front_jump rear_jump" scripts/sim_turned_campaign.sh 20
#   FIRST=41 scripts/sim_turned_campaign.sh 40   # targets 41-80
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
n="${1:-10}"
out="${2:-build/sim_turned}"
max_heading="${3:-0.35}"
first="${FIRST:-1}"
mkdir -p "$out"
# u range and z range of each sagittal motion this campaign turns (docs/motions.md).
declare -A u_range=([front_jump]="0.2 0.8" [rear_jump]="-0.5 -0.1")
declare -A z_range=([front_jump]="0.2 0.35" [rear_jump]="0.2 0.35")
motions="${MOTIONS:-front_jump rear_jump}"
for motion in $motions; do
  if [[ -z "${u_range[$motion]:-}" ]]; then
    echo "sim_turned_campaign.sh: no range for motion '$motion' (known: ${!u_range[*]})" >&2
    exit 2
  fi
  landed=0
  planned=0
  for i in $(seq "$first" $((first + n - 1))); do
    read -r heading x y z < <(awk -v seed="$i" -v h="$max_heading" \
      -v u="${u_range[$motion]}" -v zr="${z_range[$motion]}" 'BEGIN {
        srand(seed); split(u, U, " "); split(zr, Z, " ");
        psi = (2 * rand() - 1) * h; d = U[1] + rand() * (U[2] - U[1]);
        zz = Z[1] + rand() * (Z[2] - Z[1]);
        printf "%.4f %.4f %.4f %.4f\n", psi, d * cos(psi), d * sin(psi), zz }')
    plan="$out/${motion}_$i.json"
    log="$(build/bin/dlc_plan --motion "$motion" --x "$x" --y "$y" --z "$z" --seed "$i" \
      --beyond-range --force --out "$plan" 2>&1 || true)"
    feasible="$(grep '^feasible' <<<"$log" | awk '{print $2}')"
    [[ "$feasible" == yes ]] && planned=$((planned + 1))
    if [[ -f "$plan" ]]; then
      result="$(build/bin/dlc_sim run "$plan" --frames 0 --out "$out/${motion}_$i" || true)"
      verdict="$(grep '^landed' <<<"$result" | sed 's/^landed *//')"
    else
      verdict="no plan: $(tail -1 <<<"$log")"
    fi
    case "$verdict" in yes*) landed=$((landed + 1)) ;; esac
    printf '%-11s heading %+.3f x=%+.3f y=%+.3f z=%.3f  feasible %-3s  %s\n' "$motion" \
      "$heading" "$x" "$y" "$z" "${feasible:-?}" "$verdict"
  done
  printf '== %s: %d of %d feasible, %d of %d landed\n' "$motion" "$planned" "$n" "$landed" "$n"
done
