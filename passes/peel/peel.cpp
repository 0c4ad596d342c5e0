#include "peel/peel.h"

#include "abi/storage_abi.h"

#include <algorithm>
#include <cstring>

#include "core/error.h"
#include "core/parameter_error.h"
#include "gpu/graph_executor.h"
#include "peel/trim_peel.h"
#include "trim/trim_setup.h"

namespace strata::passes {

using graph::Access;

PeelMethod::PeelMethod(gpu::Context& ctx, const MethodParams& p, PeelVariant v)
    : FragmentCapture(ctx, peelRow(v).name, p), row_(peelRow(v)), variant_(v) {
  if (p.maxPasses == 0 || p.maxPasses > 1024) throw ParameterError("MethodParams::maxPasses", "must be in 1..1024");
  layout_.slotFragments = row_.slotFragments;
  if (row_.configure) row_.configure(p, layout_);
  trim_ = layout_.trim;
  if (loops()) {
    const uint32_t least = static_cast<uint32_t>(row_.init.size() + row_.iteration.size() + row_.final.size());
    if (p.maxPasses < least)
      throw ParameterError("MethodParams::maxPasses", name_ + " needs at least " + std::to_string(least) +
                                                          " geometry passes (got " + std::to_string(p.maxPasses) + ")");
    maxIterations_ =
        (p.maxPasses - static_cast<uint32_t>(row_.init.size() + row_.final.size())) / geometryPassesPerIteration();
    if (layout_.maxIterations) maxIterations_ = std::min(maxIterations_, layout_.maxIterations);
  }
  composite_ = p.peelComposite;
  if (composite_ && p.effect != "oit")
    throw ParameterError("MethodParams::peelComposite", "composites transparency only; effect '" + p.effect +
                                                            "' needs the kept layers (drop --peel-composite)");
  layout_.stateWords += composite_ ? 8 : 0;
  if (p.culling && !row_.caps.culls)
    throw ParameterError("MethodParams::culling",
                         name_ + " does not cull: geometry culling (6.4) needs the Z-buffer variants' last " +
                             "peeled depth (" + cullingVariantNames() + ")");
  culling_ = p.culling;
  if (culling_ && !ctx.features().conditionalRendering)
    throw ParameterError("MethodParams::culling", "needs the conditionalRendering feature, which this device lacks");
  storageSpec_.set(abi::kSpecBuckets, layout_.buckets)
      .set(abi::kSpecStateWords, layout_.stateWords)
      .set(abi::kSpecSlotFragments, std::max(layout_.slotFragments, 1u))
      .set(abi::kSpecArrayLength, std::max(layout_.arrayLength, 1u))
      .set(abi::kSpecComposite, composite_ ? 1u : 0u)
      .set(abi::kSpecBunLayout, layout_.bunLayout ? 1u : 0u);
  fetchName_ = layout_.fetch;
  claimsAll_ = true;  // every method here claims all fragments; what it loses is counted
  // F2B: the step reads the layer target and writes the last layer's depth image, which the
  // next geometry pass reads through set 2 (kSetPeelLast) of its own pipeline layout.
  imageLayout_ = std::make_unique<gpu::DescriptorSetLayout>(
      ctx, row_.colourTarget ? std::vector<gpu::Binding>{{abi::kBindingPeeledImage, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
                                                          VK_SHADER_STAGE_COMPUTE_BIT},
                                                         {abi::kBindingPeelLastImage, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
                                                          VK_SHADER_STAGE_COMPUTE_BIT}}
                             : std::vector<gpu::Binding>{});
  if (row_.colourTarget) {
    lastLayout_ = std::make_unique<gpu::DescriptorSetLayout>(
        ctx, std::vector<gpu::Binding>{
                 {abi::kBindingPeelLastImage, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_SHADER_STAGE_FRAGMENT_BIT}});
    f2bGeometryLayout_ = std::make_unique<gpu::PipelineLayout>(
        ctx, std::vector<VkDescriptorSetLayout>{sceneLayout_.handle(), storageLayout_.handle(), lastLayout_->handle()},
        static_cast<uint32_t>(sizeof(uint32_t)));
  }
  stepLayout_ = std::make_unique<gpu::PipelineLayout>(
      ctx, std::vector<VkDescriptorSetLayout>{imageLayout_->handle(), storageLayout_.handle()}, 16,
      VK_SHADER_STAGE_COMPUTE_BIT);
  if (culling_) {
    cullLayout_ = std::make_unique<gpu::DescriptorSetLayout>(
        ctx, std::vector<gpu::Binding>{
                 {abi::kBindingCullBoxSamples, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                 {abi::kBindingCullObjectPredicates, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                 {abi::kBindingCullCullable, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                 {abi::kBindingCullNextPredicates, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT}});
    cullCombineLayout_ = std::make_unique<gpu::PipelineLayout>(
        ctx, std::vector<VkDescriptorSetLayout>{cullLayout_->handle(), storageLayout_.handle()}, 8,
        VK_SHADER_STAGE_COMPUTE_BIT);
  }
}

bool PeelMethod::zbuffer() const {
  for (const PeelGeometryPass& gp : row_.iteration)
    if (gp.depth != PeelDepth::None) return true;
  return false;
}

uint32_t PeelMethod::iterationsRun(const CaptureStats& s) const {
  if (!loops()) return 0;
  // stats.iterationsPeeled: the iterations that peeled something (countPeelProgress).
  if (!ctx_.features().conditionalRendering) return maxIterations_;  // no GPU-side termination
  return std::min(s.iterationsPeeled + (row_.terminalIteration ? 1u : 0u), maxIterations_);
}

uint32_t PeelMethod::geometryPassesRun(const CaptureStats& s) const {
  const uint32_t fixed = static_cast<uint32_t>(row_.init.size() + row_.final.size());
  return fixed + geometryPassesPerIteration() * iterationsRun(s);
}

uint64_t PeelMethod::bytesNeeded(uint64_t, uint32_t w, uint32_t h) const {
  // What the method itself needs per pixel (state words and extraction slots, the Z-buffer
  // and F2B's colour target), without the layers kept for the effects and the check.
  const uint64_t pixels = uint64_t(w) * h;
  uint64_t perPixel = uint64_t(layout_.stateWords) * 4 + uint64_t(layout_.slotFragments) * 16;
  if (layout_.poolIsSlots) perPixel += uint64_t(layout_.buckets) * 2 * 16;  // BUN's slots
  if (zbuffer()) perPixel += 4;
  if (row_.colourTarget) perPixel += 16 + 4;  // the layer target, the last layer's depth
  return pixels * perPixel;
}

VkPipeline PeelMethod::stepPipeline(const std::string& shader) {
  pipelines_.push_back(std::make_unique<gpu::Pipeline>(ctx_, shader, stepLayout_->handle(), storageSpec_));
  return pipelines_.back()->handle();
}

PeelMethod::GeometryPipeline PeelMethod::geometryPipeline(const PeelGeometryPass& gp, bool firstLayer) {
  gpu::GraphicsPipelineDesc d;
  // F2B's pass reads the draw's words from flat inputs (scene_flat.vert) and the last layer's
  // depth from its own set 2.
  d.vertexShader = row_.colourTarget ? "scene_flat.vert" : "zbuffer.vert";
  std::string shader = gp.shader;
  if (firstLayer) shader = shader.substr(0, shader.rfind('.')) + "_first.frag";
  d.fragmentShader = shader;
  d.fragmentSpec = storageSpec_;
  d.layout = row_.colourTarget ? f2bGeometryLayout_->handle() : geometryLayout_.handle();
  if (row_.colourTarget) d.colorFormats = {VK_FORMAT_R32G32B32A32_UINT};
  d.depthFormat = gp.depth == PeelDepth::None ? VK_FORMAT_UNDEFINED : VK_FORMAT_D32_SFLOAT;
  d.depthTest = gp.depth != PeelDepth::None;
  d.depthWrite = gp.depth == PeelDepth::Less;
  d.depthCompare = gp.depth == PeelDepth::Equal ? VK_COMPARE_OP_EQUAL : VK_COMPARE_OP_LESS;
  d.vertexStride = SceneGpu::kVertexStride;
  d.attributes = {{0, VK_FORMAT_R32G32B32_SFLOAT, 0}, {1, VK_FORMAT_R32G32B32_SFLOAT, 12}};
  pipelines_.push_back(std::make_unique<gpu::Pipeline>(ctx_, d));
  std::string kind = gp.shader;
  kind = kind.substr(0, kind.rfind('.'));
  if (kind.rfind("peel_", 0) == 0) kind = kind.substr(5);
  return {pipelines_.back()->handle(), gp.depth, kind};
}

void PeelMethod::capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) {
  const uint32_t w = scene.width(), ht = scene.height();
  const uint64_t pixels = uint64_t(w) * ht;
  // The kept layers' pool; in composite mode only the LL variants need one, for one
  // iteration's fragments at a time (emptied by the step, reset before the next iteration).
  // BUN keeps its 2 x buckets slots per pixel in the pool (no list).
  const uint64_t capacity = layout_.poolIsSlots ? pixels * 2 * layout_.buckets
                            : (composite_ && !layout_.compositeUsesPool) || !layout_.keepsPool
                                ? 1
                                : std::max<uint64_t>(uint64_t(params_.poolPerPixel) * pixels, 1);
  setCapacity(capacity, name_, "node pool");
  const uint64_t range = gpu::Buffer::rangeBytes(ctx_, 4);
  auto checked = [&](const std::string& what, uint64_t bytes) {
    if (bytes > range)
      throw DeviceLimitError(name_ + ": " + what + " needs " + std::to_string(bytes >> 20) +
                             " MiB, more than one storage binding (maxStorageBufferRange, " +
                             std::to_string(range >> 20) + " MiB) holds at " + std::to_string(w) + "x" +
                             std::to_string(ht));
    return bytes;
  };
  pixelWords = g.createBuffer(name_ + ".heads",
                              {checked("list heads", pixels * 4 * (layout_.headsPerBucket ? layout_.buckets : 1))});
  linkWords = g.createBuffer(name_ + ".next", {checked("node links", capacity * 4)});
  createNodes(g, name_ + ".nodes", capacity);
  sharedCounters =
      g.createBuffer(name_ + ".counters", {uint64_t(kPredicateBase + maxIterations_ + 2 + layout_.buckets) * 4});
  lockWords = g.createBuffer(name_ + ".state", {checked("per-pixel state", pixels * layout_.stateWords * 4)});
  fillWords =
      layout_.dynTrim
          ? g.createBuffer(name_ + ".dyn_input", {checked("dynamic trim input", kDynInputBytes + dynStateBytes_)})
          : g.createBuffer(name_ + ".slots",
                           {checked("extraction slots", pixels * std::max(layout_.slotFragments, 1u) * 16)});
  createStats(g);
  if (zbuffer()) depth_ = g.createImage(name_ + ".depth", {w, ht, VK_FORMAT_D32_SFLOAT});
  if (row_.colourTarget) {
    target_ = g.createImage(name_ + ".peeled", {w, ht, VK_FORMAT_R32G32B32A32_UINT});
    last_ = g.createImage(name_ + ".last", {w, ht, VK_FORMAT_R32_UINT});
  }
  std::vector<std::pair<graph::BufferHandle, uint32_t>> fills = {
      {pixelWords, kNone}, {sharedCounters, 0u}, {fillWords, 0u}, {statsBuffer, 0u}};
  if (layout_.poolIsSlots) fills.push_back({nodes, 0u});  // empty slots: primitive id 0
  objects_ = static_cast<uint32_t>(scene.draws().size());
  if (culling_) setUpCulling(g, scene, fills);
  addClearPass(g, name_ + ".clear", fills);
  if (layout_.dynTrim) addDynInputPass(g);

  if (trim_) {
    // Spec constants of trim_peel_state.glsl: the rule, the clip / cap plane in window space,
    // classification only.
    const bool classify = params_.trimClassifyOnly || variant_ == PeelVariant::Trim2pass;
    if (!trimSet_) {
      trimRule_ = params_.trimRule;
      trimClip_ =
          params_.trimClip ? clipDepthOf(params_.trimPlane, scene.viewProj(), w, ht, "clip plane") : ClipDepth{};
    }
    const ClipDepth& c = trimClip_;
    auto bits = [](float f) {
      uint32_t u;
      std::memcpy(&u, &f, 4);
      return u;
    };
    storageSpec_.set(abi::kSpecTrimRule, static_cast<uint32_t>(trimRule_))
        .set(abi::kSpecTrimClip, static_cast<uint32_t>(c.mode))
        .set(abi::kSpecTrimCap, c.cap ? 1u : 0u)
        .set(abi::kSpecTrimClassify, classify ? 1u : 0u)
        .set(abi::kSpecClipA, bits(c.a))
        .set(abi::kSpecClipB, bits(c.b))
        .set(abi::kSpecClipC, bits(c.c));
  }
  addLoopPasses(g, scene, h);
}

bool PeelMethod::buildTrim(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h, const TrimSetup& setup,
                           TrimOutputs& out) {
  if (!trim_ || layout_.dynTrim || setup.program.mode != TrimMode::Trim || setup.program.operandRule.size() != 1)
    return false;
  trimRule_ = setup.program.operandRule[0];
  trimClip_ = setup.clip;
  trimSet_ = true;
  out.image = build(g, scene, h);
  out.picks = trimPicks;
  return true;
}

graph::ImageHandle PeelMethod::build(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) {
  if (layout_.dynTrim)
    throw InputError(name_, "renders the dynamic-rule trim of S_t + S_r only (strata-anim render --capture " + name_ +
                                ", passes/trim/dyn_run.h)");
  if (!composite_ && !trim_) return FragmentCapture::build(g, scene, h);
  capture(g, scene, h);
  // Composite mode: the frame from the pass-by-pass composite; trim: the image and the pick
  // buffer from the per-pixel answers (trim_output.comp).
  if (trim_) trimPicks = g.createBuffer(name_ + ".picks", {uint64_t(scene.width()) * scene.height() * 8});
  pipelines_.push_back(std::make_unique<gpu::Pipeline>(ctx_, trim_ ? "trim_output.comp" : "peel_composite.comp",
                                                       resolveLayoutPipe_.handle(), storageSpec_));
  const VkPipeline pipeline = pipelines_.back()->handle();
  const uint32_t w = scene.width(), ht = scene.height();
  struct Data {
    graph::ImageHandle image;
  };
  const Data& out = g.addPass<Data>(
      name_ + (trim_ ? ".output" : ".composite"),
      [&](graph::PassBuilder& b, Data& d) {
        b.read(lockWords, Access::StorageReadCompute);
        b.write(trim_ ? trimPicks : statsBuffer, Access::StorageReadWriteCompute);
        d.image =
            b.write(b.createImage(name_ + ".frame", {w, ht, VK_FORMAT_R8G8B8A8_UNORM}), Access::StorageWriteCompute);
      },
      [this, &scene, pipeline](const Data& d, graph::PassContext& pc) {
        auto& vk = gpu::vulkan(pc);
        const VkDescriptorSet set0 = vk.allocateSet(resolveLayout_);
        gpu::DescriptorWriter()
            .storageImage(abi::kBindingResolveImage, pc.view(d.image))
            .buffer(abi::kBindingResolvePicks, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                    pc.buffer(trim_ ? trimPicks : statsBuffer))
            .update(ctx_, set0);
        recordResolveDispatch(pc, pipeline, set0, scene.background(), scene.width(), scene.height(), 0);
      });
  return out.image;
}

void PeelMethod::recordScene(VkCommandBuffer cmd, const SceneGpu& scene, bool culled, VkBuffer objectPredicates) const {
  if (!culled || !ctx_.features().conditionalRendering) {
    scene.recordDraws(cmd, geometryLayout_.handle());
    return;
  }
  scene.bindGeometry(cmd);
  for (uint32_t d = 0; d < objects_; ++d) {
    VkConditionalRenderingBeginInfoEXT ci{VK_STRUCTURE_TYPE_CONDITIONAL_RENDERING_BEGIN_INFO_EXT};
    ci.buffer = objectPredicates;
    ci.offset = uint64_t(d) * 4;
    ctx_.cmdBeginConditionalRendering(cmd, &ci);
    scene.recordDraw(cmd, geometryLayout_.handle(), d);
    ctx_.cmdEndConditionalRendering(cmd);
  }
}

}  // namespace strata::passes
