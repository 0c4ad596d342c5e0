#!/usr/bin/env python3
"""The before/after table of tools/setup/bench_perf.sh from its vkbench JSON files
(<scene>_<before|after>_<rep>.json): medians over the repetitions of each pass's median, or with
STAT=min the smallest of them (on a shared machine another process only ever adds time to a run,
so the least of the repetitions is the estimate least disturbed by it)."""
import glob
import json
import os
import statistics
import sys


def method_rows(doc):
    rows = {}
    for m in doc["methods"]:
        if not m.get("supported", True):
            continue
        passes = {p["pass"]: p["gpu_ms"]["median"] for p in m["passes"]}
        total = m["total_gpu_ms"]["median"]
        resolve = sum(v for k, v in passes.items() if k.endswith(".resolve_oit"))
        row = {"store": total - resolve, "resolve": resolve, "total": total}
        if m["method"] == "f2b":
            ran = m.get("geometry_passes_run", 0)
            geo_ran, skipped = [], 0.0
            for k, v in passes.items():
                if ".it" not in k:
                    continue
                it = int(k.split(".it")[1].split(".")[0])
                if it < ran and k.endswith(".f2b"):
                    geo_ran.append(v)
                if it >= ran:
                    skipped += v
            row["per_iteration"] = sum(geo_ran) / len(geo_ran) if geo_ran else 0.0
            row["skipped"] = skipped
            row["skipped_count"] = sum(1 for k in passes if ".it" in k and k.endswith(".f2b")) - ran
        rows[m["method"]] = row
    return rows


def main():
    folder = sys.argv[1]
    stat = os.environ.get("STAT", "median")
    if stat not in ("median", "min"):
        sys.exit(f"STAT={stat}: expected median or min")
    pick = statistics.median if stat == "median" else min
    runs = {}
    for path in sorted(glob.glob(os.path.join(folder, "*_*_*.json"))):
        name = os.path.basename(path)[:-5]
        scene, build, rep = name.rsplit("_", 2)
        if build not in ("before", "after"):
            continue
        runs.setdefault((scene, build), []).append(method_rows(json.load(open(path))))
    for scene in sorted({s for s, _ in runs}):
        print(f"\n### {scene} (GPU ms, {stat} of {len(runs.get((scene, 'after'), []))} runs' medians of 3 frames)\n")
        print("| method | store before | after | resolve before | after | resolve/store before | after |"
              " total before | after | x ab_fixed before | after |")
        print("|---|---|---|---|---|---|---|---|---|---|---|")
        med = {}
        for build in ("before", "after"):
            reps = runs.get((scene, build), [])
            keys = reps[0].keys() if reps else []
            med[build] = {m: {f: pick([r[m][f] for r in reps if m in r]) for f in reps[0][m]} for m in keys}
        for m in med["after"]:
            b, a = med["before"].get(m), med["after"][m]
            if not b:
                continue
            nan = {"total": float("nan")}
            fb, fa = med["before"].get("ab_fixed", nan)["total"], med["after"].get("ab_fixed", nan)["total"]
            ratio = lambda r: f"{r['resolve'] / r['store']:.2f}" if r["resolve"] else "-"
            print(f"| {m} | {b['store']:.1f} | {a['store']:.1f} | {b['resolve']:.1f} | {a['resolve']:.1f} | "
                  f"{ratio(b)} | {ratio(a)} | {b['total']:.1f} | {a['total']:.1f} | {b['total'] / fb:.2f} | "
                  f"{a['total'] / fa:.2f} |")
        if "f2b" in med["after"] and "f2b" in med["before"]:
            b, a = med["before"]["f2b"], med["after"]["f2b"]
            z = lambda x: x["zbuffer"]["total"] if "zbuffer" in x else float("nan")
            print(f"\nf2b geometry pass per iteration that ran: before {b['per_iteration']:.1f} ms "
                  f"({b['per_iteration'] / z(med['before']):.2f}x zbuffer), after {a['per_iteration']:.1f} ms "
                  f"({a['per_iteration'] / z(med['after']):.2f}x zbuffer); the {int(a['skipped_count'])} skipped "
                  f"iterations together: before {b['skipped']:.2f} ms, after {a['skipped']:.2f} ms")


if __name__ == "__main__":
    main()
