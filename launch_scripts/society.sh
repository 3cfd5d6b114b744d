#!/usr/bin/env bash
# Starts one IHU society: the physics bridge and one ihu_node per device of the robot, and
# supervises them: a process that dies is started again (the evolver re-sends the evaluation
# it lost). Runs until Ctrl-C / TERM, then stops every child it started, by PID.
#   society.sh --robot NAME --society K [--wiring mesh|relay] [--domain D] [--pool P]
#              [--run-dir DIR] [--lan [--discovery-server IP:PORT]] [--host LABEL]
#              [--real-time [--deadline-fraction F]] [--bridge physics|servo [--port PATH] [--bus FILE]]
#              [--engine bullet|mujoco] [--ros2] [--secure DIR]
# The society serves any evolver of its pool (default 'default'; evolver_node evolve --pool P)
# on its DDS domain. --lan: over UDP on every interface, for an evolver on another host
# (docs/hosts.md); --discovery-server: where multicast is absent. Society ids must be unique
# per robot within a pool, across hosts. --real-time: the bridge paces ticks by the wall clock
# at the control period, as a robot does; an IHU output later than the deadline (F of the
# period, default 0.5) counts as hold (docs/bridges.md). --bridge servo: the robot is on a
# DYNAMIXEL bus (servo_bridge_node, always real time; --bus replaces its servo_bus.pbtxt, --port the port).
# --engine: the physics bridge's engine (default bullet; mujoco: docs/bridges.md "MuJoCo").
# --ros2: the physics bridge also publishes rt/joint_states and rt/trunk_pose under ROS 2's
# names and QoS, for ROS 2 tools (docs/recordings.md "ROS 2 tools").
# --secure: every process joins with DDS-Security, its identity from DIR
# (launch_scripts/secure_society.sh; docs/security.md).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

bridge=physics port_given=0 engine_given=0 ros2_given=0 robot="" society="" wiring=relay domain=${IHU_DOMAIN:-0} run_dir="" pool=${IHU_POOL:-default} lan=0 servers="" host=""
while [ $# -gt 0 ]; do
  case $1 in
    --robot) ihu_value "$@"; robot=$2; shift 2 ;;
    --society) ihu_value "$@"; society=$2; shift 2 ;;
    --wiring) ihu_value "$@"; wiring=$2; shift 2 ;;
    --domain) ihu_value "$@"; domain=$2; shift 2 ;;
    --run-dir) ihu_value "$@"; run_dir=$2; shift 2 ;;
    --pool) ihu_value "$@"; pool=$2; shift 2 ;;
    --secure) ihu_value "$@"; ihu_use_secure "$2"; shift 2 ;;
    --lan) lan=1; shift ;;
    --discovery-server) ihu_value "$@"; servers=$2; shift 2 ;;
    --host) ihu_value "$@"; host=$2; shift 2 ;;
    --real-time) IHU_BRIDGE_ARGS+=(--real-time); shift ;;
    --deadline-fraction) ihu_value "$@"; IHU_BRIDGE_ARGS+=(--deadline-fraction "$2"); shift 2 ;;
    --bridge) ihu_value "$@"; bridge=$2; shift 2 ;;
    --port) ihu_value "$@"; IHU_BRIDGE_ARGS+=(--port "$2"); port_given=1; shift 2 ;;
    --bus) ihu_value "$@"; IHU_BRIDGE_ARGS+=(--bus "$2"); port_given=1; shift 2 ;;
    --engine) ihu_value "$@"
              case $2 in bullet|mujoco) ;; *) echo "society.sh: --engine: must be bullet or mujoco (value '$2')" >&2; exit 2 ;; esac
              IHU_BRIDGE_ARGS+=(--engine "$2"); engine_given=1; shift 2 ;;
    --ros2) IHU_BRIDGE_ARGS+=(--ros2); ros2_given=1; shift ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    *) echo "society.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[ -n "$robot" ] || { echo "society.sh: --robot is required" >&2; exit 2; }
case $bridge in
  physics) [ $port_given -eq 0 ] || { echo "society.sh: --port, --bus: only with --bridge servo" >&2; exit 2; } ;;
  servo) [ $engine_given -eq 0 ] || { echo "society.sh: --engine: only with --bridge physics (a servo bus is the robot itself)" >&2; exit 2; }
         [ $ros2_given -eq 0 ] || { echo "society.sh: --ros2: only with --bridge physics" >&2; exit 2; }
         IHU_BRIDGE_BIN=servo_bridge_node
         # the servo bridge is always real time: drop the flag it does not take
         args=(); for a in "${IHU_BRIDGE_ARGS[@]}"; do [ "$a" = --real-time ] || args+=("$a"); done
         IHU_BRIDGE_ARGS=("${args[@]}") ;;
  *) echo "society.sh: --bridge: must be physics or servo (value '$bridge')" >&2; exit 2 ;;
esac
[ -n "$society" ] || { echo "society.sh: --society is required" >&2; exit 2; }
case $wiring in mesh|relay) ;; *) echo "society.sh: --wiring: must be mesh or relay (value '$wiring')" >&2; exit 2 ;; esac
[[ $society =~ ^[0-9]+$ ]] || { echo "society.sh: --society: must be a non-negative integer (value '$society')" >&2; exit 2; }
ihu_check_pool "$pool"
ihu_check_domain "$domain" "--domain (or IHU_DOMAIN)"
[ -z "$servers" ] || [ $lan -eq 1 ] || { echo "society.sh: --discovery-server: only with --lan (value '$servers')" >&2; exit 2; }
[ $lan -eq 0 ] || ihu_use_lan "$servers"
[ -n "$run_dir" ] || run_dir=$IHU_ROOT/runs/society_${robot}_s${society}_$(date +%Y%m%d_%H%M%S)
ihu_need_binaries
mkdir -p "$run_dir"

trap 'ihu_stop_children; exit 0' INT TERM
# whatever ends this script (a failed command under set -e too) stops every child by PID
trap ihu_stop_children EXIT
ihu_start_society "$robot" "$society" "$wiring" "$domain" "$run_dir" "$pool" "$host"
# stay up; start again whatever dies, unless it refused its input or keeps dying
while :; do
  status=0
  ihu_supervise || status=$?
  if [ $status -ne 0 ]; then
    ihu_log "society.sh: stopping the society"
    ihu_stop_children
    exit $status
  fi
  sleep 0.5 &
  wait $! || true
done
