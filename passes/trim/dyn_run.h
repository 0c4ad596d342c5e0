// One graph per dynamic trim frame (thesis 8.1.2): [a pass writing S_t's vertices (GPU
// skinning, the deformation tool)] -> frame.class -> capture (S_t and S_r from one
// viewport) -> the capture's trimdyn resolve -> [S_r := S_t on a new reference frame] ->
// readback. Built once, run per frame (DynTrimState::setFrame between runs); rebuild()
// builds it anew (the exact A-buffers size their pool for the frame they are prepared on).
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/fragment_capture.h"
#include "common/readback.h"
#include "gpu/graph_executor.h"
#include "method.h"
#include "trim/dyn_trim.h"
#include "trim/trim_reference.h"

namespace strata::passes {

/// Passes that write S_t's vertices (SceneGpu mesh 0) before the frame classes: `build`
/// adds them (importing what they own), `bind` binds what they imported.
struct DynVertexSource {
  std::function<void(graph::Graph&, const SceneGpu&, const SceneGpu::Handles&)> build;
  std::function<void(gpu::GraphExecutor&)> bind;
};

struct DynFrameResult {
  std::vector<std::array<uint32_t, 2>> picks;  // (pick, flags) per pixel
  ImageRGBA8 image;
  CaptureStats stats;
  double gpuMs = 0.0;           // the whole graph
  uint32_t geometryPasses = 0;  // geometry passes the capture ran (peeling), 0 for single-pass captures
  std::vector<gpu::PassTiming> passes;
};

class DynTrimRunner {
 public:
  /// Throws InputError naming the method when it has no dynamic trim variant (no lists). The
  /// peeling variants trimdyn_f2b / trimdyn_dual build their own walk instead of capture +
  /// trimdyn resolve (PeelMethod::buildDynTrim, passes/peel/variants/trimdyn.cpp).
  DynTrimRunner(gpu::Context& ctx, const SceneGpu& scene, DynTrimState& state, const std::string& method,
                const MethodParams& params, DynVertexSource source = {});
  void rebuild();
  DynFrameResult run();
  const std::string& method() const { return method_; }
  VkDeviceSize bytesHeld() const;

 private:
  gpu::Context& ctx_;
  const SceneGpu& scene_;
  DynTrimState& state_;
  std::string method_;
  MethodParams params_;
  DynVertexSource source_;
  std::unique_ptr<Method> m_;
  std::unique_ptr<graph::Graph> g_;
  std::unique_ptr<Readback> readback_;
  std::unique_ptr<gpu::GraphExecutor> ex_;
  ResolveOutputs out_;
};

/// Per-pixel comparison of a GPU frame with the CPU reference: picks equal where neither is
/// flagged overflow, flags equal everywhere.
struct DynCompare {
  uint64_t pixels = 0, exact = 0, wrong = 0, flagged = 0, violations = 0, shown = 0;
};
DynCompare compareDynTrim(const std::vector<std::array<uint32_t, 2>>& gpu, const std::vector<TrimPixel>& cpu);

}  // namespace strata::passes
