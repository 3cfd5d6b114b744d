#!/usr/bin/env bash
# Distributed evolution across "hosts" made of network namespaces: three namespaces, each with
# its own address on one virtual LAN (veth pairs on a bridge inside a fourth namespace) and its
# own /dev/shm, so Fast DDS cannot take a shortcut through shared memory. A society on host 1,
# one on host 2, the evolver on host 3, all with society.sh / evolve.sh --lan. Run twice:
#   multicast:         builtin discovery over the LAN (multicast routed on the veths);
#   discovery server:  no multicast at all (no route, interfaces with multicast off); a Fast
#                      DDS discovery server on host 3 and --discovery-server on every node.
# Each run's champion and per-generation CSV must equal the in-process run's, byte for byte,
# and both societies must have run episodes; so must those of the same evolution on 2
# in-process workers and on 1 and 2 DDS societies of this host. The namespaces have no route anywhere else, so
# nothing leaves them; they are removed by name when the test ends, also on failure.
#   tests/hosts_test.sh            (root; IHU_BIN_DIR / IHU_SOURCE_DIR as ctest sets them)
set -euo pipefail
root=${IHU_SOURCE_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}
bin=${IHU_BIN_DIR:-$root/build/bin}
[ "$(id -u)" -eq 0 ] || { echo "hosts_test.sh: needs root (ip netns)" >&2; exit 1; }

tag=ihut$$
work=$(mktemp -d /tmp/ihu_hosts_XXXXXX)
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$p" 2>/dev/null || true
    wait "$p" 2>/dev/null || true
  done
  for ns in ${tag}_h1 ${tag}_h2 ${tag}_h3 ${tag}_lan; do ip netns del "$ns" 2>/dev/null || true; done
  [ -n "${IHU_KEEP_SCRATCH:-}" ] && echo "kept $work" || rm -rf "$work"
}
trap cleanup EXIT

fail() { echo "hosts_test.sh: FAILED: $*" >&2; exit 1; }

# the LAN: a bridge in its own namespace, one veth pair per host
ip netns add ${tag}_lan
ip -n ${tag}_lan link set lo up
ip -n ${tag}_lan link add lan0 type bridge
ip -n ${tag}_lan link set lan0 up
for i in 1 2 3; do
  ns=${tag}_h$i
  ip netns add "$ns"
  ip link add eth0 netns "$ns" type veth peer name port$i netns ${tag}_lan
  ip -n ${tag}_lan link set port$i master lan0
  ip -n ${tag}_lan link set port$i up
  ip -n "$ns" addr add 10.213.0.$i/24 dev eth0
  ip -n "$ns" link set eth0 up
  ip -n "$ns" link set lo up
done

# on_host N CMD...: runs CMD on host N with a /dev/shm of its own (in a subshell: call it as
# `on_host ... &` or `(on_host ...)`)
on_host() {
  local n=$1
  shift
  # exec all the way down: a PID taken with $! is the command's own, so TERM reaches it
  exec ip netns exec ${tag}_h$n unshare -m --propagation private \
    sh -c 'mount -t tmpfs tmpfs /dev/shm && exec "$@"' on_host "$@"
}

# in_mcast N: multicast IP packets host N has received (IpExt InMcastPkts of its namespace)
in_mcast() {
  ip netns exec ${tag}_h$1 awk '$1 == "IpExt:" { if (!h) { for (i = 1; i <= NF; i++) if ($i == "InMcastPkts") c = i; h = 1 } else print $c }' /proc/net/netstat
}

config=$work/tiny.pbtxt
sed -e 's/^generations: .*/generations: 3/' -e 's/subpopulation_size: .*/subpopulation_size: 4/' \
  -e 's/trials_per_neuron: .*/trials_per_neuron: 2/' -e 's/episode_s: .*/episode_s: 2/' \
  "$root/experiments/two_wheeled_avoid.pbtxt" >"$config"
"$bin/evolver_node" evolve --inprocess --config "$config" --run-dir "$work/reference" >"$work/reference.log" 2>&1 ||
  fail "in-process reference run: $(tail -n 3 "$work/reference.log")"

