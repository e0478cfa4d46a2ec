#!/usr/bin/env python3
"""Early-estimate accuracy of ClassifyStream against the fraction of the carry
seen (docs/streaming.md), from `motionctl watch --json` output of simulated
sessions (motion-lab synth --sessions) and their manifests.

Every `estimate` event of a detected carry that matches a true one (the
intervals overlap by at least half of the longer, as in
carry-detection-score.py) counts at the fraction
(seen_s - true start_s) / (true end_s - true start_s), clipped to [0, 1] and
put in 10 % bins; the final results count at "final". Per task, the share of
estimates whose label equals the true label. Prints a table and, with --svg,
draws it as a line chart.

  scripts/early-estimate-accuracy.py [--svg OUT.svg] MANIFEST WATCH_JSONL [MANIFEST WATCH_JSONL ...]
"""
import argparse
import csv
import json

TASKS = ["weight", "balance", "strategy"]
BINS = 10


def overlap_ok(a, b):
    inter = min(a[1], b[1]) - max(a[0], b[0])
    return inter >= 0.5 * max(a[1] - a[0], b[1] - b[0])


def load(manifest, watch):
    with open(manifest, newline="") as f:
        truth = [row for row in csv.DictReader(f)]
    events = [json.loads(line) for line in open(watch) if line.strip()]
    finished = {e["carry"]: e for e in events if e.get("event") == "finished"}
    match = {}
    for c, e in sorted(finished.items(), key=lambda kv: kv[1]["start_s"]):
        for i, t in enumerate(truth):
            if i not in match.values() and overlap_ok((e["start_s"], e["end_s"]),
                                                      (float(t["start_s"]), float(t["end_s"]))):
                match[c] = i
                break
    return truth, events, match


def tally(pairs):
    counts = {task: [[0, 0] for _ in range(BINS + 1)] for task in TASKS}  # [right, all]; the last: final
    for manifest, watch in pairs:
        truth, events, match = load(manifest, watch)
        for e in events:
            kind = e.get("event")
            if kind not in ("estimate", "finished") or e["carry"] not in match:
                continue
            t = truth[match[e["carry"]]]
            if kind == "estimate":
                start, end = float(t["start_s"]), float(t["end_s"])
                fraction = min(1.0, max(0.0, (e["seen_s"] - start) / max(end - start, 1e-9)))
                b = min(BINS - 1, int(fraction * BINS))
            else:
                b = BINS
            for r in e.get("results", []):
                if r["task"] in counts:
                    counts[r["task"]][b][1] += 1
                    counts[r["task"]][b][0] += int(r["label"] == t[r["task"]])
    return counts


def svg(counts, path):
    w, h, left, top, pw, ph = 560, 300, 50, 20, 440, 220
    colours = {"weight": "#d62728", "balance": "#1f77b4", "strategy": "#2ca02c"}
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="DejaVu Sans" font-size="11">',
           f'<rect width="{w}" height="{h}" fill="white"/>']
    for k in range(0, 11):
        y = top + ph - ph * k / 10
        out.append(f'<line x1="{left}" y1="{y}" x2="{left + pw}" y2="{y}" stroke="#ddd"/>')
        out.append(f'<text x="{left - 6}" y="{y + 4}" text-anchor="end">{k / 10:.1f}</text>')
    for b in range(BINS + 1):
        x = left + pw * (b + 0.5) / (BINS + 1)
        label = "final" if b == BINS else f"{10 * b}-{10 * b + 10}%"
        out.append(f'<text x="{x}" y="{top + ph + 14}" text-anchor="middle" font-size="9">{label}</text>')
    for i, task in enumerate(TASKS):
        pts = []
        for b in range(BINS + 1):
            right, n = counts[task][b]
            if n:
                pts.append((left + pw * (b + 0.5) / (BINS + 1), top + ph - ph * right / n))
        out.append('<polyline fill="none" stroke-width="2" stroke="{}" points="{}"/>'.format(
            colours[task], " ".join(f"{x:.1f},{y:.1f}" for x, y in pts)))
        out.append(f'<text x="{left + pw + 8}" y="{top + 14 + 16 * i}" fill="{colours[task]}">{task}</text>')
    out.append(f'<text x="{left + pw / 2}" y="{h - 4}" text-anchor="middle">fraction of the carry seen</text>')
    out.append(f'<text x="12" y="{top + ph / 2}" transform="rotate(-90 12 {top + ph / 2})" '
               'text-anchor="middle">accuracy of the estimate</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--svg")
    parser.add_argument("pairs", nargs="+")
    a = parser.parse_args()
    if len(a.pairs) % 2:
        parser.error("give MANIFEST WATCH_JSONL pairs")
    counts = tally(list(zip(a.pairs[::2], a.pairs[1::2])))
    print("seen      " + "  ".join(f"{t:>16}" for t in TASKS))
    for b in range(BINS + 1):
        label = "final" if b == BINS else f"{10 * b:3d}-{10 * b + 10:3d}%"
        cells = []
        for t in TASKS:
            right, n = counts[t][b]
            cells.append(f"{right / n:6.3f} ({n:6d})" if n else f"{'-':>16}")
        print(f"{label:<10}" + "  ".join(f"{c:>16}" for c in cells))
    if a.svg:
        svg(counts, a.svg)


if __name__ == "__main__":
    main()
