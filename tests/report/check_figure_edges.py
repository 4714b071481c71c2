#!/usr/bin/python3
"""Checks that no PNG in a directory has ink on its outer border (a title or label cut off).

    check_figure_edges.py FIG_DIR
Exit 0 if every figure's 2-pixel border is blank (light); 1 naming the figures and edges otherwise.
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402

bad = []
files = sorted(Path(sys.argv[1]).glob("*.png"))
for f in files:
    a = mpimg.imread(f)[:, :, :3].mean(axis=2)
    edges = {"left": a[:, :2], "right": a[:, -2:], "top": a[:2], "bottom": a[-2:]}
    cut = [k for k, v in edges.items() if (v < 0.6).any()]
    if cut:
        bad.append(f"{f.name}: ink on the {', '.join(cut)} edge (text cut off?)")
for b in bad:
    print(b)
print(f"checked {len(files)} figures, {len(bad)} problems")
sys.exit(1 if bad or not files else 0)
