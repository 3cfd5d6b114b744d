# Shared by the launchers (sourced, not run). Every child is started in the background with
# its own log file, remembered by PID, and stopped by PID: TERM first, KILL after a grace
# period, then stale Fast DDS shared-memory files are cleared.
# Supervision: a child started with ihu_supervised is started again, with the same command
# and appending to the same log, when it dies (ihu_supervise, called from the launcher's
# loop). A child that exits cleanly (status 0: it was asked to stop) is not, nor one that
# exits with status 2 (bad input): the input will not get better.
# Nor is one in a crash loop (IHU_CRASH_LOOP deaths in a row, each within 10 s of its start).

IHU_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
IHU_BIN=${IHU_BIN_DIR:-${IHU_BUILD_DIR:-$IHU_ROOT/build}/bin}
IHU_CHILDREN=()
IHU_CRASH_LOOP=${IHU_CRASH_LOOP:-5}
# supervised children, by slot: command (quoted for eval), log, name, pid, start time, deaths
IHU_SLOT_CMD=() IHU_SLOT_LOG=() IHU_SLOT_NAME=() IHU_SLOT_PID=() IHU_SLOT_START=() IHU_SLOT_QUICK=()
IHU_RESTARTS=0

ihu_log() { printf '%s %s\n' "$(date +%H:%M:%S)" "$*" >&2; }

