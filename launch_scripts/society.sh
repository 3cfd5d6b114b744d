#!/usr/bin/env bash
# Starts one IHU society: the physics bridge and one ihu_node per device of the robot.
# Runs until Ctrl-C / TERM, then stops every child it started, by PID.
#   society.sh --robot NAME --society K [--wiring mesh|relay] [--domain D] [--run-dir DIR]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

robot="" society="" wiring=relay domain=${IHU_DOMAIN:-0} run_dir=""
while [ $# -gt 0 ]; do
  case $1 in
    --robot) robot=$2; shift 2 ;;
    --society) society=$2; shift 2 ;;
    --wiring) wiring=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --run-dir) run_dir=$2; shift 2 ;;
    -h|--help) sed -n '2,5p' "$0"; exit 0 ;;
    *) echo "society.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[ -n "$robot" ] || { echo "society.sh: --robot is required" >&2; exit 2; }
[ -n "$society" ] || { echo "society.sh: --society is required" >&2; exit 2; }
case $wiring in mesh|relay) ;; *) echo "society.sh: --wiring: must be mesh or relay (value '$wiring')" >&2; exit 2 ;; esac
[ -n "$run_dir" ] || run_dir=$IHU_ROOT/runs/society_${robot}_s${society}_$(date +%Y%m%d_%H%M%S)
mkdir -p "$run_dir"
ihu_need_binaries

trap 'ihu_stop_children; exit 0' INT TERM
ihu_start_society "$robot" "$society" "$wiring" "$domain" "$run_dir"
echo "society.sh: pids ${IHU_CHILDREN[*]}"
# stay up while the children do; if one dies, stop the rest and say which
while :; do
  for pid in "${IHU_CHILDREN[@]}"; do
    if ! kill -0 "$pid" 2>/dev/null; then
      ihu_log "society.sh: process $pid ended; stopping the society"
      ihu_stop_children
      exit 1
    fi
  done
  sleep 0.5 &
  wait $! || true
done
