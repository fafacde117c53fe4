#!/usr/bin/env bash
# The held-out evaluation of whole searches (issue 23): generates a world per seed (`lookout
# world generate`), runs the shipped search on it as demo.sh does (sim_search.launch.yaml, the
# simulator's localization error on), with --baseline also the exhaustive planner on the same
# world, and reports with `lookout eval search` (Markdown on stdout, report.md and report.json
# in the output folder).
#   launch_scripts/eval_search.sh [--seeds A..B] [--rooms K] [--objects M] [--baseline]
#                                 [--baseline-only] [--out DIR] [--timeout S] [-- --set KEY:=VALUE ...]
# --baseline-only runs only the exhaustive search (into SEED/exhaustive/); a later run without
# --baseline into the same --out folder reports against it, so the baseline, which no planner
# option changes, can run ahead in another lane.
# Seeds 0-99 are for development (tune on them); 1000 and up are test seeds that no default was
# tuned on: report those. Default: --seeds 1000..1029, rooms and objects as the generator picks.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seeds="1000..1029"
rooms=""
objects=""
baseline=0
out="$root/runs/eval-$(date +%Y%m%d-%H%M%S)"
timeout=900
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) seeds=$2; shift 2 ;;
    --rooms) rooms=$2; shift 2 ;;
    --objects) objects=$2; shift 2 ;;
    --baseline) baseline=1; shift ;;
    --baseline-only) baseline=2; shift ;;
    --out) out=$2; shift 2 ;;
    --timeout) timeout=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n 2,13p "$0"; exit 0 ;;
    *) echo "eval_search.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
if ! [[ "$seeds" =~ ^([0-9]+)\.\.([0-9]+)$ ]] || [ "${BASH_REMATCH[1]}" -gt "${BASH_REMATCH[2]}" ]; then
  echo "eval_search.sh: --seeds must be A..B with A <= B (got '$seeds')" >&2
  exit 2
fi
first=${BASH_REMATCH[1]}
last=${BASH_REMATCH[2]}
[[ "$timeout" =~ ^[0-9]+$ ]] || { echo "eval_search.sh: --timeout must be seconds" >&2; exit 2; }
[ "${LOOKOUT_EVAL_SKIP_SETUP:-0}" = 1 ] || "$root/launch_scripts/setup.sh"
build_dir=${LOOKOUT_BUILD_DIR:-$root/build}
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$root/config/cyclonedds_loopback.xml}
mkdir -p "$out"
out=$(realpath "$out")

# search RUN_DIR WORLD OBJECTS [--set ...]: one whole search, its log in RUN_DIR/search.log.
search() {
  local run_dir=$1 world=$2 objects_file=$3
  shift 3
  mkdir -p "$run_dir"
  timeout "$timeout" "$build_dir/components/lookout_container" \
    "$root/launch_scripts/sim_search.launch.yaml" --set "sim.world:=$world" \
    --set "planner.objects_file:=$objects_file" --set "vision.objects_file:=$objects_file" \
    --set "search.objects_file:=$objects_file" --set "search.run_dir:=$run_dir" \
    --set "vision.database:=$out/object_db/$(basename "$objects_file" .yaml)" "$@" \
    >"$run_dir/search.log" 2>&1 || echo "eval: $run_dir: the search exited with $?" >&2
}

dirs=()
for seed in $(seq "$first" "$last"); do
  dir="$out/seed_$seed"
  mkdir -p "$dir"
  args=(generate --seed "$seed" --out "$dir/world.yaml")
  [ -n "$rooms" ] && args+=(--rooms "$rooms")
  [ -n "$objects" ] && args+=(--objects "$objects")
  "$build_dir/tools/lookout-world" "${args[@]}" >"$dir/world.txt"
  objects_file="$dir/world.objects.yaml"
  start=$(date +%s)
  [ "$baseline" = 2 ] || search "$dir" "$dir/world.yaml" "$objects_file" "${extra[@]}"
  if [ "$baseline" -ge 1 ]; then
    search "$dir/exhaustive" "$dir/world.yaml" "$objects_file" --set "planner.planner:=exhaustive" \
      "${extra[@]}"
  fi
  log="$dir/search.log"
  [ "$baseline" = 2 ] && log="$dir/exhaustive/search.log"
  echo "eval: seed $seed ($(grep -E '^rooms:' "$dir/world.txt" | tr -d '\n'), $(($(date +%s) - start)) s):" \
    "$(grep -E '^\s+[a-z_0-9]+ +(yes|no)' "$log" | awk '{printf "%s %s, ", $1, $2}')" >&2
  [ -f "$dir/results.json" ] && dirs+=("$dir")
done
[ "$baseline" = 2 ] && { echo "eval: baselines in $out/seed_*/exhaustive" >&2; exit 0; }
[ ${#dirs[@]} -gt 0 ] || { echo "eval_search.sh: no search ended with results" >&2; exit 1; }
"$build_dir/tools/lookout-eval" search --json "$out/report.json" "${dirs[@]}" | tee "$out/report.md"
echo "eval: report in $out/report.md" >&2
