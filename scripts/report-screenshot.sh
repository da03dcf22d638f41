#!/usr/bin/env bash
# Regenerates docs/report-screenshot.png, the README's picture of a run's
# report.html, from a fresh 6-DOF flight of scripts/paper_flight_test.toml
# rendered in headless Chromium (the browser tests/cli/report.rs opens the
# reports in; scripts/provision-test-tools.sh installs it). Run it after any
# change to the report or to the paper flight, so that the figures in the
# picture are the ones a user gets today.
#
# Usage: scripts/report-screenshot.sh [RUN_DIR]
#   RUN_DIR: where the flight goes and stays (default runs/report-screenshot)
#   GTT: the gtt to run (default: cargo run --release --quiet --)
#   CHROMIUM: the browser (default: the first of chromium, chromium-browser,
#   google-chrome found)
set -euo pipefail
cd "$(dirname "$0")/.."
run_dir=${1:-runs/report-screenshot}
read -r -a gtt <<<"${GTT:-cargo run --release --quiet --}"
browser=${CHROMIUM:-}
if [ -z "$browser" ]; then
    for c in chromium chromium-browser google-chrome; do
        if command -v "$c" >/dev/null; then browser=$c; break; fi
    done
fi
if [ -z "$browser" ]; then
    echo "no chromium found: run scripts/provision-test-tools.sh or set CHROMIUM" >&2
    exit 2
fi

"${gtt[@]}" fly scripts/paper_flight_test.toml --plant jsbsim --out "$run_dir" --force
page=$(cd "$run_dir" && pwd)/report.html
shot=$(mktemp --suffix=.png)
trap 'rm -f "$shot"' EXIT
# The window the README's picture has always had: the page's head, the
# tracking table and the first figures.
"$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars \
    --window-size=1300,1500 --screenshot="$shot" "file://$page" 2>/dev/null
# A screenshot of a blank or failed page is a few kilobytes; the report's
# is far larger. Keep the old picture rather than replace it with that.
size=$(stat -c %s "$shot")
if [ "$size" -lt 50000 ]; then
    echo "the screenshot of $page is only $size bytes: not replacing docs/report-screenshot.png" >&2
    exit 1
fi
mv "$shot" docs/report-screenshot.png
trap - EXIT
echo "wrote docs/report-screenshot.png from $page"
