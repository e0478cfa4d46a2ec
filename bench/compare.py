#!/usr/bin/python3
"""One run, both engines: runs motion_bench (Google Benchmark, JSON) and
bench/pytorch_reference.py on the same networks, batches and thread counts,
and prints our time, PyTorch's, the ratio, the GEMM work of one iteration
(counted by the engine) with the rate our run did it at, the floor (that
work at the same run's BM_GemmSquare rate for the thread count) and our time
over it, the share of our time a GEMM ran (gemm_share) split into the GEMMs'
own time over the floor and the rest in ms, and the targets.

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
    "BM_CriticStep/batch:64/threads:2": 1.5,
    "BM_GeneratorStep/batch:64/threads:2": 1.5,
    "BM_GeneratorForward/batch:64/threads:1": 1.3,
    "BM_GeneratorForward/batch:64/threads:2": 1.3,
}
# Targets as our time over the case's GEMM floor in the same run.
FLOOR_TARGETS = {
    "BM_CriticStep/batch:64/threads:2": 1.25,
    "BM_GeneratorStep/batch:64/threads:2": 1.25,
}


def verdict(name, mine, peer, floor):
    """Each target of the case, met or missed."""
    verdicts = []
    if name in TARGETS:
        target = TARGETS[name]
        verdicts.append(f"{target} ms ok" if mine <= target else f"{target} ms missed by {mine / target:.2f}x")
    if name in RATIO_TARGETS and peer:
        target = RATIO_TARGETS[name]
        verdicts.append(f"{target}x PyTorch ok" if peer / mine >= target
                        else f"{target}x PyTorch missed ({peer / mine:.2f}x)")
    if name in FLOOR_TARGETS and floor:
        target = FLOOR_TARGETS[name]
        verdicts.append(f"{target}x floor ok" if mine / floor <= target
                        else f"{target}x floor missed ({mine / floor:.2f}x)")
    return "; ".join(verdicts)


def gemm_rates(ours, gemm_gflop):
    """GFLOP/s of the fastest BM_GemmSquare run per thread count ("threads:N")."""
    rates = {}
    for name, ms in ours.items():
        if name.startswith("BM_GemmSquare/") and gemm_gflop.get(name):
            rates[name.rsplit("/", 1)[-1]] = gemm_gflop[name] / (ms / 1000)
    return rates


def fastest_runs(bench_json):
    """Each benchmark's fastest repetition (wall time, milliseconds), its GEMM work (GFLOP per iteration) and
    the GEMM share of the fastest repetition's instrumented runs (None when the case reports none)."""
    best, gemm_gflop, gemm_share = {}, {}, {}
    for b in json.loads(bench_json)["benchmarks"]:
        if b.get("time_unit") != "ms" or b.get("run_type", "iteration") != "iteration":
            continue
        name = b.get("run_name", b["name"])
        if b["real_time"] < best.get(name, float("inf")):
            best[name] = b["real_time"]
            gemm_share[name] = b.get("gemm_share")
        gemm_gflop[name] = b.get("gemm_gflop", 0.0)
    return best, gemm_gflop, gemm_share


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
    ours, gemm_gflop, gemm_share = fastest_runs(ours_json)
    rates = gemm_rates(ours, gemm_gflop)
    print("running pytorch_reference.py ...", file=sys.stderr)
    theirs = json.loads(subprocess.run(
        [sys.executable, os.path.join(HERE, "pytorch_reference.py"), f"--min-time={args.min_time}",
         f"--repetitions={args.repetitions}", f"--filter={args.filter}"], check=True, capture_output=True,
        text=True).stdout)

    print(f"| case | motion (ms) | PyTorch {theirs.get('_torch_version', '?')} (ms) | PyTorch / motion "
          "| GEMM GFLOP | motion GEMM GFLOP/s | floor (ms) | motion / floor | GEMM share "
          "| GEMMs / floor | rest (ms) | targets |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|")
    for name in sorted(ours):
        mine, peer = ours[name], theirs.get(name)
        ratio = f"{peer / mine:.2f}x" if peer else "-"
        peer_text = f"{peer:.3f}" if peer else "-"
        work = gemm_gflop.get(name, 0.0)
        rate = f"{work / (mine / 1000):.1f}" if work else "-"
        square_rate = rates.get(name.rsplit("/", 1)[-1])
        floor = work / square_rate * 1000 if work and square_rate else None
        share = gemm_share.get(name)
        split = (f"{share:.2f} | {share * mine / floor:.2f} | {(1 - share) * mine:.2f}" if share is not None and floor
                 else "- | - | -")
        floor_text = f"{floor:.3f} | {mine / floor:.2f}" if floor else "- | -"
        print(f"| {name.removeprefix('BM_')} | {mine:.3f} | {peer_text} | {ratio} | {work:.4f} | {rate} "
              f"| {floor_text} | {split} | {verdict(name, mine, peer, floor)} |")


if __name__ == "__main__":
    main()
