#!/usr/bin/python3
"""One run, both engines: runs motion_bench (Google Benchmark, JSON) and
bench/pytorch_reference.py on the same networks, batches and thread counts,
and prints our time, PyTorch's, the ratio, the GEMM work of one iteration
(counted by the engine) with the rate our run did it at, and the issue's target.

    /usr/bin/python3 bench/compare.py [--bench build/release/bench/motion_bench] [--min-time 1.0]
        [--repetitions N] [--filter NAME]

With repetitions, each engine's fastest run of each case is reported (the
machine is shared: the minimum is the least disturbed). Prints a Markdown table (docs/benchmarks.md holds one) and exits 0.
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))

# Targets on the 2-core machine, milliseconds.
TARGETS = {
    "BM_GeneratorForward/batch:1/threads:1": 0.15,
    "BM_GeneratorForward/batch:1/threads:2": 0.15,
    "BM_GeneratorForward/batch:64/threads:2": 4.0,
    "BM_ClassifierForward/batch:1/threads:1": 0.03,
    "BM_ClassifierForward/batch:1/threads:2": 0.03,
    "BM_CriticStep/batch:64/threads:2": 25.0,
    "BM_GeneratorStep/batch:64/threads:2": 16.0,
}
# Targets as a speed-up over PyTorch in the same run (PyTorch's time / ours).
RATIO_TARGETS = {
    "BM_ClassifierForward/batch:64/threads:1": 1.5,
    "BM_ClassifierForward/batch:64/threads:2": 1.5,
}


def verdict(name, mine, peer):
    if name in TARGETS:
        target = TARGETS[name]
        return f"{target} ok" if mine <= target else f"{target} missed by {mine / target:.2f}x"
    if name in RATIO_TARGETS and peer:
        target = RATIO_TARGETS[name]
        return f"{target}x ok" if peer / mine >= target else f"{target}x missed ({peer / mine:.2f}x)"
    return ""


def fastest_runs(bench_json):
    """Each benchmark's fastest repetition (wall time, milliseconds) and its GEMM work (GFLOP per iteration)."""
    best, gemm_gflop = {}, {}
    for b in json.loads(bench_json)["benchmarks"]:
        if b.get("time_unit") != "ms" or b.get("run_type", "iteration") != "iteration":
            continue
        name = b.get("run_name", b["name"])
        best[name] = min(best.get(name, float("inf")), b["real_time"])
        gemm_gflop[name] = b.get("gemm_gflop", 0.0)
    return best, gemm_gflop


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--bench", default=os.path.join(HERE, "..", "build", "release", "bench", "motion_bench"))
    parser.add_argument("--min-time", type=float, default=1.0)
    parser.add_argument("--filter", default="")
    parser.add_argument("--repetitions", type=int, default=1, help="runs per case; the fastest is reported")
    args = parser.parse_args()

    print("running motion_bench ...", file=sys.stderr)
    ours_json = subprocess.run(
        [args.bench, "--benchmark_format=json", f"--benchmark_min_time={args.min_time}",
         f"--benchmark_repetitions={args.repetitions}", f"--benchmark_filter={args.filter or '.'}"],
        check=True, capture_output=True, text=True).stdout
    ours, gemm_gflop = fastest_runs(ours_json)
    print("running pytorch_reference.py ...", file=sys.stderr)
    theirs = json.loads(subprocess.run(
        [sys.executable, os.path.join(HERE, "pytorch_reference.py"), f"--min-time={args.min_time}",
         f"--repetitions={args.repetitions}", f"--filter={args.filter}"], check=True, capture_output=True,
        text=True).stdout)

    print(f"| case | motion (ms) | PyTorch {theirs.get('_torch_version', '?')} (ms) | PyTorch / motion "
          "| GEMM GFLOP | motion GEMM GFLOP/s | target |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for name in sorted(ours):
        mine, peer = ours[name], theirs.get(name)
        ratio = f"{peer / mine:.1f}x" if peer else "-"
        peer_text = f"{peer:.3f}" if peer else "-"
        work = gemm_gflop.get(name, 0.0)
        rate = f"{work / (mine / 1000):.1f}" if work else "-"
        print(f"| {name.removeprefix('BM_')} | {mine:.3f} | {peer_text} | {ratio} | {work:.4f} | {rate} "
              f"| {verdict(name, mine, peer)} |")


if __name__ == "__main__":
    main()
