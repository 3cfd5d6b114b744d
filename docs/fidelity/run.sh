#!/bin/bash
# The model-fidelity measurements of docs/walk.md ("Model fidelity"): the scripted-crawl scan per
# robot and option, and the scripted stand-up per option. OUT=DIR (default /tmp) takes the
# outputs; bench/scan_stats.py DIR/scan_*.txt makes the table (docs/fidelity/scans.md).
# About 25 minutes with an evolution on the other core.
set -eu
cd "$(dirname "$0")/../.."
B=${B:-build/bin/crawl_bench}
for robot in aibo_ers7 aibo_ers7_soft_paws; do
  for opt in "" "--interpolate-targets" "--paw-force-threshold 1" "--paw-force-threshold 0.5"; do
    name=$(echo "$robot $opt" | tr ' ' '_')
    nice $B --robot $robot $opt --scan > ${OUT:-/tmp}/scan_$name.txt 2>&1
  done
done
for opt in "" "--interpolate-targets" "--paw-force-threshold 1" "--paw-force-threshold 0.5"; do
  echo "$opt: $(nice $B --robot aibo_ers7 --substeps 8 $opt --scripted-stand-up)" >> ${OUT:-/tmp}/stand_up.txt
done

