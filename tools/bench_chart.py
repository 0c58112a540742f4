#!/usr/bin/python3
"""Speed against accuracy: mean angular error against ns per direction, from `povcodec bench`.

    povcodec bench --format csv > bench.csv
    tools/bench_chart.py bench.csv -o bench.png [--set uniform] [--title TEXT]

Two panels (encode, decode), both axes logarithmic, every codec labelled. Codecs that land on
the same point (same encoder, or decoders of equal speed and error) share one label. Reads the
CSV from standard input when the file is '-'. Debian's matplotlib: run with /usr/bin/python3.
"""
import argparse
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.text import Text  # noqa: E402
from output_file import output_path  # noqa: E402

FAMILIES = [  # (name prefix, colour, legend label)
    ("legacy", "#7f7f7f", "legacy (POV-Ray 3.7)"),
    ("fs264", "#d62728", "FS264"),
    ("fs", "#ff9896", "FS family (12..24 bits)"),
    ("smith", "#9467bd", "Smith et al. 2012"),
    ("tuned", "#e377c2", "tuned16"),
    ("oct", "#1f77b4", "octahedral"),
    ("sf", "#2ca02c", "spherical Fibonacci"),
    ("snorm", "#8c564b", "snorm8x3"),
    ("float3", "#000000", "float3 (reference)"),
]


def family(codec):
    for prefix, colour, label in FAMILIES:
        if codec.startswith(prefix):
            return prefix, colour, label
    return "other", "#bcbd22", "other"


def read_rows(path, wanted_set):
    stream = sys.stdin if path == "-" else open(path, newline="")
    rows = [r for r in csv.DictReader(stream) if r["set"] == wanted_set]
    if not rows:
        sys.exit(f"bench_chart: no rows for set '{wanted_set}' in {path}")
    return rows


def merged_points(rows, speed_key):
    """One point per distinct (speed, error) position, with all codecs there in one label."""
    points = []
    for r in rows:
        x, y = float(r[speed_key]), float(r["mean_deg"])
        for p in points:
            if abs(math.log10(p["x"] / x)) < 0.02 and abs(math.log10(p["y"] / y)) < 0.01:
                p["codecs"].append(r["codec"])
                break
        else:
            points.append({"x": x, "y": y, "codecs": [r["codec"]], "bits": r["bits"]})
    for p in points:
        names = p["codecs"]
        label = names[0]
        for n in names[1:]:  # fs264-trig after fs264-nearest: "-trig"
            common = 0
            while common < min(len(n), len(names[0])) and n[common] == names[0][common]:
                common += 1
            cut = n.rfind("-", 0, common + 1)
            label += ", " + (n[cut:] if cut > 0 else n)
        p["label"] = f"{label} ({p['bits']})"
    return points


