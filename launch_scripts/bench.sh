#!/usr/bin/env bash
# Installs what is missing, builds, and runs the benchmarks; figures go to docs/BENCHMARKS.md
# by hand, with the machine and date.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/launch_scripts/setup.sh"
build_dir=${LOOKOUT_BUILD_DIR:-$root/build}
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$root/config/cyclonedds_loopback.xml}
export LOOKOUT_DOMAIN_ID=${LOOKOUT_DOMAIN_ID:-19}
echo "== bench_transport"
"$build_dir/tests/bench/bench_transport" --count 1000
for b in "$build_dir"/tests/*/bench_* "$build_dir"/tests/*/*_benchmark; do
  [ -x "$b" ] || continue
  case "$b" in */bench_transport) continue ;; esac
  echo "== $(basename "$b")"
  "$b" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
done
