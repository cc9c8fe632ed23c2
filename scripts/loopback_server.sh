# Sourced by scripts that need a running dlc_server on loopback (demo.sh, robot_build_check.sh):
#   start_loopback_server BIN_DIR LOG KEY [dlc_server flags...]
# starts BIN_DIR/dlc_server on 127.0.0.1 with an ephemeral port and the key file KEY (created when
# missing), waits until it answers a status request, and sets LOOPBACK_PORT and LOOPBACK_PID;
# on failure it prints why (with the log) and exits 1.
#   stop_loopback_server   SIGTERM and wait; returns the server's exit status.
LOOPBACK_PORT=""
LOOPBACK_PID=""

loopback_server_failed() {
  echo "$(basename "$0"): dlc_server did not start: $1" >&2
  if [ -s "$2" ]; then
    echo "$(basename "$0"): its log ($2):" >&2
    sed 's/^/  /' "$2" >&2
  fi
  exit 1
}

start_loopback_server() {
  local bin="$1" log="$2" key="$3"
  shift 3
  "$bin/dlc_server" --bind 127.0.0.1 --port 0 --key-file "$key" "$@" 2>"$log" &
  LOOPBACK_PID=$!
  LOOPBACK_PORT=""
  local _
  for _ in $(seq 1 200); do  # up to 20 s for the data files and the library to load
    LOOPBACK_PORT="$(sed -n 's/^dlc_server: listening on 127\.0\.0\.1:\([0-9]*\) .*/\1/p' "$log")"
    [ -n "$LOOPBACK_PORT" ] && break
    if ! kill -0 "$LOOPBACK_PID" 2>/dev/null; then
      local rc=0
      wait "$LOOPBACK_PID" || rc=$?
      LOOPBACK_PID=""
      loopback_server_failed "it exited with status $rc" "$log"
    fi
    sleep 0.1
  done
  [ -n "$LOOPBACK_PORT" ] || loopback_server_failed "no 'listening' line after 20 s" "$log"
  for _ in $(seq 1 20); do
    if "$bin/dlc_client" status --server "127.0.0.1:$LOOPBACK_PORT" --key-file "$key" \
      --timeout-ms 500 >/dev/null 2>&1; then
      return 0
    fi
    kill -0 "$LOOPBACK_PID" 2>/dev/null ||
      loopback_server_failed "it exited after binding 127.0.0.1:$LOOPBACK_PORT" "$log"
  done
  loopback_server_failed "no answer to a status request on 127.0.0.1:$LOOPBACK_PORT" "$log"
}

stop_loopback_server() {
  local rc=0
  if [ -n "$LOOPBACK_PID" ] && kill -0 "$LOOPBACK_PID" 2>/dev/null; then
    kill -TERM "$LOOPBACK_PID" 2>/dev/null || true
    wait "$LOOPBACK_PID" || rc=$?
  fi
  LOOPBACK_PID=""
  return "$rc"
}
