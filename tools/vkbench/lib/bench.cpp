#include "bench.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstring>

#include "common/fragment_capture.h"
#include "common/readback.h"
#include "gpu/graph_executor.h"
#include "peel/peel.h"
#include "peel/trim_peel.h"
#include "trim/trim_reference.h"

namespace strata::tools {

Stats statsOf(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  const size_t n = v.size();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  return s;
}

bool isAnalysisPass(const std::string& pass) {
  return pass == "readback" || (pass.size() > 15 && pass.compare(pass.size() - 15, 15, ".resolve_digest") == 0);
}

std::vector<PassGroup> foldIterationPasses(const std::vector<PassResult>& passes, uint32_t iterationsRun) {
  std::vector<PassGroup> out;
  for (const PassResult& p : passes) {
    // "<method>.it<i>.<kind>"
    const size_t at = p.name.find(".it");
    size_t end = at == std::string::npos ? at : at + 3;
    while (end != std::string::npos && end < p.name.size() && std::isdigit(static_cast<unsigned char>(p.name[end])))
      ++end;
    const bool folded = at != std::string::npos && end > at + 3 && end < p.name.size() && p.name[end] == '.';
    if (!folded) {
      out.push_back({p.name, p.gpuMs, p.gpuMs.median, 1, 1});
      continue;
    }
    const uint32_t i = static_cast<uint32_t>(std::stoul(p.name.substr(at + 3, end - at - 3)));
    const std::string name = p.name.substr(0, at) + ".it*" + p.name.substr(end);
    auto g = std::find_if(out.begin(), out.end(), [&](const PassGroup& x) { return x.name == name; });
    if (g == out.end()) {
      out.push_back({name, {}, 0, 0, 0});
      g = out.end() - 1;
    }
    g->sumMs.median += p.gpuMs.median;
    g->sumMs.min += p.gpuMs.min;
    g->sumMs.max += p.gpuMs.max;
    ++g->copies;
    if (i < iterationsRun) {
      g->ranSumMs += p.gpuMs.median;
      ++g->ran;
    }
  }
  return out;
}

namespace {
/// Runs the recorded graph warmup + frames times and keeps, for the measured frames, each
/// pass's GPU ms, the method's total (analysis passes such as the readback copy are the
/// benchmark's, not the method's: reported apart) and the CPU wall time of a frame.
struct FrameTimes {
  std::vector<PassResult> passes;
  Stats totalGpuMs;
  Stats cpuWallMs;
};
FrameTimes timeFrames(gpu::GraphExecutor& ex, uint32_t warmup, uint32_t frames) {
  std::vector<std::vector<double>> perPass;
  std::vector<double> totals, walls;
  std::vector<std::string> names;
  for (uint32_t f = 0; f < warmup + frames; ++f) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto timings = ex.run();
    const double wall = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (f < warmup) continue;
    if (names.empty()) {
      for (const auto& t : timings) names.push_back(t.pass);
      perPass.resize(names.size());
    }
    double total = 0;
    for (size_t i = 0; i < timings.size(); ++i) {
      perPass[i].push_back(timings[i].gpuMs);
      if (!isAnalysisPass(timings[i].pass)) total += timings[i].gpuMs;
    }
    totals.push_back(total);
    walls.push_back(wall);
  }
  FrameTimes t;
  for (size_t i = 0; i < names.size(); ++i) t.passes.push_back({names[i], statsOf(perPass[i])});
  t.totalGpuMs = statsOf(totals);
  t.cpuWallMs = statsOf(walls);
  return t;
}
}  // namespace

passes::ReferenceFrame referenceFor(gpu::Context& ctx, const Scene& scene, const BenchOptions& opt) {
  passes::SceneGpu sceneGpu(ctx, scene, opt.width, opt.height);
  return passes::captureReference(ctx, sceneGpu);
}

MethodResult runMethod(gpu::Context& ctx, const Scene& scene, const std::string& name, const BenchOptions& opt,
                       const passes::ReferenceFrame* ref) {
  const std::string why = passes::unsupportedReason(passes::findMethod(name), ctx.features(), opt.params);
  if (!why.empty()) {
    MethodResult r;
    r.method = name;
    r.supported = false;
    r.skipReason = why;
    return r;
  }
  passes::SceneGpu sceneGpu(ctx, scene, opt.width, opt.height);
  return runMethodOn(ctx, sceneGpu, name, opt, ref);
}

