#!/usr/bin/env python3
"""cli.vkbench_charts: vkbench --charts on a tiny budget sweep of a scene named 'R&D <test>'.

    check_charts.py VKBENCH WORK_DIR

Checks that the chart data (CSV) and every chart (SVG) exist and parse as XML, that the
scene's name survives escaping, that the accuracy chart has a curve per method over the
budget with labelled points, that the memory chart shows the kept-layer pool apart, that
the JSON records the command line, the version and the parameters; then that --no-accuracy
says what it leaves out, and that a missing matplotlib stops the run before any work.
"""
import csv
import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

vkbench, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
NAME = "R&D <test>"
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def run(args, env=None):
    p = subprocess.run([vkbench] + args, capture_output=True, text=True, env=env)
    return p.returncode, p.stdout + p.stderr


# A deep little scene: 12 parallel translucent quads (12 fragments per covered pixel).
scene = os.path.join(work, "rd_scene.json")
with open(scene, "w") as f:
    json.dump({"name": NAME,
               "meshes": {"stack": {"generator": "parallel_quads", "n": 12, "spacing": 0.1}},
               "objects": [{"mesh": "stack", "color": [0.8, 0.3, 0.2], "alpha": 0.3}],
               "camera": "auto"}, f)

charts = os.path.join(work, "charts")
js = os.path.join(work, "charts.json")
rc, out = run(["--scene", scene, "--size=48x32", "--frames", "1", "--warmup", "0",
               "--methods", "zbuffer,ab_fixed,kplus_array,f2b", "--pool", "16", "--sweep", "budget:2,16",
               "--charts", charts, "--json", js])
check(rc == 0, "vkbench exit code %d:\n%s" % (rc, out))
stem = "R_D__test_"
files = {k: os.path.join(charts, stem + k) for k in
         ("_chart_points.csv", "_accuracy_time.svg", "_memory.svg", "_sweep_budget_time.svg",
          "_sweep_budget_memory.svg")}
for k, path in files.items():
    check(os.path.exists(path), "missing %s (vkbench said:\n%s)" % (path, out))
if not failures:
    rows = list(csv.DictReader(open(files["_chart_points.csv"])))
    check(len(rows) == 8, "expected 8 chart rows (2 points x 4 methods), got %d" % len(rows))
    check(all(r["scene"] == NAME for r in rows), "the CSV does not carry the scene name as given")
    kb = [r for r in rows if r["method"] == "kplus_array"]
    # k = 2 of 12 layers: exact against its own k nearest, not against the full reference.
    low = next(r for r in kb if r["budget"] == "k=2")
    check(float(low["exact_share_own"]) > float(low["error_share"]) and float(low["error_share"]) > 0,
          "kplus_array k=2 must be wrong against the full reference (error %s) though right on its own k nearest"
          % low["error_share"])
    f2b = [r for r in rows if r["method"] == "f2b"]
    check(all(int(r["kept_layer_bytes"]) > 0 for r in f2b), "f2b's kept-layer pool is not reported apart")
    check(all(int(r["own_bytes"]) < int(r["bytes_held"]) for r in f2b), "f2b's own bytes include the pool")
    texts = {}
    for k, path in files.items():
        if not path.endswith(".svg"):
            continue
        try:
            root = ET.parse(path).getroot()  # well-formed XML (the name escaped)
        except ET.ParseError as e:
            failures.append("%s does not parse: %s" % (path, e))
            continue
        texts[k] = " ".join(t for t in root.itertext())
    acc = texts.get("_accuracy_time.svg", "")
    check(NAME in acc, "the accuracy chart's title lacks the scene name 'R&D <test>'")
    for label in ("k=2", "k=16", "slots=2", "passes<=16", "zbuffer"):
        check(label in acc, "the accuracy chart has no label '%s'" % label)
    check("kept layers" in texts.get("_memory.svg", ""), "the memory chart does not show the kept-layer pool apart")
    j = json.load(open(js))
    check(j.get("version", "").startswith("0."), "JSON: no version")
    check("--sweep budget:2,16" in j.get("command_line", ""), "JSON: no command line")
    p = j.get("params", {})
    for key in ("effect", "max_passes", "culling", "buckets", "k", "slots", "pool_per_pixel", "sweep"):
        check(key in p, "JSON params: no '%s'" % key)
    check(j.get("width") == 48 and j.get("height") == 32, "JSON: resolution not recorded")

# --no-accuracy: what can be drawn is drawn, what is left out is said.
rc, out = run(["--scene", scene, "--size", "48x32", "--frames", "1", "--warmup", "0", "--methods", "zbuffer,f2b",
               "--no-accuracy", "--charts", os.path.join(work, "noacc")])
check(rc == 0, "--no-accuracy --charts: exit code %d:\n%s" % (rc, out))
check("left out the accuracy-time chart" in out, "--no-accuracy --charts does not say the accuracy chart is left out")
check(os.path.exists(os.path.join(work, "noacc", stem + "_memory.svg")), "--no-accuracy: no memory chart")

# No matplotlib (a Python without it): refused before any work, exit 1, one message.
env = dict(os.environ, STRATA_PYTHON=os.path.join(work, "no-such-python"))
rc, out = run(["--size", "48x32", "--frames", "1", "--charts", os.path.join(work, "nompl")], env)
check(rc == 1 and "cannot draw charts" in out and "total" not in out,
      "without a usable Python: exit %d, output:\n%s" % (rc, out))

if failures:
    print("\n".join("FAIL: " + f for f in failures))
    sys.exit(1)
print("charts ok: %s" % ", ".join(sorted(os.path.basename(p) for p in files.values())))
