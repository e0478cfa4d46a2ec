#!/usr/bin/env python3
"""Markdown tables for docs/results.md from scripts/eval-classifiers.sh's
JSON lines (standard library only).

    python3 scripts/results-tables.py docs/results/classifier.jsonl
"""
import json
import sys


def pct(x):
    return f"{100 * x:.1f}"


def main(path):
    rows = [json.loads(line) for line in open(path) if line.strip()]
    print("| task | model | split | augmentation | runs | accuracy % (mean +/- sd) | min-max | per-class recall % (pooled) |")
    print("|---|---|---|---|---:|---:|---:|---|")
    for r in rows:
        conf = r["confusion_sum"]
        recall = []
        for i, c in enumerate(r["classes"]):
            total = sum(conf[i])
            recall.append(f"{c} {pct(conf[i][i] / total) if total else '-'}")
        print(f"| {r['task']} | {r['arch']} | {r['split']} | {r['augment']} | {len(r['runs'])} | "
              f"{pct(r['accuracy_mean'])} +/- {pct(r['accuracy_std'])} | {pct(r['accuracy_min'])}-{pct(r['accuracy_max'])} | "
              f"{', '.join(recall)} |")
    print()
    for r in rows:
        print(f"Confusion (rows true, columns predicted; summed over runs) for {r['task']} / {r['arch']} / "
              f"{r['split']} / {r['augment']}: classes {', '.join(r['classes'])}: `{r['confusion_sum']}`")
        print()


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "docs/results/classifier.jsonl")
