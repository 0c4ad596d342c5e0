#!/usr/bin/env python3
"""Draws vkbench's charts (SVG) from the chart data vkbench --charts DIR writes.

    python3 plot_charts.py DIR/<scene>_chart_points.csv --out DIR [--stem NAME]
    python3 plot_charts.py --check      # exit 0 when matplotlib can be imported

Charts (README "vkbench", charts):
  <stem>_accuracy_time.svg   what accuracy costs: median GPU ms (log) against the share of
                             pixels that are not exactly right (log), measured against the full
                             reference for every method (a k-buffer is right only where it holds
                             every fragment); each method a curve over its budget (k, slots,
                             passes) with --sweep, points labelled, one marker per family
  <stem>_memory.svg          each method's own storage, allocated and needed, and vkbench's
                             pool of kept peeled layers drawn apart (the last sweep point)
  <stem>_sweep_<kind>_time.svg, <stem>_sweep_<kind>_memory.svg   with --sweep
Needs matplotlib (Debian: python3-matplotlib); without it the script says so and exits 1.
"""
import argparse
import csv
import math
import os
import sys

MARKERS = {"z-buffer": "s", "a-buffer": "o", "k-buffer": "^", "k+-buffer": "v", "depth peeling": "D", "trim": "X"}
MIB = 1024.0 * 1024.0


def need_matplotlib():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt  # noqa: F401
    except ImportError as e:
        print("plot_charts.py: matplotlib is not installed (%s): apt-get install python3-matplotlib" % e,
              file=sys.stderr)
        sys.exit(1)
    matplotlib.rcParams.update({"svg.fonttype": "none", "svg.hashsalt": "strata", "font.size": 9})
    return plt


def text(s):
    """Text drawn as is: '$' would start matplotlib's mathtext."""
    return str(s).replace("$", r"\$")


def num(row, key):
    v = row.get(key, "")
    return float(v) if v not in ("", None) else None


def read_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit("plot_charts.py: %s: no rows" % path)
    need = {"scene", "sweep", "point", "budget", "method", "family", "supported", "time_ms", "accuracy", "pixels",
            "error_share", "own_bytes", "kept_layer_bytes", "needed_bytes"}
    missing = need - set(rows[0].keys())
    if missing:
        raise SystemExit("plot_charts.py: %s: missing columns %s" % (path, ", ".join(sorted(missing))))
    return [r for r in rows if r["supported"] == "1"]


def methods_in_order(rows):
    seen = []
    for r in rows:
        if r["method"] not in seen:
            seen.append(r["method"])
    return seen


def colours(plt, names):
    cmap = plt.get_cmap("tab20")
    return {m: cmap(i % 20) for i, m in enumerate(names)}


ALSO_PNG = False  # --png: a PNG beside every SVG (for documents)


def save(fig, path, written):
    fig.savefig(path, format="svg", metadata={"Date": None}, bbox_inches="tight")
    written.append(os.path.basename(path))
    if ALSO_PNG:
        fig.savefig(path[:-4] + ".png", format="png", dpi=110, bbox_inches="tight")


