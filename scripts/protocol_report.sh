#!/usr/bin/env bash
# Protocol dlc.v2 measurements for RELIABILITY.md ("Protocol dlc.v2: two robots, AEAD, transport"):
# makes two robot keys with dlc_keys, starts dlc_server --key-dir on loopback (shipped library),
#  1. replays the sample recording with one robot's key (dlc_replay, compact): transport p50/p99,
#     at normal scheduling and with the client's exchange at SCHED_FIFO (the server's I/O thread
#     is, --io-priority 10, as docs/server-and-client.md's transport figures),
#  2. replays it with both robots' keys at once (--concurrency 2, a client per key), then reads the
#     server's per-robot counters (dlc_client status),
#  3. times the AEAD per plan without the network (dlc_transport_bench --encoding compact:
#     seal_all = encrypting every chunk on the server, open_all = decrypting them on the robot),
#  4. runs the security probe (scripts/security_probe.sh) and the fault campaign's loss mixes
#     (scripts/fault_campaign.sh with --only loss) unless DLC_REPORT_QUICK=1,
# and writes the figures, stamped with commit, date, machine and the commands, to OUT/report.md
# and into RELIABILITY.md between its protocol-report markers (nothing there is edited by hand).
# Usage: scripts/protocol_report.sh [REPEAT] [OUT]   (default 5 passes of the 41-request log,
#        out/protocol_report). Environment: DLC_REPORT_QUICK=1 skips step 4,
#        DLC_REPORT_FAULT_REQUESTS (default 40) requests per fault mix.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bin=build/bin
repeat="${1:-5}"
out="${2:-out/protocol_report}"
fault_requests="${DLC_REPORT_FAULT_REQUESTS:-40}"
log_file=library_data/recordings/sample.dlcrec
mkdir -p "$out"
run_dir="$(mktemp -d "${TMPDIR:-/tmp}/dlc_protocol_report.XXXXXX")"
keys="$run_dir/keys"
server_pid=""
cleanup() {
  if [ -n "$server_pid" ] && kill -0 "$server_pid" 2>/dev/null; then
    kill -TERM "$server_pid" 2>/dev/null || true
    wait "$server_pid" 2>/dev/null || true
  fi
  rm -rf "$run_dir"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

commands=()
run() {  # run CMD...: records the command line, runs it
  commands+=("$*")
  "$@"
}

run "$bin/dlc_keys" add alpha --key-dir "$keys" >/dev/null
run "$bin/dlc_keys" add beta --key-dir "$keys" >/dev/null
server_log="$out/server.log"
# The I/O thread at SCHED_FIFO (as docs/server-and-client.md's transport figures: a woken thread runs at once).
commands+=("$bin/dlc_server --bind 127.0.0.1 --port 0 --key-dir KEYS --io-priority 10")
"$bin/dlc_server" --bind 127.0.0.1 --port 0 --key-dir "$keys" --io-priority 10 2>"$server_log" &
server_pid=$!
port=""
for _ in $(seq 1 300); do
  port="$(sed -n 's/^dlc_server: listening on 127\.0\.0\.1:\([0-9]*\) .*/\1/p' "$server_log")"
  [ -n "$port" ] && break
  kill -0 "$server_pid" 2>/dev/null || { cat "$server_log" >&2; exit 1; }
  sleep 0.1
done
[ -n "$port" ] || { echo "protocol_report: dlc_server did not start" >&2; exit 1; }
server="127.0.0.1:$port"
"$bin/dlc_client" status --server "$server" --key-file "$keys/alpha.key" --timeout-ms 3000 >/dev/null

run "$bin/dlc_replay" --server "$server" --key-file "$keys/alpha.key" --log "$log_file" \
  --rate max --repeat "$repeat" --encoding compact --no-plot --out "$out/one_robot" >/dev/null
run "$bin/dlc_replay" --server "$server" --key-file "$keys/alpha.key" --log "$log_file" \
  --rate max --repeat "$repeat" --encoding compact --realtime-priority 10 --no-plot \
  --out "$out/one_robot_realtime" >/dev/null
run "$bin/dlc_replay" --server "$server" --key-file "$keys/alpha.key" --key-file "$keys/beta.key" \
  --log "$log_file" --rate max --repeat "$repeat" --concurrency 2 --encoding compact --no-plot \
  --out "$out/two_robots" >/dev/null
run "$bin/dlc_client" status --server "$server" --key-file "$keys/beta.key" >"$out/server_status.txt"
kill -TERM "$server_pid"
server_rc=0
wait "$server_pid" || server_rc=$?
server_pid=""
run "$bin/dlc_transport_bench" --encoding compact --runs 20 --out "$out/transport_bench" >/dev/null \
  2>"$out/transport_bench.log"

probe_rc=skipped
fault_rc=skipped
if [ "${DLC_REPORT_QUICK:-0}" != 1 ]; then
  probe_rc=0
  run scripts/security_probe.sh 20000 "$out/security_probe" >"$out/security_probe.log" 2>&1 ||
    probe_rc=$?
  fault_rc=0
  export DLC_CAMPAIGN_FLAGS="--only loss"
  commands+=("DLC_CAMPAIGN_FLAGS=\"--only loss\" scripts/fault_campaign.sh $fault_requests $out/fault_campaign")
  scripts/fault_campaign.sh "$fault_requests" "$out/fault_campaign" >"$out/fault_campaign.log" 2>&1 ||
    fault_rc=$?
fi

commit="$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- . ':!RELIABILITY.md' || echo -dirty)"
{
  echo "Produced by \`scripts/protocol_report.sh $repeat $out\` at commit \`$commit\` on"
  echo "$(date -u '+%Y-%m-%d %H:%M UTC'), $(uname -srm), $(nproc) cores"
  echo "($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); load average at the"
  echo "end $(cut -d' ' -f1-3 /proc/loadavg)). The server exited with status $server_rc."
  echo
  echo "Commands (KEYS: the two-robot key directory made by the first two):"
  echo
  echo '```'
  for c in "${commands[@]}"; do echo "$c" | sed "s|$run_dir|TMP|g"; done
  echo '```'
  echo
  echo "**One robot** (alpha), the sample recording × $repeat, compact trajectories, AEAD on:"
  echo
  echo '```'
  grep -E '^(requests|answered|retransmission|transport ms|compact|machine load)' \
    "$out/one_robot/summary.txt"
  echo '```'
  echo
  echo "The same with the client's exchange at SCHED_FIFO (\`--realtime-priority 10\`):"
  echo
  echo '```'
  grep -E '^(requests|answered|transport ms|scheduling|machine load)' \
    "$out/one_robot_realtime/summary.txt"
  echo '```'
  echo
  echo "**Two robots at once** through one server (alpha and beta, one client each):"
  echo
  echo '```'
  grep -E '^(requests|answered|transport ms|robot )' "$out/two_robots/summary.txt"
  echo '```'
  echo
  echo "The server's per-robot counters afterwards (\`dlc_client status\`):"
  echo
  echo '```'
  grep -E '^(server|requests|robot )' "$out/server_status.txt"
  echo '```'
  echo
  echo "**AEAD cost per plan** (XChaCha20-Poly1305, all chunks of one compact plan; no network):"
  echo
  echo '```'
  grep -E '^(plans|compact  |part|seal_all|open_all|open_reassemble|burst_loopback)' \
    "$out/transport_bench/summary.txt"
  echo '```'
  if [ "$probe_rc" != skipped ]; then
    echo
    echo "**Security probe** (\`scripts/security_probe.sh 20000\`, exit $probe_rc):"
    echo
    sed -n '/^| attack/,/^results in/p' "$out/security_probe/security_probe.md" | grep -v '^results in'
  fi
  if [ "$fault_rc" != skipped ]; then
    echo
    echo "**Fault campaign, loss mixes** (\`DLC_CAMPAIGN_FLAGS=\"--only loss\" scripts/fault_campaign.sh $fault_requests\`, exit $fault_rc):"
    echo
    grep -E '^\|' "$out/fault_campaign/fault_campaign.md"
  fi
} | sed "s|$PWD/||g" >"$out/report.md"

# Into RELIABILITY.md between the markers.
python3 - "$out/report.md" <<'EOF'
import sys
report = open(sys.argv[1]).read()
path = "RELIABILITY.md"
text = open(path).read()
begin, end = "<!-- protocol-report:begin -->\n", "<!-- protocol-report:end -->"
i, j = text.index(begin) + len(begin), text.index(end)
open(path, "w").write(text[:i] + report + text[j:])
EOF
echo "protocol_report: $out/report.md, and RELIABILITY.md updated"
cat "$out/report.md"
