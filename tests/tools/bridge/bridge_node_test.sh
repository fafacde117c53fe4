#!/usr/bin/env bash
# lookout bridge met by Foxglove's own WebSocket client (@foxglove/ws-protocol, from npm,
# installed here into the build folder) while `lookout play --loop` publishes a recording made by
# lookout record. Exits 77 (CTest: skipped) only when Node.js or npm are not installed.
#   bridge_node_test.sh SOURCE_DIR WORK_DIR LOOKOUT_BRIDGE LOOKOUT_PLAY RECORD_PLAY_TEST
set -euo pipefail
source_dir=$1
work=$2
bridge=$3
play=$4
record_test=$5

for tool in node npm; do
  if ! command -v "$tool" > /dev/null; then
    echo "SKIPPED: $tool is not installed (launch_scripts/setup.sh installs it)"
    exit 77
  fi
done

mkdir -p "$work"
cp "$source_dir/tests/tools/bridge/package.json" "$work/package.json"
for p in @foxglove/ws-protocol @foxglove/rosmsg2-serialization @foxglove/rosmsg-msgs-common \
  @mcap/core ws; do
  if [ ! -f "$work/node_modules/$p/package.json" ]; then
    echo "installing the Node packages into $work"
    (cd "$work" && npm install --no-audit --no-fund --loglevel=error)
    break
  fi
done

# A short run recorded by lookout record: the C++ test publishes it and keeps the file.
rm -f "$work/run.mcap" "$work/run.mcap.expected.json" "$work/run.mcap.all_types.mcap"
LOOKOUT_MCAP_KEEP="$work/run.mcap" "$record_test" --gtest_filter=RecordPlay.RecordsWhatWasPublished

pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done; wait || true; }
trap cleanup EXIT
token=lookout-bridge-test-token
"$bridge" --listen 127.0.0.1:0 --token "$token" > "$work/bridge.log" 2>&1 &
pids+=($!)
port=
for _ in $(seq 300); do
  port=$(sed -n 's|.*Foxglove WebSocket on ws://127.0.0.1:\([0-9]*\)/.*|\1|p' "$work/bridge.log")
  [ -n "$port" ] && break
  kill -0 "${pids[0]}" 2> /dev/null || { cat "$work/bridge.log"; echo "lookout bridge ended"; exit 1; }
  sleep 0.1
done
[ -n "$port" ] || { cat "$work/bridge.log"; echo "lookout bridge did not listen"; exit 1; }
"$play" "$work/run.mcap" --loop > "$work/play.log" 2>&1 &
pids+=($!)

status=0
NODE_PATH="$work/node_modules" node "$source_dir/tests/tools/bridge/bridge_node_test.mjs" \
  "ws://127.0.0.1:$port/" "$token" "$work/run.mcap" "$work/run.mcap.expected.json" "${pids[1]}" ||
  status=$?
kill -0 "${pids[0]}" 2> /dev/null || { echo "FAILED: lookout bridge died"; status=1; }
echo "--- lookout bridge's log"
cat "$work/bridge.log"
exit $status