def place_labels(fig, ax, items):
    """Annotates (x, y, text, colour) items without overprinting: each label tries a few
    offsets around its point and is left out when all of them overlap a placed label or
    point. Returns how many were left out."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    taken = []
    for x, y, _, _ in items:  # the markers themselves
        px, py = ax.transData.transform((x, y))
        taken.append((px - 5, py - 5, px + 5, py + 5))
    offsets = [(6, 4), (6, -11), (-8, 6), (-8, -12), (6, 14), (6, -21), (-8, 16), (-8, -22)]
    dropped = 0
    for x, y, label, colour in items:
        placed = False
        for dx, dy in offsets:
            ha = "left" if dx > 0 else "right"
            a = ax.annotate(text(label), (x, y), xytext=(dx, dy), textcoords="offset points", fontsize=7,
                            color=colour, ha=ha)
            bb = a.get_window_extent(renderer)
            box = (bb.x0, bb.y0, bb.x1, bb.y1)
            axbb = ax.get_window_extent(renderer)
            inside = bb.x0 >= axbb.x0 and bb.x1 <= axbb.x1 and bb.y0 >= axbb.y0 and bb.y1 <= axbb.y1
            if inside and not any(box[0] < t[2] and t[0] < box[2] and box[1] < t[3] and t[1] < box[3] for t in taken):
                taken.append(box)
                placed = True
                break
            a.remove()
        dropped += 0 if placed else 1
    return dropped


def accuracy_time(plt, rows, scene, path, written, notes):
    from matplotlib.ticker import LogLocator

    rows = [r for r in rows if r["accuracy"] == "1" and num(r, "time_ms")]
    if not rows:
        return False
    pixels = max(int(r["pixels"]) for r in rows)
    sweep = rows[0]["sweep"] not in ("", "none")
    names = methods_in_order(rows)
    col = colours(plt, names)
    # Left: the share of pixels not exactly right; right: the transparency image's RMSE against
    # the full reference composite (0..255). 0 is drawn at a floor (a log axis has no 0).
    panels = [("error_share", 0.5 / max(pixels, 1), "share of pixels not exactly right", "exact: no wrong pixel"),
              ("full_rmse", 0.01, "transparency RMSE against the full reference (0..255)", "exact image")]
    fig, axes = plt.subplots(1, 2, figsize=(13, 5.6))
    dropped = 0
    for ax, (key, floor, ylabel, exact) in zip(axes, panels):
        items = []
        ymax = floor
        for m in names:
            pts = [r for r in rows if r["method"] == m and num(r, key) is not None]
            if not pts:
                continue
            xs = [num(r, "time_ms") for r in pts]
            ys = [max(num(r, key), floor) for r in pts]
            ymax = max(ymax, max(ys))
            fam = pts[0]["family"]
            ax.plot(xs, ys, marker=MARKERS.get(fam, "P"), color=col[m], linewidth=1.2 if len(pts) > 1 else 0,
                    markersize=7, label="%s (%s)" % (m, fam))
            if not sweep:
                items.append((xs[0], ys[0], m, col[m]))
            elif len({r["budget"] for r in pts}) == 1:  # its budget is not swept: the name, once
                b = pts[0]["budget"]
                items.append((xs[-1], ys[-1], m if b == "-" else "%s %s" % (m, b), col[m]))
            else:
                items += [(x, y, r["budget"], col[m]) for r, x, y in zip(pts, xs, ys)]
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.axhline(floor, color="#888", linestyle="--", linewidth=0.8)
        ax.set_ylim(floor / 3, max(ymax * 3, floor * 10))
        ax.annotate(exact, (0.01, floor), xycoords=("axes fraction", "data"), xytext=(0, 3),
                    textcoords="offset points", fontsize=7, color="#555")
        ax.yaxis.set_major_locator(LogLocator(base=10))
        ax.set_xlabel("median GPU ms per frame (log)")
        ax.set_ylabel(ylabel + " (log)")
        ax.grid(True, which="major", color="#ddd")
        dropped += place_labels(fig, ax, items)
    axes[1].legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, title="method (family)")
    fig.suptitle(text("what does accuracy cost: %s" % scene) +
                 ("\neach method over its budget (%s sweep); k-buffers against every fragment, not their k nearest"
                  % rows[0]["sweep"] if sweep else "\nk-buffers against every fragment, not their k nearest"))
    if dropped:
        notes.append("%d crowded point labels left out of the accuracy-time chart (the CSV has every point)" % dropped)
    save(fig, path, written)
    plt.close(fig)
    return True


def memory(plt, rows, scene, path, written):
    from matplotlib.ticker import MaxNLocator

    last = rows[-1]["point"]
    pts = [r for r in rows if r["point"] == last]
    names = methods_in_order(pts)
    has_needed = any(r["needed_bytes"] not in ("", None) for r in pts)
    fig, ax = plt.subplots(figsize=(max(6, 0.7 * len(names) + 3), 4.8))
    width = 0.27
    for i, m in enumerate(names):
        r = next(r for r in pts if r["method"] == m)
        own = num(r, "own_bytes") / MIB
        ax.bar(i - width, own, width, color="#1f77b4", label="own storage, allocated" if i == 0 else None)
        if has_needed and r["needed_bytes"]:
            ax.bar(i, num(r, "needed_bytes") / MIB, width, color="#ff7f0e", label="own storage, needed" if i == 0 else None)
        pool = num(r, "kept_layer_bytes") / MIB
        if pool > 0:
            ax.bar(i + width, pool, width, color="white", edgecolor="#555", hatch="//",
                   label="vkbench's pool of kept layers (not the method's)")
    handles, labels = ax.get_legend_handles_labels()
    uniq = dict(zip(labels, handles))
    ax.legend(uniq.values(), uniq.keys(), fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels([text(m) for m in names], rotation=40, ha="right")
    ax.yaxis.set_major_locator(MaxNLocator(nbins=6, steps=[1, 2, 2.5, 5, 10]))
    ax.set_ylabel("MiB")
    ax.grid(True, axis="y", color="#ddd")
    ax.set_axisbelow(True)
    title = "memory per method: %s" % scene
    if rows[0]["sweep"] not in ("", "none"):
        title += " (%s)" % last
    if not has_needed:
        title += "\n('needed' left out: --no-accuracy)"
    ax.set_title(text(title))
    save(fig, path, written)
    plt.close(fig)
    return has_needed


def sweep_chart(plt, rows, scene, kind, metric, path, written):
    from matplotlib.ticker import MaxNLocator

    labels = []
    for r in rows:
        if r["point"] not in labels:
            labels.append(r["point"])
    names = methods_in_order(rows)
    col = colours(plt, names)
    fig, ax = plt.subplots(figsize=(8, 4.8))
    for m in names:
        xs, ys = [], []
        for r in rows:
            if r["method"] != m:
                continue
            xs.append(labels.index(r["point"]))
            ys.append(num(r, "time_ms") if metric == "time" else num(r, "own_bytes") / MIB)
        ax.plot(xs, ys, marker=MARKERS.get(next(r["family"] for r in rows if r["method"] == m), "P"), color=col[m],
                label=text(m))
    ax.set_xticks(range(len(labels)))
    ax.set_xticklabels([text(l) for l in labels], rotation=30, ha="right")
    ax.yaxis.set_major_locator(MaxNLocator(nbins=6, steps=[1, 2, 2.5, 5, 10]))
    ax.set_ylabel("median GPU ms per frame" if metric == "time" else "own storage, MiB")
    ax.set_title(text("%s over the %s sweep: %s" % ("time" if metric == "time" else "memory", kind, scene)))
    ax.grid(True, color="#ddd")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    save(fig, path, written)
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description="vkbench's charts from its chart data (CSV)")
    p.add_argument("csv", nargs="?")
    p.add_argument("--out", help="folder for the SVG files (default: the CSV's)")
    p.add_argument("--stem", help="file-name stem (default: the CSV's name without _chart_points.csv)")
    p.add_argument("--check", action="store_true", help="only check that matplotlib can be imported")
    p.add_argument("--png", action="store_true", help="also write a PNG beside every SVG")
    a = p.parse_args()
    global ALSO_PNG
    ALSO_PNG = a.png
    plt = need_matplotlib()
    if a.check:
        return 0
    if not a.csv:
        p.error("the chart data CSV is required")
    rows = read_rows(a.csv)
    out = a.out or os.path.dirname(a.csv) or "."
    stem = a.stem or os.path.basename(a.csv).replace("_chart_points.csv", "")
    if not rows:
        print("charts: no method ran; nothing drawn")
        return 0
    scene, kind = rows[0]["scene"], rows[0]["sweep"]
    written, left_out = [], []
    notes = []
    if not accuracy_time(plt, rows, scene, os.path.join(out, stem + "_accuracy_time.svg"), written, notes):
        left_out.append("the accuracy-time chart (no accuracy measured: --no-accuracy, or no method keeps lists)")
    if not memory(plt, rows, scene, os.path.join(out, stem + "_memory.svg"), written):
        left_out.append("the memory chart's 'needed' bars (--no-accuracy)")
    if kind not in ("", "none"):
        for metric in ("time", "memory"):
            sweep_chart(plt, rows, scene, kind, metric, os.path.join(out, "%s_sweep_%s_%s.svg" % (stem, kind, metric)),
                        written)
    print("charts: %s" % ", ".join(written))
    for what in left_out:
        print("charts: left out %s" % what)
    for n in notes:
        print("charts: %s" % n)
    return 0


if __name__ == "__main__":
    sys.exit(main())
