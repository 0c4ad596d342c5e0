#include "trim/dyn_run.h"

#include <cstring>

#include "core/error.h"
#include "peel/peel.h"
#include "trim/trim_reference.h"

namespace strata::passes {

DynTrimRunner::DynTrimRunner(gpu::Context& ctx, const SceneGpu& scene, DynTrimState& state, const std::string& method,
                             const MethodParams& params, DynVertexSource source)
    : ctx_(ctx), scene_(scene), state_(state), method_(method), params_(params), source_(std::move(source)) {
  rebuild();
}

void DynTrimRunner::rebuild() {
  ex_.reset();
  readback_.reset();
  g_.reset();
  m_.reset();
  const MethodInfo& info = findMethod(method_);
  m_ = info.create(ctx_, params_);
  auto* capture = dynamic_cast<FragmentCapture*>(m_.get());
  auto* peel = dynamic_cast<PeelMethod*>(m_.get());
  const bool peeling = peel && peel->isDynTrim();  // trimdyn_f2b / trimdyn_dual: the dynamic rules on peeling
  if (!capture || (!peeling && (!capture->keepsFragments() || !capture->keepsPrimitiveIds())))
    throw InputError(method_,
                     "no dynamic trim variant (needs a capture that keeps fragment lists with primitive ids, or "
                     "trimdyn_f2b / trimdyn_dual)");
  m_->prepare(scene_);
  g_ = std::make_unique<graph::Graph>();
  graph::Graph& g = *g_;
  const SceneGpu::Handles sh = scene_.importInto(g);
  const DynTrimState::Handles dh = state_.importInto(g);
  if (source_.build) source_.build(g, scene_, sh);
  state_.addClassifyPass(g, sh, dh);
  if (peeling) {
    out_ = peel->buildDynTrim(g, scene_, sh, state_.paramsBuffer(), dh.state, state_.stateBytes());
  } else {
    capture->capture(g, scene_, sh);
    out_ = state_.addResolve(g, *capture, scene_, dh);
  }
  state_.addReferenceUpdatePass(g, sh, dh);
  readback_ = std::make_unique<Readback>(ctx_, g, out_.image);
  g.markOutput(out_.picks);
  g.markOutput(capture->statsBuffer);
  g.compile();
  ex_ = std::make_unique<gpu::GraphExecutor>(ctx_, g);
  scene_.bind(*ex_, sh);
  state_.bind(*ex_, dh);
  if (source_.bind) source_.bind(*ex_);
  readback_->bind(*ex_);
  ex_->record();
}

DynFrameResult DynTrimRunner::run() {
  DynFrameResult r;
  r.passes = ex_->run();
  for (const auto& t : r.passes) r.gpuMs += t.gpuMs;
  const auto bytes = ex_->transientBuffer(out_.picks).download();
  r.picks.resize(bytes.size() / 8);
  std::memcpy(r.picks.data(), bytes.data(), r.picks.size() * 8);
  r.image = readback_->image();
  r.stats = dynamic_cast<FragmentCapture&>(*m_).stats(*ex_);
  r.geometryPasses = dynamic_cast<FragmentCapture&>(*m_).geometryPassesRun(r.stats);
  return r;
}

VkDeviceSize DynTrimRunner::bytesHeld() const { return ex_->transientBytes() + m_->ownBytes() + state_.bytesHeld(); }

DynCompare compareDynTrim(const std::vector<std::array<uint32_t, 2>>& gpu, const std::vector<TrimPixel>& cpu) {
  DynCompare c;
  c.pixels = gpu.size();
  for (size_t p = 0; p < gpu.size() && p < cpu.size(); ++p) {
    const auto [pick, flags] = gpu[p];
    const bool flagged = (flags & kTrimFlagOverflow) != 0;
    c.flagged += flagged ? 1 : 0;
    c.violations += (flags & kTrimFlagViolation) ? 1 : 0;
    c.shown += pick != kTrimPickNone ? 1 : 0;
    const bool same = flags == cpu[p].flags && (flagged || pick == cpu[p].pick);
    (same ? c.exact : c.wrong) += 1;
  }
  return c;
}

}  // namespace strata::passes
