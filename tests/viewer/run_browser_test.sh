#!/usr/bin/env bash
# The browser test of `smclab animate` (ctest Viewer.Browser): a short Panda pick-and-place
# run, its page, and that page opened in headless Chromium by tests/viewer/browser_test.mjs.
# usage: tests/viewer/run_browser_test.sh SMCLAB_BINARY WORK_FOLDER
set -euo pipefail
smclab=$1
work=$2
src=$(cd "$(dirname "$0")/../.." && pwd)
if [ ! -x "${SMCLAB_CHROMIUM:-/usr/bin/chromium}" ]; then
  echo "run_browser_test.sh: no Chromium at ${SMCLAB_CHROMIUM:-/usr/bin/chromium} (apt-get install chromium; .ci/install-deps does)" >&2
  exit 1
fi
rm -rf "$work"
mkdir -p "$work"
"$smclab" simulate --controller nnbsmc --config "$src/data/scenarios/panda_pick_place.ini" \
  --set sim.T=2 --set metrics.window_start=1 --quiet --out "$work/run"
"$smclab" animate "$work/run" --out "$work/arm.html" --quiet
node "$src/tests/viewer/browser_test.mjs" "$work/arm.html" "$work/arm.png"
