#!/usr/bin/env bash
# The main job: bootstrap, build, then the seed paper's first Aibo experiment, keep standing
# with as few movement commands as possible, evolved over real DDS processes: two societies,
# each a physics bridge + 31 ihu_node (one per servo, joint sensor, paw switch and
# accelerometer axis), and the evolver, with the paper's Table 1 ESP (400 episodes of 10 s per
# generation), for one generation of seed 3: ESP's first 400 teams, of which seed 3's best
# holds the stand (4 movement commands in 10 s at 99.6 % of the stand height; seeds 1-12 scanned
# in-process, docs/results.md "The main job"). A generation takes 6.5-10 minutes over DDS here
# (0.7-1.0 episodes/s), so one fits in the job's 15 minutes. Then the champion is replayed for
# twice the evaluation time and recorded for the viewer.
#   run.sh [--run-dir DIR] [--societies K] [--wiring mesh|relay] [--generations G] [--seed S]
#          [--secure DIR]   (DDS-Security: launch_scripts/secure_society.sh; docs/security.md)
# The run checkpoints every generation: `launch_scripts/evolve.sh --resume DIR --societies K`
# continues it (and `-- --generations N` extends it). TERM or Ctrl-C stops every process it
# started.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
run_dir=$root/runs/main_$(date +%Y%m%d_%H%M%S) societies=2 wiring=relay generations=1 seed=3
while [ $# -gt 0 ]; do
  case $1 in
    --run-dir) ihu_value "$@"; run_dir=$2; shift 2 ;;
    --societies) ihu_value "$@"; societies=$2; shift 2 ;;
    --wiring) ihu_value "$@"; wiring=$2; shift 2 ;;
    --generations) ihu_value "$@"; generations=$2; shift 2 ;;
    --seed) ihu_value "$@"; seed=$2; shift 2 ;;
    --secure) ihu_value "$@"; ihu_use_secure "$2"; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "run.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
"$root/launch_scripts/build.sh"
config=$root/experiments/aibo_stand.pbtxt
echo "run.sh: evolving the Aibo stand ($config, seed $seed, $generations generations) over Fast DDS:"
echo "run.sh: $societies $wiring societ$([ "$societies" = 1 ] && echo y || echo ies) of 32 processes each; 6.5-10 minutes per generation on 2 cores"
# in the background, so that a TERM to this script reaches evolve.sh (which stops its
# processes) instead of leaving it running without its parent
"$root/launch_scripts/evolve.sh" --config "$config" --societies "$societies" --wiring "$wiring" \
  --run-dir "$run_dir" -- --seed "$seed" --generations "$generations" &
evolve_pid=$!
trap 'kill -TERM "$evolve_pid" 2>/dev/null; wait "$evolve_pid"; exit 143' INT TERM
status=0
wait "$evolve_pid" || status=$?
trap - INT TERM
[ "$status" -eq 0 ] || exit "$status"

echo "run.sh: the champion replayed for 20 s (twice the evaluation time), in-process:"
result=$("${IHU_BIN_DIR:-${IHU_BUILD_DIR:-$root/build}/bin}/evolver_node" evaluate --champion "$run_dir/champion.pbtxt" --inprocess \
  --duration-s 20 --trajectory-csv "$run_dir/replay_trajectory.csv" --record "$run_dir/replay.mcap")
echo "$result" > "$run_dir/replay.json"
echo "$result"
value() { echo "$result" | sed -n "s/.*\"$1\":\\([^,}]*\\).*/\\1/p"; }
height=$(value final_height_m) movements=$(value movements) paws=$(value contacts_down) ticks=$(value ticks)
echo
best=$(sed -n 's/^fitness: //p' "$run_dir/champion.pbtxt" | awk '{ printf "%.4g", $1 }')
awk -v h="$height" -v m="$movements" -v p="$paws" -v t="$ticks" -v b="$best" 'BEGIN {
  printf "run.sh: learned: best fitness %s (finalHeight / (movements + 1); 0.146 = Sony stand height with no movement)\n", b
  printf "run.sh: replayed for 20 s: trunk at %.3f m (%.0f%% of the 0.146 m stand), %d movement commands in %d ticks x 12 servos, %d paws down\n", h, 100 * h / 0.146, m, t, p
  # the stand'"'"'s bar (docs/results.md): height and stillness; on the rigid model a hind paw
  # often hangs 0.3 mm above the floor in Sony'"'"'s stand until the body settles, so 3 paws count
  ok = (h >= 0.95 * 0.146 && m <= 0.01 * 12 * t && p >= 3)
  printf "run.sh: %s\n", ok ? "it stands: >= 95% of the stand height, movements under 1% of the servo-ticks" : "not yet standing still by the bar (>= 95% height, movements under 1% of the servo-ticks): resume it for more generations"
}'
echo "run.sh: champion  $run_dir/champion.pbtxt"
echo "run.sh: log       $run_dir/evolver.log (and one log per process), per generation $run_dir/generations.csv, $run_dir/best_trials.csv"
echo "run.sh: plot      $run_dir/fitness.svg"
echo "run.sh: watch it  ./launch_scripts/view.sh $run_dir/replay.mcap  (then open the address it prints; docs/recordings.md)"
