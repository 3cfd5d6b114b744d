#!/usr/bin/env bash
# Bootstraps, builds, and runs every test with ctest (real Fast DDS processes on loopback and
# real Bullet worlds; nothing leaves the machine).   test.sh [ctest args, e.g. -R esp]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${IHU_BUILD_DIR:-$root/build}
"$root/launch_scripts/build.sh"
cd "$build"
# one test at a time: the multi-process tests want both cores
ctest --output-on-failure --timeout 600 "$@"
