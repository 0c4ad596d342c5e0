// vkbench's charts: the numbers as CSV (one row per sweep point and method), drawn by
// tools/vkbench/plot_charts.py (matplotlib) into SVG:
//   <scene>_accuracy_time.svg  what accuracy costs: per method a curve over its budget (with
//                              --sweep; one point per method without), time against the share
//                              of pixels not exactly right on a log axis, against the full
//                              reference for every method (k-buffers included)
//   <scene>_memory.svg         each method's own storage (allocated and needed), vkbench's pool
//                              of kept peeled layers drawn apart
//   <scene>_sweep_<kind>_{time,memory}.svg  with --sweep: time and memory over the points
// The CSV is written first; the plotter is checked before the run (checkChartPlotter).
#pragma once

#include <string>
#include <vector>

#include "bench.h"
#include "options.h"
#include "sweep.h"

namespace strata::bench {

/// The plotting script: $STRATA_PLOT_CHARTS, else the installed share/strata/plot_charts.py
/// beside the executable's bin/, else the source tree's tools/vkbench/plot_charts.py.
std::string chartScriptPath();
/// Runs the script's --check (python3 and matplotlib importable); InputError("--charts", ...)
/// naming what is missing otherwise.
void checkChartPlotter();

struct ChartPoint {
  SweepPoint point;
  std::vector<tools::MethodResult> results;
};

/// A file-name stem for a scene name: letters, digits, '-', '_' and '.' kept, the rest '_'.
std::string fileStem(const std::string& sceneName);

/// Writes DIR/<stem>_chart_points.csv and draws the charts from it. Without accuracy (--no-
/// accuracy) the accuracy chart and the memory chart's "needed" bars are left out, and
/// the script says so. Returns the CSV's path.
std::string writeCharts(const Options& o, const std::string& sceneName, const std::vector<ChartPoint>& points);

}  // namespace strata::bench
