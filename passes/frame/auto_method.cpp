#include "frame/auto_method.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/fragment_capture.h"
#include "core/error.h"
#include "gpu/graph_executor.h"
#include "reference/reference.h"
#include "zbuffer/zbuffer_pass.h"

namespace strata::passes {
namespace {

// The count pass of PreCalc / the S-buffer on its own (count.frag), optionally tested
// against a depth image: the fragments per pixel a capture would store.
class CountPass final : public FragmentCapture {
 public:
  CountPass(gpu::Context& ctx, std::string name) : FragmentCapture(ctx, std::move(name), MethodParams{}) {}
  void capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) override {
    pixelWords = g.createBuffer(name_ + ".counts", {uint64_t(scene.width()) * scene.height() * 4});
    createStats(g);
    addClearPass(g, name_ + ".clear", {{pixelWords, 0u}, {statsBuffer, 0u}});
    addGeometryPass(g, scene, h, name_ + ".count", "count.frag",
                    {{pixelWords, graph::Access::StorageReadWriteFragment}});
    g.markOutput(pixelWords);
  }
  uint64_t bytesNeeded(uint64_t, uint32_t, uint32_t) const override { return 0; }
};

std::vector<uint32_t> words(const std::vector<uint8_t>& bytes) {
  std::vector<uint32_t> w(bytes.size() / 4);
  std::memcpy(w.data(), bytes.data(), w.size() * 4);
  return w;
}

std::vector<uint64_t> histogramOf(const std::vector<uint32_t>& counts, uint32_t& maxPerPixel, uint64_t& total,
                                  uint64_t& covered) {
  maxPerPixel = 0;
  total = 0;
  covered = 0;
  for (uint32_t c : counts) {
    maxPerPixel = std::max(maxPerPixel, c);
    total += c;
    covered += c ? 1 : 0;
  }
  std::vector<uint64_t> h(maxPerPixel + 1, 0);
  for (uint32_t c : counts) ++h[c];
  return h;
}

std::string mib(uint64_t bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f MiB", double(bytes) / 1048576.0);
  return b;
}

bool isKPlus(const std::string& m) { return m == "kplus_array" || m == "kplus_heap" || m == "kplus_sb"; }
bool isPeel(const std::string& m) { return m == "f2b" || m == "dual"; }

// The cost model's file format; a cached model of another version is calibrated again.
constexpr const char* kModelVersion = "5";

// What a method keeps per pixel at most with these parameters (UINT32_MAX: every fragment).
uint32_t keptOf(const std::string& m, const MethodParams& p) {
  if (isKPlus(m)) return p.k;
  if (m == "ab_fixed") return p.slots;
  return UINT32_MAX;
}

using Features = std::array<double, kCostTerms>;

Features featuresOf(const std::string& m, const MethodParams& p, const SceneStats& s) {
  const double tri = double(s.triangles) / 1e6;
  if (isPeel(m)) {
    // Each geometry pass draws every triangle and every fragment of the scene (the untested
    // count) and its step visits every pixel; the loop is unrolled to maxPasses.
    const double passes = p.maxPasses;
    return {1.0, passes * double(s.pixels()) / 1e6, passes * double(s.untested) / 1e6, 0.0, passes * tri, 0.0};
  }
  // The buffer methods draw the scene once or twice: their triangle work is small beside the
  // fragments' on the scenes measured (a fit with it there, on a loaded machine, made their
  // choice worse), so they have no triangle term; peeling draws it once per pass.
  const uint32_t kept = keptOf(m, p);
  const double slotTerm = kept == UINT32_MAX ? 0.0 : double(s.pixels()) * double(kept) / 1e6;
  return {1.0, double(s.pixels()) / 1e6, double(s.fragments) / 1e6, s.sumMinSquared(kept) / 1e6, 0.0, slotTerm};
}

// Least squares with non-negative coefficients (drop the most negative and refit): times
// cannot fall as pixels or fragments grow.
Features fitNonNegative(const std::vector<Features>& x, const std::vector<double>& y) {
  constexpr int N = kCostTerms;
  std::array<bool, N> active;
  active.fill(true);
  for (int round = 0; round < N; ++round) {
    std::vector<int> idx;
    for (int i = 0; i < N; ++i)
      if (active[i]) idx.push_back(i);
    const size_t n = idx.size();
    std::vector<double> a(n * n, 0.0), b(n, 0.0);
    for (size_t r = 0; r < x.size(); ++r)
      for (size_t i = 0; i < n; ++i) {
        b[i] += x[r][idx[i]] * y[r];
        for (size_t j = 0; j < n; ++j) a[i * n + j] += x[r][idx[i]] * x[r][idx[j]];
      }
    for (size_t i = 0; i < n; ++i) a[i * n + i] += 1e-9;  // keeps a rank-deficient fit solvable
    // Gaussian elimination with partial pivoting.
    for (size_t c = 0; c < n; ++c) {
      size_t piv = c;
      for (size_t r = c + 1; r < n; ++r)
        if (std::abs(a[r * n + c]) > std::abs(a[piv * n + c])) piv = r;
      for (size_t j = 0; j < n; ++j) std::swap(a[c * n + j], a[piv * n + j]);
      std::swap(b[c], b[piv]);
      for (size_t r = 0; r < n; ++r) {
        if (r == c || a[c * n + c] == 0.0) continue;
        const double f = a[r * n + c] / a[c * n + c];
        for (size_t j = 0; j < n; ++j) a[r * n + j] -= f * a[c * n + j];
        b[r] -= f * b[c];
      }
    }
    Features coef{};
    int worst = -1;
    for (size_t i = 0; i < n; ++i) {
      coef[idx[i]] = a[i * n + i] != 0.0 ? b[i] / a[i * n + i] : 0.0;
      if (coef[idx[i]] < 0 && (worst < 0 || coef[idx[i]] < coef[worst])) worst = idx[i];
    }
    if (worst < 0) return coef;
    active[worst] = false;
  }
  return Features{};
}

// The parameters that make `m` meet `req` on these statistics, or why it cannot.
bool paramsFor(const std::string& m, const AccuracyRequirement& req, const SceneStats& s, MethodParams& p,
               std::string& why) {
  const uint32_t maxF = std::max<uint32_t>(s.maxPerPixel, 1);
  // How many nearest fragments per pixel suffice: all of them (exact), K (k-nearest), or the
  // k after which what is left changes no channel by more than E - 1 levels (approximate;
  // +1 for the 8-bit rounding of both images): the part behind the k nearest contributes at
  // most T_k <= (1 - a_min)^k of any colour (front-to-back compositing, thesis 5.1.3).
  uint32_t need = maxF;
  std::string needWhy = "max " + std::to_string(s.maxPerPixel) + " fragments/pixel";
  if (req.kind == AccuracyRequirement::Kind::KNearest) {
    need = std::min(req.k, maxF);
    needWhy = "the " + std::to_string(req.k) + " nearest";
  } else if (req.kind == AccuracyRequirement::Kind::Approximate && s.minAlpha > 0.0f && req.maxImageError > 1.0f) {
    const double perLayer = std::log(1.0 - double(std::min(s.minAlpha, 0.999999f)));
    const double kNeeded = std::ceil(std::log((double(req.maxImageError) - 1.0) / 255.0) / perLayer);
    if (kNeeded < double(maxF)) {
      need = std::max<uint32_t>(1, static_cast<uint32_t>(kNeeded));
      char b[96];
      std::snprintf(b, sizeof b, "k = %u keeps the error <= 255 (1 - %.2f)^k + 1 <= %g", need, double(s.minAlpha),
                    double(req.maxImageError));
      needWhy = b;
    }
  }
  if (need > 1024) {
    why = "needs " + std::to_string(need) + " fragments/pixel, more than 1024 (the longest list a resolve sorts)";
    return false;
  }
  p.maxResolve = std::clamp<uint32_t>(std::max(maxF, 256u), 1, 1024);
  if (isPeel(m)) {
    // Peeling composited pass by pass (--peel-composite): no lists, constant memory per
    // pixel, one layer (F2B) or two (DUAL) per geometry pass. It peels one fragment per
    // distinct depth, so a coplanar fragment is lost: exact only where Cp = 0 (thesis 6.1),
    // and a Cp of 0 on a sample does not prove that (chooseMethodFor measures every pixel).
    p.peelComposite = true;
    p.effect = "oit";
    if (req.kind == AccuracyRequirement::Kind::KNearest) {
      why = "composites pass by pass and keeps no lists: cannot deliver the k nearest";
      return false;
    }
    if (s.cp > 0.0) {
      char b[96];
      std::snprintf(b, sizeof b, "loses coplanar fragments (Cp %.3f > 0)", s.cp);
      why = b;
      return false;
    }
    // Approximate with F2B: the `need` nearest layers composited front to back (the bound
    // leaves the rest, at most T_k of any colour); DUAL peels both ends, so all of them.
    const bool front = m == "f2b" && need < maxF;
    p.maxPasses = front ? need : peelPassesFor(m, maxF);
    if (p.maxPasses > 1024) {
      why = "needs " + std::to_string(p.maxPasses) + " geometry passes, more than 1024";
      return false;
    }
    why = std::to_string(p.maxPasses) + " geometry passes (" + needWhy + (front ? ", front to back" : "") + ", Cp " +
          (s.cpFullResolution() ? "0 on every pixel)" : "0 on a sample)");
    return true;
  }
  if (m == "ab_fixed") {
    p.slots = maxF;
    why = "slots = " + std::to_string(maxF) + " (" + needWhy + ", every fragment kept)";
  } else if (m == "ab_linked") {
    p.poolPerPixel = static_cast<uint32_t>(std::max<uint64_t>(1, (s.fragments + s.pixels() - 1) / s.pixels()));
    why = "pool " + std::to_string(p.poolPerPixel) + "/pixel holds F = " + std::to_string(s.fragments);
  } else if (m == "ab_prefix" || m == "sbuffer") {
    why = "sized exactly by its count pass";
  } else if (isKPlus(m)) {
    p.k = need;
    why = "k = " + std::to_string(need) + " (" + needWhy + ")";
  } else {
    why = "not a candidate";
    return false;
  }
  return true;
}

}  // namespace

