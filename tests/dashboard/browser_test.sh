#!/usr/bin/env bash
# The dashboard in a real browser: Debian's Chromium, headless, driven by playwright-core from
# npm (installed here into the build folder, never a downloaded browser). Exits 77 (CTest:
# skipped) only when Chromium, Node.js or npm are not installed.
#   browser_test.sh SOURCE_DIR WORK_DIR DASHBOARD CONTAINER
set -euo pipefail
source_dir=$1
work=$2
dashboard=$3
container=$4
chromium=${LOOKOUT_CHROMIUM:-/usr/bin/chromium}

for tool in node npm; do
  if ! command -v "$tool" > /dev/null; then
    echo "SKIPPED: $tool is not installed (launch_scripts/setup.sh installs it)"
    exit 77
  fi
done
if [ ! -x "$chromium" ]; then
  echo "SKIPPED: Chromium is not installed at $chromium (apt-get install chromium)"
  exit 77
fi

mkdir -p "$work"
cp "$source_dir/tests/dashboard/package.json" "$work/package.json"
if [ ! -f "$work/node_modules/playwright-core/package.json" ]; then
  echo "installing playwright-core into $work"
  (cd "$work" && npm install --no-audit --no-fund --loglevel=error)
fi
export NODE_PATH="$work/node_modules"
exec node "$source_dir/tests/dashboard/browser_test.mjs" \
  --work "$work" --source "$source_dir" --dashboard "$dashboard" --container "$container" \
  --chromium "$chromium"
