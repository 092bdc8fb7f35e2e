#!/usr/bin/env bash
# Screenshots a cordon HTML replay in headless Chromium, or checks that it renders.
#
#   scripts/replay-screenshot.sh [--play] [--budget MS] [--speed X] [--view group|all] HTML OUT.png [SECONDS]
#       screenshot of the replay at SECONDS (default 0) into OUT.png (1280x900); with
#       --play the page is playing (from SECONDS, for about MS of virtual time, default
#       3000 ms, at speed X); --view group zooms to the boxes. Runs the check below first
#       and fails like it.
#   scripts/replay-screenshot.sh --check [--play] [--budget MS] [--speed X] [--view V] HTML [SECONDS]
#       dumps the DOM after the page has run and fails (exit 1) unless the viewer has drawn
#       (<body data-rendered="1">) without a script error (no data-error); prints the time
#       the page shows (data-time) and whether it is playing.
#
# Exit codes: 0 fine, 1 the page failed to render or Chromium failed, 2 bad usage.
# Needs Chromium: `apt-get install -y chromium` (Debian; /usr/bin/chromium). Set CHROMIUM
# to use another binary.
set -euo pipefail

usage() {
    sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//' >&2
    exit 2
}

check=0 play=0 budget=3000 speed="" view=""
while [[ $# -gt 0 ]]; do
    case "$1" in
        --check) check=1; shift ;;
        --play) play=1; shift ;;
        --budget) [[ $# -ge 2 ]] || usage; budget="$2"; shift 2 ;;
        --speed) [[ $# -ge 2 ]] || usage; speed="$2"; shift 2 ;;
        --view) [[ $# -ge 2 ]] || usage; view="$2"; shift 2 ;;
        -h|--help) usage ;;
        --*) echo "unknown option $1" >&2; usage ;;
        *) break ;;
    esac
done

html="${1:-}"
[[ -n "$html" ]] || usage
if [[ $check -eq 1 ]]; then
    [[ $# -le 2 ]] || usage
    seconds="${2:-0}"
else
    [[ $# -ge 2 && $# -le 3 ]] || usage
    out="$2"
    seconds="${3:-0}"
fi
[[ -f "$html" ]] || { echo "no such file: $html" >&2; exit 2; }
[[ "$seconds" =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "SECONDS must be a number, got $seconds" >&2; exit 2; }
[[ "$budget" =~ ^[0-9]+$ ]] || { echo "--budget must be whole milliseconds, got $budget" >&2; exit 2; }
[[ -z "$speed" || "$speed" =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "--speed must be a number, got $speed" >&2; exit 2; }
[[ -z "$view" || "$view" == group || "$view" == all ]] || { echo "--view must be group or all, got $view" >&2; exit 2; }

chromium="${CHROMIUM:-$(command -v chromium || command -v chromium-browser || true)}"
[[ -n "$chromium" && -x "$chromium" ]] || {
    echo "Chromium not found: apt-get install -y chromium (or set CHROMIUM)" >&2
    exit 1
}

url="file://$(realpath "$html")"
if [[ $play -eq 1 ]]; then url="$url?play=1"; fi
url="$url#t=$seconds"
if [[ -n "$speed" ]]; then url="$url&speed=$speed"; fi
if [[ -n "$view" ]]; then url="$url&view=$view"; fi

profile="$(mktemp -d)"
trap 'rm -rf "$profile"' EXIT
run_chromium() {
    # A fresh profile and no background traffic: the page must work offline.
    "$chromium" --headless --no-sandbox --disable-gpu --disable-background-networking \
        --disable-component-update --disable-sync --no-first-run --hide-scrollbars \
        --user-data-dir="$profile" --window-size=1280,900 \
        --virtual-time-budget="$budget" "$@" "$url" 2>"$profile/chromium.log"
}

# The check: the viewer sets data-rendered="1" on <body> after its first draw, data-error on
# any script error.
dom="$(run_chromium --dump-dom)" || {
    echo "chromium failed:" >&2
    tail -n 20 "$profile/chromium.log" >&2
    exit 1
}
body_tag="$(grep -o '<body[^>]*>' <<<"$dom" | head -n 1 || true)"
if grep -q 'data-error=' <<<"$body_tag"; then
    echo "FAIL: the page reported a script error: $(grep -o 'data-error="[^"]*"' <<<"$body_tag")" >&2
    exit 1
fi
if ! grep -q 'data-rendered="1"' <<<"$body_tag"; then
    echo "FAIL: the page did not render (no data-rendered=\"1\" on <body>): $body_tag" >&2
    exit 1
fi
shown="$(grep -o 'data-time="[^"]*"' <<<"$body_tag" | cut -d'"' -f2 || true)"
playing="$(grep -o 'data-playing="[^"]*"' <<<"$body_tag" | cut -d'"' -f2 || true)"
echo "rendered: t = ${shown} s, playing = ${playing:-0}"

if [[ $check -eq 1 ]]; then exit 0; fi

# The screenshot, in a second run of the page (Chromium takes one action per run).
run_chromium --screenshot="$(realpath -m "$out")" >/dev/null || {
    echo "chromium failed to screenshot:" >&2
    tail -n 20 "$profile/chromium.log" >&2
    exit 1
}
[[ -s "$out" ]] || { echo "FAIL: no screenshot written to $out" >&2; exit 1; }
echo "wrote $out"
