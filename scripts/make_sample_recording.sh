#!/usr/bin/env bash
# Makes library_data/recordings/sample.dlcrec, a request log (proto/README.md, "Request log") for
# dlc_replay: starts dlc_server on loopback (an ephemeral port, a fresh key file in a temporary
# directory, as scripts/demo.sh), sends one `dlc_client plan --record` request for every catalogue
# motion at its default target (platform motions on their own terrain) and three more per motion
# at other targets inside the motion's range (docs/motions.md) with seeds 1-3, then stops the
# server. The log is written to a temporary file and moved into place at the end, so an aborted
# run leaves the previous recording untouched.
# Usage: scripts/make_sample_recording.sh [OUTPUT]   (default library_data/recordings/sample.dlcrec)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bin=build/bin
dest="${1:-library_data/recordings/sample.dlcrec}"
mkdir -p "$(dirname "$dest")"
run_dir="$(mktemp -d "${TMPDIR:-/tmp}/dlc_recording.XXXXXX")"  # mode 0700: key, log, partial output
key="$run_dir/psk.key"
log="$run_dir/server.log"
partial="$run_dir/sample.dlcrec"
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
  echo "make_sample_recording: dlc_server did not start: $1" >&2
  [ -s "$log" ] && sed 's/^/  /' "$log" >&2
  exit 1
}

"$bin/dlc_server" --bind 127.0.0.1 --port 0 --key-file "$key" 2>"$log" &
server_pid=$!
port=""
for _ in $(seq 1 200); do  # up to 20 s for the data files and the library to load
  port="$(sed -n 's/^dlc_server: listening on 127\.0\.0\.1:\([0-9]*\) .*/\1/p' "$log")"
  [ -n "$port" ] && break
  kill -0 "$server_pid" 2>/dev/null || fail_start "it exited"
  sleep 0.1
done
[ -n "$port" ] || fail_start "no 'listening' line after 20 s"
"$bin/dlc_client" status --server "127.0.0.1:$port" --key-file "$key" --timeout-ms 2000 \
  >/dev/null || fail_start "no answer to a status request on 127.0.0.1:$port"
echo "make_sample_recording: dlc_server on 127.0.0.1:$port (pid $server_pid)"

# Three other targets per motion (flags as dlc_plan's; an explicit z is a world height, so the
# platform motions' z is the landing ground plus the range above it: desk 0.3 m, platform -0.3 m).
varied() {
  case "$1" in
    front_jump)        printf '%s\n' "--x 0.3 --z 0.25" "--x 0.5 --z 0.3" "--x 0.7 --z 0.28" ;;
    rear_jump)         printf '%s\n' "--x -0.2 --z 0.25" "--x -0.3 --z 0.3" "--x -0.45 --z 0.27" ;;
    vertical_jump)     printf '%s\n' "--apex 0.5" "--z 0.3 --apex 0.7" "--z 0.22 --apex 0.45" ;;
    backflip)          printf '%s\n' "--x -0.2" "--x 0.0 --z 0.27" "--x -0.1 --z 0.22" ;;
    two_leg_jump)      printf '%s\n' "--x -0.1 --z 0.45" "--x 0.1 --z 0.5" "--x 0.0 --z 0.42" ;;
    side_jump)         printf '%s\n' "--y 0.2" "--y -0.3 --z 0.3" "--y 0.35 --z 0.25" ;;
    side_flip)         printf '%s\n' "--y 0.2" "--y -0.1" "--y 0.0 --z 0.28" ;;
    desk_jump)         printf '%s\n' "--x 0.6 --z 0.56" "--x 0.7 --z 0.6" "--x 0.65 --z 0.58" ;;
    platform_backflip) printf '%s\n' "--x -0.5 --z -0.05" "--x -0.56 --z -0.04" "--x -0.52 --z -0.02" ;;
    window_jump)       printf '%s\n' "--x 1.21 --z 0.27" "--x 1.24" "--x 1.28 --z 0.28" ;;
    *) ;;  # a motion added to the catalogue later: its default target only
  esac
}

mapfile -t motions < <("$bin/dlc_plan" --list-motions | awk 'NF {print $1}')
[ "${#motions[@]}" -gt 0 ] || { echo "make_sample_recording: no motions listed" >&2; exit 1; }
n=0
bad=0
send() {  # motion, extra flags (split on purpose)
  local motion="$1" rc=0
  shift
  # shellcheck disable=SC2068
  "$bin/dlc_client" plan --server "127.0.0.1:$port" --key-file "$key" --motion "$motion" $@ \
    --deadline-ms 5000 --record "$partial" >"$run_dir/last.txt" 2>&1 || rc=$?
  n=$((n + 1))
  local status
  status="$(sed -n 's/^status  *//p' "$run_dir/last.txt" | head -1)"
  printf '  %-18s %-28s exit %d  %s\n' "$motion" "${*:-(default target)}" "$rc" "$status"
  # 0 feasible, 3 best effort; 2 (bad request) or 4 (no answer) would make a poor sample.
  if [ "$rc" != 0 ] && [ "$rc" != 3 ]; then bad=$((bad + 1)); sed 's/^/    /' "$run_dir/last.txt" >&2; fi
}
for m in "${motions[@]}"; do
  send "$m"
  seed=1
  while IFS= read -r flags; do
    [ -n "$flags" ] || continue
    send "$m" $flags --seed "$seed"
    seed=$((seed + 1))
  done < <(varied "$m")
done

server_rc=0
kill -TERM "$server_pid"
wait "$server_pid" || server_rc=$?
server_pid=""
[ "$server_rc" = 0 ] || { echo "make_sample_recording: dlc_server exited with $server_rc" >&2; exit 1; }
if [ "$bad" != 0 ]; then
  echo "make_sample_recording: $bad of $n requests were refused or unanswered; $dest not written" >&2
  exit 1
fi
mv -f "$partial" "$dest"
echo "make_sample_recording: $n requests in $dest ($(wc -c <"$dest") bytes)"
