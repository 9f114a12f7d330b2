#!/usr/bin/env python3
"""Old build against new build, alternated in one run: the kernel benchmark (bench/kernels) per
kernel and ISA, and `egopose bench --profile` per op type and per frame at each thread count.

  /usr/bin/python3 bench/compare_builds.py --old OLD_BUILD_DIR --new NEW_BUILD_DIR --model M.egp
         [--rounds 5] [--threads 1,2] [--runs 20] [--rename global_avg_pool=global_average_pool]

Each round runs old then new, the next new then old, so drift on a shared machine (another job
starting, the clock changing) falls on both sides alike. Per item the figure is the median over
the rounds; the table prints new/old time ratios (1.03 = 3 % slower) and flags every item
slower than --flag. The kernel benchmark's reference twins are left out (they are the spec).
"""
import argparse
import json
import re
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

OP_ROW = re.compile(r"^(\w+)\s+([0-9.]+)\s+(\d+)\s+[0-9.]+%$")


def kernel_times(build, renames, min_time):
    with tempfile.NamedTemporaryFile(suffix=".json") as out:
        subprocess.run([str(build / "bench/kernels/egp_kernel_bench"), f"--benchmark_out={out.name}",
                        "--benchmark_out_format=json", "--benchmark_filter=-/ref$", f"--benchmark_min_time={min_time}"],
                       check=True, capture_output=True, text=True)
        report = json.loads(Path(out.name).read_text())
    times = {}
    for b in report["benchmarks"]:
        name = b["name"]
        for old, new in renames:
            name = name.replace(old, new)
        times["kernel " + name] = b["cpu_time"]
    return times


def network_times(build, model, threads, runs):
    times = {}
    for t in threads:
        out = subprocess.run([str(build / "egopose"), "bench", str(model), "--threads", str(t), "--fixed-threads",
                              "--runs", str(runs), "--profile"], check=True, capture_output=True, text=True).stdout
        for line in out.splitlines():
            m = re.match(r"^median ([0-9.]+) ms", line)
            if m:
                times[f"egopose bench {t} thread(s): frame"] = float(m.group(1))
            m = OP_ROW.match(line.strip())
            if m:
                times[f"egopose bench {t} thread(s): {m.group(1)}"] = float(m.group(2))
    return times


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--old", type=Path, required=True, help="build directory of the old code")
    p.add_argument("--new", type=Path, required=True, help="build directory of the new code")
    p.add_argument("--model", type=Path, required=True)
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--threads", default="1,2")
    p.add_argument("--runs", type=int, default=20, help="egopose bench --runs per round")
    p.add_argument("--min-time", type=float, default=0.2, help="--benchmark_min_time of the kernel benchmark")
    p.add_argument("--rename", action="append", default=[], metavar="OLD=NEW",
                   help="benchmark names the old build spells otherwise")
    p.add_argument("--flag", type=float, default=1.03, help="flag items whose new/old ratio exceeds this")
    return p.parse_args(argv)


def main(argv=None):
    args = parse_args(argv)
    renames = [tuple(r.split("=", 1)) for r in args.rename]
    threads = [int(t) for t in args.threads.split(",")]
    samples = {"old": {}, "new": {}}
    for r in range(args.rounds):
        for side in (("old", "new") if r % 2 == 0 else ("new", "old")):
            build = args.old if side == "old" else args.new
            times = kernel_times(build, renames if side == "old" else [], args.min_time)
            times.update(network_times(build, args.model, threads, args.runs))
            for k, v in times.items():
                samples[side].setdefault(k, []).append(v)
        print(f"round {r + 1}/{args.rounds} done", file=sys.stderr, flush=True)
    common = [k for k in samples["new"] if k in samples["old"]]
    missing = sorted(set(samples["old"]) ^ set(samples["new"]))
    print(f"{'item':58s} {'old':>10s} {'new':>10s} {'new/old':>8s}")
    slower = 0
    for k in common:
        old, new = statistics.median(samples["old"][k]), statistics.median(samples["new"][k])
        ratio = new / old if old > 0 else float("inf")
        flag = "  SLOWER" if ratio > args.flag else ""
        slower += bool(flag)
        print(f"{k:58s} {old:10.3f} {new:10.3f} {ratio:8.3f}{flag}")
    print(f"{len(common)} items, {slower} slower than {args.flag:.2f} x old; medians of {args.rounds} alternated rounds "
          f"(kernels: CPU ns per call; egopose: ms)")
    if missing:
        print("in one build only: " + ", ".join(missing))
    return 0


if __name__ == "__main__":
    sys.exit(main())
