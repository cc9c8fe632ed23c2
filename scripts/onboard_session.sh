#!/usr/bin/env bash
# One session of the robot computer's program against the simulated robot, all on loopback:
# dlc_server (planning), `dlc_sim serve` (the Mini Cheetah in MuJoCo, lying on the floor at the
# start) and dlc_onboard (stands it up and runs the script's jumps at 500 Hz). Prints the jumps as
# dlc_onboard reports them and the simulator's ground truth (truth.json) at the end.
#   scripts/onboard_session.sh [--script FILE] [--lockstep] [--seed S] [--out DIR]
#                              [--sim-flags "dlc_sim serve flags"] [--server HOST:PORT --key-file K]
# Defaults: library_data/sessions/six_jumps.json, real time, seed 1, out/onboard. With --server
# it uses that dlc_server instead of starting one. Exit status: dlc_onboard's.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bin=build/bin
script=library_data/sessions/six_jumps.json
mode=""
seed=1
out=out/onboard
sim_flags=""
server=""
key=""
while [ $# -gt 0 ]; do
  case "$1" in
    --script) script="${2:?--script needs a file}"; shift 2 ;;
    --lockstep) mode="--lockstep"; shift ;;
    --seed) seed="${2:?--seed needs a number}"; shift 2 ;;
    --out) out="${2:?--out needs a directory}"; shift 2 ;;
    --sim-flags) sim_flags="${2?--sim-flags needs flags}"; shift 2 ;;
    --server) server="${2:?--server needs HOST:PORT}"; shift 2 ;;
    --key-file) key="${2:?--key-file needs a file}"; shift 2 ;;
    -h | --help) sed -n '2,9p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "onboard_session.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[ -f "$script" ] || { echo "onboard_session.sh: no script $script" >&2; exit 2; }
if [ -n "$server" ] && [ -z "$key" ]; then
  echo "onboard_session.sh: --server needs --key-file" >&2
  exit 2
fi
mkdir -p "$out"
run_dir="$(mktemp -d "$out/.run.XXXXXX")"
sim_pid=""
own_server=0
# shellcheck source=scripts/loopback_server.sh
. scripts/loopback_server.sh
cleanup() {
  [ -z "$sim_pid" ] || kill "$sim_pid" 2>/dev/null || true
  [ "$own_server" = 0 ] || stop_loopback_server >/dev/null 2>&1 || true
  rm -rf "$run_dir"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

if [ -z "$server" ]; then
  key="$run_dir/psk.key"
  start_loopback_server "$bin" "$out/server.log" "$key"
  own_server=1
  server="127.0.0.1:$LOOPBACK_PORT"
fi
# shellcheck disable=SC2086  # the extra flags are meant to split
"$bin/dlc_sim" serve --port 0 --out "$out/sim" --seed "$seed" $mode $sim_flags \
  >"$out/sim.log" 2>&1 &
sim_pid=$!
sim_port=""
for _ in $(seq 1 200); do
  sim_port="$(sed -n 's/^dlc_sim serve: listening on 127\.0\.0\.1:\([0-9]*\) .*/\1/p' "$out/sim.log")"
  [ -n "$sim_port" ] && break
  kill -0 "$sim_pid" 2>/dev/null || { cat "$out/sim.log" >&2; exit 1; }
  sleep 0.1
done
[ -n "$sim_port" ] || { echo "onboard_session.sh: dlc_sim serve did not start" >&2; exit 1; }

rc=0
"$bin/dlc_onboard" --robot "sim:127.0.0.1:$sim_port" --server "$server" --key-file "$key" \
  --script "$script" --out "$out" --force || rc=$?
kill -TERM "$sim_pid"
wait "$sim_pid" || true
sim_pid=""
/usr/bin/python3 - "$out/sim/truth.json" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))
tds = t["touchdowns"]
f = t["final"]
print("truth           %d of %d touchdowns landed, %d resets, final %s at (%.3f, %.3f) m" % (
    sum(d["landed"] for d in tds), len(tds), t["resets"],
    "standing" if f["standing"] else "NOT standing", f["base_pos"][0], f["base_pos"][1]))
PY
echo "files           $out/session.json, $out/sim/truth.json"
exit "$rc"
