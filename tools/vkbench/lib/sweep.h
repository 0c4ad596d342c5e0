// vkbench's plan: the configurations one run measures (one without --sweep, one per sweep
// point with it). Adding a sweep kind: a branch in sweepPoints() (sweep.cpp) that fills the
// fields below, and its name in the --sweep help (options.cpp) and the README.
#pragma once

#include <string>
#include <vector>

#include "options.h"

namespace strata::bench {

struct SweepPoint {
  std::string label;
  uint32_t width = 0, height = 0, counters = 0;
  float density = -1.0f;             // < 0: the scene as given
  float zoom = 1.0f;                 // camera moved towards its target by this factor
  uint32_t k = 0;                    // 0: as given
  uint32_t budget = 0;               // 0: as given; else k = slots = max-passes = budget
  std::string sceneKey, sceneValue;  // a built-in scene parameter to set (n, tess, order, front, cp)
  int culling = -1;                  // peeling: -1 as given, 0 off, 1 on
};

/// The sweep's kind ("k" of "k:4,8"); empty without --sweep.
std::string sweepKind(const Options& o);
/// The points of o.sweep. `synthetic` / `peelstack`: the scene is that built-in (sweeps of
/// its parameters need it: InputError otherwise). A malformed value or an unknown kind is a
/// UsageError.
std::vector<SweepPoint> sweepPoints(const Options& o, bool synthetic, bool peelstack);
/// The kind and values of o.sweep parse (UsageError otherwise); the scene is not checked.
void checkSweepSyntax(const Options& o);
/// The point of a run without --sweep.
SweepPoint singlePoint(const Options& o);
/// The method parameters at point p.
passes::MethodParams paramsAt(const Options& o, const SweepPoint& p);

/// "synthetic?n=64&pd=0.5" with one parameter replaced (or added).
std::string withParam(const std::string& spec, const std::string& key, const std::string& value);

}  // namespace strata::bench
