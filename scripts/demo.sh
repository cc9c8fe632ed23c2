#!/usr/bin/env bash
# The main job on the shipped defaults, through the planning service: starts dlc_server on
# loopback (an ephemeral port, a fresh key file it creates in the output directory, so nothing in
# the home directory is touched), waits until it answers a status request, asks it for the demo set
# (dlc_demo --server: every motion at its default target on its default terrain), simulates each
# plan, stops the server (SIGTERM) and draws the pictures.
# Extra dlc_server flags: DLC_DEMO_SERVER_FLAGS (e.g. "--no-library"); extra dlc_demo flags: "$@".
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out=out
bin=build/bin
mkdir -p "$out"
run_dir="$(mktemp -d "$out/.server.XXXXXX")"  # mode 0700: the key file and the server's log
key="$run_dir/psk.key"
log="$out/server.log"
server_pid=""

stop_server() {
  if [ -n "$server_pid" ] && kill -0 "$server_pid" 2>/dev/null; then
    kill -TERM "$server_pid" 2>/dev/null || true
    wait "$server_pid" 2>/dev/null || true
  fi
  server_pid=""
}
cleanup() {
  stop_server
  rm -rf "$run_dir"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

fail_start() {
  echo "demo: dlc_server did not start: $1" >&2
  if [ -s "$log" ]; then
    echo "demo: its log ($log):" >&2
    sed 's/^/  /' "$log" >&2
  fi
  exit 1
}

# shellcheck disable=SC2086  # the extra flags are meant to split
"$bin/dlc_server" --bind 127.0.0.1 --port 0 --key-file "$key" ${DLC_DEMO_SERVER_FLAGS:-} \
  2>"$log" &
server_pid=$!

port=""
for _ in $(seq 1 200); do  # up to 20 s for the data files and the library to load
  port="$(sed -n 's/^dlc_server: listening on 127\.0\.0\.1:\([0-9]*\) .*/\1/p' "$log")"
  [ -n "$port" ] && break
  if ! kill -0 "$server_pid" 2>/dev/null; then
    rc=0
    wait "$server_pid" || rc=$?
    server_pid=""
    fail_start "it exited with status $rc"
  fi
  sleep 0.1
done
[ -n "$port" ] || fail_start "no 'listening' line after 20 s"
answered=0
for _ in $(seq 1 20); do
  if "$bin/dlc_client" status --server "127.0.0.1:$port" --key-file "$key" --timeout-ms 500 \
    >/dev/null 2>&1; then
    answered=1
    break
  fi
  kill -0 "$server_pid" 2>/dev/null || fail_start "it exited after binding 127.0.0.1:$port"
done
[ "$answered" = 1 ] || fail_start "no answer to a status request on 127.0.0.1:$port"
echo "demo: dlc_server on 127.0.0.1:$port (pid $server_pid, log $log)"

status=0
"$bin/dlc_demo" --server "127.0.0.1:$port" --key-file "$key" --out "$out" "$@" || status=$?

peak_rss="$(awk '/^VmHWM:/ {printf "%.1f MB", $2 / 1024}' "/proc/$server_pid/status" 2>/dev/null || true)"
server_rc=0
kill -TERM "$server_pid"
wait "$server_pid" || server_rc=$?
server_pid=""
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
  done
  scripts/plots/plot_cspace.py -o "$out/pictures/cspace.png" >/dev/null
  echo "pictures: $out/pictures/*_plan.png (path, joints, torques), $out/pictures/cspace.png," \
       "$out/sim/*/filmstrip.png (simulated jumps)"
fi
exit "$status"
