#!/usr/bin/env bash
# Checks that the `twintrace regress` HTML report opens from file:// (no server) and renders:
# makes a report with one deliberately failing case (scene 2 with one sphere's material
# changed) and one passing case (scene 1), screenshots it with headless Chromium and checks
# the page is not blank and every image it links exists beside it.
#
# usage: bash tools/report_screenshot.sh [REPORT_DIR]   (default: build a report in
#        out/regress-screenshot/); the screenshot is written to REPORT_DIR/screenshot.png.
# Needs chromium (apt-get install -y chromium); without it, says so and exits 0 (skipped).
# TWINTRACE=path/to/twintrace picks the binary (default build/release/src/twintrace).
set -euo pipefail
cd "$(dirname "$0")/.."

BROWSER=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$BROWSER" ]; then
  echo "report_screenshot: SKIPPED: chromium is not installed (apt-get install -y chromium)"
  exit 0
fi

if [ $# -ge 1 ]; then
  REPORT=$1
else
  BIN=${TWINTRACE:-build/release/src/twintrace}
  [ -x "$BIN" ] || { echo "report_screenshot: no $BIN: build first (bash tools/build.sh release) or set TWINTRACE" >&2; exit 2; }
  WORK=out/regress-screenshot
  rm -rf "$WORK" && mkdir -p "$WORK/ref"
  sed 's/name="chrome"/name="ruby"/' scenes/scene2.xml > "$WORK/scene2.xml"
  cp scenes/scene2_config.xml "$WORK/scene2_config.xml"
  cp reference/scene1.png "$WORK/ref/scene1.png"
  cp reference/scene2.png "$WORK/ref/scene2.png"
  cat > "$WORK/ref/manifest.txt" <<MANIFEST
scene1 ../../../scenes/scene1_config.xml shadow.use=1 reflection.depth=1
scene2 ../scene2_config.xml shadow.use=1 reflection.depth=1
MANIFEST
  REPORT=$WORK/report
  set +e
  "$BIN" regress --manifest "$WORK/ref/manifest.txt" --report "$REPORT"
  rc=$?
  set -e
  [ "$rc" -eq 1 ] || { echo "report_screenshot: expected the perturbed run to fail (exit 1), got $rc" >&2; exit 1; }
fi

PAGE=$(cd "$REPORT" && pwd)/index.html
[ -f "$PAGE" ] || { echo "report_screenshot: no $PAGE" >&2; exit 1; }
missing=0
for src in $(grep -o 'src="[^"]*"' "$PAGE" | sed 's/^src="//; s/"$//'); do
  [ -f "$REPORT/$src" ] || { echo "report_screenshot: $PAGE links $src, which is missing" >&2; missing=1; }
done
[ "$missing" -eq 0 ] || exit 1

SHOT=$(cd "$REPORT" && pwd)/screenshot.png
PROFILE=$(mktemp -d)
trap 'rm -rf "$PROFILE"' EXIT
rm -f "$SHOT"
timeout 120 "$BROWSER" --headless --no-sandbox --disable-gpu --disable-background-networking \
  --disable-component-update --disable-sync --no-first-run --user-data-dir="$PROFILE" \
  --hide-scrollbars --window-size=1280,1400 --screenshot="$SHOT" "file://$PAGE" >/dev/null 2>&1 || true
[ -s "$SHOT" ] || { echo "report_screenshot: chromium wrote no screenshot" >&2; exit 1; }

# A blank page (white, or broken images only) has almost no variation (StdDev, of 255); a
# rendered report has dark scene images beside text on a light background (about 95 here).
stats=$(oiiotool "$SHOT" --printstats 2>/dev/null | grep -i "stddev" | head -1 | sed 's/^ *//')
stddev=$(echo "$stats" | sed -n 's/.*StdDev: *\([0-9.]*\).*/\1/p')
awk -v s="${stddev:-0}" 'BEGIN { exit !(s > 20) }' || {
  echo "report_screenshot: the screenshot looks blank ($stats)" >&2; exit 1; }
echo "report_screenshot: OK: $SHOT ($(grep -c 'class="case' "$PAGE") cases, $stats)"
