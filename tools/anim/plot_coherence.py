#!/usr/bin/env python3
"""Draws the temporal-coherence figure of the dynamic trim rules (thesis 8.1.1-8.1.2) from the
per-frame CSVs of `strata-anim render --coherence --coherence-csv FILE` (one per script).

    python3 plot_coherence.py NAME=FILE.csv [NAME=FILE.csv ...] --out DIR

Writes DIR/coherence.csv (per script: steady pixel-frames and flips for the dynamic rule and
each static rule, summed over the frames) and DIR/coherence.svg (grouped bars: the share of
steady pixels that flip, per script and rule). A pixel is steady in a frame step when it
showed unmoved geometry (a triangle that did not move, or a cap bounded by such triangles);
it flips when its pick changes to something that is not moving geometry either (passes/
README.md, "Temporal coherence"). Needs matplotlib (Debian: python3-matplotlib).
"""
import argparse
import csv
import os
import sys

RULES = ["dynamic", "parity", "positive", "border"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("inputs", nargs="+", help="NAME=FILE.csv")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    rows = []
    for item in a.inputs:
        if "=" not in item:
            sys.exit("plot_coherence.py: expected NAME=FILE.csv, got '%s'" % item)
        name, path = item.split("=", 1)
        try:
            with open(path, newline="") as f:
                frames = list(csv.DictReader(f))
        except OSError as e:
            sys.exit("plot_coherence.py: %s: %s" % (path, e.strerror))
        if not frames or "steady_dynamic" not in frames[0]:
            sys.exit("plot_coherence.py: %s: not a --coherence-csv file" % path)
        r = {"script": name, "rule": frames[0]["rule"], "frames": len(frames)}
        for k in RULES:
            r["steady_" + k] = sum(int(x["steady_" + k]) for x in frames)
            r["flips_" + k] = sum(int(x["flips_" + k]) for x in frames)
        rows.append(r)
    os.makedirs(a.out, exist_ok=True)
    summary = os.path.join(a.out, "coherence.csv")
    with open(summary, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["script", "dynamic_rule", "frames"] + [p + k for k in RULES for p in ("steady_", "flips_")])
        for r in rows:
            w.writerow([r["script"], r["rule"], r["frames"]] + [r[p + k] for k in RULES for p in ("steady_", "flips_")])
    print("coherence -> %s" % summary)
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        sys.exit("plot_coherence.py: matplotlib is not installed (%s): apt-get install python3-matplotlib" % e)
    matplotlib.rcParams.update({"svg.fonttype": "none", "svg.hashsalt": "strata", "font.size": 9})
    fig, ax = plt.subplots(figsize=(1.6 + 1.5 * len(rows), 3.4))
    width = 0.8 / len(RULES)
    for i, k in enumerate(RULES):
        xs = [j + (i - (len(RULES) - 1) / 2) * width for j in range(len(rows))]
        ys = [100.0 * r["flips_" + k] / r["steady_" + k] if r["steady_" + k] else 0.0 for r in rows]
        label = "dynamic (%s)" % rows[0]["rule"] if k == "dynamic" else "static " + k
        bars = ax.bar(xs, ys, width, label=label)
        for b, r in zip(bars, rows):
            ax.annotate(str(r["flips_" + k]), (b.get_x() + b.get_width() / 2, b.get_height()), ha="center",
                        va="bottom", fontsize=7)
    ax.set_xticks(range(len(rows)))
    ax.set_xticklabels([r["script"] for r in rows], rotation=15, ha="right")
    ax.set_ylabel("flipped steady pixels (%)")
    ax.set_title("pick flips away from moving geometry, between consecutive frames")
    ax.legend(fontsize=7)
    fig.tight_layout()
    svg = os.path.join(a.out, "coherence.svg")
    fig.savefig(svg)
    print("coherence -> %s" % svg)


if __name__ == "__main__":
    main()
