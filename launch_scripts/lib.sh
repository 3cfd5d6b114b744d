# Shared by the launchers (sourced, not run). Every child is started in the background with
# its own log file, remembered by PID, and stopped by PID: TERM first, KILL after a grace
# period, then stale Fast DDS shared-memory files are cleared.

IHU_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
IHU_BIN=${IHU_BIN_DIR:-$IHU_ROOT/build/bin}
IHU_CHILDREN=()

ihu_log() { printf '%s %s\n' "$(date +%H:%M:%S)" "$*" >&2; }

ihu_need_binaries() {
  local b
  for b in physics_node ihu_node evolver_node; do
    if [ ! -x "$IHU_BIN/$b" ]; then
      echo "$IHU_BIN/$b: missing; build first (./launch_scripts/build.sh)" >&2
      exit 2
    fi
  done
}

# ihu_spawn LOGFILE CMD...: starts CMD in the background, logging to LOGFILE.
ihu_spawn() {
  local log=$1
  shift
  "$@" >"$log" 2>&1 &
  IHU_CHILDREN+=($!)
}

# ihu_start_society ROBOT SOCIETY WIRING DOMAIN RUN_DIR: the bridge, then one ihu_node per
# device of the robot (the list comes from the robot folder, never from here).
ihu_start_society() {
  local robot=$1 society=$2 wiring=$3 domain=$4 run_dir=$5 devices device
  if ! devices=$("$IHU_BIN/physics_node" --robot "$robot" --list-devices); then
    exit 2
  fi
  ihu_spawn "$run_dir/bridge_s$society.log" "$IHU_BIN/physics_node" --robot "$robot" \
    --society "$society" --wiring "$wiring" --domain "$domain"
  for device in $devices; do
    ihu_spawn "$run_dir/ihu_s${society}_$device.log" "$IHU_BIN/ihu_node" --robot "$robot" \
      --device "$device" --society "$society" --wiring "$wiring" --domain "$domain"
  done
  ihu_log "society $society: $robot, $wiring wiring, bridge + $(echo "$devices" | wc -w) IHUs, logs in $run_dir"
}

# Stops every child by PID; KILLs what TERM did not stop within 5 s.
ihu_stop_children() {
  local pid killed=0 waited=0
  for pid in "${IHU_CHILDREN[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  while [ $waited -lt 50 ]; do
    local alive=0
    for pid in "${IHU_CHILDREN[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ $alive -eq 0 ] && break
    sleep 0.1
    waited=$((waited + 1))
  done
  for pid in "${IHU_CHILDREN[@]}"; do
    if kill -0 "$pid" 2>/dev/null; then
      kill -KILL "$pid" 2>/dev/null || true
      killed=1
    fi
  done
  for pid in "${IHU_CHILDREN[@]}"; do wait "$pid" 2>/dev/null || true; done
  IHU_CHILDREN=()
  # a KILLed participant leaves its shared-memory segments behind
  if [ $killed -eq 1 ] && command -v fastdds >/dev/null; then
    fastdds shm clean >/dev/null 2>&1 || true
  fi
}
