#!/usr/bin/env bash
# Bootstraps, builds, and runs every test with ctest (real Fast DDS processes on loopback and
# real Bullet worlds; nothing leaves the machine).   test.sh [ctest args, e.g. -R esp]
# Afterwards removes the shared-memory files the tests' killed processes left in /dev/shm.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$root/launch_scripts/lib.sh"
build=${IHU_BUILD_DIR:-$root/build}
case ${1:-} in -h|--help) sed -n '2,4p' "$0"; exit 0 ;; esac
"$root/launch_scripts/build.sh"
cd "$build"
# one test at a time: the multi-process tests want both cores
status=0
ctest --output-on-failure --timeout 600 "$@" || status=$?
before=$(find /dev/shm -maxdepth 1 -name '*fast*' | wc -l)
ihu_clean_stale_shm
after=$(find /dev/shm -maxdepth 1 -name '*fast*' | wc -l)
echo "test.sh: Fast DDS files in /dev/shm: $before after the tests, $after once those of ended processes were removed"
exit $status
