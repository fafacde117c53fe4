#!/usr/bin/env bash
# Installs what is missing, builds, and runs Lookout on the default launch file.
#   launch_scripts/demo.sh [--launch FILE] [extra lookout_container arguments]
# It stops after $LOOKOUT_DEMO_SECONDS seconds (default 10; 0 runs until Ctrl-C).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/launch_scripts/setup.sh"
build_dir=${LOOKOUT_BUILD_DIR:-$root/build}
launch="$root/launch_scripts/default.launch.yaml"
if [ "${1:-}" = "--launch" ]; then
  launch=$2
  shift 2
fi
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$root/config/cyclonedds_loopback.xml}
seconds=${LOOKOUT_DEMO_SECONDS:-10}
duration=()
[ "$seconds" != "0" ] && duration=(--duration "$seconds")
exec "$build_dir/components/lookout_container" "$launch" "${duration[@]}" "$@"
