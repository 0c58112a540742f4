#!/usr/bin/python3
"""The labelled side-by-side picture of tools/render_impact.sh (README, "Render impact").

    tools/impact_picture.py PANELS.png TABLE.tsv OUT.png --scale S [--title TEXT]

PANELS.png is `image_diff --png`'s output: a top row of N renders (the exact one first, then one
per scheme) over a bottom row of each scheme's error image (black under the exact render), every
panel the render's size. TABLE.tsv is `image_diff EXACT OFF IMAGE...`'s table for the same
schemes in the same order (it names them, and gives each one's RMSE, max and visible pixels and
the exact render's mean over the lit pixels). S is the error scale that `image_diff --png`
printed: the largest |error| of all the error panels, in linear units, drawn white-hot; 0 when
every scheme rendered every pixel identical to the exact render.

The picture labels every panel, and states the error images' colour scale beside them (a colour
bar in the cell under the exact render, in percent of the exact render's lit mean: orange where a
scheme is brighter, blue darker, brightness (|error| / S)^(1/2.2), the mapping image_diff uses).
Exit 0, 2 usage, 3 an unreadable or inconsistent input (one line; OUT is then not written).
Debian's matplotlib: run with /usr/bin/python3.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from output_file import output_path  # noqa: E402

# image_diff.cpp's error colours and display gamma (writeStrip): keep in step.
BRIGHT = np.array([255, 150, 0]) / 255
DARK = np.array([60, 140, 255]) / 255
GAMMA = 2.2


def percent(v):
    """A relative figure from the table as a short percentage."""
    return "0" if v == 0 else f"{100 * v:.2g}%"


def error_colormap():
    """The error colours from -S (left) through black to +S (right)."""
    v = np.linspace(-1, 1, 511)
    t = np.abs(v) ** (1 / GAMMA)
    rgb = np.where(v[:, None] > 0, t[:, None] * BRIGHT, t[:, None] * DARK)
    return ListedColormap(rgb)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("panels", help="image_diff --png output")
    ap.add_argument("table", help="image_diff's table (TSV) for the same schemes")
    ap.add_argument("out", help="the labelled PNG")
    ap.add_argument("--scale", type=float, required=True,
                    help="the error scale image_diff --png printed (linear units; 0: no error)")
    ap.add_argument("--title", default="", help="a line above the panels (e.g. the scene)")
    args = ap.parse_args()

    def bad(msg):  # bad input: one line, exit 3 (the project's convention), nothing written
        print(f"impact_picture: {msg}", file=sys.stderr)
        sys.exit(3)

    try:
        with open(args.table, newline="") as f:
            rows = [r for r in csv.DictReader((line for line in f if not line.startswith("#")),
                                              delimiter="\t")]
        names = [r["image"].removesuffix(".exr") for r in rows]
        mean = float(rows[0]["lit_mean"]) if rows else 0.0
    except (OSError, KeyError, ValueError) as e:
        bad(f"{args.table}: not an image_diff table ({e})")
    if not rows:
        bad(f"{args.table}: no scheme rows")
    try:
        strip = plt.imread(args.panels)
    except (OSError, ValueError, SyntaxError) as e:
        bad(f"{args.panels}: not a PNG ({e})")
    n = len(rows) + 1
    height, width = strip.shape[0] // 2, strip.shape[1] // n
    if strip.shape[0] != 2 * height or strip.shape[1] != n * width:
        bad(f"{args.panels}: {strip.shape[1]}x{strip.shape[0]} is not 2 rows of {n} panels")

    fig, axes = plt.subplots(2, n, figsize=(1.9 * n, 1.9 * 2 * height / width + 0.9),
                             gridspec_kw={"hspace": 0.32, "wspace": 0.04})
    for col in range(n):
        for row in range(2):
            ax = axes[row][col]
            ax.set_xticks([])
            ax.set_yticks([])
            if row == 1 and col == 0:
                continue
            panel = strip[row * height:(row + 1) * height, col * width:(col + 1) * width]
            ax.imshow(panel, interpolation="nearest")
        if col == 0:
            axes[0][0].set_title("exact (reference)", fontsize=8)
            continue
        r = rows[col - 1]
        axes[0][col].set_title(names[col - 1], fontsize=8)
        axes[1][col].set_title(f"{names[col - 1]} - exact\nRMSE {percent(float(r['rmse_rel']))},"
                               f" {r['visible']} visible px", fontsize=7)

    # The scale, in the free cell under the exact render.
    key = axes[1][0]
    for side in key.spines.values():
        side.set_visible(False)
    if args.scale > 0:
        rel = args.scale / mean if mean > 0 else args.scale
        unit = "%" if mean > 0 else ""
        k = 100 if mean > 0 else 1
        key.imshow(np.linspace(-1, 1, 511)[None, :], cmap=error_colormap(), aspect="auto",
                   extent=(-rel * k, rel * k, 0, 1))
        key.set_xticks([-rel * k, 0, rel * k])
        ticks = key.set_xticklabels([f"-{rel * k:.2g}{unit}", "0", f"+{rel * k:.2g}{unit}"],
                                    fontsize=6)
        ticks[0].set_horizontalalignment("left")  # inside the cell, clear of the next panel
        ticks[2].set_horizontalalignment("right")
        key.set_box_aspect(0.18)
        of = "of the\nexact render's lit mean" if mean > 0 else "(linear units)"
        key.set_title(f"error scale, all panels:\nwhite = {rel * k:.2g}{unit} {of}", fontsize=6.5)
        key.set_xlabel("blue darker, orange brighter\nbrightness (|error|/scale)^(1/2.2)",
                       fontsize=5.5)
    else:
        key.text(0.5, 0.5, "error images all zero:\nevery scheme rendered\nevery pixel exactly\n"
                 "as the exact render", ha="center", va="center", fontsize=7,
                 transform=key.transAxes)
    if args.title:
        fig.suptitle(args.title, fontsize=9)
    with output_path(args.out, inputs=[args.panels, args.table]) as tmp:
        fig.savefig(tmp, format="png", dpi=110, bbox_inches="tight")


if __name__ == "__main__":
    main()
