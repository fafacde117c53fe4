#!/usr/bin/env bash
# Installs what is missing, builds, and runs a search in the simulator: the robot searches the
# world for its objects, room by room, and reports where each one is.
#   launch_scripts/demo.sh [--world FILE] [--objects-file FILE] [--objects A,B] [--rooms 0,2]
#                          [--planner P] [--split] [--launch FILE] [--resume RUN_DIR] [--record]
#                          [--robots N]
# The simulator renders the world; the search knows only the objects file (default: the one the
# world names, else the world's own objects written by `lookout objects` into the run folder), so
# --objects-file can give it
# other photos, or objects that are not there. P: octomap (the launch files' default), grid (the
# paper's) or exhaustive (the baseline: every node, every pan direction, every object). Writes
# runs/<date-time>/: results.json (as objects are found), search.log and map.png. --resume carries
# on the search of an earlier run folder (killed, say): what it found stays found, the views it
# searched are not searched again. --record records every topic to search.mcap in the run folder
# (`lookout record`; open it in Foxglove, or play it back with `lookout play`).
# --robots N (2..4): N robots search together (launch_scripts/fleet.launch.yaml, docs/FLEET.md),
# each in its own container, on three_rooms.yaml unless --world says (a generated building:
# `lookout world generate --seed S --rooms 12 --out b.yaml`); `lookout search` asks the fleet and
# reports as with one robot; each robot's log is robotK.log in the run folder. 1: one robot.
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
robots=1
world_given=0
while [ $# -gt 0 ]; do
  case "$1" in
    --world) world=$(realpath "$2"); world_given=1; shift 2 ;;
    --objects) objects=$2; shift 2 ;;
    --objects-file) objects_file=$(realpath "$2"); shift 2 ;;
    --rooms) rooms=$2; shift 2 ;;
    --planner) planner=$2; shift 2 ;;
    --split) launch="$root/launch_scripts/sim_search_split.launch.yaml"; shift ;;
    --launch) launch=$(realpath "$2"); shift 2 ;;
    --resume) resume=$(realpath "$2"); shift 2 ;;
    --record) record=1; shift ;;
    --robots) robots=$2; shift 2 ;;
    -h|--help) sed -n 2,20p "$0"; exit 0 ;;
    *) echo "demo.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
case "$robots" in
  1) ;;
  2|3|4) [ "$world_given" = 1 ] || world="$root/launch_scripts/worlds/three_rooms.yaml" ;;
  *) echo "demo.sh: --robots must be 1 to 4, got $robots" >&2; exit 2 ;;
esac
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
if [ "$robots" -gt 1 ]; then
  # One container per robot, each its own vision database (trained at once, not shared).
  fleet=(--set "sim.world:=$world" --set "planner.objects_file:=$objects_file"
         --set "vision.objects_file:=$objects_file" --set "search.objects_file:=$objects_file"
         --set "coordinator.objects_file:=$objects_file")
  [ -n "$planner" ] && fleet+=(--set "planner.planner:=$planner")
  # Robots start apart: fleet.params.yaml's nodes on three_rooms, else spread over the world's
  # room nodes (robot1 at the world's start).
  if [ "$(basename "$world")" != three_rooms.yaml ]; then
    mapfile -t nodes < <(grep -E '^ *- *\{id: *[0-9]+, *position' "$world" | grep -v 'door: *true' |
                         sed -E 's/.*id: *([0-9]+).*/\1/')
    fleet+=(--set "/robot1/sim.start_node:=-1")
    for k in $(seq 2 "$robots"); do
      fleet+=(--set "/robot$k/sim.start_node:=${nodes[$(((k - 1) * ${#nodes[@]} / robots))]}")
    done
  fi
  pids=()
  stop_fleet() { for p in "${pids[@]}"; do kill -INT "$p" 2> /dev/null || true; done; wait || true; }
  # The recorder (--record) first, so it writes its summary (stop_fleet's wait waits for it too).
  trap 'if [ -n "$recorder" ]; then stop_recorder; fi; stop_fleet' EXIT
  for k in $(seq 1 "$robots"); do
    "$build_dir/components/lookout_container" "$root/launch_scripts/fleet.launch.yaml" \
      --process "robot$k" "${fleet[@]}" \
      --set "/robot$k/vision.database:=$build_dir/object_db/$db_name-robot$k" \
      > "$run_dir/robot$k.log" 2>&1 &
    pids+=($!)
  done
  # `lookout search` gives up after 30 s unanswered: ask once every coordinator is up (the last
  # component each container makes, after vision has trained).
  echo "demo: $robots robots starting (logs: $run_dir/robot1.log ...)"
  until [ "$(grep -l 'in the fleet: reports every' "$run_dir"/robot*.log | wc -l)" -ge "$robots" ]; do
    for p in "${pids[@]}"; do
      kill -0 "$p" 2> /dev/null || { echo "demo: a robot's container ended, see its log" >&2; exit 1; }
    done
    sleep 1
  done
  echo "demo: asking the fleet with lookout search"
  search_args=()
  [ -n "$objects" ] && search_args+=(--objects "$objects")
  [ -n "$rooms" ] && search_args+=(--rooms "$rooms")
  "$build_dir/tools/lookout-search" "${search_args[@]}" 2>&1 | tee -a "$run_dir/search.log"
  echo "demo: the fleet's search in $run_dir/search.log, each robot's in $run_dir/robotK.log"
  exit 0
fi
"$build_dir/components/lookout_container" "$launch" "${sets[@]}" 2>&1 | tee -a "$run_dir/search.log"
echo "demo: results in $run_dir/results.json, map in $run_dir/map.png"
