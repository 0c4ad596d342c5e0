#include "bench.h"

#include <algorithm>
#include <chrono>

#include "common/readback.h"
#include "gpu/graph_executor.h"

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

MethodResult runMethod(gpu::Context& ctx, const Scene& scene, const std::string& name, const BenchOptions& opt) {
  MethodResult r;
  r.method = name;
  const passes::MethodInfo& info = passes::findMethod(name);
  r.skipReason = passes::unsupportedReason(info, ctx.features());
  if (!r.skipReason.empty()) {
    r.supported = false;
    return r;
  }
  passes::SceneGpu sceneGpu(ctx, scene, opt.width, opt.height);
  std::unique_ptr<passes::Method> method = info.create(ctx, opt.params);

  graph::Graph g;
  const auto handles = sceneGpu.importInto(g);
  const graph::ImageHandle color = method->build(g, sceneGpu, handles);
  passes::Readback readback(ctx, g, color);
  g.compile();
  r.dot = g.toDot();

  gpu::GraphExecutor ex(ctx, g);
  sceneGpu.bind(ex, handles);
  readback.bind(ex);
  ex.record();

  std::vector<std::vector<double>> perPass;
  std::vector<double> totals, walls;
  std::vector<std::string> names;
  for (uint32_t f = 0; f < opt.warmup + opt.frames; ++f) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto timings = ex.run();
    const double wall = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (f < opt.warmup) continue;
    if (names.empty()) {
      for (const auto& t : timings) names.push_back(t.pass);
      perPass.resize(names.size());
    }
    double total = 0;
    for (size_t i = 0; i < timings.size(); ++i) {
      // The readback copy is the benchmark's, not the method's: report it apart.
      perPass[i].push_back(timings[i].gpuMs);
      if (timings[i].pass != "readback") total += timings[i].gpuMs;
    }
    totals.push_back(total);
    walls.push_back(wall);
  }
  for (size_t i = 0; i < names.size(); ++i) r.passes.push_back({names[i], statsOf(perPass[i])});
  r.totalGpuMs = statsOf(totals);
  r.cpuWallMs = statsOf(walls);
  r.bytesHeld = ex.transientBytes() + method->ownBytes();
  r.sceneBytes = sceneGpu.bytesHeld();
  r.frame = readback.image();
  return r;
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
  return j;
}

}  // namespace strata::tools
