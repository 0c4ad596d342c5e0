// vkbench's console tables (what a run prints): the pass timings, the accuracy table, the
// time ratios, a sweep point's line and --list.
#pragma once

#include <string>
#include <vector>

#include "bench.h"
#include "options.h"
#include "reference/reference.h"
#include "sweep.h"

namespace strata::bench {

std::string humanBytes(uint64_t b);
/// --list: the registry, capabilities and device support.
int listMethods(gpu::Context& ctx);
void printRunHeader(const Scene& scene, const Options& o, gpu::Context& ctx);
void printReference(const passes::ReferenceFrame& ref, const passes::Coplanarity& cop);
void printPassHeader();
/// A method's pass rows, its total and, for peeling, the passes run.
void printMethodRows(const tools::MethodResult& r, const Options& o);
void printAccuracyTable(const std::vector<tools::MethodResult>& results, uint64_t referenceFragments, const Options& o);
/// Time ratios to ab_fixed and zbuffer when they ran.
void printTimeRatios(const std::vector<tools::MethodResult>& results);
/// A sweep point's one line: every method's median time.
void printSweepLine(const SweepPoint& p, const std::vector<tools::MethodResult>& results,
                    const passes::Coplanarity& cop, bool accuracy);

}  // namespace strata::bench
