#!/usr/bin/python3
"""One run, both engines: runs motion_bench (Google Benchmark, JSON) and
bench/pytorch_reference.py on the same networks, batches and thread counts,
and prints our time, PyTorch's, the ratio and the issue's target.

    /usr/bin/python3 bench/compare.py [--bench build/release/bench/motion_bench] [--min-time 1.0]

Prints a Markdown table (docs/benchmarks.md holds one) and exits 0.
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))

# Targets on the 2-core machine (issue 2), milliseconds.
TARGETS = {
    "BM_GeneratorForward/batch:1/threads:1": 0.15,
    "BM_GeneratorForward/batch:1/threads:2": 0.15,
    "BM_GeneratorForward/batch:64/threads:2": 4.0,
    "BM_ClassifierForward/batch:1/threads:1": 0.03,
    "BM_ClassifierForward/batch:1/threads:2": 0.03,
    "BM_CriticStep/batch:64/threads:2": 30.0,
    "BM_GeneratorStep/batch:64/threads:1": 20.0,
    "BM_GeneratorStep/batch:64/threads:2": 20.0,
}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--bench", default=os.path.join(HERE, "..", "build", "release", "bench", "motion_bench"))
    parser.add_argument("--min-time", type=float, default=1.0)
    parser.add_argument("--filter", default="")
    args = parser.parse_args()

    print("running motion_bench ...", file=sys.stderr)
    ours_json = subprocess.run(
        [args.bench, "--benchmark_format=json", f"--benchmark_min_time={args.min_time}",
         f"--benchmark_filter={args.filter or '.'}"],
        check=True, capture_output=True, text=True).stdout
    ours = {b["name"]: b["real_time"] for b in json.loads(ours_json)["benchmarks"]
            if b.get("time_unit") == "ms"}
    print("running pytorch_reference.py ...", file=sys.stderr)
    theirs = json.loads(subprocess.run(
        [sys.executable, os.path.join(HERE, "pytorch_reference.py"), f"--min-time={args.min_time}",
         f"--filter={args.filter}"], check=True, capture_output=True, text=True).stdout)

    print(f"| case | motion (ms) | PyTorch {theirs.get('_torch_version', '?')} (ms) | PyTorch / motion | target (ms) |")
    print("|---|---:|---:|---:|---:|")
    for name in sorted(ours):
        mine, peer = ours[name], theirs.get(name)
        target = TARGETS.get(name)
        ratio = f"{peer / mine:.1f}x" if peer else "-"
        verdict = "" if target is None else (f"{target} ok" if mine <= target else f"{target} missed by {mine / target:.1f}x")
        print(f"| {name.removeprefix('BM_')} | {mine:.3f} | {peer:.3f} | {ratio} | {verdict} |" if peer else
              f"| {name.removeprefix('BM_')} | {mine:.3f} | - | - | {verdict} |")


if __name__ == "__main__":
    main()
