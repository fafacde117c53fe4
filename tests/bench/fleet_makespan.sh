#!/usr/bin/env bash
# Several robots, one search (issue 27, docs/FLEET.md): the makespan of 1, 2, 3 and 4 robots on
# generated 12-room worlds, and of 3 robots with robot2 SIGKILLed in the middle. Each robot is a
# container of its own on launch_scripts/fleet.launch.yaml (as demo.sh --robots N runs it), the
# search asked with `lookout search`; the makespan is the fleet's /search/status robot_time at
# its end (docs/FLEET.md, "The makespan"). One line per run: world, robots, objects found of those
# the world holds, the makespan, its ratio to the one robot's on the same world, the wall time,
# whether it found every object the one robot found, and the objects.
#   tests/bench/fleet_makespan.sh [--oracle] [SEED ...]       (default 1000 1001)
#   --oracle: the vision oracle (tests/bench/fleet/oracle_vision.hpp: answers each look from the
#     world's ground truth) in place of the real vision, on tests/bench/fleet/
#     fleet_oracle.launch.yaml in lookout_bench_container, so that the makespans measure the
#     coordination apart from recognition (every run finds what its views see).
#   ROOMS (12), OBJECTS (4: placed objects per world), VIEWS_PER_PAIR (2 with --oracle, the
#   launch files'; 1 without), ROBOTS ("1 2 3 4"), KILL (1: the run of 3 robots with robot2
#   SIGKILLed at half the wall time of the run of 3 without), REPEAT (1: the runs of each world
#   this many times), LOOKOUT_BUILD_DIR (build), LOOKOUT_DOMAIN_ID (6), CYCLONEDDS_URI
#   (loopback), OUT (a folder for the worlds and the logs; default a temporary one, kept)
# Lighter than the launch files' options so that a 12-room search ends in minutes (with
# search.params.yaml's two views per pair and 16 objects one robot's plan is ~180,000 s): fewer
# objects (each view's processing costs 2 s per sought object, and views are planned per object
# and cell) and, with the real vision, one view per (object, cell) pair.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build_dir=${LOOKOUT_BUILD_DIR:-$root/build}
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$root/config/cyclonedds_loopback.xml}
export LOOKOUT_DOMAIN_ID=${LOOKOUT_DOMAIN_ID:-6}
oracle=0
if [ "${1:-}" = --oracle ]; then
  oracle=1
  shift
fi
rooms=${ROOMS:-12}
objects=${OBJECTS:-4}
views_per_pair=${VIEWS_PER_PAIR:-$([ $oracle = 1 ] && echo 2 || echo 1)}
robot_counts=${ROBOTS:-1 2 3 4}
kill_run=${KILL:-1}
repeat=${REPEAT:-1}
if [ $oracle = 1 ]; then
  container=$build_dir/tests/bench/fleet/lookout_bench_container
  launch=$root/tests/bench/fleet/fleet_oracle.launch.yaml
else
  container=$build_dir/components/lookout_container
  launch=$root/launch_scripts/fleet.launch.yaml
