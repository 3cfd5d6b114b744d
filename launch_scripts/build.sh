#!/usr/bin/env bash
# Installs what is missing (bootstrap.sh), configures and builds with Ninja (-j2).
#   build.sh [--debug]     build dir: build/ (override with IHU_BUILD_DIR)
# Configures when the build dir has no build.ninja yet or was configured for the other build
# type; otherwise only builds.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${IHU_BUILD_DIR:-$root/build}
type=Release
[ "${1:-}" = "--debug" ] && type=Debug
"$root/launch_scripts/bootstrap.sh"
configured=""
[ -f "$build/CMakeCache.txt" ] && configured=$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt")
if [ ! -f "$build/build.ninja" ] || [ "$configured" != "$type" ]; then
  mkdir -p "$build"
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=$type >"$build.configure.log" 2>&1 ||
    { cat "$build.configure.log" >&2; exit 1; }
fi
ninja -C "$build" -j2 --quiet
