#!/usr/bin/env bash
# Installs every Debian package Lookout needs (listed once, here), then configures and builds
# into build/. Re-running it is cheap: apt is skipped when everything is installed, and the
# build is incremental.
#   LOOKOUT_BUILD_DIR   build folder (default: build)
#   LOOKOUT_CMAKE_ARGS  extra CMake arguments (e.g. -DLOOKOUT_SANITIZE=ON)
#   LOOKOUT_BUILD_TARGET  build only this target (default: all)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

packages=(
  build-essential cmake pkg-config python3 git
  cyclonedds-dev cyclonedds-tools
  libopencv-dev opencv-doc
  libeigen3-dev liboctomap-dev libglpk-dev
  libspdlog-dev libfmt-dev libyaml-cpp-dev nlohmann-json3-dev libjemalloc-dev
  libgtest-dev googletest libgmock-dev libbenchmark-dev
  clang-format clang libclang-rt-14-dev
  libcivetweb-dev chromium nodejs npm
)

missing=()
for p in "${packages[@]}"; do
  # NodeSource's nodejs package carries npm itself (and conflicts with Debian's): a working npm
  # counts as installed.
  if [ "$p" = npm ] && command -v npm > /dev/null 2>&1; then continue; fi
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Large images over DDS want 4 MiB socket buffers (config/cyclonedds_loopback.xml asks for them
# without requiring them): as root, raise a stock kernel's 208 KiB limit until the next boot.
# Lookout runs without it, with large best-effort images lost between processes.
want=4194304
if [ "$(id -u)" -eq 0 ]; then
  for key in rmem_max wmem_max; do
    now=$(cat "/proc/sys/net/core/$key" 2>/dev/null || echo "$want")
    if [ "$now" -lt "$want" ] && echo "$want" 2>/dev/null > "/proc/sys/net/core/$key"; then
      echo "setup: raised net.core.$key from $now to $want for large DDS messages (until reboot)"
    fi
  done
fi

build_dir=${LOOKOUT_BUILD_DIR:-$root/build}
# shellcheck disable=SC2086
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo ${LOOKOUT_CMAKE_ARGS:-} >/dev/null
jobs=$(nproc 2>/dev/null || echo 2)
cmake --build "$build_dir" -j "$jobs" ${LOOKOUT_BUILD_TARGET:+--target "$LOOKOUT_BUILD_TARGET"}
