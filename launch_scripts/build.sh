#!/usr/bin/env bash
# Installs what is missing (bootstrap.sh), configures once and builds with Ninja (-j2).
#   build.sh [--debug]     build dir: build/ (override with IHU_BUILD_DIR)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${IHU_BUILD_DIR:-$root/build}
type=Release
[ "${1:-}" = "--debug" ] && type=Debug
"$root/launch_scripts/bootstrap.sh"
if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=$type >"$build.configure.log" 2>&1 ||
    { cat "$build.configure.log" >&2; exit 1; }
fi
ninja -C "$build" -j2 --quiet
