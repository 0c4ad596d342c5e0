// vkbench's engine: runs methods on a scene through the render graph and collects per-pass
// GPU times, CPU wall time, memory held and the frame; separate from main() for testing.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gpu/context.h"
#include "image/image.h"
#include "method.h"
#include "scene/scene.h"

namespace strata::tools {

struct Stats {
  double median = 0, min = 0, max = 0;
};
Stats statsOf(std::vector<double> v);

struct PassResult {
  std::string name;
  Stats gpuMs;
};

struct MethodResult {
  std::string method;
  bool supported = true;
  std::string skipReason;
  std::vector<PassResult> passes;
  Stats totalGpuMs;
  Stats cpuWallMs;
  uint64_t bytesHeld = 0;      // transient graph resources + the method's own
  uint64_t sceneBytes = 0;     // the scene's buffers (shared by all methods)
  std::string dot;             // the compiled graph
  ImageRGBA8 frame;
};

struct BenchOptions {
  uint32_t width = 1024, height = 768;
  uint32_t frames = 5, warmup = 1;
  passes::MethodParams params;
};

MethodResult runMethod(gpu::Context& ctx, const Scene& scene, const std::string& method, const BenchOptions& opt);

nlohmann::json toJson(const MethodResult& r);

}  // namespace strata::tools
