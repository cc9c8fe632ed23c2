#!/usr/bin/env bash
# The robot-only build as a test (ctest robot_only_build): builds it with scripts/robot_build.sh
# in WORK, measures one real request against this build's dlc_server on loopback, and checks
# that the robot build holds only the robot programs, links none of the planner's or simulator's
# libraries, and refuses --execute sim with exit 2.
#   scripts/robot_build_check.sh BIN_DIR WORK
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${1:?usage: robot_build_check.sh BIN_DIR WORK}"
work="${2:?usage: robot_build_check.sh BIN_DIR WORK}"
mkdir -p "$work"
run_dir="$(mktemp -d "$work/.server.XXXXXX")"
# shellcheck source=scripts/loopback_server.sh
. "$root/scripts/loopback_server.sh"
trap 'stop_loopback_server || true; rm -rf "$run_dir"' EXIT
start_loopback_server "$bin" "$run_dir/server.log" "$run_dir/psk.key"

fail() {
  echo "robot_build_check: $1" >&2
  exit 1
}
"$root/scripts/robot_build.sh" --no-deps --build-dir "$work/build" \
  --server "127.0.0.1:$LOOPBACK_PORT" --key-file "$run_dir/psk.key"
robot_bin="$work/build/bin"
programs="$(cd "$robot_bin" && ls)"
[ "$programs" = "$(printf 'dlc_client\ndlc_onboard\ndlc_replay')" ] ||
  fail "the robot build's bin holds other than dlc_client, dlc_onboard and dlc_replay: $programs"
for program in dlc_client dlc_replay dlc_onboard; do
  if ldd "$robot_bin/$program" | grep -Ei 'mujoco|yaml|libGL|libEGL|libpng'; then
    fail "$program links a library the robot computer does not need"
  fi
done
grep -q '^DLC_ROBOT_ONLY:BOOL=ON$' "$work/build/CMakeCache.txt" || fail "not configured robot-only"
rc=0
message="$("$robot_bin/dlc_client" plan --server "127.0.0.1:$LOOPBACK_PORT" \
  --key-file "$run_dir/psk.key" --motion front_jump --execute sim --out "$run_dir/p.json" 2>&1)" ||
  rc=$?
[ "$rc" = 2 ] || fail "--execute sim in the robot build exited $rc, not 2: $message"
echo "robot_build_check: ok (--execute sim refused: $message)"