fi
seeds=("$@")
[ ${#seeds[@]} -eq 0 ] && seeds=(1000 1001)
out=${OUT:-$(mktemp -d /tmp/lookout-fleet-makespan-XXXXXX)}
mkdir -p "$out"
pids=()
stop_fleet() {
  for p in "${pids[@]}"; do kill -INT "$p" 2> /dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2> /dev/null || true; done
  pids=()
}
trap stop_fleet EXIT

# run WORLD N KILL_AFTER ROUND: one search by N robots (robot2 SIGKILLed KILL_AFTER s of wall
# time after the request when not 0); sets makespan, found and wall, and leaves the logs in $dir.
run() {
  local world=$1 n=$2 kill_after=$3 round=$4 name
  name=$(basename "$world" .yaml)
  dir="$out/$name-$n"
  if [ "$kill_after" != 0 ]; then dir="$dir-kill"; fi
  if [ "$round" != 1 ]; then dir="$dir-r$round"; fi
  mkdir -p "$dir"
  local objects_file="${world%.yaml}.objects.yaml"
  local sets=(--set "sim.world:=$world" --set "planner.objects_file:=$objects_file"
              --set "vision.objects_file:=$objects_file" --set "search.objects_file:=$objects_file"
              --set "coordinator.objects_file:=$objects_file"
              --set "planner.views_per_pair:=$views_per_pair" --set "/robot1/sim.start_node:=-1")
  # Robots start apart, spread over the world's room nodes (robot1 at the world's start), as
  # demo.sh --robots starts them.
  local nodes
  mapfile -t nodes < <(grep -E '^ *- *\{id: *[0-9]+, *position' "$world" | grep -v 'door: *true' |
                       sed -E 's/.*id: *([0-9]+).*/\1/')
  for k in $(seq 2 "$n"); do
    sets+=(--set "/robot$k/sim.start_node:=${nodes[$(((k - 1) * ${#nodes[@]} / n))]}")
  done
  # The oracle answers from the simulator's world; the real vision caches its training.
  [ $oracle = 1 ] && sets+=(--set "vision.world:=$world")
  pids=()
  for k in $(seq 1 "$n"); do
    local own=()
    [ $oracle = 0 ] && own=(--set "/robot$k/vision.database:=$build_dir/object_db/$name-robot$k")
    "$container" "$launch" --process "robot$k" "${sets[@]}" "${own[@]}" \
      > "$dir/robot$k.log" 2>&1 &
    pids+=($!)
  done
  until [ "$(grep -l 'in the fleet: reports every' "$dir"/robot*.log 2> /dev/null | wc -l)" -ge "$n" ]; do
    for p in "${pids[@]}"; do
      kill -0 "$p" 2> /dev/null || { echo "a robot's container ended, see $dir" >&2; exit 1; }
    done
    sleep 1
  done
  sleep 2  # every coordinator hears the others' first reports
  local start end
  start=$(date +%s.%N)
  local killer=""
  if [ "$kill_after" != 0 ]; then
    (sleep "$kill_after"; kill -KILL "${pids[1]}"; echo "robot2 SIGKILLed at $(date -u +%T)") \
      > "$dir/kill.log" 2>&1 &
    killer=$!
  fi
  "$build_dir/tools/lookout-search" --timeout 3000 > "$dir/search.log" 2>&1 || true
  end=$(date +%s.%N)
  [ -n "$killer" ] && { kill "$killer" 2> /dev/null || true; wait "$killer" 2> /dev/null || true; }
  stop_fleet
  makespan=$(sed -n 's/^\[done\].*robot time \([0-9.]*\) s.*/\1/p' "$dir/search.log" | tail -1)
  makespan=${makespan:-none}
  found=$(sed -n 's/^\([0-9]*\) object(s) found$/\1/p' "$dir/search.log")
  found=${found:-0}
  names=$(sed -n 's/^found \([^ ]*\) at .*/\1/p' "$dir/search.log" | sort | paste -sd, -)
  wall=$(awk -v a="$start" -v b="$end" 'BEGIN{printf "%.0f", b - a}')
}

# line ROBOTS: one line of the table, from run's results; "as one" is whether the run found every
# object the one robot found (yes, or the ones it missed).
line() {
  local ratio missing=""
  ratio=$([ -n "$one" ] && [ "$makespan" != none ] &&
          awk -v a="$makespan" -v b="$one" 'BEGIN{printf "%.2f", a / b}' || echo -)
  for o in ${one_names//,/ }; do
    [[ ",$names," == *",$o,"* ]] || missing="$missing${missing:+,}$o"
  done
  printf "%-24s %-8s %-9s %10s %7s %7s %-10s %s\n" "world $seed ($rooms rooms)" "$1" \
    "$found of $placed" "$makespan" "$ratio" "$wall" "${missing:-yes}" "$names"
}

echo "# $(date -u +%FT%TZ), load: $(uptime | sed 's/.*load average: //'), domain $LOOKOUT_DOMAIN_ID"
echo "# rooms $rooms, objects $objects, views_per_pair $views_per_pair," \
     "vision $([ $oracle = 1 ] && echo ORACLE || echo real), logs in $out"
printf "%-24s %-8s %-9s %10s %7s %7s %-10s %s\n" world robots found makespan ratio wall "as one" \
  objects
for seed in "${seeds[@]}"; do
  world="$out/world$seed.yaml"
  "$build_dir/tools/lookout-world" generate --seed "$seed" --rooms "$rooms" --objects "$objects" \
    --out "$world" > "$out/world$seed.txt"
  placed=$(sed -n 's/^placed://p' "$out/world$seed.txt" | wc -w)
  for round in $(seq 1 "$repeat"); do
    one="" one_names="" wall3=""
    for n in $robot_counts; do
      run "$world" "$n" 0 "$round"
      if [ "$n" = 1 ]; then one=$makespan one_names=$names; fi
      [ "$n" = 3 ] && wall3=$wall
      line "$n"
    done
    if [ "$kill_run" = 1 ] && [ -n "$wall3" ]; then
      run "$world" 3 $((wall3 / 2)) "$round"
      line "3, kill"
    fi
  done
done
