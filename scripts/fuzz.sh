#!/usr/bin/env bash
# scripts/fuzz.sh [seconds] [target ...]: builds the libFuzzer binaries of fuzz/ in build-fuzz/
# (clang, -DDLC_FUZZ=ON: libFuzzer with the address and undefined-behaviour sanitizers) and runs
# each target for the given seconds (default 60) from its seed corpus, one after the other (one
# core each). The corpus grows in build-fuzz/corpus/<target>/ (the committed seeds in
# fuzz/corpus/<target>/ are only read); a crash or a violated invariant leaves its input in
# build-fuzz/artifacts/<target>/. Prints a table (executions, exec/s, coverage, corpus, crashes)
# also written to build-fuzz/fuzz_summary.txt. Exit 1 when any target crashed.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then targets=(datagram reassembler request response lowlevel); fi
jobs=${DLC_BUILD_JOBS:-2}

cxx=${CXX:-clang++}
if ! command -v "$cxx" >/dev/null; then
  echo "fuzz.sh: $cxx not found: libFuzzer needs clang (apt-get install clang)" >&2
  exit 2
fi
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" \
  -DDLC_FUZZ=ON -DBUILD_TESTING=OFF >/dev/null
cmake --build build-fuzz -j"$jobs" --target "${targets[@]/#/fuzz_}"

summary=build-fuzz/fuzz_summary.txt
printf "%-12s %8s %12s %8s %8s %8s %8s %8s\n" target seconds executions exec/s cov ft corpus \
  crashes | tee "$summary"
failed=0
for t in "${targets[@]}"; do
  corpus=build-fuzz/corpus/$t
  artifacts=build-fuzz/artifacts/$t
  log=build-fuzz/fuzz_$t.log
  mkdir -p "$corpus" "$artifacts"
  set +e
  build-fuzz/bin/fuzz_"$t" -max_total_time="$seconds" -print_final_stats=1 -rss_limit_mb=2048 \
    -timeout=10 -artifact_prefix="$artifacts/" "$corpus" fuzz/corpus/"$t" >"$log" 2>&1
  rc=$?
  set -e
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$({ grep -o 'cov: [0-9]*' "$log" || true; } | tail -1 | cut -d' ' -f2)
  ft=$({ grep -o 'ft: [0-9]*' "$log" || true; } | tail -1 | cut -d' ' -f2)
  corpus_size=$(find "$corpus" -type f | wc -l)
  crashes=$(find "$artifacts" -type f | wc -l)
  if [ "$rc" -ne 0 ] || [ "$crashes" -ne 0 ]; then failed=1; fi
  printf "%-12s %8s %12s %8s %8s %8s %8s %8s\n" "$t" "$seconds" "${executions:--}" "${rate:--}" \
    "${cov:--}" "${ft:--}" "$corpus_size" "$crashes" | tee -a "$summary"
done
if [ "$failed" -ne 0 ]; then
  echo "fuzz.sh: a target crashed or broke an invariant; inputs in build-fuzz/artifacts/, logs in build-fuzz/fuzz_*.log" >&2
  exit 1
fi