uint64_t SceneStats::sumMin(uint32_t k) const {
  uint64_t s = 0;
  for (size_t c = 0; c < histogram.size(); ++c) s += histogram[c] * std::min<uint64_t>(c, k);
  return s;
}

double SceneStats::sumMinSquared(uint32_t k) const {
  double s = 0;
  for (size_t c = 0; c < histogram.size(); ++c) {
    const double m = double(std::min<uint64_t>(c, k));
    s += double(histogram[c]) * m * m;
  }
  return s;
}

SceneStats measureSceneStats(gpu::Context& ctx, const Scene& scene, uint32_t width, uint32_t height,
                             const Scene* opaque, uint32_t cpSampleDivisor) {
  SceneStats st;
  st.width = width;
  st.height = height;
  for (const auto& o : scene.objects) st.minAlpha = std::min(st.minAlpha, o.color.a);
  SceneGpu sg(ctx, scene, width, height);
  st.triangles = sg.triangleCount();
  std::unique_ptr<SceneGpu> og = opaque ? std::make_unique<SceneGpu>(ctx, *opaque, width, height) : nullptr;
  graph::Graph g;
  const auto h = sg.importInto(g);
  CountPass untested(ctx, "stats.all");
  untested.capture(g, sg, h);
  std::unique_ptr<ZBufferMethod> z;
  std::unique_ptr<CountPass> tested;
  SceneGpu::Handles oh{};
  if (og) {
    z = std::make_unique<ZBufferMethod>(ctx);
    oh = og->importInto(g);
    z->build(g, *og, oh);
    tested = std::make_unique<CountPass>(ctx, "stats.tested");
    tested->testAgainstDepth(z->depth);
    tested->capture(g, sg, h);
  }
  gpu::GraphExecutor ex(ctx, g);
  sg.bind(ex, h);
  if (og) og->bind(ex, oh);
  ex.run();
  uint32_t maxAll = 0;
  uint64_t coveredAll = 0;
  histogramOf(words(ex.transientBuffer(untested.pixelWords).download()), maxAll, st.untested, coveredAll);
  if (tested) {
    st.histogram = histogramOf(words(ex.transientBuffer(tested->pixelWords).download()), st.maxPerPixel, st.fragments,
                               st.coveredPixels);
  } else {
    st.histogram = histogramOf(words(ex.transientBuffer(untested.pixelWords).download()), st.maxPerPixel, st.fragments,
                               st.coveredPixels);
  }
  // Cp (thesis 6.5) from an exact capture at 1 / cpSampleDivisor of the resolution in each
  // direction: cheap, an estimate of the share of covered pixels with coplanar fragments.
  if (st.untested > 0 && cpSampleDivisor) {
    st.cpSampleWidth = std::max(1u, width / cpSampleDivisor);
    st.cpSampleHeight = std::max(1u, height / cpSampleDivisor);
    SceneGpu small(ctx, scene, st.cpSampleWidth, st.cpSampleHeight);
    st.cp = coplanarityOf(captureReference(ctx, small)).cp();
  }
  return st;
}

