#!/usr/bin/env bash
# Evaluations per second of the evolver against the number of DDS societies: two generations
# of the shipped experiment (seed 2), K societies on this machine, wall time from the log.
#   bench/farm_bench.sh [K ...]      (default: 1 2 4)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
config=$root/experiments/two_wheeled_avoid.pbtxt
domain=${IHU_DOMAIN:-51}
[ $# -gt 0 ] || set -- 1 2 4
for k in "$@"; do
  dir=$(mktemp -d)
  "$root/launch_scripts/evolve.sh" --config "$config" --societies "$k" --domain "$domain" \
    --run-dir "$dir" -- --generations 2 >/dev/null 2>&1
  awk -F, -v k="$k" 'NR > 1 { e += $3; w += $2 } END { printf "societies %d: %d episodes in %.1f s = %.1f episodes/s\n", k, e, w, e / w }' "$dir/timing.csv"
  sha=$(sha256sum "$dir/champion.pbtxt" | cut -c1-16)
  echo "societies $k: champion sha256 $sha"
  rm -rf "$dir"
  domain=$((domain + 1))
done
