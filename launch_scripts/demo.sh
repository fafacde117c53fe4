#!/usr/bin/env bash
# Installs what is missing, builds, and runs a search in the simulator: the robot searches the
# world for its objects, room by room, and reports where each one is.
#   launch_scripts/demo.sh [--world FILE] [--objects-file FILE] [--objects A,B] [--rooms 0,2]
#                          [--planner P] [--split] [--launch FILE] [--resume RUN_DIR] [--record]
# The simulator renders the world; the search knows only the objects file (default: the one the
# world names, else the world's own objects written by `lookout objects` into the run folder), so
# --objects-file can give it
# other photos, or objects that are not there. P: octomap (the launch files' default), grid (the
# paper's) or exhaustive (the baseline: every node, every pan direction, every object). Writes
# runs/<date-time>/: results.json (as objects are found), search.log and map.png. --resume carries
# on the search of an earlier run folder (killed, say): what it found stays found, the views it
# searched are not searched again. --record records every topic to search.mcap in the run folder
# (`lookout record`; open it in Foxglove, or play it back with `lookout play`).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
world="$root/launch_scripts/worlds/office_room.yaml"
objects=""
objects_file=""
rooms=""
planner=""
launch="$root/launch_scripts/sim_search.launch.yaml"
resume=""
record=0
while [ $# -gt 0 ]; do
  case "$1" in
    --world) world=$(realpath "$2"); shift 2 ;;
    --objects) objects=$2; shift 2 ;;
    --objects-file) objects_file=$(realpath "$2"); shift 2 ;;
    --rooms) rooms=$2; shift 2 ;;
    --planner) planner=$2; shift 2 ;;
    --split) launch="$root/launch_scripts/sim_search_split.launch.yaml"; shift ;;
    --launch) launch=$(realpath "$2"); shift 2 ;;
    --resume) resume=$(realpath "$2"); shift 2 ;;
    --record) record=1; shift ;;
    -h|--help) sed -n 2,15p "$0"; exit 0 ;;
    *) echo "demo.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -f "$world" ] || { echo "demo.sh: no world file $world" >&2; exit 2; }
[ -z "$objects_file" ] || [ -f "$objects_file" ] ||
  { echo "demo.sh: no objects file $objects_file" >&2; exit 2; }
"$root/launch_scripts/setup.sh"
build_dir=${LOOKOUT_BUILD_DIR:-$root/build}
if [ -n "$resume" ]; then
  [ -f "$resume/results.json" ] || { echo "demo.sh: no results.json in $resume" >&2; exit 2; }
  run_dir=$resume
  [ -z "$objects_file" ] && [ -f "$run_dir/objects.yaml" ] && objects_file="$run_dir/objects.yaml"
else
  run_dir="$root/runs/$(date +%Y%m%d-%H%M%S)"
fi
mkdir -p "$run_dir"
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$root/config/cyclonedds_loopback.xml}
# The objects file the world names (it was made with), else one written from its objects.
[ -n "$objects_file" ] || objects_file=$("$build_dir/tools/lookout-objects" --world "$world" --named)
if [ -z "$objects_file" ]; then
  objects_file="$run_dir/objects.yaml"
  "$build_dir/tools/lookout-objects" --world "$world" --out "$objects_file"
  db_name=$(basename "$world" .yaml)
else
  db_name=$(basename "$objects_file" .yaml)
fi
sets=(--set "sim.world:=$world" --set "planner.objects_file:=$objects_file"
      --set "vision.objects_file:=$objects_file" --set "search.objects_file:=$objects_file"
      --set "search.run_dir:=$run_dir"
      --set "vision.database:=$build_dir/object_db/$db_name")
[ -n "$objects" ] && sets+=(--set "search.objects:=[$objects]")
[ -n "$rooms" ] && sets+=(--set "search.rooms:=[$rooms]")
[ -n "$planner" ] && sets+=(--set "planner.planner:=$planner")
[ -n "$resume" ] && sets+=(--resume "$run_dir")
echo "demo: searching $(basename "$world") for the objects of $objects_file (run folder $run_dir)"
recorder=""
if [ "$record" = 1 ]; then
  # Beside the container, in its own process; stopped (SIGTERM: it writes its summary) at the end.
  mcap="$run_dir/search.mcap"
  [ -e "$mcap" ] && mcap="$run_dir/search-$(date +%H%M%S).mcap"
  "$build_dir/tools/lookout-record" --all --out "$mcap" >> "$run_dir/record.log" 2>&1 &
  recorder=$!
  stop_recorder() {
    kill -TERM "$recorder" 2> /dev/null || true
    wait "$recorder" || echo "demo: lookout record failed, see $run_dir/record.log" >&2
    echo "demo: recording in $mcap (lookout play $mcap)"
  }
  trap stop_recorder EXIT
fi
"$build_dir/components/lookout_container" "$launch" "${sets[@]}" 2>&1 | tee -a "$run_dir/search.log"
echo "demo: results in $run_dir/results.json, map in $run_dir/map.png"