const std::vector<std::string>& autoCandidates() {
  static const std::vector<std::string> c{"ab_fixed",   "ab_linked", "ab_prefix", "sbuffer", "kplus_array",
                                          "kplus_heap", "kplus_sb",  "f2b",       "dual"};
  return c;
}

const std::vector<std::string>& peelingCandidates() {
  static const std::vector<std::string> c{"f2b", "dual"};
  return c;
}

uint32_t peelPassesFor(const std::string& m, uint32_t layers) {
  // passes/peel/peel_table.cpp: f2b "one per layer (+1)", dual "1 + one per 2 layers".
  if (m == "f2b") return layers + 1;
  if (m == "dual") return 1 + (layers + 1) / 2;
  throw Error("peelPassesFor: " + m + " is not a peeling candidate");
}

uint64_t methodBytes(const std::string& m, const MethodParams& p, const SceneStats& s) {
  // passes/method.cpp "memory": per pixel and per fragment, as each method allocates it.
  const uint64_t P = s.pixels();
  const uint64_t image = P * 4, stats = sizeof(CaptureStats);
  uint64_t b = 0;
  if (m == "ab_fixed")
    b = P * 4 + P * p.slots * 16;  // 4 + 16*slots B (fixed)
  else if (m == "ab_linked")
    b = P * 4 + P * uint64_t(p.poolPerPixel) * 20;  // 4 B + 20 B/node (pool)
  else if (m == "ab_prefix")
    b = P * 8 + s.untested * 16;  // 8 B + 16 B/fragment, sized by a count without the depth test
  else if (m == "sbuffer")
    b = P * 8 + s.untested * 16 + (2ull * p.counters + 1) * 4;
  else if (m == "kplus_array" || m == "kplus_heap")
    b = P * (8 + 16ull * p.k);  // 8 + 16k B
  else if (m == "kplus_sb")
    b = P * 16 + std::min<uint64_t>(s.untested, P * p.k) * 16 + (2ull * p.counters + 1) * 4;  // 16 B + 16 B x min(f, k)
  else if (m == "f2b")
    // "64 + 24 B" composited (passes/peel/peel.cpp): 16 + 8 state words, one extraction slot,
    // list head, depth, the RGBA32UI layer target, the last layer's depth; a one-node pool;
    // the loop's predicates.
    b = P * (96 + 16 + 4 + 4 + 16 + 4) + 40 + (64ull + p.maxPasses) * 4;
  else if (m == "dual")
    // "64 + 32 B" composited: 16 + 8 state words, two extraction slots, list head.
    b = P * (96 + 32 + 4) + 40 + (64ull + p.maxPasses) * 4;
  else
    throw Error("methodBytes: no formula for " + m);
  return b + image + stats;
}

