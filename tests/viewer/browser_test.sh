#!/usr/bin/env bash
# Browser test of the replay viewer: records a short paper run, writes the HTML page with
# `endure view`, opens it in headless Chromium with the #test-scrub hook (which scrubs the real
# slider to the first and last frame and writes a verdict into the DOM), and checks that the page
# loaded with no console errors, drew a non-blank canvas and that scrubbing changed the picture.
# Usage: browser_test.sh ENDURE_CLI WORK_DIR. Exits 77 (ctest SKIP) when Chromium is missing.
set -euo pipefail

cli=$1
work=$2/browser_test
rm -rf "$work"
mkdir -p "$work"

browser=""
for candidate in chromium chromium-browser google-chrome; do
  if command -v "$candidate" >/dev/null 2>&1; then
    browser=$(command -v "$candidate")
    break
  fi
done
if [[ -z $browser ]]; then
  echo "SKIP: Chromium is not installed (Debian: apt-get install chromium); the viewer was not tested in a browser"
  exit 77
fi

"$cli" run --iterations 900 --record "$work/run.rec" --record-every 3 >/dev/null
"$cli" view "$work/run.rec" -o "$work/replay.html"

# Self-contained: no external scripts, styles or network addresses.
if grep -Eiq '<script[^>]+src=|<link[^>]+href=|https?://' "$work/replay.html"; then
  echo "FAIL: replay.html refers to something outside itself"
  exit 1
fi

profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
# Name resolution is disabled, so a page that tried the network would fail to load it.
timeout 120 "$browser" --headless --no-sandbox --disable-gpu --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync \
  --host-resolver-rules="MAP * ~NOTFOUND" --user-data-dir="$profile" --window-size=1280,800 \
  --enable-logging=stderr --v=0 --virtual-time-budget=5000 \
  --dump-dom "file://$work/replay.html#test-scrub" >"$work/dom.html" 2>"$work/browser.log" || {
  echo "FAIL: $browser exited with an error"
  tail -20 "$work/browser.log"
  exit 1
}

verdict=$(sed -n 's/.*<pre id="verdict">\([^<]*\)<\/pre>.*/\1/p' "$work/dom.html")
echo "verdict: ${verdict:-<none>}"
# Chromium logs page console output as CONSOLE lines; errors and uncaught exceptions fail.
console_errors=$(grep -E 'CONSOLE' "$work/browser.log" | grep -Ei 'error|uncaught' || true)
if [[ -n $console_errors ]]; then
  echo "FAIL: console errors:"
  echo "$console_errors"
  exit 1
fi
if [[ $verdict != "VERDICT PASS"* ]]; then
  echo "FAIL: the page's self-test did not pass (see $work/dom.html and $work/browser.log)"
  exit 1
fi
echo "PASS"
