#!/usr/bin/env bash
# Serves the replay viewer for one recording on this machine only and prints its address.
#   view.sh RECORDING.mcap [--port P] [--robot NAME]   (Ctrl-C stops it)
#   view.sh RECORDING.mcap --screenshot OUT.png [--tick N] [--size WxH]   (headless Chromium)
# RECORDING: from `evolver_node evaluate --record FILE.mcap` (docs/recordings.md). The robot
# folder (its URDF) is the one the recording names, under robots/. Needs the built viewer
# (build/viewer, from ./launch_scripts/build.sh); nothing is fetched from the network.
# --screenshot: the page at tick N (default: the last) as PNG, and the page's status line.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
case ${1:-} in -h|--help) sed -n '2,8p' "$0"; exit 0 ;; esac

recording="" port=8765 robot="" screenshot="" tick="" size=1280x900
while [ $# -gt 0 ]; do
  case $1 in
    --port) ihu_value "$@"; port=$2; shift 2 ;;
    --robot) ihu_value "$@"; robot=$2; shift 2 ;;
    --screenshot) ihu_value "$@"; screenshot=$2; shift 2 ;;
    --tick) ihu_value "$@"; tick=$2; shift 2 ;;
    --size) ihu_value "$@"; size=$2; shift 2 ;;
    --*) echo "view.sh: unknown flag '$1'" >&2; exit 2 ;;
    *) [ -z "$recording" ] || { echo "view.sh: one recording only (value '$1')" >&2; exit 2; }
       recording=$1; shift ;;
  esac
done
[ -n "$recording" ] || { echo "view.sh: no recording (view.sh RECORDING.mcap)" >&2; exit 2; }
[ -f "$recording" ] || { echo "view.sh: RECORDING: no such file (value '$recording')" >&2; exit 2; }
[[ $port =~ ^[0-9]+$ ]] && [ "$port" -ge 1 ] && [ "$port" -le 65535 ] ||
  { echo "view.sh: --port: must be in 1..65535 (value '$port')" >&2; exit 2; }
[ -z "$tick" ] || [[ $tick =~ ^[0-9]+$ ]] || { echo "view.sh: --tick: must be a tick number (value '$tick')" >&2; exit 2; }
[[ $size =~ ^[0-9]+x[0-9]+$ ]] || { echo "view.sh: --size: must be WIDTHxHEIGHT (value '$size')" >&2; exit 2; }
if [ -n "$screenshot" ]; then
  [ -d "$(dirname "$screenshot")" ] && [ ! -d "$screenshot" ] ||
    { echo "view.sh: --screenshot: cannot write there (value '$screenshot')" >&2; exit 2; }
  chrome=$(command -v chromium || true)
  [ -n "$chrome" ] || { echo "view.sh: --screenshot: needs chromium (./launch_scripts/bootstrap.sh)" >&2; exit 2; }
fi
viewer=${IHU_BUILD_DIR:-$IHU_ROOT/build}/viewer
[ -f "$viewer/viewer.js" ] || { echo "view.sh: $viewer/viewer.js: missing; build first (./launch_scripts/build.sh)" >&2; exit 2; }

# the recording says which robot it is (and is read whole once: a broken file stops here)
if [ -z "$robot" ]; then
  summary=$(node "$IHU_ROOT/viewer/mcap_summary.mjs" "$recording") ||
    { echo "view.sh: RECORDING: not a readable recording (value '$recording')" >&2; exit 2; }
  robot=$(sed -n 's/^metadata episode .*robot=\([^ ]*\).*/\1/p' <<<"$summary")
fi
[ -f "$IHU_ROOT/robots/$robot/robot.urdf" ] ||
  { echo "view.sh: --robot: no robots/$robot/robot.urdf (value '$robot')" >&2; exit 2; }

# one folder to serve: the page, the recording and the robot folder, linked
site=$(mktemp -d /tmp/ihu_view.XXXXXX)
cleanup() {
  if [ -n "${server:-}" ]; then
    kill "$server" 2>/dev/null || true
    wait "$server" 2>/dev/null || true
  fi
  rm -rf "$site" "$site.log"
}
trap cleanup EXIT
trap 'exit 0' INT TERM
ln -s "$viewer/index.html" "$viewer/viewer.js" "$site/"
ln -s "$(cd "$(dirname "$recording")" && pwd)/$(basename "$recording")" "$site/recording.mcap"
ln -s "$IHU_ROOT/robots/$robot" "$site/robot"

python3 -m http.server "$port" --bind 127.0.0.1 --directory "$site" >"$site.log" 2>&1 &
server=$!
for _ in $(seq 50); do
  grep -q "Serving HTTP" "$site.log" 2>/dev/null && break
  kill -0 "$server" 2>/dev/null || { echo "view.sh: --port: cannot serve on 127.0.0.1:$port ($(tail -n 1 "$site.log"))" >&2; rm -f "$site.log"; exit 2; }
  sleep 0.1
done
rm -f "$site.log"
if [ -z "$screenshot" ]; then
  echo "view.sh: $robot replay at http://127.0.0.1:$port/ (Ctrl-C stops it)"
  wait "$server"
  exit 0
fi

# headless: the page paused at the tick, its status line, then the picture
ticks=$(sed -n 's/^channel [0-9]* \/trunk_pose json schema [0-9]* messages \([0-9]*\)$/\1/p' <<<"${summary:-}")
[ -n "$tick" ] || tick=$(( ${ticks:-1} - 1 ))
url="http://127.0.0.1:$port/?tick=$tick"
chrome_flags=(--headless --no-sandbox --user-data-dir="$site/.chromium" --use-angle=swiftshader
              --enable-unsafe-swiftshader --hide-scrollbars --window-size="${size/x/,}"
              --virtual-time-budget=20000)
dom=$(timeout 120 "$chrome" "${chrome_flags[@]}" --dump-dom "$url" 2>/dev/null) || true
page=$(sed -n 's/.*<pre id="status">\([^<]*\)<\/pre>.*/\1/p' <<<"$dom")
grep -q 'data-ready="1"' <<<"$dom" ||
  { echo "view.sh: the page did not show the recording: ${page:-no status}" >&2; exit 1; }
echo "view.sh: page: $page"
timeout 120 "$chrome" "${chrome_flags[@]}" --screenshot="$screenshot" "$url" >/dev/null 2>&1 ||
  { echo "view.sh: chromium made no screenshot" >&2; exit 1; }
echo "view.sh: screenshot $screenshot ($size, tick $tick)"
