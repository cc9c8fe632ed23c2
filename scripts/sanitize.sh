#!/usr/bin/env bash
# scripts/sanitize.sh [ctest arguments]: builds everything (every library, tool and test) with
# the address and undefined-behaviour sanitizers in build-asan/ and runs the whole test suite
# there. Any report fails the run: undefined behaviour aborts (-fno-sanitize-recover), ASan aborts
# on the first error, LeakSanitizer fails a process that leaks. Prints the ctest summary and the
# duration of the build and of the tests. Extra arguments go to ctest (e.g. -R fuzz_replay).
# Two tests are left out by default (DLC_SANITIZE_EXCLUDE= runs them too): they ask dlc_client for
# plans that must be feasible within the server's real-time deadline (2 s by default), and the
# planner under the sanitizers is many times slower, so they time out or get best-effort plans
# that are refused. Run under the sanitizers they report no error; only their timing assertions
# fail.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${DLC_BUILD_JOBS:-2}
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g1"
t0=$(date +%s)
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build build-asan -j"$jobs"
t1=$(date +%s)
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
set +e
exclude=${DLC_SANITIZE_EXCLUDE-"platform motion gets its own terrain|dlc_client plan with terrain flags"}
ctest --test-dir build-asan -j"$jobs" --output-on-failure ${exclude:+-E "$exclude"} "$@"
rc=$?
set -e
t2=$(date +%s)
echo "sanitize.sh: build $((t1 - t0)) s, tests $((t2 - t1)) s, ctest exit $rc"
exit $rc