# A flag's value is there: `--x) ihu_value "$@"; x=$2; shift 2 ;;` in a launcher's argument
# loop. Without one (the flag last, or followed by another flag): one line, exit 2.
ihu_value() {
  if [ $# -lt 2 ] || [[ $2 == --* ]]; then
    echo "$(basename "$0"): $1: needs a value" >&2
    exit 2
  fi
}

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
# The child learns its launcher's pid (IHU_PARENT_PID), and a binary of the project stops when
# the launcher dies, however it dies (society/shutdown_signal.hpp, stop_with_launcher).
ihu_spawn() {
  local log=$1
  shift
  IHU_PARENT_PID=$$ "$@" >"$log" 2>&1 &
  IHU_CHILDREN+=($!)
}

# ihu_supervised NAME LOGFILE CMD...: ihu_spawn, and started again by ihu_supervise if it dies.
ihu_supervised() {
  local name=$1 log=$2 slot=${#IHU_SLOT_CMD[@]}
  shift 2
  ihu_spawn "$log" "$@"
  IHU_SLOT_CMD[$slot]=$(printf '%q ' "$@")
  IHU_SLOT_LOG[$slot]=$log
  IHU_SLOT_NAME[$slot]=$name
  IHU_SLOT_PID[$slot]=${IHU_CHILDREN[-1]}
  IHU_SLOT_START[$slot]=$SECONDS
  IHU_SLOT_QUICK[$slot]=0
}

# describes a wait status: "status 1" or "killed by signal 9"
ihu_describe_status() {
  if [ "$1" -gt 128 ]; then echo "killed by signal $(($1 - 128))"; else echo "status $1"; fi
}

# ihu_supervise: restarts every supervised child that has died. Returns 2 if one ended with
# bad input, 1 if one is in a crash loop (both: the caller stops everything), else 0.
ihu_supervise() {
  local slot pid status i
  for slot in "${!IHU_SLOT_CMD[@]}"; do
    pid=${IHU_SLOT_PID[$slot]}
    kill -0 "$pid" 2>/dev/null && continue
    status=0
    wait "$pid" 2>/dev/null || status=$?
    if [ "$status" -eq 0 ]; then
      # a clean exit: someone stopped it on purpose (TERM); nothing to mend
      ihu_log "supervisor: ${IHU_SLOT_NAME[$slot]} (pid $pid) stopped cleanly; not restarted"
      unset "IHU_SLOT_CMD[$slot]"
      continue
    fi
    if [ "$status" -eq 2 ]; then
      ihu_log "supervisor: ${IHU_SLOT_NAME[$slot]} (pid $pid) refused its input (status 2, see ${IHU_SLOT_LOG[$slot]}); not restarted"
      return 2
    fi
    if [ $((SECONDS - IHU_SLOT_START[$slot])) -lt 10 ]; then
      IHU_SLOT_QUICK[$slot]=$((IHU_SLOT_QUICK[$slot] + 1))
    else
      IHU_SLOT_QUICK[$slot]=0
    fi
    if [ "${IHU_SLOT_QUICK[$slot]}" -ge "$IHU_CRASH_LOOP" ]; then
      ihu_log "supervisor: ${IHU_SLOT_NAME[$slot]} died $IHU_CRASH_LOOP times in a row within 10 s of its start (last: $(ihu_describe_status "$status"), see ${IHU_SLOT_LOG[$slot]}); giving up"
      return 1
    fi
    # No `fastdds shm clean` here: the restarted process may take the dead one's port
    # number, and the living peers still have that port's segment mapped; removing it now
    # would leave them writing into a segment nobody reads. It is cleaned at the end.
    printf '\n=== %s supervisor: pid %s ended (%s); restarting ===\n' "$(date +%H:%M:%S)" "$pid" \
      "$(ihu_describe_status "$status")" >>"${IHU_SLOT_LOG[$slot]}"
    IHU_PARENT_PID=$$ eval "${IHU_SLOT_CMD[$slot]}" '>>"${IHU_SLOT_LOG[$slot]}" 2>&1 &'
    IHU_SLOT_PID[$slot]=$!
    IHU_SLOT_START[$slot]=$SECONDS
    for i in "${!IHU_CHILDREN[@]}"; do
      [ "${IHU_CHILDREN[$i]}" = "$pid" ] && IHU_CHILDREN[$i]=$!
    done
    IHU_RESTARTS=$((IHU_RESTARTS + 1))
    ihu_log "supervisor: ${IHU_SLOT_NAME[$slot]} (pid $pid) ended ($(ihu_describe_status "$status")); restarted as pid $!"
  done
  return 0
}

# ihu_start_society ROBOT SOCIETY WIRING DOMAIN RUN_DIR [POOL [HOST]]: the bridge, then one
# ihu_node per device of the robot (the list comes from the robot folder, never from here),
# all supervised. HOST labels the society in its manifest (default: the hostname). Prints
# "society K: pids BRIDGE IHU..." on stderr.
# The bridge program of the societies started here (society.sh --bridge) and its extra flags
# (society.sh --real-time, --port).
IHU_BRIDGE_BIN=physics_node
IHU_BRIDGE_ARGS=()
ihu_start_society() {
  local robot=$1 society=$2 wiring=$3 domain=$4 run_dir=$5 pool=${6:-default} host=${7:-} devices device first
  local host_args=()
  [ -z "$host" ] || host_args=(--host "$host")
  if ! devices=$("$IHU_BIN/$IHU_BRIDGE_BIN" --robot "$robot" --list-devices); then
    exit 2
  fi
  first=${#IHU_CHILDREN[@]}
  ihu_supervised "bridge of society $society" "$run_dir/bridge_s$society.log" \
    "$IHU_BIN/$IHU_BRIDGE_BIN" --robot "$robot" --society "$society" --wiring "$wiring" \
    --domain "$domain" --pool "$pool" "${host_args[@]}" "${IHU_BRIDGE_ARGS[@]}"
  for device in $devices; do
    # with DDS-Security, processes started together sometimes leave an authentication
    # handshake stuck for good in Fast DDS 2.9.1 (docs/security.md): one at a time
    [ -z "${IHU_SECURE:-}" ] || sleep 0.1
    ihu_supervised "ihu_node $device of society $society" "$run_dir/ihu_s${society}_$device.log" \
      "$IHU_BIN/ihu_node" --robot "$robot" --device "$device" --society "$society" \
      --wiring "$wiring" --domain "$domain" --pool "$pool"
  done
  ihu_log "society $society: $robot, $wiring wiring, pool $pool, bridge + $(echo "$devices" | wc -w) IHUs, logs in $run_dir"
  ihu_log "society $society: pids ${IHU_CHILDREN[*]:$first}"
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
      ihu_log "stop: pid $pid did not stop within 5 s of its TERM; killed"
      kill -KILL "$pid" 2>/dev/null || true
      killed=1
    fi
  done
  for pid in "${IHU_CHILDREN[@]}"; do wait "$pid" 2>/dev/null || true; done
  IHU_CHILDREN=()
  IHU_SLOT_CMD=() IHU_SLOT_LOG=() IHU_SLOT_NAME=() IHU_SLOT_PID=() IHU_SLOT_START=() IHU_SLOT_QUICK=()
  # a KILLed participant leaves its shared-memory segments behind (here, or one that died
  # during the run)
  if [ $killed -eq 1 ] || [ "$IHU_RESTARTS" -gt 0 ]; then
    ihu_clean_stale_shm
    IHU_RESTARTS=0  # cleaned: a second stop (the EXIT trap after INT's) need not scan again
  fi
}

# ihu_clean_stale_shm: removes the Fast DDS shared-memory files of processes that are gone.
# `fastdds shm clean` removes only ports whose lock file it can take; the segments, named
# mutexes and data-sharing pools of participants that were killed stay (about 600 after a
# full test run). A file that no live process has open or mapped belongs to nobody: a living
# participant maps its port, the ports it sends to and its data-sharing pools, and holds its
# lock files open. Safe while other societies run: theirs are mapped.
ihu_clean_stale_shm() {
  if command -v fastdds >/dev/null; then fastdds shm clean >/dev/null 2>&1 || true; fi
  local live f
  live=$({
    cat /proc/[0-9]*/maps 2>/dev/null | awk '$6 ~ /^\/dev\/shm\// { print $6 }'
    find /proc/[0-9]*/fd -lname '/dev/shm/*' -printf '%l\n' 2>/dev/null
  } | sort -u || true)  # processes end while they are read
  for f in /dev/shm/fastrtps_* /dev/shm/sem.fastrtps_* /dev/shm/fast_datasharing_*; do
    [ -e "$f" ] || continue
    grep -qxF -- "$f" <<<"$live" || rm -f -- "$f"
  done
}

# ihu_check_pool NAME: pools name a partition; letters, digits, '_' and '-', 1-32 of them
# A DDS domain id Fast DDS opens (0-232, dds/dds_fabric.hpp kMaxDomain): `ihu_check_domain
# "$domain" --domain`; otherwise one line naming where it came from, exit 2.
ihu_check_domain() {
  if ! [[ $1 =~ ^[0-9]{1,3}$ ]] || [ "$1" -gt 232 ]; then
    echo "$(basename "$0"): ${2:---domain}: must be a DDS domain id in [0, 232] (value '$1')" >&2
    exit 2
  fi
}

ihu_check_pool() {
  [[ $1 =~ ^[A-Za-z0-9_-]{1,32}$ ]] ||
    { echo "${0##*/}: --pool: letters, digits, '_' or '-', 1 to 32 of them (value '$1')" >&2; exit 2; }
}

# ihu_use_secure DIR: every child from here on joins with DDS-Security (IHU_SECURE: each binary
# takes its role's identity from DIR, made by secure_society.sh; docs/security.md).
ihu_use_secure() {
  [ -f "$1/ca.pem" ] && [ -f "$1/governance.p7s" ] ||
    { echo "${0##*/}: --secure: no ca.pem and governance.p7s in it (make it with launch_scripts/secure_society.sh) (value '$1')" >&2; exit 2; }
  IHU_SECURE=$(cd "$1" && pwd)
  export IHU_SECURE
}

# ihu_use_lan [DISCOVERY_SERVERS]: every child from here on talks UDP on every interface
# (the ihu_participant_lan profile: societies and evolver on several hosts) and, given
# "IP:PORT[;IP:PORT...]", finds its peers through those Fast DDS discovery servers instead of
# multicast.
ihu_use_lan() {
  export IHU_DDS_PARTICIPANT=ihu_participant_lan
  if [ -n "${1:-}" ]; then
    [[ $1 =~ ^[0-9.]+:[0-9]+(\;[0-9.]+:[0-9]+)*$ ]] ||
      { echo "${0##*/}: --discovery-server: IP:PORT[;IP:PORT...] (value '$1')" >&2; exit 2; }
    export ROS_DISCOVERY_SERVER=$1
  fi
}
