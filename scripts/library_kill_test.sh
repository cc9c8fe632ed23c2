#!/usr/bin/env bash
# scripts/library_kill_test.sh [--kills N] [--seed S] [--motions LIST] [--step M] [--bin-dir DIR]
#                              [--work DIR]
# A pre-motion library build killed with SIGKILL at random moments never loses a finished entry.
# Builds a small grid (default: front_jump at a 0.1 m step, 21 entries) once without interruption
# (the reference), then again from nothing, each run a `dlc_library build --resume` that is
# killed with SIGKILL after a seeded random time, until N kills were made (a build that completes
# before its kill starts a new one from nothing); then a last resume runs to the end. After every
# kill:
#   1. the library loads and every entry re-evaluates to what it stores (dlc_library check);
#   2. every entry line that was on disk just before the kill is still there, byte for byte;
# and at the end the library is complete and every entry has the reference build's D_res (the
# build is deterministic). The kill moments are uniform in [0, 1.2 x the reference build time].
# Prints one line per kill and a summary; exit 0 when every check held, 1 otherwise.
set -euo pipefail
kills=5 seed=1 motions=front_jump step=0.1 bin_dir="" work=""
while [ $# -gt 0 ]; do
  case "$1" in
    --kills) kills=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --motions) motions=$2; shift 2 ;;
    --step) step=$2; shift 2 ;;
    --bin-dir) bin_dir=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    *) echo "library_kill_test.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
root=$(cd "$(dirname "$0")/.." && pwd)
bin_dir=${bin_dir:-$root/build/bin}
tool=$bin_dir/dlc_library
[ -x "$tool" ] || { echo "library_kill_test.sh: $tool not found (build first)" >&2; exit 2; }
if [ -z "$work" ]; then
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
else
  rm -rf "$work"
  mkdir -p "$work"
fi
grid=(--motions "$motions" --step "$step" --seed 7 --threads 2)

entries() { grep '^  - {' "$1" 2>/dev/null || true; }
# id and D_res of every entry (the solver's output; the timings differ between builds)
solutions() { entries "$1" | sed -E 's/^  - \{id: ("[^"]*").*(d_res: \[[^]]*\]).*/\1 \2/' | sort; }

start=$(date +%s.%N)
"$tool" build "${grid[@]}" --out "$work/reference" >"$work/reference.out" 2>"$work/reference.err" || {
  echo "library_kill_test.sh: the reference build failed:" >&2
  cat "$work/reference.err" >&2
  exit 1
}
reference_s=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
grid_entries=$(entries "$work/reference/index.yaml" | wc -l)
echo "reference build: $grid_entries entries in ${reference_s} s ($motions, step $step)"

lib=$work/lib
index=$lib/index.yaml
failures=0 loaded=0 no_library=0 kept_total=0 lost_total=0 killed=0 unsaved_total=0 rounds=1
for ((k = 1; k <= kills; k++)); do
  delay=$(awk -v s="$seed" -v k="$k" -v t="$reference_s" 'BEGIN { srand(s * 100003 + k); printf "%.3f", rand() * 1.2 * t }')
  "$tool" build "${grid[@]}" --resume --out "$lib" >>"$work/runs.out" 2>"$work/run.err" &
  pid=$!
  sleep "$delay"
  before=0
  if [ -f "$index" ]; then cp "$index" "$work/before.yaml"; before=$(entries "$work/before.yaml" | wc -l); else : >"$work/before.yaml"; fi
  if kill -0 "$pid" 2>/dev/null; then kill -KILL "$pid" 2>/dev/null || true; fi
  set +e
  { wait "$pid"; } 2>/dev/null
  status=$?
  set -e
  cat "$work/run.err" >>"$work/runs.err"
  if [ "$status" -eq 137 ]; then
    how="killed"
    killed=$((killed + 1))
  else
    how="had finished (exit $status)"
  fi
  # Solved in memory (the last progress line) but not yet in a checkpoint: the work a SIGKILL
  # may cost (at most the checkpoint period, 2 s).
  solved=$(sed -n 's/^dlc_library: \([0-9]*\)\/[0-9]* done.*/\1/p' "$work/run.err" | tail -1)
  if [ ! -f "$index" ]; then
    if [ "$before" -eq 0 ]; then
      no_library=$((no_library + 1))
      echo "kill $k at ${delay} s: $how before the first checkpoint: no library yet (nothing was finished)"
      continue
    fi
    echo "kill $k at ${delay} s: FAIL: $index disappeared ($before entries before the kill)"
    failures=$((failures + 1))
    continue
  fi
  if "$tool" check "$lib" >"$work/check.out" 2>&1; then
    loaded=$((loaded + 1))
    verdict="loads, check ok"
  else
    failures=$((failures + 1))
    verdict="FAIL: dlc_library check: $(grep -m1 FAIL "$work/check.out" || tail -1 "$work/check.out")"
  fi
  after=$(entries "$index" | wc -l)
  lost=$(comm -23 <(entries "$work/before.yaml" | sort) <(entries "$index" | sort) | wc -l)
  kept_total=$((kept_total + before - lost))
  lost_total=$((lost_total + lost))
  if [ "$lost" -ne 0 ]; then
    failures=$((failures + 1))
    verdict="$verdict; FAIL: $lost of the $before entries on disk before the kill are gone or changed"
  fi
  leftovers=$(find "$lib" -name '*.tmp*' | wc -l)
  unsaved=0
  if [ -n "$solved" ] && [ "$solved" -gt "$after" ]; then unsaved=$((solved - after)); fi
  unsaved_total=$((unsaved_total + unsaved))
  echo "kill $k at ${delay} s: $how; $before entries on disk before, $after after, $lost lost ($unsaved solved since the last checkpoint, to redo); $verdict; temp files left: $leftovers"
  if [ "$(sed -n 's/^complete: //p' "$index")" = "true" ] && [ "$k" -lt "$kills" ]; then
    rounds=$((rounds + 1))
    echo "  the library is complete: the next run starts a new build from nothing"
    rm -rf "$lib"
  fi
done

if ! "$tool" build "${grid[@]}" --resume --out "$lib" >>"$work/runs.out" 2>"$work/final.err"; then
  echo "FAIL: the final resume failed:"
  cat "$work/final.err"
  exit 1
fi
final=$(entries "$index" | wc -l)
complete=$(sed -n 's/^complete: //p' "$index")
if ! "$tool" check "$lib" >"$work/check.out" 2>&1; then
  failures=$((failures + 1))
  echo "FAIL: the finished library does not check: $(grep -m1 FAIL "$work/check.out" || tail -1 "$work/check.out")"
fi
if [ "$final" -ne "$grid_entries" ] || [ "$complete" != "true" ]; then
  failures=$((failures + 1))
  echo "FAIL: the finished library has $final of $grid_entries entries (complete: $complete)"
fi
differ=$(comm -3 <(solutions "$work/reference/index.yaml") <(solutions "$index") | wc -l)
if [ "$differ" -ne 0 ]; then
  failures=$((failures + 1))
  echo "FAIL: $differ entries differ from the uninterrupted build's"
fi
echo "summary: $kills runs stopped at random moments (seed $seed, $rounds builds from nothing), $killed of them killed with SIGKILL mid-build: $loaded left a library that loads and checks, $no_library came before the first checkpoint, $kept_total entries on disk before a kill all kept ($lost_total lost); $unsaved_total solved entries not yet checkpointed were redone; final resume: $final of $grid_entries entries, complete: $complete, $differ differ from the uninterrupted build; failures: $failures"
[ "$failures" -eq 0 ]
