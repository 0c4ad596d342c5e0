#include "sweep.h"

#include <cstdlib>
#include <sstream>

#include "core/error.h"

namespace strata::bench {

std::string sweepKind(const Options& o) { return o.sweep.substr(0, o.sweep.find(':')); }

SweepPoint singlePoint(const Options& o) {
  SweepPoint p;
  p.label = "-";
  p.width = o.width;
  p.height = o.height;
  p.counters = o.params.counters;
  return p;
}

passes::MethodParams paramsAt(const Options& o, const SweepPoint& p) {
  passes::MethodParams m = o.params;
  m.counters = p.counters;
  if (p.k) m.k = p.k;
  if (p.budget) m.k = m.slots = m.maxPasses = p.budget;
  if (p.culling >= 0) m.culling = p.culling == 1;
  return m;
}

void checkSweepSyntax(const Options& o) { sweepPoints(o, true, true); }

std::vector<SweepPoint> sweepPoints(const Options& a, bool synthetic, bool peelstack) {
  const size_t colon = a.sweep.find(':');
  const std::string kind = a.sweep.substr(0, colon);
  std::vector<std::string> values;
  if (colon != std::string::npos) {
    std::stringstream ss(a.sweep.substr(colon + 1));
    for (std::string v; std::getline(ss, v, ',');)
      if (!v.empty()) values.push_back(v);
  }
  std::vector<SweepPoint> pts;
  const SweepPoint base = singlePoint(a);
  if (kind == "resolution") {
    if (values.empty()) values = {"256x192", "512x384", "1024x768"};
    for (const auto& v : values) {
      const size_t x = v.find('x');
      if (x == std::string::npos) throw UsageError("--sweep resolution", "expected WxH values, got '" + v + "'");
      SweepPoint p = base;
      p.width = parseCount("--sweep resolution", v.substr(0, x), 1, 65536);
      p.height = parseCount("--sweep resolution", v.substr(x + 1), 1, 65536);
      p.label = v;
      pts.push_back(p);
    }
  } else if (kind == "counters") {
    if (values.empty()) values = {"1", "2", "4", "8", "16", "30", "64", "128", "256"};
    for (const auto& v : values) {
      SweepPoint p = base;
      p.counters = parseCount("--sweep counters", v, 1, 4096);
      p.label = "S=" + v;
      pts.push_back(p);
    }
  } else if (kind == "density") {
    if (!synthetic) throw InputError("--sweep density", "needs --scene builtin:synthetic (pd is its parameter)");
    if (values.empty()) values = {"0.1", "0.25", "0.5", "0.75", "1"};
    for (const auto& v : values) {
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      if (*end || !(d > 0 && d <= 1)) throw UsageError("--sweep density", "pd must be in (0, 1], got '" + v + "'");
      SweepPoint p = base;
      p.density = static_cast<float>(d);
      p.label = "pd=" + v;
      pts.push_back(p);
    }
  } else if (kind == "n" || kind == "tess" || kind == "order") {
    // Synthetic-scene parameters: fragments per pixel (Fig. 7.6), tessellation (Fig. 7.8),
    // arrival order.
    if (!synthetic) throw InputError("--sweep " + kind, "needs --scene builtin:synthetic");
    if (values.empty())
      values = kind == "n"      ? std::vector<std::string>{"16", "64", "256", "1024"}
               : kind == "tess" ? std::vector<std::string>{"1", "4", "16", "64"}
                                : std::vector<std::string>{"sorted", "random", "reverse"};
    for (const auto& v : values) {
      SweepPoint p = base;
      p.sceneKey = kind;
      p.sceneValue = v;
      p.label = kind + "=" + v;
      pts.push_back(p);
    }
  } else if (kind == "coplanarity") {
    // Thesis Fig. 6.4: the synthetic scene's coplanar share cp (its Cp), from none to all.
    if (!synthetic) throw InputError("--sweep coplanarity", "needs --scene builtin:synthetic (cp is its parameter)");
    if (values.empty()) values = {"0", "0.25", "0.5", "0.75", "1"};
    for (const auto& v : values) {
      char* end = nullptr;
      const double cp = std::strtod(v.c_str(), &end);
      if (v.empty() || *end || !(cp >= 0 && cp <= 1))
        throw UsageError("--sweep coplanarity", "cp must be in [0, 1], got '" + v + "'");
      SweepPoint p = base;
      p.sceneKey = "cp";
      p.sceneValue = v;
      p.label = "cp=" + v;
      pts.push_back(p);
    }
  } else if (kind == "culling") {
    // Thesis Fig. 6.6: culling off and on with 0, 1, 2 objects that get completely peeled
    // (the spheres of builtin:peelstack in front of its quads).
    if (!peelstack) throw InputError("--sweep culling", "needs --scene builtin:peelstack (front is its parameter)");
    if (values.empty()) values = {"0", "1", "2"};
    for (const auto& v : values) {
      parseCount("--sweep culling", v, 0, 4);
      for (int on = 0; on < 2; ++on) {
        SweepPoint p = base;
        p.sceneKey = "front";
        p.sceneValue = v;
        p.culling = on;
        p.label = "front=" + v + (on ? ",culling" : ",no-culling");
        pts.push_back(p);
      }
    }
  } else if (kind == "k") {
    // Thesis Fig. 7.5: the k-buffers as k grows (on the synthetic scene, n = 128).
    if (values.empty()) values = {"4", "8", "16", "32", "64"};
    for (const auto& v : values) {
      SweepPoint p = base;
      p.k = parseCount("--sweep k", v, 1, 1024);
      p.label = "k=" + v;
      pts.push_back(p);
    }
  } else if (kind == "budget") {
    // "What does accuracy cost" (issue 15): every method at the same per-pixel budget, k =
    // slots = max-passes = V (k-buffers: k, ab_fixed: slots, peeling: geometry passes); the
    // accuracy-time chart draws each method as a curve over it.
    if (values.empty()) values = {"1", "2", "4", "8", "16", "32"};
    for (const auto& v : values) {
      SweepPoint p = base;
      p.budget = parseCount("--sweep budget", v, 1, 1024);
      p.label = "budget=" + v;
      pts.push_back(p);
    }
  } else if (kind == "zoom") {
    // From sparse to dense (thesis Fig. 5.3): the camera closes in, the object fills and then
    // overflows the viewport, clipped at its borders.
    if (values.empty()) values = {"1", "1.5", "2", "3", "4"};
    for (const auto& v : values) {
      char* end = nullptr;
      const double z = std::strtod(v.c_str(), &end);
      if (*end || !(z >= 0.1 && z <= 100))
        throw UsageError("--sweep zoom", "zoom must be in [0.1, 100], got '" + v + "'");
      SweepPoint p = base;
      p.zoom = static_cast<float>(z);
      p.label = "zoom=" + v;
      pts.push_back(p);
    }
  } else {
    throw UsageError("--sweep",
                     "unknown sweep '" + kind +
                         "' (resolution, counters, density, zoom, k, budget, n, tess, order, culling, coplanarity)");
  }
  return pts;
}

// "synthetic?n=64&pd=0.5" with one parameter replaced (or added).
std::string withParam(const std::string& spec, const std::string& key, const std::string& value) {
  const size_t q = spec.find('?');
  std::string out = spec.substr(0, q) + "?";
  if (q != std::string::npos) {
    std::stringstream ss(spec.substr(q + 1));
    for (std::string kv; std::getline(ss, kv, '&');)
      if (kv.rfind(key + "=", 0) != 0) out += kv + "&";
  }
  return out + key + "=" + value;
}

}  // namespace strata::bench
