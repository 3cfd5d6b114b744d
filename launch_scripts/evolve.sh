#!/usr/bin/env bash
# Starts K societies and the evolver over Fast DDS; shows the evolver's progress; when it ends
# (or on Ctrl-C / TERM) stops every child it started, by PID. Each process logs to its own
# file in the run directory. Supervised: a dead ihu_node or bridge is started again (the
# evolver re-sends the evaluation it lost), a dead evolver too, from its last checkpoint; the
# run's result is the same as if nothing had died.
#   evolve.sh --config FILE [--societies K] [--wiring mesh|relay] [--run-dir DIR] [--domain D]
#             [--pool P] [--secure DIR] [-- more evolver_node evolve flags, e.g. --seed 3 --generations 10]
#   evolve.sh --resume RUN_DIR [--societies K] [--wiring mesh|relay] [--domain D] [-- ...]
#             continues a run from its checkpoint (any number of societies: same result)
# The pool (default: one of this launcher's own) keeps other experiments on the domain apart.
#   evolve.sh --config FILE --remote-societies K --pool P --lan [--discovery-server IP:PORT]
#             starts no society: evaluates on K societies of pool P started elsewhere with
#             society.sh --lan (docs/hosts.md)
# --secure DIR: every process joins with DDS-Security (secure_society.sh; docs/security.md).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

config="" resume="" societies=1 wiring=relay domain=${IHU_DOMAIN:-0} run_dir="" extra=() pool="" remote=0 lan=0 servers=""
while [ $# -gt 0 ]; do
  case $1 in
    --config) ihu_value "$@"; config=$2; shift 2 ;;
    --resume) ihu_value "$@"; resume=$2; shift 2 ;;
    --societies) ihu_value "$@"; societies=$2; shift 2 ;;
    --wiring) ihu_value "$@"; wiring=$2; shift 2 ;;
    --domain) ihu_value "$@"; domain=$2; shift 2 ;;
    --run-dir) ihu_value "$@"; run_dir=$2; shift 2 ;;
    --pool) ihu_value "$@"; pool=$2; shift 2 ;;
    --secure) ihu_value "$@"; ihu_use_secure "$2"; shift 2 ;;
    --remote-societies) ihu_value "$@"; remote=1; societies=$2; shift 2 ;;
    --lan) lan=1; shift ;;
    --discovery-server) ihu_value "$@"; servers=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "evolve.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
if [ -n "$resume" ]; then
  [ -z "$config" ] || { echo "evolve.sh: --config: not allowed with --resume (value '$config')" >&2; exit 2; }
  [ -f "$resume/checkpoint.pb" ] || { echo "evolve.sh: --resume: no checkpoint.pb in the run directory (value '$resume')" >&2; exit 2; }
  run_dir=$resume
  robot_file=$resume/experiment.pbtxt
  # the earlier sessions' logs are kept, not overwritten
  for f in "$run_dir"/*.log; do [ -e "$f" ] && mv "$f" "${f%.log}.before_$(date +%Y%m%d_%H%M%S).log"; done
  start=(--resume "$resume")
else
  [ -n "$config" ] || { echo "evolve.sh: --config (or --resume) is required" >&2; exit 2; }
  [ -f "$config" ] || { echo "evolve.sh: --config: no such file (value '$config')" >&2; exit 2; }
  robot_file=$config
fi
[[ $societies =~ ^[1-9][0-9]*$ ]] || { echo "evolve.sh: --societies: must be a positive integer (value '$societies')" >&2; exit 2; }
case $wiring in mesh|relay) ;; *) echo "evolve.sh: --wiring: must be mesh or relay (value '$wiring')" >&2; exit 2 ;; esac
if [ $remote -eq 1 ] && [ -z "$pool" ]; then
  echo "evolve.sh: --remote-societies: needs the societies' --pool" >&2; exit 2
fi
[ -n "$pool" ] || pool=evolve$$
ihu_check_pool "$pool"
ihu_check_domain "$domain" "--domain (or IHU_DOMAIN)"
[ -z "$servers" ] || [ $lan -eq 1 ] || { echo "evolve.sh: --discovery-server: only with --lan (value '$servers')" >&2; exit 2; }
[ $lan -eq 0 ] || ihu_use_lan "$servers"
[ -n "$run_dir" ] || run_dir=$IHU_ROOT/runs/evolve_$(date +%Y%m%d_%H%M%S)
ihu_need_binaries
[ -n "$resume" ] || start=(--config "$config" --run-dir "$run_dir")
robot=$(sed -n 's/^[[:space:]]*robot:[[:space:]]*"\([^"]*\)".*/\1/p' "$robot_file" | head -n 1)
[ -n "$robot" ] || { echo "$robot_file: robot: must be set" >&2; exit 2; }
# checked: now the run directory may be made
mkdir -p "$run_dir"