passes::TrimPeelSetup trimSetupFor(const passes::SceneGpu& scene, const passes::MethodParams& p,
                                   const std::string& method) {
  passes::TrimPeelSetup s;
  s.rule = p.trimRule;
  s.walk = p.trimClassifyOnly || method == "trim_2pass" ? passes::TrimWalk::Classify : passes::TrimWalk::Trim;
  if (p.trimClip) s.clip = clipDepthOf(p.trimPlane, scene.viewProj(), scene.width(), scene.height(), "clip plane");
  return s;
}

std::vector<passes::TrimPeelPixel> trimExpected(const passes::ReferenceFrame& ref, const passes::SceneGpu& scene,
                                                const passes::MethodParams& p, const std::string& method) {
  const passes::TrimPeelSetup setup = trimSetupFor(scene, p, method);
  std::vector<passes::TrimPeelPixel> want = passes::trimPeelReference(ref, setup);
  if (setup.walk == passes::TrimWalk::Classify) return want;
  // Trimming: the answer of the trim reference (passes/trim), the whole scene one operand.
  passes::TrimSetup t;
  uint32_t objects = 1;
  for (const auto& f : ref.fragments) objects = std::max(objects, (f[3] >> 8) + 1);
  t.program.mode = TrimMode::Trim;
  t.program.operandOfObject.assign(objects, 0u);
  t.program.operandRule = {p.trimRule};
  t.program.operandObject = {0u};
  t.program.code = {trimInstruction(CsgExpr::Op::Object, 0, 0)};
  t.clip = setup.clip;
  for (uint32_t y = 0; y < ref.height; ++y)
    for (uint32_t x = 0; x < ref.width; ++x) {
      const uint32_t i = y * ref.width + x;
      const passes::TrimPixel r = passes::trimPixel(ref.fragments.data() + ref.begin[i], ref.count(i), t, x, y);
      want[i].pick = r.pick;
      want[i].flags = r.flags;
    }
  return want;
}

TrimPeelAccuracy trimAccuracy(const passes::ReferenceFrame& ref, const passes::SceneGpu& scene,
                              const passes::MethodParams& p, const std::string& method,
                              const std::vector<uint32_t>& picks) {
  TrimPeelAccuracy a;
  a.computed = true;
  const auto want = trimExpected(ref, scene, p, method);
  std::vector<passes::TrimPeelPixel> trimmed;
  if (p.trimClassifyOnly || method == "trim_2pass") {
    passes::MethodParams t = p;
    t.trimClassifyOnly = false;
    trimmed = trimExpected(ref, scene, t, "trim_f2b");
  }
  a.pixels = want.size();
  for (size_t i = 0; i < want.size() && 2 * i + 1 < picks.size(); ++i) {
    const uint32_t pick = picks[2 * i], flags = picks[2 * i + 1];
    if (pick == want[i].pick && flags == want[i].flags) ++a.exactPixels;
    if (flags & kTrimFlagOpen) ++a.openPixels;
    if (flags & kTrimFlagUnresolved) ++a.unresolvedPixels;
    if (!trimmed.empty() && trimmed[i].pick != want[i].pick) ++a.differsFromTrim;
  }
  return a;
}

