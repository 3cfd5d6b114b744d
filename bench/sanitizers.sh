#!/usr/bin/env bash
# The unit and in-process tests under AddressSanitizer + UndefinedBehaviorSanitizer
# (build-asan/), and the serial executor's, the in-process society's (protocol_test) and the
# in-process farm's worker threads (in_process_workers_test) under ThreadSanitizer
# (build-tsan/), each a build of its own with -DIHU_SANITIZE, of those tests' targets only.
# tsan-dds: the farm over DDS (FarmTest: ihu_node, physics_node and evolver_node processes,
# killed and restarted) with every process under ThreadSanitizer, the reports inside Fast DDS
# suppressed (bench/tsan_fastdds.supp says why), each process's reports kept in
# build-tsan/tsan-dds-reports/. Any report fails the test it is in.
#   bench/sanitizers.sh [asan|tsan|tsan-dds ...]     (default: asan and tsan)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
case ${1:-} in -h|--help) sed -n '2,5p' "$0"; exit 0 ;; esac
kinds=("$@")
[ ${#kinds[@]} -gt 0 ] || kinds=(asan tsan)
# the tests of one process (no DDS process to spawn under the sanitizer's slowdown)
# the tests of one process, and the programs they run
asan_targets=(tests/network_test tests/quantisation_test tests/esp_test tests/cmaes_per_network_test
              tests/robot_description_test tests/experiment_test tests/walk_rules_test tests/gait_test
              tests/champion_test tests/protocol_test tests/translate_test tests/in_process_workers_test
              bin/fuzz_replay)
asan_tests='^(Network|Quantisation|Esp|CmaesPerNetwork|RobotDescription|Experiment|WalkRules|WalkTask|Gait|Champion|Protocol|Translate|InProcessWorkers|Fuzz)'
tsan_targets=(tests/serial_executor_test tests/protocol_test tests/in_process_workers_test)
tsan_tests='^(SerialExecutor|Protocol|InProcessWorkers)'
dds_targets=(tests/farm_test bin/ihu_node bin/physics_node bin/evolver_node)
"$root/launch_scripts/bootstrap.sh"
status=0
for kind in "${kinds[@]}"; do
  case $kind in
    asan) flags=address,undefined tests=$asan_tests targets=("${asan_targets[@]}")
          export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ;;
    tsan) flags=thread tests=$tsan_tests targets=("${tsan_targets[@]}")
          export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 ;;
    tsan-dds) flags=thread tests='^FarmTest' targets=("${dds_targets[@]}")
          reports=$root/build-tsan/tsan-dds-reports
          rm -rf "$reports" && mkdir -p "$reports"
          export TSAN_OPTIONS=halt_on_error=0:second_deadlock_stack=1:log_path=$reports/report:suppressions=$root/bench/tsan_fastdds.supp
          export IHU_TEST_TIME_SCALE=6 ;;
    *) echo "sanitizers.sh: unknown build '$kind' (asan or tsan)" >&2; exit 2 ;;
  esac
  build=$root/build-${kind%-dds}
  if [ ! -f "$build/build.ninja" ]; then
    cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DIHU_SANITIZE=$flags \
      >"$build.configure.log" 2>&1 || { cat "$build.configure.log" >&2; exit 1; }
  fi
  echo "sanitizers.sh: $kind: building"
  ninja -C "$build" -j2 "${targets[@]}" >/dev/null
  echo "sanitizers.sh: $kind: ctest -R '$tests'"
  (cd "$build" && ctest --output-on-failure --timeout 1200 -R "$tests") || status=1
  if [ "$kind" = tsan-dds ]; then
    found=$(cat "$reports"/report.* 2>/dev/null | grep -c '^WARNING: ThreadSanitizer' || true)
    echo "sanitizers.sh: tsan-dds: $found reports outside Fast DDS ($reports)"
    [ "$found" = 0 ] || status=1
  fi
done
exit $status
