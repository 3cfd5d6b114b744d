#!/usr/bin/env bash
# Installs what is missing (bootstrap.sh), configures and builds with Ninja (-j2).
#   build.sh [--debug]     build dir: build/ (override with IHU_BUILD_DIR)
# Configures when the build dir has no build.ninja yet or was configured for the other build
# type; otherwise only builds.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${IHU_BUILD_DIR:-$root/build}
type=Release
case ${1:-} in
  "") ;;
  --debug) type=Debug ;;
  -h|--help) sed -n '2,5p' "$0"; exit 0 ;;
  *) echo "build.sh: unknown argument '$1'" >&2; exit 2 ;;
esac
"$root/launch_scripts/bootstrap.sh"
configured=""
[ -f "$build/CMakeCache.txt" ] && configured=$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt")
if [ ! -f "$build/build.ninja" ] || [ "$configured" != "$type" ]; then
  mkdir -p "$build"
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=$type >"$build.configure.log" 2>&1 ||
    { cat "$build.configure.log" >&2; exit 1; }
fi
# ninja's own progress: one updating line on a terminal, a line per step elsewhere
echo "build.sh: building in $build (Ninja, -j2; a first build takes about 4 minutes here)"
ninja -C "$build" -j2