MethodResult runMethodOn(gpu::Context& ctx, const passes::SceneGpu& sceneGpu, const std::string& name,
                         const BenchOptions& opt, const passes::ReferenceFrame* ref) {
  MethodResult r;
  r.method = name;
  const passes::MethodInfo& info = passes::findMethod(name);
  r.skipReason = passes::unsupportedReason(info, ctx.features(), opt.params);
  if (!r.skipReason.empty()) {
    r.supported = false;
    return r;
  }
  std::unique_ptr<passes::Method> method = info.create(ctx, opt.params);

  method->prepare(sceneGpu);
  graph::Graph g;
  const auto handles = sceneGpu.importInto(g);
  const graph::ImageHandle color = method->build(g, sceneGpu, handles);
  passes::Readback readback(ctx, g, color);
  auto* capture = dynamic_cast<passes::FragmentCapture*>(method.get());
  graph::BufferHandle digests;
  if (ref && capture) {
    if (capture->keepsFragments()) {
      digests = capture->resolve(g, sceneGpu, passes::Effect::Digest).digests;
      g.markOutput(digests);
    }
    g.markOutput(capture->statsBuffer);
  }
  const auto* trimPeel = dynamic_cast<const passes::PeelMethod*>(capture);
  if (trimPeel && !trimPeel->isTrim()) trimPeel = nullptr;
  if (trimPeel) g.markOutput(trimPeel->trimPicks);
  g.compile();
  r.dot = g.toDot();
  if (const graph::Graph* sizing = method->sizingGraph()) r.dot += sizing->toDot();  // exact sizing's graph

  gpu::GraphExecutor ex(ctx, g);
  sceneGpu.bind(ex, handles);
  readback.bind(ex);
  ex.record();

  FrameTimes times = timeFrames(ex, opt.warmup, opt.frames);
  r.passes = std::move(times.passes);
  r.totalGpuMs = times.totalGpuMs;
  r.cpuWallMs = times.cpuWallMs;
  // The digest buffer is the benchmark's, not the method's.
  r.bytesHeld =
      ex.transientBytes() + method->ownBytes() - (digests.valid() ? ex.transientBuffer(digests).allocatedBytes() : 0);
  r.outputBytes = ex.transientImage(color).allocatedBytes();
  r.sceneBytes = sceneGpu.bytesHeld();
  if (const auto* peel = dynamic_cast<const passes::PeelMethod*>(capture);
      peel && capture->keepsFragments() && name != "bun") {  // BUN's pool is its own bucket slots
    for (graph::BufferHandle b : {capture->pixelWords, capture->linkWords, capture->nodes})
      if (b.valid()) r.keptLayerBytes += ex.transientBuffer(b).allocatedBytes();
  }
  r.frame = readback.image();
  if (capture) {
    const passes::CaptureStats st = capture->stats(ex);
    r.geometryPassesRun = capture->geometryPassesRun(st);
    if (r.geometryPassesRun) r.layersPeeled = st.iterationsPeeled;
    if (const auto* peel = dynamic_cast<const passes::PeelMethod*>(capture)) {
      r.pixelsLeftAtBound = peel->pixelsLeftAtBound(st);
      r.culledObjectIterations = passes::PeelMethod::culledObjectIterations(st);
      r.iterationsRun = peel->iterationsRun(st);
    }
  }
  if (trimPeel) {
    const auto bytes = ex.transientBuffer(trimPeel->trimPicks).download();
    r.trimPicks.resize(bytes.size() / 4);
    std::memcpy(r.trimPicks.data(), bytes.data(), r.trimPicks.size() * 4);
  }
  if (!ref) return r;
  if (trimPeel) {  // no lists, no transparency: the picks are the accuracy
    r.trim = trimAccuracy(*ref, sceneGpu, opt.params, name, r.trimPicks);
    return r;
  }

  // Accuracy against the reference.
  Accuracy& a = r.accuracy;
  a.computed = true;
  a.generated = ref->generated;
  a.pixels = uint64_t(ref->width) * ref->height;
  // A k-buffer is measured against the reference's k nearest of every pixel: its lists, its
  // Rh within the first k, and k-layer transparency.
  const uint32_t kept = capture ? capture->claimedPerPixel() : UINT32_MAX;
  const bool bounded = capture && kept < ref->maxPerPixel;
  uint64_t expected = 0;  // fragments an exact method of this kind delivers
  ImageRGBA8 expectedImage = ref->transparency;
  for (uint64_t p = 0; p < a.pixels; ++p) {
    const uint32_t n = std::min(ref->count(static_cast<uint32_t>(p)), kept);
    expected += n;
    if (bounded && n < ref->count(static_cast<uint32_t>(p))) {
      const auto c = passes::compositeOf(ref->fragments.data() + ref->begin[p], n, sceneGpu.background());
      for (int k = 0; k < 3; ++k)
        expectedImage.pixels[p * 4 + k] = static_cast<uint8_t>(std::lround(std::clamp(c[k], 0.0f, 1.0f) * 255.0f));
    }
  }
  // The image error is the transparency's: only measured when the frame is transparency.
  const bool oit = opt.params.effect == "oit";
  if (oit) {
    a.transparencyError = compareImages(r.frame, expectedImage, {1, 0.0});
    a.fullTransparencyError = bounded ? compareImages(r.frame, ref->transparency, {1, 0.0}) : a.transparencyError;
  }
  // Issue 18 (defect 7): an exact pixel has the right list and, where the frame is the
  // transparency, the right colour (within 1 of 255, the tolerance of the image error):
  // kb_mdt64's lists match by depth while its colours differ at depth ties.
  const bool sameSize = r.frame.width == expectedImage.width && r.frame.height == expectedImage.height;
  const auto colourRight = [&](uint64_t p) {
    if (!oit) return true;
    if (!sameSize) return false;
    for (int k = 0; k < 4; ++k)
      if (std::abs(int(r.frame.pixels[p * 4 + k]) - int(expectedImage.pixels[p * 4 + k])) > 1) return false;
    return true;
  };
  if (capture && !capture->keepsFragments()) {
    // Composited pass by pass, nothing kept: Rh from the fragments composited, and the
    // transparency error above; no list to compare (exact pixels not measured).
    const passes::CaptureStats st = capture->stats(ex);
    a.bytesNeeded = capture->bytesNeeded(ref->total(), ref->width, ref->height);
    a.geometryOverflow = st.geometryOverflow;
    a.captured = st.composited;
    a.listsCompared = false;
  } else if (capture) {
    a.bytesNeeded = capture->bytesNeeded(ref->total(), ref->width, ref->height);
    a.geometryOverflow = capture->stats(ex).geometryOverflow;
    const auto bytes = ex.transientBuffer(digests).download();
    std::vector<uint32_t> d(bytes.size() / 4);
    std::memcpy(d.data(), bytes.data(), d.size() * 4);
    for (uint64_t p = 0; p < a.pixels; ++p) {
      const uint32_t* q = &d[p * 4];  // digest x, y, sorted n, stored
      a.captured += q[2];
      a.resolveOverflow += q[3] - q[2];
      const uint32_t refCount = std::min(ref->count(static_cast<uint32_t>(p)), kept);
      std::array<uint32_t, 2> want =
          bounded ? passes::digestOf(ref->fragments.data() + ref->begin[p], refCount) : ref->digests[p];
      if (!capture->keepsPrimitiveIds()) {
        // Without primitive ids only the depths can be compared: the digest over (depth, 0)
        // does not depend on the order of equal depths.
        std::vector<passes::FragmentWords> f(ref->fragments.begin() + ref->begin[p],
                                             ref->fragments.begin() + ref->begin[p] + refCount);
        for (auto& w : f) w[2] = 0;
        want = passes::digestOf(f.data(), refCount);
      }
      // A k-buffer's pixel is right when its k nearest are, even if fragments past the
      // resolve's limit were cut (they are counted as resolve overflow either way).
      if (q[2] == refCount && (bounded || q[3] == refCount) && q[0] == want[0] && q[1] == want[1] && colourRight(p)) {
        ++a.exactPixels;
        a.rightFragments += refCount;
        if (refCount == ref->count(static_cast<uint32_t>(p))) ++a.fullExactPixels;  // it held them all
      }
    }
  } else {
    // A single-layer method: it keeps the nearest fragment of every covered pixel, so it
    // is exact exactly where the reference has at most one fragment.
    a.bytesNeeded = r.storageBytes();
    for (uint64_t p = 0; p < a.pixels; ++p) {
      const uint32_t n = ref->count(static_cast<uint32_t>(p));
      a.captured += n > 0 ? 1 : 0;
      if (n <= 1) {  // (its frame is shaded, not composited: no colour to compare)
        ++a.exactPixels;
        ++a.fullExactPixels;
        a.rightFragments += n;
      }
    }
  }
  a.expected = expected;
  // Rh: for unbounded methods captured / generated; for a k-buffer within the first k.
  const uint64_t denom = bounded ? expected : a.generated;
  a.hitRatio = denom ? static_cast<double>(a.captured) / static_cast<double>(denom) : 1.0;
  // Rr: the share of the expected fragments delivered right (not measured without lists).
  a.rightRatio = expected ? static_cast<double>(a.rightFragments) / static_cast<double>(expected) : 1.0;
  return r;
}

