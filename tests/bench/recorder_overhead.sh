#!/usr/bin/env bash
# What recording a whole search costs the search: the office_room search in the simulator
# (sim_search.launch.yaml, as demo.sh runs it) run RUNS times each without a recorder, with the
# Recorder component in its container (every topic, zero-copy), and with `lookout record --all`
# beside it as a process of its own (demo.sh --record), the three alternating (each round
# starting with the next) so the machine's load falls on each alike. One line per run: wall time
# of the container, the robot time, the objects found, views, images and zooms (results.json),
# the container's CPU, the recorder's CPU (the component's thread, from its log; the process's,
# from /proc), the file's size and messages. Then the medians. A first search, not counted,
# writes the object database.
#   tests/bench/recorder_overhead.sh [RUNS]    (default 5)
#   LOOKOUT_BUILD_DIR (default build), LOOKOUT_DOMAIN_ID (default 19), CYCLONEDDS_URI (loopback)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
runs=${1:-5}
build_dir=${LOOKOUT_BUILD_DIR:-$root/build}
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$root/config/cyclonedds_loopback.xml}
export LOOKOUT_DOMAIN_ID=${LOOKOUT_DOMAIN_ID:-19}
world="$root/launch_scripts/worlds/office_room.yaml"
work=$(mktemp -d /tmp/lookout-recorder-overhead-XXXXXX)
recorder=""
trap 'if [ -n "$recorder" ]; then kill "$recorder" 2> /dev/null || true; fi; rm -rf "$work"' EXIT

objects=$("$build_dir/tools/lookout-objects" --world "$world" --named)
# The launch file with the Recorder beside the search's components (its parameter files by
# their absolute path, as the copy is elsewhere).
sed "s|\$(dirname)|$root/launch_scripts|g" "$root/launch_scripts/sim_search.launch.yaml" \
  > "$work/plain.launch.yaml"
cp "$work/plain.launch.yaml" "$work/component.launch.yaml"
echo "  - {name: recorder, class: lookout::record::Recorder, parameters: {out: /dev/null}}" \
  >> "$work/component.launch.yaml"

# run VARIANT N: one search; prints its line.
run() {
  local variant=$1 n=$2 dir="$work/$1-$2" launch="$work/plain.launch.yaml"
  recorder=""
  mkdir -p "$dir"
  local sets=(--set "sim.world:=$world" --set "planner.objects_file:=$objects"
              --set "vision.objects_file:=$objects" --set "search.objects_file:=$objects"
              --set "search.run_dir:=$dir"
              --set "vision.database:=$build_dir/object_db/$(basename "$objects" .yaml)")
  case $variant in
    component) launch="$work/component.launch.yaml"; sets+=(--set "recorder.out:=$dir/search.mcap") ;;
    process)
      "$build_dir/tools/lookout-record" --all --out "$dir/search.mcap" > "$dir/record.log" 2>&1 &
      recorder=$!
      sleep 1 ;;  # it is listening before the search starts, as in demo.sh
  esac
  local start end
  start=$(date +%s.%N)
  /usr/bin/time -f "%U %S" -o "$dir/container.time" \
    "$build_dir/components/lookout_container" "$launch" "${sets[@]}" > "$dir/search.log" 2>&1
  end=$(date +%s.%N)
  local rec_cpu="-"
  if [ -n "$recorder" ]; then
    # Its CPU (user + system, /proc/PID/stat fields 14 and 15) as the search ends; then stopped.
    rec_cpu=$(awk -v hz="$(getconf CLK_TCK)" '{printf "%.2f", ($14 + $15) / hz}' \
      "/proc/$recorder/stat")
    kill -TERM "$recorder"
    wait "$recorder" || true
    recorder=""
  elif [ "$variant" = component ]; then
    rec_cpu=$(sed -n 's/.*its thread used \([0-9.]*\) s of CPU.*/\1/p' "$dir/search.log")
  fi
  local messages="-" size="-"
  if [ -f "$dir/search.mcap" ]; then
    size=$(du -m "$dir/search.mcap" | cut -f1)
    messages=$(cat "$dir"/*.log | sed -n 's/.*wrote \([0-9]*\) message.*/\1/p' | head -1)
  fi
  python3 - "$dir/results.json" "$variant" "$n" "$start" "$end" "$dir/container.time" \
    "$rec_cpu" "$size" "${messages:--}" << 'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
user, system = map(float, open(sys.argv[6]).read().split()[-2:])
print(f"{sys.argv[2]:<10} {sys.argv[3]:>3} {float(sys.argv[5]) - float(sys.argv[4]):8.2f}"
      f" {r['robot_time_s']:8.1f} {len(r['found']):5d} {user + system:8.2f} {sys.argv[7]:>8}"
      f" {sys.argv[8]:>5} {sys.argv[9]:>6} {r['views_processed']:5d} {r['images_taken']:6d}"
      f" {r['zooms']:5d}")
EOF
}

echo "# $(date -u '+%Y-%m-%d %H:%M UTC'); $(uptime)"
echo "# $(git -C "$root" rev-parse --short HEAD); build $build_dir"
run plain 0 > /dev/null  # the object database
echo "variant      n   wall_s  robot_s found  cont_cpu  rec_cpu    MB   msgs views images zooms"
variants=(plain component process)
for n in $(seq 1 "$runs"); do
  # Each round starts with the next variant, so none always runs after the same one.
  for k in 0 1 2; do
    v=${variants[$(((n - 1 + k) % 3))]}
    run "$v" "$n" | tee -a "$work/lines"
  done
done
echo "# medians; $(uptime)"
python3 - "$work/lines" << 'EOF'
import statistics, sys
rows = {}
for line in open(sys.argv[1]):
    f = line.split()
    rows.setdefault(f[0], []).append(f)
def med(rs, i):
    v = [float(r[i]) for r in rs if r[i] != "-"]
    return statistics.median(v) if v else float("nan")
base = med(rows["plain"], 2)
for v, rs in rows.items():
    print(f"{v:<10} wall {med(rs, 2):7.2f} s ({med(rs, 2) / base:.3f} of plain)"
          f"  robot {med(rs, 3):7.1f} s  found {med(rs, 4):.0f}  container CPU {med(rs, 5):6.2f} s"
          f"  recorder CPU {med(rs, 6):5.2f} s")
EOF