double CostModel::predict(const std::string& m, const MethodParams& p, const SceneStats& s) const {
  auto it = coefficients.find(m);
  if (it == coefficients.end()) throw Error("cost model of " + device + " has no constants for " + m);
  const auto x = featuresOf(m, p, s);
  double t = 0;
  for (int i = 0; i < kCostTerms; ++i) t += it->second[i] * x[i];
  return t;
}

CostModel calibrateCostModel(gpu::Context& ctx) {
  // Synthetic scenes of thesis 7.2 (n fragments on a share pd of the pixels, random order)
  // at two sizes: pixels, fragments and the per-pixel list length vary independently.
  // Two of them tessellated (thesis Fig. 7.8: the same fragments from more, smaller triangles),
  // so the triangle term is not confounded with the fragment terms.
  struct Config {
    uint32_t w, h, n;
    float pd;
    uint32_t tess;
  };
  const Config configs[] = {{128, 96, 2, 1.0f, 1},
                            {128, 96, 16, 1.0f, 1},
                            {256, 192, 4, 0.5f, 1},
                            {256, 192, 12, 1.0f, 1},
                            {256, 192, 24, 0.3f, 1},
                            {192, 144, 8, 0.75f, 1},
                            {192, 144, 4, 1.0f, 64},
                            {128, 96, 2, 0.5f, 128},
                            // Sparse: few fragments over many pixels, so the per-pixel work
                            // (clears, the resolve's visit, kept slots) is fitted apart from
                            // the per-fragment work (on the dense scenes the two move together).
                            {256, 192, 1, 0.05f, 1},
                            {256, 192, 2, 0.15f, 1}};
  CostModel model;
  model.device = ctx.deviceName();
  model.version = kModelVersion;
  std::map<std::string, std::vector<Features>> xs;
  std::map<std::string, std::vector<double>> ys;
  for (size_t ci = 0; ci < std::size(configs); ++ci) {
    const Config& c = configs[ci];
    const Scene scene = makeSyntheticScene(c.n, c.pd, float(c.w) / float(c.h), 7, Arrival::Random, c.tess);
    SceneGpu sg(ctx, scene, c.w, c.h);
    SceneStats st = measureSceneStats(ctx, scene, c.w, c.h, nullptr, 0);
    for (const std::string& m : autoCandidates()) {
      // The tessellated scenes calibrate peeling's triangle term; the others have none.
      if (c.tess > 1 && !isPeel(m)) continue;
      // Kept slots (ab_fixed's slots, the k+-buffers' k) alternate between what an exact
      // auto choice would take here (the max fragments per pixel) and a fixed 32, so their
      // per-pixel cost (x5) is fitted apart from the pixel term.
      const uint32_t kept = ci % 2 == 0 ? std::max<uint32_t>(st.maxPerPixel, 1) : 32u;
      MethodParams p;
      p.k = kept;
      p.slots = kept;
      p.poolPerPixel = 32;
      if (isPeel(m)) {
        // Peeling as auto runs it: composited, unrolled to the passes this scene needs.
        p.peelComposite = true;
        p.maxPasses = peelPassesFor(m, st.maxPerPixel);
      }
      auto method = findMethod(m).create(ctx, p);
      method->prepare(sg);
      graph::Graph g;
      const auto h = sg.importInto(g);
      const auto image = method->build(g, sg, h);
      g.markOutput(image);
      gpu::GraphExecutor ex(ctx, g);
      sg.bind(ex, h);
      std::vector<double> totals;
      for (int f = 0; f < 4; ++f) {
        double t = 0;
        for (const auto& pt : ex.run()) t += pt.gpuMs;
        if (f > 0) totals.push_back(t);  // the first frame warms up
      }
      // The fastest of the measured frames: on a shared machine the others carry the noise
      // of whatever else ran (timings only ever get slower, never faster, from contention).
      xs[m].push_back(featuresOf(m, p, st));
      ys[m].push_back(*std::min_element(totals.begin(), totals.end()));
    }
  }
  for (const std::string& m : autoCandidates()) model.coefficients[m] = fitNonNegative(xs[m], ys[m]);
  return model;
}

