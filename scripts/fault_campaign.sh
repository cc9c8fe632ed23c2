#!/usr/bin/env bash
# Fault-injection campaign (RELIABILITY.md, "Fault injection"): starts dlc_server on loopback with
# the shipped library, then dlc_fault_campaign sends plan requests through its in-process
# dlc_fault_proxy under each fault mix and compares every accepted plan with the reference.
# Usage: scripts/fault_campaign.sh [REQUESTS_PER_MIX] [OUT]   (default 40, out/fault_campaign)
# Extra dlc_fault_campaign flags: DLC_CAMPAIGN_FLAGS.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bin=build/bin
requests="${1:-40}"
out="${2:-out/fault_campaign}"
mkdir -p "$out"
# shellcheck source=scripts/lib/loopback_server.sh
. scripts/lib/loopback_server.sh
trap stop_loopback_server EXIT
trap 'exit 130' INT TERM
start_loopback_server "$out/server.log"
rc=0
# shellcheck disable=SC2086
"$bin/dlc_fault_campaign" --server "127.0.0.1:$server_port" --key-file "$server_key" \
  --requests "$requests" --out "$out" ${DLC_CAMPAIGN_FLAGS:-} || rc=$?
"$bin/dlc_client" status --server "127.0.0.1:$server_port" --key-file "$server_key" \
  >"$out/server_status.txt" || true
stop_loopback_server
echo "fault_campaign: dlc_server exited with status $server_rc; dlc_fault_campaign with $rc"
[ "$server_rc" -eq 0 ] || exit 1
exit "$rc"
