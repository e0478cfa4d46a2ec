#!/usr/bin/env python3
"""Draws the rest pose of a character BVH (motion-lab convert ... OUT.bvh) as an SVG:
front (X right, Y up) and side (Z right, Y up) views of the bones with their names.

    scripts/draw-rig-rest-pose.py FILE.bvh OUT.svg
"""
import re
import sys


def rest_pose(path):
    """(name, head, tail) per bone: heads from the OFFSETs, tails at the first child or the End Site."""
    bones, stack, names, end = {}, [], [], False
    with open(path) as f:
        for line in f:
            words = line.split()
            if not words:
                continue
            if words[0] in ("ROOT", "JOINT"):
                names.append(words[1])
            elif words[0] == "End":
                end = True
            elif words[0] == "OFFSET":
                offset = [float(w) for w in words[1:4]]
                parent = stack[-1] if stack else None
                base = bones[parent]["head"] if parent else [0.0, 0.0, 0.0]
                at = [b + o for b, o in zip(base, offset)]
                if end:
                    bones[parent]["tail"] = bones[parent]["tail"] or at
                    stack.append(None)
                    end = False
                    continue
                name = names[-1]
                bones[name] = {"head": at, "tail": None, "parent": parent}
                if parent and bones[parent]["tail"] is None and parent != "root":
                    bones[parent]["tail"] = at
                stack.append(name)
            elif words[0] == "}":
                stack.pop()
            elif words[0] == "MOTION":
                break
    return bones


def view(bones, axis, x0, scale, height):
    out = []
    for name, b in bones.items():
        tail = b["tail"] or b["head"]
        px = lambda p: x0 + scale * p[axis]
        py = lambda p: height - 20 - scale * p[1]
        colour = "#c0502a" if name == "bowl" else "#3a5a8c"
        out.append('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="%s" stroke-width="3"/>'
                   % (px(b["head"]), py(b["head"]), px(tail), py(tail), colour))
        out.append('<circle cx="%.1f" cy="%.1f" r="3.5" fill="#222"/>' % (px(b["head"]), py(b["head"])))
        if axis == 0:
            out.append('<text x="%.1f" y="%.1f" font-size="10" font-family="DejaVu Sans">%s</text>'
                       % (px(b["head"]) + 4, py(b["head"]) - 3, name))
    return out


def main():
    bvh, svg = sys.argv[1:3]
    bones = rest_pose(bvh)
    scale, height = 260, 520
    parts = ['<svg xmlns="http://www.w3.org/2000/svg" width="760" height="%d" viewBox="0 0 760 %d">' % (height, height),
             '<rect width="100%" height="100%" fill="white"/>',
             '<text x="20" y="24" font-size="14" font-family="DejaVu Sans">front (X, Y)</text>',
             '<text x="560" y="24" font-size="14" font-family="DejaVu Sans">side (Z, Y), facing +Z</text>',
             '<line x1="0" y1="%d" x2="760" y2="%d" stroke="#999"/>' % (height - 20, height - 20)]
    parts += view(bones, 0, 270, scale, height)
    parts += view(bones, 2, 600, scale, height)
    parts.append("</svg>")
    with open(svg, "w") as f:
        f.write("\n".join(parts) + "\n")


if __name__ == "__main__":
    main()