std::string costModelPath(const gpu::Context& ctx) {
  if (const char* p = std::getenv("STRATA_COST_MODEL"); p && *p) return p;
  std::string dir;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x)
    dir = std::string(x) + "/strata";
  else if (const char* home = std::getenv("HOME"); home && *home)
    dir = std::string(home) + "/.cache/strata";
  else
    dir = ".";
  std::string name = ctx.deviceName();
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  // The version in the name: builds of another version sharing the cache keep their own.
  return dir + "/cost_model_" + name + "_v" + kModelVersion + ".json";
}

std::string costModelJson(const CostModel& m) {
  nlohmann::json j;
  j["device"] = m.device;
  j["version"] = m.version;
  j["model"] =
      "ms = c0 + c1 * Mpixels + c2 * Mfragments + c3 * sum(min(f, kept)^2) / 1e6 + c5 * Mpixels * kept; "
      "peeling: c0 + passes * (c1 * Mpixels + c2 * Mfragments + c4 * Mtriangles)";
  for (const auto& [name, c] : m.coefficients) j["methods"][name] = c;
  return j.dump(2) + "\n";
}

CostModel parseCostModel(const std::string& text, const std::string& source) {
  CostModel m;
  try {
    const auto j = nlohmann::json::parse(text);
    m.device = j.at("device").get<std::string>();
    m.version = j.at("version").get<std::string>();
    // Another version's model (another layout of the constants) is not read: it is stale,
    // and the caller calibrates again.
    if (m.version != kModelVersion) return m;
    for (auto it = j.at("methods").begin(); it != j.at("methods").end(); ++it) {
      const auto& a = it.value();
      if (!a.is_array() || a.size() != kCostTerms)
        throw InputError(source, "methods." + it.key() + ": expected " + std::to_string(kCostTerms) + " numbers");
      Features c{};
      for (int i = 0; i < kCostTerms; ++i) {
        c[i] = a[i].get<double>();
        if (!std::isfinite(c[i]) || c[i] < 0)
          throw InputError(source, "methods." + it.key() + ": negative or not finite");
      }
      m.coefficients[it.key()] = c;
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, std::string("malformed cost model: ") + e.what());
  }
  return m;
}

