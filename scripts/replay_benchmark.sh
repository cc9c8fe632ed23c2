#!/usr/bin/env bash
# Replay benchmark of a request log: starts dlc_server on loopback (shipped library loaded, an
# ephemeral port, a fresh key file in a temporary directory, as scripts/demo.sh), replays the log
# with dlc_replay --rate max --repeat R until at least N requests (default 10000) were sent, samples
# the server's resident memory (VmRSS of /proc/PID/status) every few seconds, then prints the
# server's status and stops it.
# Usage: scripts/replay_benchmark.sh [LOG] [N] [OUT]
#   LOG default library_data/recordings/sample.dlcrec, OUT default out/replay_benchmark
# Extra dlc_server flags: DLC_BENCH_SERVER_FLAGS; extra dlc_replay flags: DLC_BENCH_REPLAY_FLAGS;
# RSS sample period: DLC_BENCH_RSS_PERIOD (s, default 5).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bin=build/bin
log_file="${1:-library_data/recordings/sample.dlcrec}"
want="${2:-10000}"
out="${3:-out/replay_benchmark}"
period="${DLC_BENCH_RSS_PERIOD:-5}"
mkdir -p "$out"
run_dir="$(mktemp -d "${TMPDIR:-/tmp}/dlc_bench.XXXXXX")"
key="$run_dir/psk.key"
log="$out/server.log"
server_pid=""
sampler_pid=""

cleanup() {
  if [ -n "$sampler_pid" ]; then kill "$sampler_pid" 2>/dev/null || true; wait "$sampler_pid" 2>/dev/null || true; fi
  if [ -n "$server_pid" ] && kill -0 "$server_pid" 2>/dev/null; then
    kill -TERM "$server_pid" 2>/dev/null || true
    wait "$server_pid" 2>/dev/null || true
  fi
  rm -rf "$run_dir"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# shellcheck disable=SC2086
"$bin/dlc_server" --bind 127.0.0.1 --port 0 --key-file "$key" ${DLC_BENCH_SERVER_FLAGS:-} 2>"$log" &
server_pid=$!
port=""
for _ in $(seq 1 200); do
  port="$(sed -n 's/^dlc_server: listening on 127\.0\.0\.1:\([0-9]*\) .*/\1/p' "$log")"
  [ -n "$port" ] && break
  kill -0 "$server_pid" 2>/dev/null || { cat "$log" >&2; exit 1; }
  sleep 0.1
done
[ -n "$port" ] || { echo "replay_benchmark: dlc_server did not start" >&2; cat "$log" >&2; exit 1; }
"$bin/dlc_client" status --server "127.0.0.1:$port" --key-file "$key" --timeout-ms 2000 >/dev/null
grep -m1 'pre-motion library' "$log" || true

# Requests in the log: one varint-delimited record each (proto/README.md, "Request log").
records="$(/usr/bin/python3 - "$log_file" <<'EOF'
import sys
data = open(sys.argv[1], 'rb').read()
i = n = 0
while i < len(data):
    length = shift = 0
    while True:
        b = data[i]; i += 1
        length |= (b & 0x7F) << shift; shift += 7
        if b < 0x80: break
    i += length; n += 1
print(n)
EOF
)"
repeat=$(( (want + records - 1) / records ))
echo "replay_benchmark: $records requests in $log_file, --repeat $repeat -> $((records * repeat)) requests"

rss="$out/rss.csv"
echo "t_s,vmrss_kb,vmhwm_kb" >"$rss"
(
  t0=$(date +%s)
  while kill -0 "$server_pid" 2>/dev/null; do
    awk -v t="$(( $(date +%s) - t0 ))" '/^VmRSS:/ {r=$2} /^VmHWM:/ {h=$2} END {if (r) print t "," r "," h}' \
      "/proc/$server_pid/status" >>"$rss" 2>/dev/null || true
    sleep "$period"
  done
) &
sampler_pid=$!

rc=0
# shellcheck disable=SC2086
"$bin/dlc_replay" --server "127.0.0.1:$port" --key-file "$key" --log "$log_file" --rate max \
  --repeat "$repeat" --out "$out" ${DLC_BENCH_REPLAY_FLAGS:-} || rc=$?
"$bin/dlc_client" status --server "127.0.0.1:$port" --key-file "$key" --timeout-ms 2000 \
  | tee "$out/server_status.txt" || true
kill "$sampler_pid" 2>/dev/null || true
wait "$sampler_pid" 2>/dev/null || true
sampler_pid=""
awk -F, 'NR == 2 {first = $2} NR > 1 {n++; last = $2; if ($2 > max) max = $2; if (min == "" || $2 < min) min = $2}
  END {printf "server RSS      %d samples: first %.1f MB, min %.1f MB, max %.1f MB, last %.1f MB (%s)\n",
       n, first / 1024, min / 1024, max / 1024, last / 1024, FILENAME}' "$rss" | tee -a "$out/summary.txt"
server_rc=0
kill -TERM "$server_pid"
wait "$server_pid" || server_rc=$?
server_pid=""
echo "replay_benchmark: dlc_server exited with status $server_rc; dlc_replay with $rc"
exit "$rc"