TrimRun runTrimOn(gpu::Context& ctx, const passes::SceneGpu& sceneGpu, const std::string& name, const BenchOptions& opt,
                  const passes::TrimSetup& setup, const passes::TrimReference* ref) {
  TrimRun r;
  const passes::MethodInfo& info = passes::findMethod(name);
  std::unique_ptr<passes::Method> method = info.create(ctx, opt.params);
  method->prepare(sceneGpu);
  graph::Graph g;
  const auto handles = sceneGpu.importInto(g);
  passes::TrimOutputs out;
  if (!method->buildTrim(g, sceneGpu, handles, setup, out)) return r;
  r.supported = true;
  passes::Readback readback(ctx, g, out.image);
  g.markOutput(out.picks);
  if (out.pairs.valid()) g.markOutput(out.pairs);
  auto* capture = dynamic_cast<passes::FragmentCapture*>(method.get());
  if (capture) g.markOutput(capture->statsBuffer);
  g.compile();
  gpu::GraphExecutor ex(ctx, g);
  sceneGpu.bind(ex, handles);
  readback.bind(ex);
  ex.record();
  FrameTimes times = timeFrames(ex, opt.warmup, std::max(opt.frames, 1u));
  r.passes = std::move(times.passes);
  r.totalGpuMs = times.totalGpuMs;
  r.bytesHeld = ex.transientBytes() + method->ownBytes();
  r.frame = readback.image();
  auto words = [&](graph::BufferHandle b) {
    const auto bytes = ex.transientBuffer(b).download();
    std::vector<std::array<uint32_t, 2>> v(bytes.size() / 8);
    std::memcpy(v.data(), bytes.data(), v.size() * 8);
    return v;
  };
  r.picks = words(out.picks);
  if (out.pairs.valid()) r.pairs = words(out.pairs);
  if (capture) {
    const passes::CaptureStats st = capture->stats(ex);
    r.accuracy.geometryOverflow = st.geometryOverflow;
    r.geometryPassesRun = capture->geometryPassesRun(st);
    if (r.geometryPassesRun) r.iterations = st.iterationsPeeled;
    if (const auto* peel = dynamic_cast<const passes::PeelMethod*>(capture))
      r.pixelsLeftAtBound = peel->pixelsLeftAtBound(st);
  }
  if (ref) {
    const uint64_t lost = r.accuracy.geometryOverflow;
    r.accuracy = compareTrim(r, *ref);
    r.accuracy.geometryOverflow = lost;
  }
  return r;
}

