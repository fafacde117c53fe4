#!/usr/bin/env bash
# Fuzzes every parser of Lookout with libFuzzer (clang, AddressSanitizer, UndefinedBehaviorSanitizer):
#   launch_scripts/fuzz.sh [SECONDS] [TARGET...]
# SECONDS per target (default 300); targets default to all of tests/fuzz (world, launch,
# vision_options, objects_file, object_database, octomap, cdr, cdr_reader). Builds into
# build-fuzz/, grows each corpus in build-fuzz/corpus/TARGET from the committed seeds in
# tests/fuzz/corpus/TARGET, keeps what fails in build-fuzz/artifacts/TARGET/ and prints the
# executions run per target.
# Exits non-zero when any target found something. docs/RELIABILITY.md says what was found.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-300}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(world launch vision_options objects_file object_database octomap cdr cdr_reader)

build_dir=${LOOKOUT_FUZZ_BUILD_DIR:-$root/build-fuzz}
LOOKOUT_BUILD_DIR="$build_dir" LOOKOUT_BUILD_TARGET=fuzzers \
  LOOKOUT_CMAKE_ARGS="-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DLOOKOUT_FUZZ=ON -DLOOKOUT_BUILD_BENCHMARKS=OFF" \
  "$root/launch_scripts/setup.sh"

# The CDR target creates a DDS participant: keep it on loopback, off every other test's domain.
export CYCLONEDDS_URI="file://$root/config/cyclonedds_loopback.xml"
export LOOKOUT_DOMAIN_ID=231
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

failed=()
summary=""
for t in "${targets[@]}"; do
  binary="$build_dir/tests/fuzz/fuzz_$t"
  [ -x "$binary" ] || { echo "fuzz: no target '$t' ($binary)"; exit 2; }
  corpus="$build_dir/corpus/$t"
  artifacts="$build_dir/artifacts/$t/"
  mkdir -p "$corpus" "$artifacts"
  log="$build_dir/fuzz_$t.log"
  echo "== fuzz $t: ${seconds} s (log $log)"
  set +e
  "$binary" "$corpus" "$root/tests/fuzz/corpus/$t" -max_total_time="$seconds" -timeout=60 \
    -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 -artifact_prefix="$artifacts" \
    > "$log" 2>&1
  rc=$?
  set -e
  rm -rf /dev/shm/lookout_fuzz_* 2>/dev/null || true  # the harnesses' scratch folders
  runs=$(grep -a -o 'stat::number_of_executed_units: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo 0)
  units=$(find "$corpus" -type f | wc -l)
  if [ "$rc" -ne 0 ]; then
    failed+=("$t")
    echo "fuzz $t: FOUND something (exit $rc); the input is in $artifacts:"
    grep -m 5 -E "ERROR|SUMMARY|error does not name|deadly|uncaught|timeout|out-of-memory" "$log" || tail -20 "$log"
    summary+=$(printf '%-16s %12s runs  %6s corpus  FOUND (exit %s)' "$t" "$runs" "$units" "$rc")$'\n'
  else
    summary+=$(printf '%-16s %12s runs  %6s corpus  no finding' "$t" "$runs" "$units")$'\n'
  fi
done
echo "== fuzz summary (${seconds} s per target, $(date -u +%Y-%m-%d))"
printf '%s' "$summary"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: findings in: ${failed[*]}"
  exit 1
fi
