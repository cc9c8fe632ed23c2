#!/usr/bin/env bash
# Security probe (RELIABILITY.md, "Security"): starts dlc_server on loopback, runs
# dlc_security_probe against it (wrong key, flipped bits, replays, spoofed sender ids, truncated,
# oversized and random datagrams) and records the server's status afterwards.
# Usage: scripts/security_probe.sh [GARBAGE_DATAGRAMS] [OUT]   (default 20000, out/security_probe)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bin=build/bin
garbage="${1:-20000}"
out="${2:-out/security_probe}"
mkdir -p "$out"
# shellcheck source=scripts/lib/loopback_server.sh
. scripts/lib/loopback_server.sh
trap stop_loopback_server EXIT
trap 'exit 130' INT TERM
start_loopback_server "$out/server.log"
rc=0
"$bin/dlc_security_probe" --server "127.0.0.1:$server_port" --key-file "$server_key" \
  --garbage "$garbage" --out "$out" || rc=$?
"$bin/dlc_client" status --server "127.0.0.1:$server_port" --key-file "$server_key" \
  | tee "$out/server_status.txt" || true
stop_loopback_server
echo "security_probe: dlc_server exited with status $server_rc; dlc_security_probe with $rc"
[ "$server_rc" -eq 0 ] || exit 1
exit "$rc"
