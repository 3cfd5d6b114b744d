#!/usr/bin/env bash
# Society benchmarks on this machine (docs/performance.md):
#   - control ticks per second of one society: in-process, relay, mesh (real processes);
#     ticks/s = (ticks_long - ticks_short) / (wall_long - wall_short), so start-up and
#     discovery cancel out;
#   - start-up: from spawning the bridge, the IHUs and the evolver until the result of a
#     one-tick episode;
#   - resident (VmRSS) and proportional (Pss) memory of one ihu_node after an episode.
#   bench/society_bench.sh [--robot two_wheeled] [--champion FILE] [--short-s 10] [--long-s 310]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$root/launch_scripts/lib.sh"
robot=two_wheeled champion="" short_s=10 long_s=310 domain=${IHU_DOMAIN:-91}
while [ $# -gt 0 ]; do
  case $1 in
    --robot) robot=$2; shift 2 ;;
    --champion) champion=$2; shift 2 ;;
    --short-s) short_s=$2; shift 2 ;;
    --long-s) long_s=$2; shift 2 ;;
    *) echo "society_bench.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
ihu_need_binaries
work=$(mktemp -d)
trap 'ihu_stop_children; rm -rf "$work"' EXIT INT TERM
if [ -z "$champion" ]; then
  # the robot's shipped champion, as a workload
  champion=$(ls "$root/robots/$robot/champions/"*.pbtxt | head -n 1)
fi
now() { date +%s.%N; }
period=$(sed -n 's/^[[:space:]]*control_period_s: *\([0-9.]*\).*/\1/p' "$champion" | head -n 1)

# ticks/s of one episode pair; "$@" selects the transport (in-process flags or none)
rate() {
  local t0 t1 t2
  t0=$(now); "$IHU_BIN/evolver_node" evaluate --champion "$champion" --duration-s "$short_s" "$@" >"$work/short.json" 2>"$work/short.err" || { cat "$work/short.err" >&2; exit 1; }
  t1=$(now); "$IHU_BIN/evolver_node" evaluate --champion "$champion" --duration-s "$long_s" "$@" >"$work/long.json" 2>"$work/long.err" || { cat "$work/long.err" >&2; exit 1; }
  t2=$(now)
  awk -v a="$t0" -v b="$t1" -v c="$t2" -v s="$short_s" -v l="$long_s" -v p="$period" \
    'BEGIN { printf "%.0f", (l - s) / p / ((c - b) - (b - a)) }'
}

echo "robot $robot, champion $champion, control period $period s, episodes of $short_s s and $long_s s"
echo "in-process relay: $(rate --inprocess --wiring relay) ticks/s"
echo "in-process mesh:  $(rate --inprocess --wiring mesh) ticks/s"
for wiring in relay mesh; do
  t0=$(now)
  ihu_start_society "$robot" 0 "$wiring" "$domain" "$work" 2>/dev/null
  "$IHU_BIN/evolver_node" evaluate --champion "$champion" --duration-s "$period" --domain "$domain" >/dev/null 2>&1
  t1=$(now)
  echo "dds $wiring: start-up to first tick (spawn of $((${#IHU_CHILDREN[@]})) processes + evolver until a 1-tick result) $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }') s"
  echo "dds $wiring: $(rate --domain "$domain") ticks/s"
  ihu=${IHU_CHILDREN[1]}
  rss=$(awk '/^VmRSS/ {print $2}' /proc/"$ihu"/status)
  pss=$(awk '/^Pss:/ {print $2}' /proc/"$ihu"/smaps_rollup)
  echo "dds $wiring: one ihu_node VmRSS $((rss / 1024)) MB ($rss kB), Pss $((pss / 1024)) MB ($pss kB)"
  ihu_stop_children
  domain=$((domain + 1))
done