run_variant() {
  local name=$1 servers=$2 dir=$work/$1 i lan=(--lan)
  mkdir -p "$dir"
  local multicast_before
  multicast_before=$(in_mcast 3)
  if [ -n "$servers" ]; then
    lan+=(--discovery-server "$servers")
    # the server binary itself (the `fastdds discovery` wrapper would hide its PID)
    on_host 3 fast-discovery-server -i 0 -l 10.213.0.3 -p 11811 >"$dir/discovery_server.log" 2>&1 &
    pids+=($!)
  else
    for i in 1 2 3; do ip -n ${tag}_h$i route add 224.0.0.0/4 dev eth0; done
  fi
  for i in 1 2; do
    on_host $i "$root/launch_scripts/society.sh" --robot two_wheeled --society $((i - 1)) --pool hosts \
      --host host$i "${lan[@]}" --domain 7 --run-dir "$dir/host$i" >"$dir/society_host$i.log" 2>&1 &
    pids+=($!)
  done
  local status=0
  (on_host 3 timeout 240 "$root/launch_scripts/evolve.sh" --config "$config" --remote-societies 2 --pool hosts \
    "${lan[@]}" --domain 7 --run-dir "$dir/evolver") >"$dir/evolve.log" 2>&1 || status=$?
  [ $status -eq 0 ] || fail "$name: evolve.sh ended with status $status: $(grep -v '^gen' "$dir/evolve.log" | tail -n 5)"
  cmp -s "$dir/evolver/champion.pbtxt" "$work/reference/champion.pbtxt" || fail "$name: champion differs from in-process"
  cmp -s "$dir/evolver/generations.csv" "$work/reference/generations.csv" || fail "$name: generations.csv differs"
  for i in 1 2; do
    grep -q "farm: society $((i - 1)) (two_wheeled, relay, host host$i, 4 IHUs) joined" "$dir/evolve.log" ||
      fail "$name: society of host$i never joined"
  done
  # stop the societies (by PID), then read what each bridge ran
  local p
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  pids=()
  local episodes
  for i in 1 2; do
    episodes=$(sed -n 's/^physics_node: \([0-9]*\) episodes.*/\1/p' "$dir/host$i/bridge_s$((i - 1)).log" | tail -n 1)
    [ "${episodes:-0}" -gt 0 ] || fail "$name: the society on host$i ran no episode"
    echo "hosts_test.sh: $name: host$i's society ran $episodes episodes"
  done
  local rx
  rx=$(ip netns exec ${tag}_h3 cat /sys/class/net/eth0/statistics/rx_packets)
  echo "hosts_test.sh: $name: champion and CSV equal the in-process run; host3 received $rx packets on its veth"
  local multicast
  multicast=$(( $(in_mcast 3) - multicast_before ))
  echo "hosts_test.sh: $name: host3 received $multicast multicast packets (its own loopback included)"
  if [ -n "$servers" ]; then
    # no multicast could cross the LAN: discovery went through the server
    for i in 1 2 3; do
      if ip -n ${tag}_h$i link show eth0 | grep -q '[<,]MULTICAST[,>]'; then fail "$name: host$i's eth0 does multicast"; fi
      if ip -n ${tag}_h$i route show | grep -q '^224\.'; then fail "$name: host$i has a multicast route"; fi
    done
  else
    [ $multicast -gt 0 ] || fail "$name: no multicast discovery packet reached host3"
  fi
}

# the same evolution on this host: two in-process workers, one DDS society, two DDS societies
"$bin/evolver_node" evolve --inprocess --workers 2 --config "$config" --run-dir "$work/workers2" >"$work/workers2.log" 2>&1 ||
  fail "two in-process workers: $(tail -n 3 "$work/workers2.log")"
for k in 1 2; do
  "$root/launch_scripts/evolve.sh" --config "$config" --societies $k --domain $((150 + $$ % 50)) \
    --run-dir "$work/local$k" >"$work/local$k.log" 2>&1 || fail "$k local societies: $(tail -n 3 "$work/local$k.log")"
done
for run in workers2 local1 local2; do
  cmp -s "$work/$run/champion.pbtxt" "$work/reference/champion.pbtxt" || fail "$run: champion differs from in-process"
  cmp -s "$work/$run/generations.csv" "$work/reference/generations.csv" || fail "$run: generations.csv differs"
done
echo "hosts_test.sh: 2 in-process workers, 1 and 2 DDS societies on this host: the in-process champion"

run_variant multicast ""
# a LAN without multicast: no route for it, and the interfaces refuse it
for i in 1 2 3; do
  ip -n ${tag}_h$i route del 224.0.0.0/4 dev eth0
  ip -n ${tag}_h$i link set eth0 multicast off
done
run_variant discovery_server "10.213.0.3:11811"
echo "hosts_test.sh: passed"
