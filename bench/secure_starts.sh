#!/usr/bin/env bash
# How reliably a secure society comes up (docs/security.md, "The 31-IHU Aibo society under
# security"): N times, starts `launch_scripts/society.sh --secure DIR` (the supervised society,
# as a user runs it), waits 1 s, runs a 1 s `evolver_node evaluate --secure DIR` of the robot's
# shipped champion against it, then stops the society by its PID.
#   bench/secure_starts.sh --secure DIR [--robot aibo_ers7] [--starts 10] [--domain N]
# DIR: made by launch_scripts/secure_society.sh with the robot's identities.
# Prints per start: whether the evaluate succeeded, its participants (1 + the "trying again"
# of its log), the time from the society's start to its result, and the supervisor's restarts;
# then the totals. Exits 1 if an evaluate failed.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$root/launch_scripts/lib.sh"
robot=aibo_ers7 starts=10 domain=${IHU_DOMAIN:-170} secure=""
while [ $# -gt 0 ]; do
  case $1 in
    --secure) ihu_value "$@"; secure=$2; shift 2 ;;
    --robot) ihu_value "$@"; robot=$2; shift 2 ;;
    --starts) ihu_value "$@"; starts=$2; shift 2 ;;
    --domain) ihu_value "$@"; domain=$2; shift 2 ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) echo "secure_starts.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[ -n "$secure" ] || { echo "secure_starts.sh: --secure is required (make DIR with launch_scripts/secure_society.sh)" >&2; exit 2; }
ihu_use_secure "$secure"
ihu_check_domain "$domain" --domain
[[ $starts =~ ^[1-9][0-9]*$ ]] || { echo "secure_starts.sh: --starts: must be a positive integer (value '$starts')" >&2; exit 2; }
ihu_check_domain "$((domain + starts - 1))" "--domain + --starts - 1 (each start takes the next domain)"
ihu_need_binaries
champion=$(ls "$root/robots/$robot/champions/"*.pbtxt | head -n 1)
work=$(mktemp -d)
society_pid=""
stop_society() {
  if [ -n "$society_pid" ]; then
    kill -TERM "$society_pid" 2>/dev/null || true
    wait "$society_pid" 2>/dev/null || true
    society_pid=""
  fi
}
trap 'stop_society; rm -rf "$work"' EXIT INT TERM
now() { date +%s.%N; }
ok=0 first=0
for ((s = 1; s <= starts; s++)); do
  t0=$(now)
  "$root/launch_scripts/society.sh" --robot "$robot" --society 0 --domain "$domain" --secure "$IHU_SECURE" \
    >"$work/society.log" 2>&1 &
  society_pid=$!
  sleep 1
  status=0
  "$IHU_BIN/evolver_node" evaluate --champion "$champion" --duration-s 1 --domain "$domain" \
    >/dev/null 2>"$work/evaluate.err" || status=$?
  t1=$(now)
  stop_society
  participants=$((1 + $(grep -c "trying again with a fresh participant" "$work/evaluate.err" || true)))
  restarts=$(grep -c "restarted as pid" "$work/society.log" || true)
  if [ $status -eq 0 ]; then
    ok=$((ok + 1))
    [ $participants -eq 1 ] && first=$((first + 1))
    result=ok
  else
    result="failed (status $status: $(tail -n 1 "$work/evaluate.err"))"
  fi
  awk -v s="$s" -v r="$result" -v p="$participants" -v a="$t0" -v b="$t1" -v x="$restarts" \
    'BEGIN { printf "start %d: %s, %d participant(s), %.1f s from the society'"'"'s start, %d restart(s)\n", s, r, p, b - a, x }'
  domain=$((domain + 1))
done
echo "secure_starts.sh: $ok of $starts evaluates succeeded, $first of them at their first participant"
[ $ok -eq "$starts" ]
