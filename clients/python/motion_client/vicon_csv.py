"""Reads a Vicon Nexus "Trajectories" CSV (the project's trial format, ../shared/spec/markers.md)."""
import numpy as np


def read_vicon_csv(path):
    """(positions, rate_hz, marker_names): positions is (frames, markers, 3) in metres, NaN for gaps.

    Raises ValueError naming the line when the file is not a Trajectories export.
    """
    with open(path, encoding="utf-8-sig") as f:
        lines = f.read().splitlines()
    if len(lines) < 5 or lines[0].split(",")[0].strip() != "Trajectories":
        raise ValueError("%s: line 1 is not 'Trajectories' (a Vicon Nexus trajectories CSV)" % path)
    try:
        rate = float(lines[1].split(",")[0])
    except ValueError:
        raise ValueError("%s: line 2 is not a frame rate: %r" % (path, lines[1][:40])) from None
    names_row = lines[2].split(",")
    names = [names_row[c].strip() for c in range(2, len(names_row), 3) if names_row[c].strip()]
    units = [u.strip() for u in lines[4].split(",")[2:2 + 3 * len(names)]]
    scale = 0.001 if units and units[0] == "mm" else 1.0
    rows = []
    for number, line in enumerate(lines[5:], start=6):
        if not line.strip():
            break
        cells = line.split(",")[2:2 + 3 * len(names)]
        if len(cells) < 3 * len(names):
            cells += [""] * (3 * len(names) - len(cells))
        try:
            rows.append([float(c) * scale if c.strip() else np.nan for c in cells])
        except ValueError:
            raise ValueError("%s: line %d has a value that is not a number" % (path, number)) from None
    if not rows:
        raise ValueError("%s: no frames" % path)
    return np.asarray(rows, dtype=np.float64).reshape(len(rows), len(names), 3), rate, names
