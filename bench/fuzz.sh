#!/usr/bin/env bash
# Fuzzes every loader and the DDS sample decoding with libFuzzer (fuzz/fuzz_targets.hpp), in a
# clang build with AddressSanitizer and UndefinedBehaviorSanitizer (build-fuzz/, -DIHU_FUZZ=ON).
#   bench/fuzz.sh [--seconds S] [TARGET ...]     (default 120 s each; every target)
# Each target starts from a copy of its seed corpus (fuzz/corpus/TARGET, never written to) in
# build-fuzz/corpus/TARGET; what libFuzzer finds goes to build-fuzz/findings/TARGET/ and is
# printed. Ends with one line per target: executions, corpus size, findings.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
case ${1:-} in -h|--help) sed -n '2,7p' "$0"; exit 0 ;; esac
seconds=120 targets=()
while [ $# -gt 0 ]; do
  case $1 in
    --seconds) [ $# -ge 2 ] || { echo "fuzz.sh: --seconds: needs a value" >&2; exit 2; }
               [[ $2 =~ ^[0-9]+$ ]] || { echo "fuzz.sh: --seconds: must be a whole number (value '$2')" >&2; exit 2; }
               seconds=$2; shift 2 ;;
    robot|experiment|champion|checkpoint|dds|society) targets+=("$1"); shift ;;
    *) echo "fuzz.sh: unknown argument '$1' (targets: robot experiment champion checkpoint dds society)" >&2; exit 2 ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=(robot experiment champion checkpoint dds society)
command -v clang++ >/dev/null || { echo "fuzz.sh: needs clang (apt-get install clang)" >&2; exit 2; }
build=$root/build-fuzz
"$root/launch_scripts/bootstrap.sh"
if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
    -DCMAKE_CXX_COMPILER=clang++ -DIHU_FUZZ=ON -DBUILD_TESTING=OFF >"$build.configure.log" 2>&1 ||
    { cat "$build.configure.log" >&2; exit 1; }
fi
ninja -C "$build" -j2 $(printf 'fuzz_%s ' "${targets[@]}")
summary=()
for t in "${targets[@]}"; do
  mkdir -p "$build/corpus/$t" "$build/findings/$t"
  cp -n "$root/fuzz/corpus/$t/"* "$build/corpus/$t/" 2>/dev/null || true
  log=$build/findings/$t.log
  echo "fuzz.sh: $t for $seconds s"
  status=0
  (cd "$build/findings/$t" && "$build/bin/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
     -artifact_prefix="$build/findings/$t/" "$build/corpus/$t" >"$log" 2>&1) || status=$?
  runs=$(grep -o 'Done [0-9]* runs' "$log" | grep -o '[0-9]*' || echo "?")
  found=$(find "$build/findings/$t" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)
  corpus=$(find "$build/corpus/$t" -type f | wc -l)
  summary+=("fuzz.sh: $t: $runs executions in $seconds s, corpus $corpus inputs, $found findings (status $status; log $log)")
  [ "$found" -eq 0 ] || grep -m 5 -E 'ERROR|SUMMARY' "$log" || true
done
printf '%s\n' "${summary[@]}"