def place_labels(ax, points, fontsize):
    """Puts each label next to its point where it overlaps no other label or point; labels
    moved away from their point get a thin leader line."""
    fig = ax.figure
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    marks = [ax.transData.transform((p["x"], p["y"])) for p in points]
    offsets = []
    for radius in (5, 10, 16, 24, 34, 46, 60, 76, 95, 120, 150):
        for angle in (0, 180, 30, -30, 150, -150, 60, -60, 120, -120, 90, -90):
            a = math.radians(angle)
            offsets.append((round(radius * math.cos(a), 1), round(radius * math.sin(a), 1)))
    axes_box = ax.get_window_extent(renderer)
    # Crowded points first, so they get the nearest places.
    crowd = [sum(1 for m in marks if abs(m[0] - c[0]) < 80 and abs(m[1] - c[1]) < 40)
             for c in marks]
    def label_at(p, ox, oy):
        far = math.hypot(ox, oy) > 11
        t = ax.annotate(
            p["label"], (p["x"], p["y"]), xytext=(ox, oy), textcoords="offset points",
            fontsize=fontsize, ha="left" if ox > 1 else ("right" if ox < -1 else "center"),
            va="center" if abs(oy) <= 1 else ("bottom" if oy > 0 else "top"),
            arrowprops={"arrowstyle": "-", "lw": 0.6, "color": "0.35", "shrinkA": 0,
                        "shrinkB": 3} if far else None)
        # The text's own box (an Annotation's extent includes its leader line), once the
        # offset is applied.
        t.update_positions(renderer)
        return t, Text.get_window_extent(t, renderer).expanded(1.03, 1.2)

    placed = []
    for i in sorted(range(len(points)), key=lambda i: -crowd[i]):
        p = points[i]
        best = None  # (overlaps, offset)
        for ox, oy in offsets:
            t, box = label_at(p, ox, oy)
            t.remove()
            inside = (box.x0 >= axes_box.x0 and box.x1 <= axes_box.x1 and
                      box.y0 >= axes_box.y0 and box.y1 <= axes_box.y1)
            if not inside:
                continue
            overlaps = sum(box.overlaps(b) for b in placed) + sum(
                box.contains(m[0], m[1]) for m in marks)
            if best is None or overlaps < best[0]:
                best = (overlaps, (ox, oy))
            if overlaps == 0:
                break
        t, box = label_at(p, *(best[1] if best else offsets[0]))
        placed.append(box)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("csv", help="output of povcodec bench --format csv ('-': standard input)")
    ap.add_argument("-o", "--output", default="bench.png", help="PNG to write")
    ap.add_argument("--set", default="uniform", help="direction set to plot (default uniform)")
    ap.add_argument("--title", default=None, help="figure title")
    ap.add_argument("--with-reference", action="store_true",
                    help="plot float3 too (its 1e-6 degrees squeeze every other codec together; "
                         "by default its figures are printed under the chart)")
    args = ap.parse_args()

    rows = read_rows(args.csv, args.set)
    reference = [r for r in rows if r["codec"] == "float3"]
    if not args.with_reference:
        rows = [r for r in rows if r["codec"] != "float3"]
    fig, axes = plt.subplots(1, 2, figsize=(20, 11))
    handles = {}
    for ax, key, what in ((axes[0], "encode_ns", "encode"), (axes[1], "decode_ns", "decode")):
        points = merged_points(rows, key)
        for p in points:
            fam, colour, label = family(p["codecs"][0])
            h = ax.scatter(p["x"], p["y"], s=36, color=colour, zorder=3, edgecolors="white",
                           linewidths=0.5)
            handles.setdefault(label, h)
        ax.set_xscale("log")
        ax.set_yscale("log")
        xs = [p["x"] for p in points]
        ys = [p["y"] for p in points]
        ax.set_xlim(min(xs) / 2.5, max(xs) * 4)
        ax.set_ylim(min(ys) / 1.8, max(ys) * 1.8)
        ax.set_xlabel(f"{what}: ns per direction (lower is faster)", fontsize=11)
        ax.set_ylabel("mean angular error, degrees (lower is more accurate)", fontsize=11)
        ax.set_title(what, fontsize=13)
        ax.grid(True, which="both", alpha=0.25)
        bound = ax.axhline(0.2984, color="0.5", lw=0.8, ls="--", zorder=1)
        handles.setdefault("lower bound for any 16-bit code: mean 0.2984", bound)
    fig.legend(handles.values(), handles.keys(), loc="lower center", ncol=5, fontsize=10,
               frameon=False)
    note = ""
    if reference and not args.with_reference:
        r = reference[0]
        note = (f"Not plotted: float3, the 96-bit reference: mean {float(r['mean_deg']):.2g} deg, "
                f"encode {float(r['encode_ns']):.1f} ns, decode {float(r['decode_ns']):.1f} ns.  ")
    fig.text(0.5, 0.075, note + "Speeds: best of repeated batches through encodeMany/decodeMany, "
             "one thread; compare codecs within this chart, not across machines.",
             ha="center", fontsize=9.5, color="0.3")
    fig.suptitle(args.title or f"povcodec bench: accuracy against speed, {args.set} directions "
                 "(label: codec (bits))", fontsize=15)
    fig.subplots_adjust(left=0.05, right=0.99, top=0.93, bottom=0.14, wspace=0.12)
    # Labels are placed once the layout is final: they are measured on the canvas.
    for ax, key in ((axes[0], "encode_ns"), (axes[1], "decode_ns")):
        place_labels(ax, merged_points(rows, key), fontsize=8.5)
    with output_path(args.output, inputs=[args.csv]) as tmp:
        fig.savefig(tmp, dpi=100, format="png")
    print(f"bench_chart: wrote {args.output}")


if __name__ == "__main__":
    main()
