#!/usr/bin/env bash
# A recording read by the tools robotics people use: @mcap/core (Foxglove's MCAP library) and
# @foxglove/rosmsg + @foxglove/rosmsg2-serialization (its ROS 2 message decoding) with ROS 2's
# own message definitions (@foxglove/rosmsg-msgs-common), from npm,
# installed here into the build folder. Exits 77 (CTest: skipped) only when Node.js or npm are
# not installed.
#   mcap_node_test.sh SOURCE_DIR WORK_DIR RECORD_PLAY_TEST
set -euo pipefail
source_dir=$1
work=$2
record_test=$3

for tool in node npm; do
  if ! command -v "$tool" > /dev/null; then
    echo "SKIPPED: $tool is not installed (launch_scripts/setup.sh installs it)"
    exit 77
  fi
done

mkdir -p "$work"
cp "$source_dir/tests/tools/record/package.json" "$work/package.json"
for p in @mcap/core @foxglove/rosmsg @foxglove/rosmsg2-serialization @foxglove/rosmsg-msgs-common; do
  if [ ! -f "$work/node_modules/$p/package.json" ]; then
    echo "installing the Node packages into $work"
    (cd "$work" && npm install --no-audit --no-fund --loglevel=error)
    break
  fi
done

# A short run recorded by lookout record: the C++ test publishes it and keeps the file.
rm -f "$work/run.mcap" "$work/run.mcap.expected.json" "$work/run.mcap.all_types.mcap"
LOOKOUT_MCAP_KEEP="$work/run.mcap" "$record_test" --gtest_filter=RecordPlay.RecordsWhatWasPublished
export NODE_PATH="$work/node_modules"
exec node "$source_dir/tests/tools/record/mcap_node_test.mjs" "$work/run.mcap" \
  "$work/run.mcap.expected.json" "$work/run.mcap.all_types.mcap"
