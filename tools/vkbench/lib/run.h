// vkbench's runs: one configuration (scene, size, parameters) is the exact reference and
// every method of --methods on it; the trim effects have their own (run_trim.cpp).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench.h"
#include "options.h"
#include "reference/reference.h"
#include "sweep.h"

namespace strata::bench {

struct Configuration {
  std::vector<tools::MethodResult> results;
  nlohmann::json methods = nlohmann::json::array();  // one entry per method (tools::toJson + output files)
  nlohmann::json reference;                          // null with --no-accuracy
  passes::Coplanarity coplanarity;                   // of the reference (zero with --no-accuracy)
  bool trimWrong = false;  // trim effects: a method showed an unflagged pixel unlike the CPU reference
};

/// The scene of the options for a w x h viewport; `key=value` replaces a parameter of a
/// built-in scene (a sweep point's); --camera applied.
Scene loadSceneFor(const Options& o, uint32_t w, uint32_t h, const std::string& key, const std::string& value);
/// The scene at a sweep point (its built-in parameter, density, zoom).
Scene sceneAt(const Options& o, const SweepPoint& p);
/// The benchmark options (size, frames, method parameters) at a sweep point.
tools::BenchOptions benchOptionsAt(const Options& o, const SweepPoint& p);

/// The reference and every method; the tables unless `quiet` (a sweep point: there a method
/// that refuses the point's parameters is skipped, not an error); PNG and dot files as asked.
Configuration runConfiguration(gpu::Context& ctx, const Scene& scene, const Options& o, const tools::BenchOptions& bo,
                               bool quiet);
/// Trim / CSG / collide: every method with a trim variant against the CPU trim reference.
Configuration runTrimConfiguration(gpu::Context& ctx, const Scene& scene, const Options& o,
                                   const tools::BenchOptions& bo);

}  // namespace strata::bench
