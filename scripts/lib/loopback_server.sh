# Sourced by the reliability scripts: starts build/bin/dlc_server on 127.0.0.1 (an ephemeral
# port, a fresh key file that the server creates in a temporary directory) and stops it.
#   start_loopback_server LOG [dlc_server flags...]   sets server_pid, server_port, server_key
#   stop_loopback_server                              SIGTERM, wait; sets server_rc
# The caller sets bin (the binaries' directory) and calls stop_loopback_server on exit.
server_pid=""
server_port=""
server_rc=0
server_run_dir="$(mktemp -d "${TMPDIR:-/tmp}/dlc_server.XXXXXX")"
server_key="$server_run_dir/psk.key"

start_loopback_server() {
  local log="$1"
  shift
  "$bin/dlc_server" --bind 127.0.0.1 --port 0 --key-file "$server_key" "$@" 2>"$log" &
  server_pid=$!
  for _ in $(seq 1 300); do
    server_port="$(sed -n 's/^dlc_server: listening on 127\.0\.0\.1:\([0-9]*\) .*/\1/p' "$log")"
    [ -n "$server_port" ] && break
    if ! kill -0 "$server_pid" 2>/dev/null; then
      echo "dlc_server did not start:" >&2
      cat "$log" >&2
      server_pid=""
      return 1
    fi
    sleep 0.1
  done
  if [ -z "$server_port" ]; then
    echo "dlc_server did not start listening within 30 s:" >&2
    cat "$log" >&2
    return 1
  fi
  "$bin/dlc_client" status --server "127.0.0.1:$server_port" --key-file "$server_key" \
    --timeout-ms 3000 >/dev/null
}

stop_loopback_server() {
  if [ -n "$server_pid" ] && kill -0 "$server_pid" 2>/dev/null; then
    kill -TERM "$server_pid" 2>/dev/null || true
    server_rc=0
    wait "$server_pid" || server_rc=$?
  fi
  server_pid=""
  rm -rf "$server_run_dir"
}
