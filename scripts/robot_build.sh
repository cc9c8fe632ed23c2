#!/usr/bin/env bash
# The robot computer's build (./dlc robot): installs only the packages it needs
# (scripts/install_deps.sh --robot), configures with DLC_ROBOT_ONLY=ON — Eigen, yaml-cpp, MuJoCo,
# OpenGL and PNG are not looked for, and the configure step fails if anything asks for them —
# builds dlc_client, dlc_replay and dlc_onboard, and reports their size, shared libraries and
# memory use.
#   scripts/robot_build.sh [--build-dir DIR] [--no-deps] [--server HOST:PORT --key-file KEY]
# With --server, the memory use is measured on one real request (front_jump, --execute dry-run);
# without, on `dlc_client --version`.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$root/build-robot"
deps=1
server=""
key=""
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir="${2:?--build-dir needs a directory}"; shift 2 ;;
    --no-deps) deps=0; shift ;;
    --server) server="${2:?--server needs HOST:PORT}"; shift 2 ;;
    --key-file) key="${2:?--key-file needs a file}"; shift 2 ;;
    -h | --help) sed -n '2,9p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "robot_build.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
if [ -n "$server" ] && [ -z "$key" ]; then
  echo "robot_build.sh: --server needs --key-file (the server's key, copied to this computer)" >&2
  exit 2
fi
[ "$deps" = 0 ] || "$root/scripts/install_deps.sh" --robot
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DDLC_ROBOT_ONLY=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_Eigen3=ON -DCMAKE_DISABLE_FIND_PACKAGE_yaml-cpp=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_mujoco=ON -DCMAKE_DISABLE_FIND_PACKAGE_OpenGL=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_PNG=ON >/dev/null
cmake --build "$build_dir" -j "$(nproc 2>/dev/null || echo 2)" --target dlc_client dlc_replay dlc_onboard
bin="$build_dir/bin"
echo "robot build in $build_dir/bin:"
for program in dlc_client dlc_replay dlc_onboard; do
  size="$(stat -c %s "$bin/$program")"
  libs="$(ldd "$bin/$program" | awk '$1 !~ /^\/|linux-vdso/ {sub(/\.so.*/, "", $1); printf "%s ", $1}')"
  awk -v p="$program" -v s="$size" -v l="$libs" \
    'BEGIN { printf "  %-11s %5.1f MB  shared libraries: %s\n", p, s / 1048576, l }'
done
command=("$bin/dlc_client" --version)
what="dlc_client --version"
if [ -n "$server" ]; then
  command=("$bin/dlc_client" plan --server "$server" --key-file "$key" --motion front_jump
    --execute dry-run)
  what="one front_jump request to $server"
fi
rss_file="$(mktemp)"
rc=0
/usr/bin/time -o "$rss_file" -f '%M' "${command[@]}" >/dev/null || rc=$?
rss_kb="$(tail -n 1 "$rss_file")"
rm -f "$rss_file"
if [ "$rc" != 0 ]; then
  echo "robot_build.sh: $what failed (exit $rc)" >&2
  exit 1
fi
awk -v w="$what" -v k="$rss_kb" 'BEGIN { printf "  peak RSS of %s: %.1f MB\n", w, k / 1024 }'