# a restarted evolver continues from the checkpoint, without the flags --resume refuses
resume_extra=()
for ((i = 0; i < ${#extra[@]}; i++)); do
  case ${extra[$i]} in
    --seed) i=$((i + 1)) ;;
    --seed=*) ;;
    *) resume_extra+=("${extra[$i]}") ;;
  esac
done

tail_pid=""
stop_all() {
  [ -z "$tail_pid" ] || kill "$tail_pid" 2>/dev/null || true
  ihu_stop_children
}
trap 'stop_all; exit 130' INT TERM
# whatever ends this script (a failed command under set -e too) stops every child by PID
trap stop_all EXIT
if [ $remote -eq 0 ]; then
  for ((k = 0; k < societies; k++)); do
    ihu_start_society "$robot" "$k" "$wiring" "$domain" "$run_dir" "$pool"
  done
else
  ihu_log "evaluating on $societies societies of pool $pool elsewhere"
fi
[ -z "${IHU_SECURE:-}" ] || sleep 0.1  # one at a time with DDS-Security (ihu_start_society)
ihu_spawn "$run_dir/evolver.log" "$IHU_BIN/evolver_node" evolve "${start[@]}" \
  --societies "$societies" --domain "$domain" --pool "$pool" "${extra[@]}"
evolver=${IHU_CHILDREN[-1]}
evolver_started=$SECONDS evolver_quick=0
ihu_log "evolver pid $evolver, log $run_dir/evolver.log"
touch "$run_dir/evolver.log"  # tail must not look before the evolver has made it
tail -n +1 -F --pid=$$ "$run_dir/evolver.log" 2>/dev/null &
tail_pid=$!
status=0
while :; do
  if ! kill -0 "$evolver" 2>/dev/null; then
    status=0
    wait "$evolver" || status=$?
    # done, or bad input: nothing to restart
    [ $status -eq 0 ] || [ $status -eq 2 ] && break
    # stopped on request (its TERM or INT: a Ctrl-C, or someone's kill): so is the run; the
    # society stops too, and --resume continues from the last checkpoint
    if [ $status -eq 130 ] || [ $status -eq 143 ]; then
      ihu_log "supervisor: the evolver (pid $evolver) was stopped by signal $((status - 128)); stopping the run (--resume $run_dir continues it)"
      status=130
      break
    fi
    if [ $((SECONDS - evolver_started)) -lt 10 ]; then evolver_quick=$((evolver_quick + 1)); else evolver_quick=0; fi
    if [ $evolver_quick -ge "$IHU_CRASH_LOOP" ]; then
      ihu_log "supervisor: the evolver died $IHU_CRASH_LOOP times in a row within 10 s of its start; giving up"
      break
    fi
    if [ -f "$run_dir/checkpoint.pb" ]; then
      again=(--resume "$run_dir" "${resume_extra[@]}")
    else
      again=("${start[@]}" "${extra[@]}")  # died before its first checkpoint: from the start
    fi
    printf '\n=== %s supervisor: evolver pid %s ended (%s); restarting ===\n' "$(date +%H:%M:%S)" "$evolver" \
      "$(ihu_describe_status "$status")" >>"$run_dir/evolver.log"
    "$IHU_BIN/evolver_node" evolve "${again[@]}" --societies "$societies" --domain "$domain" \
      --pool "$pool" >>"$run_dir/evolver.log" 2>&1 &
    for i in "${!IHU_CHILDREN[@]}"; do [ "${IHU_CHILDREN[$i]}" = "$evolver" ] && IHU_CHILDREN[$i]=$!; done
    ihu_log "supervisor: evolver (pid $evolver) ended ($(ihu_describe_status "$status")); restarted as pid $! from ${again[0]} ${again[1]}"
    evolver=$! evolver_started=$SECONDS IHU_RESTARTS=$((IHU_RESTARTS + 1))
  fi
  supervised=0
  ihu_supervise || supervised=$?
  if [ $supervised -ne 0 ]; then
    status=$supervised
    break
  fi
  sleep 0.5 &
  wait $! || true
done
ihu_stop_children
sleep 0.3  # let tail print the last lines
kill "$tail_pid" 2>/dev/null || true
wait "$tail_pid" 2>/dev/null || true
exit $status