CostModel loadOrCalibrateCostModel(gpu::Context& ctx, bool* calibrated) {
  const std::string path = costModelPath(ctx);
  if (calibrated) *calibrated = false;
  std::ifstream in(path);
  if (in) {
    std::ostringstream ss;
    ss << in.rdbuf();
    CostModel m = parseCostModel(ss.str(), path);
    bool complete = m.device == ctx.deviceName() && m.version == kModelVersion;
    for (const auto& c : autoCandidates()) complete = complete && m.has(c);
    if (complete) return m;
  }
  CostModel m = calibrateCostModel(ctx);
  if (calibrated) *calibrated = true;
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  // Written whole, then renamed, so a reader (another test, another vkbench) never sees half
  // a file; a cache: a place that cannot be written only means calibrating again next time.
  const std::string tmp = path + ".tmp." +
                          std::to_string(std::hash<std::string>{}(
                              path + std::to_string(std::chrono::steady_clock::now().time_since_epoch().count())));
  {
    std::ofstream out(tmp);
    if (out) out << costModelJson(m);
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) std::filesystem::remove(tmp, ec);
  return m;
}

AutoChoice chooseMethod(const SceneStats& s, const AccuracyRequirement& req, uint64_t budget, const CostModel& model,
                        const gpu::DeviceFeatures& features, uint64_t bindingLimit, const std::string& source,
                        const std::vector<std::string>& exclude) {
  AutoChoice out;
  out.stats = s;
  const Candidate* best = nullptr;
  const Candidate* second = nullptr;
  for (const std::string& m : autoCandidates()) {
    if (std::find(exclude.begin(), exclude.end(), m) != exclude.end()) continue;
    Candidate c;
    c.method = m;
    const bool meets = paramsFor(m, req, s, c.params, c.why);
    if (meets) {
      c.bytes = methodBytes(m, c.params, s);
      c.predictedMs = model.predict(m, c.params, s);
    }
    bool ok = meets;
    const std::string unsupported = unsupportedReason(findMethod(m), features, c.params);
    if (ok && !unsupported.empty()) {
      c.why += "; " + unsupported;
      ok = false;
    }
    if (ok && budget && c.bytes > budget) {
      c.why += "; " + mib(c.bytes) + " exceeds the budget " + mib(budget);
      ok = false;
    }
    // The node pool is bound as up to four ranges of one storage binding (FragmentCapture).
    const uint64_t nodeBytes = c.bytes - s.pixels() * 4;
    if (ok && bindingLimit && nodeBytes > 4 * bindingLimit) {
      c.why += "; its storage exceeds four storage bindings of " + mib(bindingLimit);
      ok = false;
    }
    if (!ok) c.predictedMs = -1;
    out.considered.push_back(c);
  }
  for (const Candidate& c : out.considered) {
    if (c.predictedMs < 0) continue;
    if (!best || c.predictedMs < best->predictedMs) {
      second = best;
      best = &c;
    } else if (!second || c.predictedMs < second->predictedMs) {
      second = &c;
    }
  }
  if (!best) {
    std::string why;
    for (const Candidate& c : out.considered) why += std::string(why.empty() ? " " : " | ") + c.method + ": " + c.why;
    throw InputError(source, "no method meets '" + req.text() + "'" + (budget ? " within " + mib(budget) : "") +
                                 " on this scene:" + why);
  }
  out.chosen = *best;
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "auto -> %s: %s required (max %u fragments/pixel, F %.2f M, Cp %.3f); %s; %s needed %s; predicted %.2f ms "
      "on %s",
      best->method.c_str(), req.text().c_str(), s.maxPerPixel, double(s.fragments) / 1e6, s.cp, best->why.c_str(),
      mib(best->bytes).c_str(), budget ? ("fits " + mib(budget)).c_str() : "(no budget)", best->predictedMs,
      model.device.c_str());
  out.line = buf;
  if (second) {
    std::snprintf(buf, sizeof buf, ", next %s %.2f ms", second->method.c_str(), second->predictedMs);
    out.line += buf;
  }
  return out;
}

