#!/usr/bin/env bash
# Load benchmark (RELIABILITY.md, "Load"): K clients asking as fast as they can, more than the
# server can solve. Starts dlc_server on loopback (1 solver thread, a fixed queue, no library, so
# every request is a cold solve), records a small request log with dlc_client (cold front, rear,
# back-flip and two-leg jumps with a deadline), then for each K replays it with
# dlc_replay --concurrency K --rate max, sampling the server's VmRSS from /proc every 0.2 s, and
# writes a table of throughput, latency percentiles, busy answers and deadlines kept.
# Usage: scripts/load_benchmark.sh [REQUESTS_PER_K] [OUT]   (default 64, out/load_benchmark)
# Environment: DLC_LOAD_K (default "1 2 4 8 16"; a K may repeat, e.g. "16 16 16" to watch the
# memory once the response cache is full), DLC_LOAD_QUEUE (default 4),
# DLC_LOAD_DEADLINE_MS (default 1000).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bin=build/bin
per_k="${1:-64}"
out="${2:-out/load_benchmark}"
ks="${DLC_LOAD_K:-1 2 4 8 16}"
queue="${DLC_LOAD_QUEUE:-4}"
deadline="${DLC_LOAD_DEADLINE_MS:-1000}"
mkdir -p "$out"
# shellcheck source=scripts/lib/loopback_server.sh
. scripts/lib/loopback_server.sh
sampler_pid=""
cleanup() {
  if [ -n "$sampler_pid" ]; then kill "$sampler_pid" 2>/dev/null || true; fi
  stop_loopback_server
}
trap cleanup EXIT
trap 'exit 130' INT TERM
# K clients of one key are one robot, which dlc.v2 allows 2 requests queued or solving; this
# benchmark loads the shared queue, so it lifts that per-robot bound.
printf 'max_solves_per_key: 64\n' >"$out/server.yaml"
start_loopback_server "$out/server.log" --threads 1 --queue "$queue" --no-library \
  --config "$out/server.yaml"

log_file="$out/requests.dlcrec"
rm -f "$log_file"
for motion in front_jump rear_jump backflip two_leg_jump; do
  "$bin/dlc_client" plan --server "127.0.0.1:$server_port" --key-file "$server_key" \
    --motion "$motion" --no-library --deadline-ms "$deadline" --record "$log_file" >/dev/null ||
    [ $? -eq 3 ]  # a best-effort plan is still a recorded request
done
records=4
repeat=$(( (per_k + records - 1) / records ))
echo "load_benchmark: queue $queue, 1 solver thread, deadline $deadline ms, $((records * repeat)) requests per K"
echo "load_benchmark: machine load average at start $(cut -d' ' -f1-3 /proc/loadavg)"

runs=()
index=0
for k in $ks; do
  index=$((index + 1))
  run="$(printf '%02d' "$index")_k$k"
  runs+=("$run")
  dir="$out/$run"
  mkdir -p "$dir"
  rss="$dir/rss.csv"
  echo "t_s,vmrss_kb" >"$rss"
  (
    i=0
    while kill -0 "$server_pid" 2>/dev/null; do
      awk -v t="$i" '/^VmRSS:/ {printf "%.1f,%s\n", t * 0.2, $2}' \
        "/proc/$server_pid/status" >>"$rss" 2>/dev/null || true
      i=$((i + 1))
      sleep 0.2
    done
  ) &
  sampler_pid=$!
  "$bin/dlc_client" status --server "127.0.0.1:$server_port" --key-file "$server_key" \
    >"$dir/status_before.txt"
  rc=0
  "$bin/dlc_replay" --server "127.0.0.1:$server_port" --key-file "$server_key" --log "$log_file" \
    --rate max --concurrency "$k" --repeat "$repeat" --no-plot --out "$dir" >/dev/null || rc=$?
  kill "$sampler_pid" 2>/dev/null || true
  wait "$sampler_pid" 2>/dev/null || true
  sampler_pid=""
  if ! kill -0 "$server_pid" 2>/dev/null; then
    echo "load_benchmark: dlc_server died at K = $k" >&2
    exit 1
  fi
  "$bin/dlc_client" status --server "127.0.0.1:$server_port" --key-file "$server_key" \
    >"$dir/status_after.txt"
  echo "K=$k: dlc_replay exit $rc; $(sed -n 's/^answered *//p' "$dir/summary.txt")"
done
echo "load_benchmark: machine load average at end $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/python3 scripts/load_report.py "$out" "$deadline" "$queue" "${runs[@]}" | tee "$out/load.md"
stop_loopback_server
echo "load_benchmark: dlc_server exited with status $server_rc"
[ "$server_rc" -eq 0 ]
