#!/usr/bin/env bash
# The main job: bootstrap, build, then evolve obstacle avoidance on the two-wheeled robot over
# real DDS processes (two societies, each a physics bridge + 4 ihu_node, and the evolver; two
# societies are twice as fast as one on two cores, docs/performance.md), then try the
# champion from a start pose never used in evolution for 60 s of simulated time.
#   run.sh [--run-dir DIR] [--societies K] [--wiring mesh|relay]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
run_dir=$root/runs/main_$(date +%Y%m%d_%H%M%S) societies=2 wiring=relay
while [ $# -gt 0 ]; do
  case $1 in
    --run-dir) run_dir=$2; shift 2 ;;
    --societies) societies=$2; shift 2 ;;
    --wiring) wiring=$2; shift 2 ;;
    *) echo "run.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
"$root/launch_scripts/build.sh"
config=$root/experiments/two_wheeled_avoid.pbtxt
echo "run.sh: evolving obstacle avoidance ($config) over Fast DDS, $societies $wiring societ$([ "$societies" = 1 ] && echo y || echo ies); about 7 minutes on 2 cores"
"$root/launch_scripts/evolve.sh" --config "$config" --societies "$societies" --wiring "$wiring" --run-dir "$run_dir"

echo "run.sh: the champion from pose 'elsewhere' (never used in evolution), 60 s simulated, in-process:"
result=$("$root/build/bin/evolver_node" evaluate --champion "$run_dir/champion.pbtxt" --inprocess \
  --pose elsewhere --duration-s 60 --trajectory-csv "$run_dir/elsewhere_trajectory.csv" \
  --trajectory-svg "$run_dir/elsewhere_path.svg")
echo "$result" > "$run_dir/elsewhere.json"
echo "$result"
distance=$(echo "$result" | sed -n 's/.*"distance_m":\([^,}]*\).*/\1/p' | awk '{ printf "%.2f", $1 }')
contacts=$(echo "$result" | sed -n 's/.*"obstacle_contact_ticks":\([^,}]*\).*/\1/p' | awk '{ printf "%d", $1 }')
echo
best=$(sed -n 's/^fitness: //p' "$run_dir/champion.pbtxt" | awk '{ printf "%.3f", $1 }')
echo "run.sh: learned: the best society scored $best (Floreano-Mondada fitness; 1 = full speed ahead, straight, nothing in sight);"
echo "run.sh: from a start never used in evolution it drove ${distance} m in 60 s, touching an obstacle in ${contacts} ticks."
echo "run.sh: champion  $run_dir/champion.pbtxt"
echo "run.sh: log       $run_dir/evolver.log (and one log per process), per generation $run_dir/generations.csv"
echo "run.sh: plots     $run_dir/fitness.svg (fitness per generation), $run_dir/elsewhere_path.svg (the unseen-start path)"
