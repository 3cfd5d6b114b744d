#!/usr/bin/env bash
# Where a society's start-up goes (docs/performance.md, "Start-up, measured again"): spawns one
# society (ihu_start_society, as the launchers do), then times a 1-tick `evolver_node evaluate`
# against it, and prints the two phases; then the CPU time (utime + stime) its processes spent
# to get there, in all and per process.
#   bench/startup_phases.sh [--robot aibo_ers7] [--champion FILE] [--domain N] [--runs 3]
# Environment as for every node (IHU_DDS_PROFILES, IHU_DDS_PARTICIPANT, ROS_DISCOVERY_SERVER...).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$root/launch_scripts/lib.sh"
robot=aibo_ers7 champion="" domain=${IHU_DOMAIN:-160} runs=3
while [ $# -gt 0 ]; do
  case $1 in
    --robot) ihu_value "$@"; robot=$2; shift 2 ;;
    --champion) ihu_value "$@"; champion=$2; shift 2 ;;
    --domain) ihu_value "$@"; domain=$2; shift 2 ;;
    --runs) ihu_value "$@"; runs=$2; shift 2 ;;
    -h|--help) sed -n '2,7p' "$0"; exit 0 ;;
    *) echo "startup_phases.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
ihu_check_domain "$domain" --domain
[[ $runs =~ ^[1-9][0-9]*$ ]] || { echo "startup_phases.sh: --runs: must be a positive integer (value '$runs')" >&2; exit 2; }
ihu_need_binaries
[ -n "$champion" ] || champion=$(ls "$root/robots/$robot/champions/"*.pbtxt | head -n 1)
period=$(sed -n 's/^[[:space:]]*control_period_s: *\([0-9.]*\).*/\1/p' "$champion" | head -n 1)
work=$(mktemp -d)
trap 'ihu_stop_children; rm -rf "$work"' EXIT INT TERM
now() { date +%s.%N; }
tck=$(getconf CLK_TCK)
for ((r = 1; r <= runs; r++)); do
  t0=$(now)
  ihu_start_society "$robot" 0 relay "$domain" "$work" 2>/dev/null
  t1=$(now)
  "$IHU_BIN/evolver_node" evaluate --champion "$champion" --duration-s "${period:-0.032}" --domain "$domain" >/dev/null 2>"$work/eval.err" ||
    { cat "$work/eval.err" >&2; exit 1; }
  t2=$(now)
  cpu=$(for pid in "${IHU_CHILDREN[@]}"; do awk '{ print $14 + $15 }' "/proc/$pid/stat"; done |
        awk -v t="$tck" '{ s += $1; n++; if ($1 > m) m = $1 } END { printf "%.2f s of CPU in all, %.0f ms each on average, largest %.0f ms", s / t, 1000 * s / t / n, 1000 * m / t }')
  awk -v a="$t0" -v b="$t1" -v c="$t2" -v n="${#IHU_CHILDREN[@]}" -v cpu="$cpu" \
    'BEGIN { printf "spawn of %d processes %.2f s, 1-tick evaluate %.2f s, total %.2f s; %s\n", n, b - a, c - b, c - a, cpu }'
  ihu_stop_children
  domain=$((domain + 1))
done
