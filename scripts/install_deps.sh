#!/usr/bin/env bash
# Installs the Debian 12 packages the project builds with, only those that are missing.
# Used by ./dlc and by the Dockerfiles, so a machine and an image get the same set.
#   scripts/install_deps.sh           installs what is missing (the whole project)
#   scripts/install_deps.sh --robot   only what the robot computer's build needs (./dlc robot)
#   scripts/install_deps.sh --check [--robot]   lists what is missing, installs nothing (exit 1 if any)
set -euo pipefail
check_only=0
robot_only=0
for arg in "$@"; do
  case "$arg" in
    --check) check_only=1 ;;
    --robot) robot_only=1 ;;
    *) echo "usage: scripts/install_deps.sh [--check] [--robot]" >&2; exit 2 ;;
  esac
done
# The robot computer: protocol (libsodium tags), protobuf schema, Asio (header-only Boost), the
# command line and plan files; `time` reports the build's memory use.
packages=(
  build-essential cmake ca-certificates pkg-config
  libprotobuf-dev protobuf-compiler libsodium-dev libboost-dev libcli11-dev nlohmann-json3-dev
  time
)
if [ "$robot_only" = 0 ]; then
  packages+=(
    # planner and server: Eigen, YAML data files; tests: Catch2 and the format and tidy gates
    libeigen3-dev libyaml-cpp-dev catch2 clang-format clang-tidy
    # simulator: MuJoCo (its CMake config wants qhull and OpenGL headers), EGL offscreen, PNG
    libmujoco-dev libqhull-dev libgl-dev libopengl-dev libegl-dev libegl-mesa0 libgl1-mesa-dri
    libpng-dev
    # pictures: Debian's Python with matplotlib
    python3 python3-matplotlib python3-numpy python3-yaml
  )
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
if [ "$check_only" = 1 ]; then
  echo "missing: ${missing[*]}"
  exit 1
fi
echo "installing: ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
