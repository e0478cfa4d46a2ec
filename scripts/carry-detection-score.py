#!/usr/bin/env python3
"""Carry detection precision and recall of `motionctl watch --json` against a
session's carries (motion-lab synth --sessions: <participant>_session.carries.csv).

A detected carry (a "finished" event) matches a true one when their intervals
[start_s, end_s] overlap by at least half of the longer of the two (each true
carry matches at most one detection, greedily in time order). Also prints the
final results' client-side latency and how often the final
label of each task equals the true one.

  scripts/carry-detection-score.py [--min-precision P] [--min-recall R] MANIFEST WATCH_JSONL [MANIFEST WATCH_JSONL ...]

Exits 1 when precision or recall is below the given minimum.
"""
import argparse
import csv
import json
import sys


def overlap_ok(a, b):
    inter = min(a[1], b[1]) - max(a[0], b[0])
    return inter >= 0.5 * max(a[1] - a[0], b[1] - b[0])


def score(manifest, events):
    truth = []
    with open(manifest, newline="") as f:
        for row in csv.DictReader(f):
            truth.append(row)
    found = []
    with open(events) as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            e = json.loads(line)
            if e.get("event") == "finished":
                found.append(e)
    used = set()
    matches = []
    for d in found:
        for i, t in enumerate(truth):
            if i in used:
                continue
            if overlap_ok((d["start_s"], d["end_s"]), (float(t["start_s"]), float(t["end_s"]))):
                used.add(i)
                matches.append((d, t))
                break
    return truth, found, matches


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--min-precision", type=float, default=0.0)
    p.add_argument("--min-recall", type=float, default=0.0)
    p.add_argument("pairs", nargs="+")
    a = p.parse_args()
    if len(a.pairs) % 2:
        sys.exit("give MANIFEST WATCH_JSONL pairs")
    n_truth = n_found = n_match = 0
    latencies = []
    label_hits, label_total = {}, {}
    for manifest, events in zip(a.pairs[::2], a.pairs[1::2]):
        truth, found, matches = score(manifest, events)
        n_truth += len(truth)
        n_found += len(found)
        n_match += len(matches)
        latencies += [d["latency_ms"] for d in found if "latency_ms" in d]
        for d, t in matches:
            for r in d.get("results", []):
                task = r["task"]
                label_total[task] = label_total.get(task, 0) + 1
                label_hits[task] = label_hits.get(task, 0) + (r["label"] == t.get(task))
    precision = n_match / n_found if n_found else 0.0
    recall = n_match / n_truth if n_truth else 0.0
    print(f"carries: {n_truth} true, {n_found} detected, {n_match} matched; "
          f"precision {precision:.4f}, recall {recall:.4f}")
    if latencies:
        latencies.sort()
        q = lambda x: latencies[min(len(latencies) - 1, int(x * len(latencies)))]
        print(f"client-side final-result latency (ms, includes the replay's chunking): "
              f"p50 {q(0.5):.2f}, p99 {q(0.99):.2f}, max {latencies[-1]:.2f}")
    for task in sorted(label_total):
        print(f"final {task} label = true label: {label_hits[task]}/{label_total[task]} "
              f"({label_hits[task] / label_total[task]:.3f})")
    if precision < a.min_precision or recall < a.min_recall:
        sys.exit(1)


if __name__ == "__main__":
    main()
