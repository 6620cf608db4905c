#!/usr/bin/env bash
# Renders a bridgebump HTML report the way a reader sees it: a screenshot and
# a PDF printed by headless Chromium (Debian's package; installed if missing).
#   scripts/render-report.sh report.html            -> report.png, report.pdf
set -euo pipefail
html=${1:?usage: scripts/render-report.sh FILE.html}
[ -f "$html" ] || { echo "render-report: $html does not exist" >&2; exit 2; }
if ! command -v chromium >/dev/null; then
  apt-get update -qq && apt-get install -y -qq chromium >/dev/null
fi
base=${html%.html}
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run
       --disable-background-networking --disable-component-update --disable-sync
       --user-data-dir="$profile")
url="file://$(realpath "$html")"
chromium "${flags[@]}" --window-size=1000,1400 --screenshot="$base.png" "$url" 2>/dev/null
chromium "${flags[@]}" --no-pdf-header-footer --print-to-pdf="$base.pdf" "$url" 2>/dev/null
echo "written: $base.png, $base.pdf"