bool measureFullCoplanarity(gpu::Context& ctx, const Scene& scene, SceneStats& st) {
  if (st.cpFullResolution()) return true;
  try {
    SceneGpu full(ctx, scene, st.width, st.height);
    st.cp = coplanarityOf(captureReference(ctx, full)).cp();
  } catch (const DeviceLimitError&) {
    return false;  // too many fragments for one exact capture of the whole frame
  }
  st.cpSampleWidth = st.width;
  st.cpSampleHeight = st.height;
  return true;
}

AutoChoice chooseMethodFor(gpu::Context& ctx, const Scene& scene, uint32_t width, uint32_t height,
                           const AccuracyRequirement& req, uint64_t budget, const CostModel& model,
                           const std::vector<std::string>& exclude) {
  SceneStats s = measureSceneStats(ctx, scene, width, height);
  const auto choose = [&](const std::vector<std::string>& ex) {
    return chooseMethod(s, req, budget, model, ctx.features(), gpu::Buffer::rangeBytes(ctx, 16), scene.source, ex);
  };
  AutoChoice c = choose(exclude);
  if (isPeel(c.chosen.method) && !s.cpFullResolution()) {
    // A sampled Cp of 0 does not prove that no pixel has coplanar fragments, which f2b and
    // dual would lose: measure every pixel, or leave peeling out when that does not fit.
    std::vector<std::string> ex = exclude;
    if (!measureFullCoplanarity(ctx, scene, s)) ex.insert(ex.end(), {"f2b", "dual"});
    c = choose(ex);
  }
  return c;
}

}  // namespace strata::passes
