// SVG charts from vkbench results, written by the tool itself (no plotting dependency):
// accuracy against time, and memory allocated against needed, per method.
#pragma once

#include <string>
#include <vector>

#include "bench.h"

namespace strata::tools {

/// Scatter of median total GPU ms (x, log scale) against the share of exact pixels (y).
std::string accuracyTimeChart(const std::vector<MethodResult>& results, const std::string& title);
/// Grouped bars of bytes allocated and bytes needed per method.
std::string memoryChart(const std::vector<MethodResult>& results, const std::string& title);
/// One line per method over the points of a sweep (thesis Figs. 6.3, 6.4, 6.6, 6.7 style).
enum class SweepMetric { TimeMs, MemoryMiB };
std::string sweepChart(const std::vector<std::string>& labels, const std::vector<std::vector<MethodResult>>& points,
                       SweepMetric metric, const std::string& title);

}  // namespace strata::tools
