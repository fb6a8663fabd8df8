#!/usr/bin/env bash
# Browser test of the replay viewer: records a short paper run, writes the HTML page with
# `endure view`, opens it in headless Chromium with the #test-scrub hook (which scrubs the real
# slider to the first and last frame and writes a verdict into the DOM), and checks that the page
# loaded with no console errors, drew a non-blank canvas and that scrubbing changed the picture.
# Then the deep link: #t=10&test-deeplink opens at the frame of 10 s; a plain #t=10 opens there
# and plays (its play button shows pause and its clock is not behind 10 s; how far it got depends
# on how many frames a loaded machine renders in the virtual time budget); #t=10&paused stays.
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
# open_page FRAGMENT NAME: the page's DOM after 5 s of virtual time into $work/NAME.html.
# Name resolution is disabled, so a page that tried the network would fail to load it.
open_page() {
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --host-resolver-rules="MAP * ~NOTFOUND" --user-data-dir="$profile" --window-size=1280,800 \
    --enable-logging=stderr --v=0 --virtual-time-budget=5000 \
    --dump-dom "file://$work/replay.html$1" >"$work/$2.html" 2>"$work/$2.log" || {
    echo "FAIL: $browser exited with an error on $1"
    tail -20 "$work/$2.log"
    exit 1
  }
  # Chromium logs page console output as CONSOLE lines; errors and uncaught exceptions fail.
  local console_errors
  console_errors=$(grep -E 'CONSOLE' "$work/$2.log" | grep -Ei 'error|uncaught' || true)
  if [[ -n $console_errors ]]; then
    echo "FAIL: console errors on $1:"
    echo "$console_errors"
    exit 1
  fi
}
verdict_of() { sed -n 's/.*<pre id="verdict">\([^<]*\)<\/pre>.*/\1/p' "$work/$1.html"; }
# The simulated time the clock shows ("iteration N  t = X s").
clock_of() { sed -n 's/.*<span id="clock">[^<]*t = \([0-9.]*\) s<\/span>.*/\1/p' "$work/$1.html"; }
# The play button's glyph: "pause" (two bars) while playing, "play" (a triangle) otherwise.
button_of() { if grep -q '<button id="play"[^>]*>❚❚' "$work/$1.html"; then echo pause; else echo play; fi; }

open_page "#test-scrub" dom
verdict=$(verdict_of dom)
echo "verdict: ${verdict:-<none>}"
if [[ $verdict != "VERDICT PASS"* ]]; then
  echo "FAIL: the page's self-test did not pass (see $work/dom.html and $work/dom.log)"
  exit 1
fi

open_page "#t=10&test-deeplink" deeplink
verdict=$(verdict_of deeplink)
echo "deep link verdict: ${verdict:-<none>}"
if [[ $verdict != "VERDICT PASS"* ]]; then
  echo "FAIL: #t=10 did not open at 10 s (see $work/deeplink.html)"
  exit 1
fi

open_page "#t=10" playing
playing=$(clock_of playing)
open_page "#t=10&paused" paused
paused=$(clock_of paused)
echo "clock after 5 s: #t=10 at ${playing:-?} s (button $(button_of playing)), #t=10&paused at ${paused:-?} s (button $(button_of paused))"
if [[ $(button_of playing) != pause || $(button_of paused) != play ]] ||
  ! awk -v p="$playing" -v q="$paused" 'BEGIN { exit !(p >= q && q <= 10 && q > 9) }'; then
  echo "FAIL: the viewer did not open playing from 10 s, or &paused did not hold it there"
  exit 1
fi
echo "PASS"
