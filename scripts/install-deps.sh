#!/usr/bin/env bash
# Installs every Debian 12 package GridFuse needs to build, test and benchmark.
set -euo pipefail
packages=(
  cmake ninja-build g++ pkg-config python3
  libboost-dev libeigen3-dev libyaml-cpp-dev libopencv-dev
  libcli11-dev nlohmann-json3-dev libfmt-dev libpng-dev libdeflate-dev libcairo2-dev
  fonts-dejavu-core
  libgtest-dev libgmock-dev libbenchmark-dev
  libmrpt-maps-dev libmrpt-obs-dev
  librosbag-storage-dev pluginlib-dev libclass-loader-dev librcpputils-dev libament-index-cpp-dev
  python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib
  libsqlite3-dev sqlite3 slurm-wlm munge
  libroscpp-dev libnav-msgs-dev libsensor-msgs-dev libtf2-msgs-dev
  python3-rosmaster python3-rostopic python3-roslaunch rosout python3-rosbag python3-nav-msgs
  python3-geometry-msgs
  clang-format clang-tidy
  chromium
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm for the live-view test (Foxglove's client from the npm registry); a machine that
# already has both (Debian's or another packaging of them) keeps its own.
if ! command -v node > /dev/null || ! command -v npm > /dev/null; then missing+=(nodejs npm); fi
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
