#!/usr/bin/env python3
"""Markdown tables for docs/results-history.md from the JSON lines of
scripts/eval-classifiers.sh (experiments: mean and spread over runs) and
scripts/test-classifiers.sh (a shipped model on another corpus), standard
library only.

    python3 scripts/results-tables.py docs/results/classifier-calibration.jsonl [--confusion]
"""
import json
import sys


def pct(x):
    return f"{100 * x:.1f}"


def corpus(r):
    if "corpus" in r:
        return r["corpus"].replace("--", "")
    return r.get("data", "").replace("simulated corpus ", "")


def recall_text(classes, conf):
    out = []
    for i, c in enumerate(classes):
        total = sum(conf[i])
        out.append(f"{c} {pct(conf[i][i] / total) if total else '-'}")
    return ", ".join(out)


def experiment_table(rows):
    print("| task | model | split | augmentation | corpus | runs | validation accuracy % (mean +/- sd) | min-max | per-class recall % (pooled) |")
    print("|---|---|---|---|---|---:|---:|---:|---|")
    for r in rows:
        print(f"| {r['task']} | {r['arch']} | {r['split']} | {r['augment']} | {corpus(r)} | {len(r['runs'])} | "
              f"{pct(r['accuracy_mean'])} +/- {pct(r['accuracy_std'])} | {pct(r['accuracy_min'])}-{pct(r['accuracy_max'])} | "
              f"{recall_text(r['classes'], r['confusion_sum'])} |")


def model_table(rows):
    print("| task | version | corpus | trials | test accuracy % | per-class recall % | confusion (rows true) |")
    print("|---|---:|---|---:|---:|---|---|")
    for r in rows:
        print(f"| {r['task']} | {r.get('version', '')} | {corpus(r)} | {r.get('n', '')} | {pct(r['accuracy'])} | "
              f"{recall_text(r['classes'], r['confusion'])} | `{r['confusion']}` |")


def main(path, confusion):
    rows = [json.loads(line) for line in open(path) if line.strip()]
    if rows and "runs" in rows[0]:
        experiment_table(rows)
        if confusion:
            print()
            for r in rows:
                print(f"- {r['task']} / {r['arch']} / {r['split']} / {r['augment']} / {corpus(r)}: "
                      f"classes {', '.join(r['classes'])}: `{r['confusion_sum']}`")
    else:
        model_table(rows)


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    main(args[0] if args else "docs/results/classifier-calibration.jsonl", "--confusion" in sys.argv)