TrimAccuracy classifyAccuracy(const TrimRun& run, const passes::ReferenceFrame& ref, const passes::TrimSetup& setup) {
  passes::TrimPeelSetup s;
  s.rule = setup.program.operandRule.empty() ? TrimRule::Parity : setup.program.operandRule[0];
  s.walk = passes::TrimWalk::Classify;
  s.clip = setup.clip;
  const auto want = passes::trimPeelReference(ref, s);
  TrimAccuracy a;
  a.pixels = run.picks.size();
  a.geometryOverflow = run.accuracy.geometryOverflow;
  for (size_t p = 0; p < run.picks.size() && p < want.size(); ++p) {
    const auto [pick, flags] = run.picks[p];
    a.openPixels += (flags & kTrimFlagOpen) ? 1 : 0;
    const bool flagged = (flags & (kTrimFlagOverflow | kTrimFlagUnresolved)) != 0;
    a.flaggedPixels += flagged ? 1 : 0;
    const bool same = pick == want[p].pick && (flags & kTrimFlagOpen) == (want[p].flags & kTrimFlagOpen);
    if (!flagged && !same) ++a.wrongPixels;
    a.exactPixels += same ? 1 : 0;
  }
  return a;
}

TrimAccuracy compareTrim(const TrimRun& run, const passes::TrimReference& ref) {
  TrimAccuracy a;
  a.pixels = run.picks.size();
  for (size_t p = 0; p < run.picks.size() && p < ref.pixels.size(); ++p) {
    const auto [pick, flags] = run.picks[p];
    const passes::TrimPixel& want = ref.pixels[p];
    a.openPixels += (flags & kTrimFlagOpen) ? 1 : 0;
    a.collidingPixels += (flags & kTrimFlagCollide) ? 1 : 0;
    const bool flagged = (flags & (kTrimFlagOverflow | kTrimFlagUnresolved)) != 0;
    a.flaggedPixels += flagged ? 1 : 0;
    bool same = pick == want.pick;
    if (!flagged) {
      // What the method claims must be the reference's: the Open flag (where it could
      // tell: a list it held whole reports it), the collision and its pairs.
      const uint32_t claimed = kTrimFlagCollide | (flags & kTrimFlagOpen);
      same = same && (flags & claimed) == (want.flags & claimed) &&
             (flags & kTrimFlagCollide) == (want.flags & kTrimFlagCollide);
      if (!run.pairs.empty()) same = same && (uint64_t(run.pairs[p][1]) << 32 | run.pairs[p][0]) == want.pairs;
      a.wrongPixels += same ? 0 : 1;
    }
    a.exactPixels += same ? 1 : 0;
  }
  return a;
}

