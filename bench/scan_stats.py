#!/usr/bin/env python3
"""Summarises `crawl_bench --scan` outputs as the ensemble figures of docs/performance.md and
docs/walk.md: how many crawls kept every rule, which rule ended the others, the median time of
the break, and the mean forward speed.

    bench/scan_stats.py SCAN.txt [SCAN.txt ...]      # one markdown row per file
"""
import re
import statistics
import sys

LINE = re.compile(r": (-?[0-9.]+) m in ([0-9.]+) s = (-?[0-9.]+) mm/s, .*; (.*)$")


def rule_of(reason):
    if reason == "every rule kept":
        return 0
    if "paws down, fewer than" in reason:
        return 3
    if "with no back paw lifting" in reason:
        return 4
    if "_j1_angle" in reason:
        return 1
    if "_j3_angle" in reason:
        return 2
    raise ValueError("unknown rule break: " + reason)


def summarise(path):
    kept, broke, seconds, speeds = 0, {1: 0, 2: 0, 3: 0, 4: 0}, [], []
    with open(path) as f:
        for line in f:
            m = LINE.search(line.strip())
            if not m or line.startswith("fastest"):
                continue
            rule = rule_of(m.group(4))
            speeds.append(float(m.group(3)))
            if rule == 0:
                kept += 1
            else:
                broke[rule] += 1
                seconds.append(float(m.group(2)))
    if not speeds:
        raise ValueError(path + ": no crawl_bench --scan lines")
    return (f"| {path} | {len(speeds)} | {kept} | {broke[1]} / {broke[2]} / {broke[3]} / {broke[4]} | "
            f"{statistics.median(seconds) if seconds else 0:.2f} | {statistics.mean(speeds):.2f} |")


def main():
    if len(sys.argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    print("| scan | crawls | kept every rule | broke rule 1 / 2 / 3 / 4 | median s to the break | mean mm/s |")
    print("|---|---|---|---|---|---|")
    for path in sys.argv[1:]:
        try:
            print(summarise(path))
        except (OSError, ValueError) as e:
            print(f"scan_stats.py: {e}", file=sys.stderr)
            return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
