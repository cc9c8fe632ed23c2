#!/usr/bin/env bash
# The main job on the shipped defaults, through the planning service: starts dlc_server on
# loopback (an ephemeral port, a fresh key file it creates in the output directory, so nothing in
# the home directory is touched), waits until it answers a status request, asks it for the demo set
# (dlc_demo --server: every motion at its default target on its default terrain), simulates each
# plan, runs a short dlc_onboard session (scripts/onboard_session.sh), stops the server (SIGTERM)
# and draws the pictures.
# Extra dlc_server flags: DLC_DEMO_SERVER_FLAGS (e.g. "--no-library"); extra dlc_demo flags: "$@".
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out=out
bin=build/bin
mkdir -p "$out"
run_dir="$(mktemp -d "$out/.server.XXXXXX")"  # mode 0700: the key file and the server's log
key="$run_dir/psk.key"
log="$out/server.log"
# shellcheck source=scripts/loopback_server.sh
. scripts/loopback_server.sh
cleanup() {
  stop_loopback_server || true
  rm -rf "$run_dir"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# shellcheck disable=SC2086  # the extra flags are meant to split
start_loopback_server "$bin" "$log" "$key" ${DLC_DEMO_SERVER_FLAGS:-}
port="$LOOPBACK_PORT"
server_pid="$LOOPBACK_PID"
echo "demo: dlc_server on 127.0.0.1:$port (pid $server_pid, log $log)"

status=0
"$bin/dlc_demo" --server "127.0.0.1:$port" --key-file "$key" --out "$out" "$@" || status=$?

# Then the robot computer's program for a short session: the simulated robot starts lying on the
# floor, stands up and does three jumps planned by the same server (docs/onboard.md).
if [ "$status" = 0 ] && [ -x "$bin/dlc_sim" ]; then
  echo "demo: a dlc_onboard session (three jumps, lock-step simulation)"
  scripts/onboard_session.sh --lockstep --script library_data/sessions/three_jumps.json \
    --server "127.0.0.1:$port" --key-file "$key" --out "$out/onboard" || status=$?
fi

peak_rss="$(awk '/^VmHWM:/ {printf "%.1f MB", $2 / 1024}' "/proc/$server_pid/status" 2>/dev/null || true)"
server_rc=0
stop_loopback_server || server_rc=$?
if [ "$server_rc" != 0 ]; then
  echo "demo: dlc_server exited with status $server_rc on SIGTERM (log $log)" >&2
  [ "$status" != 0 ] || status=1
else
  served="$(grep -m1 -o 'plan requests [0-9]*, solves [0-9]*' "$log" || true)"
  echo "demo: dlc_server stopped cleanly (${served:-no metrics}; peak RSS ${peak_rss:-unknown})"
fi

if [ -x /usr/bin/python3 ] && /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  mkdir -p "$out/pictures"
  for plan in "$out"/plans/*.json; do
    name="$(basename "$plan" .json)"
    scripts/plots/plot_plan.py "$plan" -o "$out/pictures/${name}_plan.png" >/dev/null
    if [ -f "$out/sim/$name/result.json" ]; then
      scripts/plots/plot_sim_vs_plan.py "$plan" "$out/sim/$name/result.json" \
        -o "$out/pictures/${name}_sim_vs_plan.png" >/dev/null
    fi
  done
  scripts/plots/plot_cspace.py -o "$out/pictures/cspace.png" >/dev/null
  echo "pictures: $out/pictures/*_plan.png (path in the terrain, joints, torques)," \
       "$out/pictures/*_sim_vs_plan.png (planned against simulated), $out/pictures/cspace.png," \
       "$out/sim/*/filmstrip.png (simulated jumps)"
fi
exit "$status"
