#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (CTest). Exits non-zero on any failure.
#   extra arguments go to ctest (e.g. -R runtime, -L integration)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/launch_scripts/setup.sh"
build_dir=${LOOKOUT_BUILD_DIR:-$root/build}
jobs=$(nproc 2>/dev/null || echo 2)
cd "$build_dir"
ctest --output-on-failure --no-tests=error -j "$jobs" "$@"
