#!/usr/bin/env python3
"""Accuracy of the tracker classifiers against the tracker's noise and rate.

Reads docs/results/tracker-accuracy.jsonl (scripts/tracker-accuracy.sh) and
draws two panels as one SVG: accuracy against the per-joint noise at 2 m
(0-6 cm, the 4 cm cap lifted) and against the tracker's rate (10-120 Hz on a log
scale, the default effects otherwise), a line per task and point set, each model on its
own tracker's input.

  scripts/tracker-accuracy-plot.py [--jsonl docs/results/tracker-accuracy.jsonl] --svg OUT.svg
"""
import argparse
import json
import math

SETS = {"kinect-v2": "", "mediapipe-pose": "6,3"}  # dash pattern per point set
TASKS = {"weight": "#1f77b4", "balance": "#d62728", "strategy": "#2ca02c"}


def setting(settings, flag):
    words = settings.split()
    return float(words[words.index(flag) + 1]) if flag in words else None


def sweeps(rows):
    """{(task, set): {"noise": [(cm, acc)], "rate": [(hz, acc)]}} of each tracker model on its own input."""
    out = {}
    for r in rows:
        if r["trained_on"] != r["input"] or r["input"] == "markers":
            continue
        s = out.setdefault((r["task"], r["input"]), {"noise": [], "rate": []})
        noise = setting(r["tracker_settings"], "--tracker-noise")
        rate = setting(r["tracker_settings"], "--tracker-rate")
        if noise is not None:
            s["noise"].append((100 * noise, r["accuracy"]))
        elif rate is not None:
            s["rate"].append((rate, r["accuracy"]))
    for s in out.values():
        s["noise"].sort()
        s["rate"].sort()
    return out


def panel(x0, title, xlabel, xs, lines, y_range, log_x=False, w=330, h=230):
    """One panel's SVG elements: axes, ticks, a polyline per (colour, dash, points); log_x: a log scale."""
    lo, hi = y_range
    left, top, pw, ph = x0 + 45, 30, w - 60, h - 70
    scale = math.log if log_x else (lambda x: x)
    x_lo, x_hi = scale(min(xs)), scale(max(xs))
    px = lambda x: left + pw * (scale(x) - x_lo) / (x_hi - x_lo)
    py = lambda y: top + ph * (1 - (y - lo) / (hi - lo))
    out = [f'<text x="{left + pw / 2}" y="18" text-anchor="middle" font-weight="bold">{title}</text>',
           f'<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="none" stroke="#888"/>']
    for x in xs:
        out.append(f'<text x="{px(x):.1f}" y="{top + ph + 15}" text-anchor="middle">{x:g}</text>')
    y = lo
    while y <= hi + 1e-9:
        out.append(f'<line x1="{left}" x2="{left + pw}" y1="{py(y):.1f}" y2="{py(y):.1f}" stroke="#eee"/>')
        out.append(f'<text x="{left - 5}" y="{py(y) + 4:.1f}" text-anchor="end">{y:.2f}</text>')
        y += 0.05
    out.append(f'<text x="{left + pw / 2}" y="{top + ph + 32}" text-anchor="middle">{xlabel}</text>')
    for colour, dash, points in lines:
        p = " ".join(f"{px(x):.1f},{py(a):.1f}" for x, a in points)
        out.append(f'<polyline points="{p}" fill="none" stroke="{colour}" stroke-width="1.8" '
                   f'stroke-dasharray="{dash}"/>')
    return out


def svg(data, path):
    accs = [a for s in data.values() for k in ("noise", "rate") for _, a in s[k]]
    y_range = (0.05 * int(min(accs) / 0.05), 0.05 * (int(max(accs) / 0.05) + 1))
    body = []
    for x0, key, title, xlabel, log_x in ((0, "noise", "against noise", "noise at 2 m (cm)", False),
                                          (340, "rate", "against rate", "rate (Hz, log scale)", True)):
        xs = sorted({x for s in data.values() for x, _ in s[key]})
        lines = [(TASKS[t], SETS[p], s[key]) for (t, p), s in sorted(data.items()) if s[key]]
        body += panel(x0, title, xlabel, xs, lines, y_range, log_x)
    legend_y = 250
    for i, (task, colour) in enumerate(TASKS.items()):
        for j, (point_set, dash) in enumerate(SETS.items()):
            x = 60 + 210 * j
            y = legend_y + 14 * i
            body.append(f'<line x1="{x}" x2="{x + 24}" y1="{y}" y2="{y}" stroke="{colour}" stroke-width="1.8" '
                        f'stroke-dasharray="{dash}"/>')
            body.append(f'<text x="{x + 30}" y="{y + 4}">{task}, {point_set}</text>')
    with open(path, "w") as f:
        f.write('<svg xmlns="http://www.w3.org/2000/svg" width="680" height="300" font-family="DejaVu Sans" '
                'font-size="11">\n<rect width="680" height="300" fill="white"/>\n')
        f.write("\n".join(body) + "\n</svg>\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jsonl", default="docs/results/tracker-accuracy.jsonl")
    parser.add_argument("--svg", required=True)
    a = parser.parse_args()
    data = sweeps([json.loads(line) for line in open(a.jsonl) if line.strip()])
    if not data:
        raise SystemExit("tracker-accuracy-plot: no tracker sweep in " + a.jsonl)
    svg(data, a.svg)
    print(f"{a.svg}: {len(data)} lines per panel")


if __name__ == "__main__":
    main()
