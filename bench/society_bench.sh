#!/usr/bin/env bash
# Society benchmarks on this machine (docs/performance.md):
#   - control ticks per second of one society: in-process, relay, mesh (real processes);
#     ticks/s = (ticks_long - ticks_short) / (wall_long - wall_short), so start-up and
#     discovery cancel out;
#   - evaluations per second: one generation of a small evolution (16 episodes of the
#     experiment's length) on the same society, from the evolver's timing.csv;
#   - start-up: from spawning the bridge, the IHUs and the evolver until the result of a
#     one-tick episode;
#   - resident (VmRSS) and proportional (Pss) memory of every ihu_node after the episodes
#     (mean and largest).
#   bench/society_bench.sh [--robot two_wheeled] [--champion FILE] [--config FILE]
#                          [--short-s 10] [--long-s 310] [--substeps N] [--secure DIR]
# --secure: the DDS societies and the evolver join with DDS-Security (secure_society.sh), for
# its cost (docs/security.md); the in-process figures are the same either way.
# --substeps overrides the physics substeps of every episode (1 isolates the society's own
# cost from the physics); the default is the experiment's.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$root/launch_scripts/lib.sh"
robot=two_wheeled champion="" config="" short_s=10 long_s=310 domain=${IHU_DOMAIN:-91} substeps=()
while [ $# -gt 0 ]; do
  case $1 in
    --robot) ihu_value "$@"; robot=$2; shift 2 ;;
    --champion) ihu_value "$@"; champion=$2; shift 2 ;;
    --config) ihu_value "$@"; config=$2; shift 2 ;;
    --short-s) ihu_value "$@"; short_s=$2; shift 2 ;;
    --long-s) ihu_value "$@"; long_s=$2; shift 2 ;;
    --substeps) ihu_value "$@"; substeps=(--substeps "$2"); shift 2 ;;
    --secure) ihu_value "$@"; ihu_use_secure "$2"; shift 2 ;;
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
if [ -z "$config" ]; then
  config=$(ls "$root/experiments/"*.pbtxt | xargs grep -l "robot: \"$robot\"" | head -n 1)
fi
# the small evolution: 4 neurons per subpopulation, 4 trials each = 16 episodes, 1 generation
sed -e 's/subpopulation_size: *[0-9]*/subpopulation_size: 4/' \
    -e 's/trials_per_neuron: *[0-9]*/trials_per_neuron: 4/' "$config" >"$work/small.pbtxt"
grep -q trials_per_neuron "$work/small.pbtxt" || sed -i 's/subpopulation_size: 4/subpopulation_size: 4 trials_per_neuron: 4/' "$work/small.pbtxt"
now() { date +%s.%N; }
period=$(sed -n 's/^[[:space:]]*control_period_s: *\([0-9.]*\).*/\1/p' "$champion" | head -n 1)

# ticks/s of one episode pair; "$@" selects the transport (in-process flags or none)
rate() {
  local t0 t1 t2
  t0=$(now); "$IHU_BIN/evolver_node" evaluate --champion "$champion" --duration-s "$short_s" "${substeps[@]}" "$@" >"$work/short.json" 2>"$work/short.err" || { cat "$work/short.err" >&2; exit 1; }
  t1=$(now); "$IHU_BIN/evolver_node" evaluate --champion "$champion" --duration-s "$long_s" "${substeps[@]}" "$@" >"$work/long.json" 2>"$work/long.err" || { cat "$work/long.err" >&2; exit 1; }
  t2=$(now)
  awk -v a="$t0" -v b="$t1" -v c="$t2" -v s="$short_s" -v l="$long_s" -v p="$period" \
    'BEGIN { printf "%.0f", (l - s) / p / ((c - b) - (b - a)) }'
}

# evaluations/s of one generation of the small evolution; "$@" selects the transport
evaluations() {
  rm -rf "$work/evo"
  "$IHU_BIN/evolver_node" evolve --config "$work/small.pbtxt" --run-dir "$work/evo" --generations 1 "$@" \
    >"$work/evo.log" 2>&1 || { cat "$work/evo.log" >&2; exit 1; }
  awk -F, 'NR == 2 { printf "%.2f (%d episodes in %.2f s)", $4, $3, $2 }' "$work/evo/timing.csv"
}

echo "robot $robot, champion $champion, control period $period s${substeps:+, substeps ${substeps[1]}}, episodes of $short_s s and $long_s s, DDS-Security $([ -n "${IHU_SECURE:-}" ] && echo "on ($IHU_SECURE)" || echo off)"
echo "in-process relay: $(rate --inprocess --wiring relay) ticks/s"
echo "in-process mesh:  $(rate --inprocess --wiring mesh) ticks/s"
echo "in-process: $(evaluations --inprocess) evaluations/s (1 worker, the experiment's wiring and substeps)"
status=0
for wiring in relay mesh; do
  t0=$(now)
  ihu_start_society "$robot" 0 "$wiring" "$domain" "$work" 2>/dev/null
  if ! "$IHU_BIN/evolver_node" evaluate --champion "$champion" --duration-s "$period" --domain "$domain" \
       >/dev/null 2>"$work/startup.err"; then
    # say why, and go on with the next wiring (a secure mesh society may never complete:
    # docs/security.md)
    echo "dds $wiring: no figures: the 1-tick evaluate failed: $(tail -n 1 "$work/startup.err")"
    status=1
    ihu_stop_children
    domain=$((domain + 1))
    continue
  fi
  t1=$(now)
  echo "dds $wiring: start-up to first tick (spawn of $((${#IHU_CHILDREN[@]})) processes + evolver until a 1-tick result) $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }') s"
  echo "dds $wiring: $(rate --domain "$domain") ticks/s"
  echo "dds $wiring: $(evaluations --domain "$domain") evaluations/s (the experiment's substeps)"
  rss_sum=0 pss_sum=0 rss_max=0 pss_max=0 n=0
  for pid in "${IHU_CHILDREN[@]:1}"; do
    rss=$(awk '/^VmRSS/ {print $2}' /proc/"$pid"/status)
    pss=$(awk '/^Pss:/ {print $2}' /proc/"$pid"/smaps_rollup)
    rss_sum=$((rss_sum + rss)) pss_sum=$((pss_sum + pss)) n=$((n + 1))
    [ "$rss" -gt "$rss_max" ] && rss_max=$rss
    [ "$pss" -gt "$pss_max" ] && pss_max=$pss
  done
  echo "dds $wiring: $n ihu_node: VmRSS mean $((rss_sum / n)) kB (largest $rss_max kB), Pss mean $((pss_sum / n)) kB (largest $pss_max kB)"
  ihu_stop_children
  domain=$((domain + 1))
done
exit $status