nlohmann::json toJson(const MethodResult& r) {
  using nlohmann::json;
  auto stats = [](const Stats& s) { return json{{"median", s.median}, {"min", s.min}, {"max", s.max}}; };
  json j{{"method", r.method}, {"supported", r.supported}};
  if (!r.supported) {
    j["skip_reason"] = r.skipReason;
    return j;
  }
  const passes::MethodInfo& info = passes::findMethod(r.method);
  j["family"] = info.family;
  j["thesis"] = info.thesis;
  j["geometry_passes"] = info.passes;
  j["memory_formula"] = info.memory;
  json passes = json::array();
  for (const auto& p : r.passes) passes.push_back({{"pass", p.name}, {"gpu_ms", stats(p.gpuMs)}});
  j["passes"] = passes;
  j["total_gpu_ms"] = stats(r.totalGpuMs);
  j["cpu_wall_ms"] = stats(r.cpuWallMs);
  j["bytes_held"] = r.bytesHeld;
  j["scene_bytes"] = r.sceneBytes;
  j["kept_layer_bytes"] = r.keptLayerBytes;         // vkbench's pool of peeled layers (in bytes_held)
  j["output_bytes"] = r.outputBytes;                // the frame's output image (in bytes_held)
  j["own_bytes"] = r.storageBytes();                // the method's own storage, without both
  if (r.geometryPassesRun) {
    j["geometry_passes_run"] = r.geometryPassesRun;
    j["iterations_run"] = r.layersPeeled;
    j["pixels_left_at_bound"] = r.pixelsLeftAtBound;
    j["culled_object_iterations"] = r.culledObjectIterations;
  }
  if (r.trim.computed)
    j["trim"] = {{"pixels", r.trim.pixels},
                 {"exact_pixels", r.trim.exactPixels},
                 {"exact_pixel_share", r.trim.pixels ? double(r.trim.exactPixels) / double(r.trim.pixels) : 1.0},
                 {"open_pixels", r.trim.openPixels},
                 {"unresolved_pixels", r.trim.unresolvedPixels},
                 {"not_the_trim_pixels", r.trim.differsFromTrim}};
  if (r.accuracy.computed) {
    const Accuracy& a = r.accuracy;
    j["accuracy"] = {
        {"generated_fragments", a.generated},
        {"captured_fragments", a.captured},
        {"hit_ratio", a.hitRatio},
        {"expected_fragments", a.expected},
        {"exact_pixels", a.listsCompared ? nlohmann::json(a.exactPixels) : nlohmann::json(nullptr)},
        {"pixels", a.pixels},
        {"exact_pixel_share", a.pixels ? double(a.exactPixels) / double(a.pixels) : 1.0},
        {"right_fragments", a.listsCompared ? nlohmann::json(a.rightFragments) : nlohmann::json(nullptr)},
        {"right_ratio", a.listsCompared ? nlohmann::json(a.rightRatio) : nlohmann::json(nullptr)},
        {"geometry_overflow", a.geometryOverflow},
        {"resolve_overflow", a.resolveOverflow},
        {"transparency_max_abs", a.transparencyError.maxChannelDifference},
        {"transparency_rmse", a.transparencyError.rmse},
        {"transparency_psnr_db", std::isinf(a.transparencyError.psnr) ? json(nullptr) : json(a.transparencyError.psnr)},
        {"bytes_needed", a.bytesNeeded},
        {"full_exact_pixels", a.listsCompared ? nlohmann::json(a.fullExactPixels) : nlohmann::json(nullptr)},
        {"full_transparency_rmse", a.fullTransparencyError.rmse}};
  }
  return j;
}

}  // namespace strata::tools
