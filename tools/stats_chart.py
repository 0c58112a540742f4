#!/usr/bin/python3
"""Angular error against latitude for legacy and FS264, from `povcodec stats --format csv`.

    povcodec stats MAP --truth TRUTH.json --bands 5 --format csv > stats.csv
    tools/stats_chart.py stats.csv -o stats.png [--title TEXT] [--full]

Two panels sharing the latitude axis: mean error (top) and worst error (bottom) per band.
Solid lines with markers: the map's photons, one line per comparison (stored, transcoded,
fresh encode of the truth; or, without --truth, the cost of converting). Dotted lines: each
scheme's intrinsic error in the band (mean over uniform directions; exact worst case), the floor
no converter can beat. Bars along the bottom panel's foot: photons per band. The latitude axis
spans the bands that hold photons (with a margin) unless --full. Legacy is drawn in greys,
FS264 in reds, as in bench_chart.py. Reads the CSV from standard input when the file is '-'.
Debian's matplotlib: run with /usr/bin/python3.
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from output_file import output_path  # noqa: E402

# (measure, scheme, source) -> (colour, legend label); anything else gets a fallback colour.
STYLE = {
    ("stored", "legacy-edge", ""): ("#000000", "legacy as stored, POV-Ray's decode (edge)"),
    ("stored", "legacy-centre", ""): ("#7f7f7f", "legacy as stored, decoded at cell centre"),
    ("transcoded", "fs264-nearest", "legacy-edge"): ("#ff9896", "FS264 transcoded from legacy (edge decode)"),
    ("transcoded", "fs264-nearest", "legacy-centre"): ("#e377c2", "FS264 transcoded from legacy (centre decode)"),
    ("fresh", "fs264-nearest", ""): ("#d62728", "FS264 encoding the truth (what FS264 would store)"),
    ("stored", "fs264-nearest", ""): ("#d62728", "FS264 as stored"),
    ("fresh", "legacy-edge", ""): ("#000000", "legacy encoding the truth, edge decode"),
    ("fresh", "legacy-centre", ""): ("#7f7f7f", "legacy encoding the truth, centre decode"),
    ("conversion", "fs264-nearest", None): ("#d62728", "cost of converting to FS264"),
    ("conversion", "fs264-seed", None): ("#ff7f0e", "cost of converting to FS264 (seed encoder)"),
    ("conversion", "legacy-centre", None): ("#7f7f7f", "cost of converting to legacy (centre)"),
    ("conversion", "legacy-edge", None): ("#000000", "cost of converting to legacy (edge)"),
}
FLOOR = {  # scheme -> (colour, label) of its intrinsic error
    "legacy-edge": ("#000000", "legacy intrinsic, edge decode"),
    "legacy-centre": ("#7f7f7f", "legacy intrinsic, centre decode"),
    "fs264-nearest": ("#d62728", "FS264 intrinsic (nearest code)"),
    "fs264-seed": ("#ff7f0e", "FS264 intrinsic (seed encoder)"),
}


def style(measure, scheme, source):
    key = (measure, scheme, None if measure == "conversion" else source)
    if key in STYLE:
        return STYLE[key]
    label = f"{measure} {scheme}" + (f" from {source}" if source else "")
    return "#1f77b4", label


def number(s):
    return float(s) if s != "" else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("csv", help="povcodec stats --format csv output, or - for standard input")
    ap.add_argument("-o", "--output", required=True, help="PNG to write")
    ap.add_argument("--title", default=None)
    ap.add_argument("--full", action="store_true", help="latitude axis from -90 to 90")
    args = ap.parse_args()

    f = sys.stdin if args.csv == "-" else open(args.csv, newline="")
    rows = list(csv.DictReader(f))
    need = {"scheme", "measure", "source", "lat_lo_deg", "lat_hi_deg", "photons", "mean_deg",
            "max_deg", "intrinsic_mean_deg", "intrinsic_max_deg"}
    if not rows or not need <= set(rows[0]):
        sys.exit("stats_chart: not the CSV of povcodec stats --format csv")

    # Comparisons in file order (povcodec's order), each a list of bands.
    series = {}
    for r in rows:
        series.setdefault((r["measure"], r["scheme"], r["source"]), []).append(r)
    first = next(iter(series.values()))
    centre = [(float(b["lat_lo_deg"]) + float(b["lat_hi_deg"])) / 2 for b in first]
    photons = [int(b["photons"]) for b in first]
    covered = [i for i, n in enumerate(photons) if n]
    if args.full or not covered:
        xlim = (-90, 90)
    else:
        lo = float(first[covered[0]]["lat_lo_deg"]) - 10
        hi = float(first[covered[-1]]["lat_hi_deg"]) + 10
        xlim = (max(-90, lo), min(90, hi))

    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(10, 8.5),
                                      gridspec_kw={"height_ratios": [1, 1]})
    floors = {}  # scheme -> its bands, drawn after the measured lines (legend order)
    for (measure, scheme, source), bands in series.items():
        colour, label = style(measure, scheme, source)
        xs = [c for c, b in zip(centre, bands) if b["photons"] != "0"]
        means = [number(b["mean_deg"]) for b in bands if b["photons"] != "0"]
        maxes = [number(b["max_deg"]) for b in bands if b["photons"] != "0"]
        kw = dict(color=colour, marker="o", markersize=4, linewidth=1.8)
        top.plot(xs, means, label=label, **kw)
        bottom.plot(xs, maxes, **kw)
        if scheme in FLOOR and bands[0]["intrinsic_mean_deg"] != "":
            floors.setdefault(scheme, bands)
    for scheme, bands in floors.items():
        fc, fl = FLOOR[scheme]
        fkw = dict(color=fc, linewidth=1.1, linestyle=(0, (1.5, 2)))
        top.plot(centre, [number(b["intrinsic_mean_deg"]) for b in bands], label=fl, **fkw)
        bottom.plot(centre, [number(b["intrinsic_max_deg"]) for b in bands], **fkw)

    # Photons per band, as light bars along the foot of the bottom panel.
    bars = bottom.twinx()
    widths = [float(b["lat_hi_deg"]) - float(b["lat_lo_deg"]) for b in first]
    bars.bar(centre, photons, width=[w * 0.9 for w in widths], color="#1f77b4", alpha=0.15,
             zorder=0)
    bars.set_ylim(0, max(photons + [1]) * 4)
    bars.set_ylabel("photons per band (bars)", color="#1f77b4")
    bars.tick_params(axis="y", colors="#1f77b4")
    bottom.set_zorder(bars.get_zorder() + 1)
    bottom.patch.set_visible(False)

    top.set_ylabel("mean angular error (degrees)")
    bottom.set_ylabel("worst angular error (degrees)")
    bottom.set_xlabel("latitude of the photon's direction (degrees; +Y pole = 90)")
    for ax in (top, bottom):
        ax.grid(True, color="#dddddd", linewidth=0.6)
        ax.set_xlim(*xlim)
        ax.set_ylim(bottom=0)
    top.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9, frameon=False)
    top.set_title(args.title or "povcodec stats: angular error by latitude band", fontsize=12)
    fig.text(0.01, 0.005, "solid: this map's photons; dotted: the scheme's intrinsic error "
             "(mean over uniform directions; exact worst case)", fontsize=8, color="#555555")
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    with output_path(args.output, inputs=[args.csv]) as tmp:
        fig.savefig(tmp, dpi=110, bbox_inches="tight", format="png")


if __name__ == "__main__":
    main()
