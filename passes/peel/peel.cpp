#include "peel/peel.h"

#include <algorithm>
#include <array>
#include <cstring>

#include "core/error.h"
#include "gpu/graph_executor.h"
#include "gpu/vk_check.h"
#include "peel/trim_peel.h"
#include "trim/trim_setup.h"

namespace strata::passes {

using graph::Access;

namespace {

constexpr uint32_t kPredicateBase = 4;  // peel_state.glsl
constexpr uint32_t kNone = 0xffffffffu;

const char* variantName(PeelVariant v) {
  switch (v) {
    case PeelVariant::F2b:
      return "f2b";
    case PeelVariant::Dual:
      return "dual";
    case PeelVariant::Bun:
      return "bun";
    case PeelVariant::F2b2p:
      return "f2b_2p";
    case PeelVariant::F2b3p:
      return "f2b_3p";
    case PeelVariant::Dual2p:
      return "dual_2p";
    case PeelVariant::F2bLl:
      return "f2b_ll";
    case PeelVariant::DualLl:
      return "dual_ll";
    case PeelVariant::BunLl:
      return "bun_ll";
    case PeelVariant::F2bFp:
      return "f2b_fp";
    case PeelVariant::DualFp:
      return "dual_fp";
    case PeelVariant::F2bKb:
      return "f2b_kb";
    case PeelVariant::TrimF2b:
      return "trim_f2b";
    case PeelVariant::TrimDual:
      return "trim_dual";
    case PeelVariant::Trim2pass:
      return "trim_2pass";
  }
  return "?";
}

enum class ZMode { None, Less, Equal };

// The 12 triangles of an axis-aligned box, as 36 vertices.
void appendBox(std::vector<float>& out, glm::vec3 lo, glm::vec3 hi) {
  const glm::vec3 c[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                          {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
  const int faces[6][4] = {{0, 1, 2, 3}, {5, 4, 7, 6}, {4, 0, 3, 7}, {1, 5, 6, 2}, {3, 2, 6, 7}, {4, 5, 1, 0}};
  for (const auto& f : faces)
    for (int i : {f[0], f[1], f[2], f[0], f[2], f[3]}) out.insert(out.end(), {c[i].x, c[i].y, c[i].z});
}

}  // namespace

PeelMethod::Shape PeelMethod::shapeOf(PeelVariant v) {
  switch (v) {
    case PeelVariant::F2b:
      return {true, 0, 1, true, true};
    case PeelVariant::F2bLl:
    case PeelVariant::F2bFp:
    case PeelVariant::F2bKb:
      return {true, 0, 2, true, true};
    case PeelVariant::F2b3p:
      return {true, 0, 3, true, true};
    case PeelVariant::F2b2p:
    case PeelVariant::Dual2p:
      return {false, 1, 2, false, true};
    case PeelVariant::Dual:
    case PeelVariant::DualLl:
    case PeelVariant::DualFp:
      return {false, 1, 1, false, true};
    case PeelVariant::Bun:
      return {false, 1, 2, false, false};
    case PeelVariant::BunLl:
      return {false, 1, 1, false, false};
    case PeelVariant::TrimF2b:
    case PeelVariant::TrimDual:
    case PeelVariant::Trim2pass:  // one "iteration": Alg. 8.10 after the classification
      return {false, 1, 1, false, true, 1};
  }
  return {};
}

PeelMethod::PeelMethod(gpu::Context& ctx, const MethodParams& p, PeelVariant v)
    : FragmentCapture(ctx, variantName(v), p), variant_(v), shape_(shapeOf(v)) {
  if (p.maxPasses == 0 || p.maxPasses > 1024) throw InputError("--max-passes", "must be in 1..1024");
  if (shape_.loop) {
    const uint32_t least = shape_.initPasses + shape_.perIteration + shape_.finalPasses;
    if (p.maxPasses < least)
      throw InputError("--max-passes", name_ + " needs at least " + std::to_string(least) + " geometry passes (got " +
                                           std::to_string(p.maxPasses) + ")");
    maxIterations_ = (p.maxPasses - shape_.initPasses - shape_.finalPasses) / shape_.perIteration;
    if (v == PeelVariant::Trim2pass) maxIterations_ = 1;
  }
  trim_ = v == PeelVariant::TrimF2b || v == PeelVariant::TrimDual || v == PeelVariant::Trim2pass;
  if (v == PeelVariant::Bun || v == PeelVariant::BunLl) {
    buckets_ = p.buckets ? p.buckets : (v == PeelVariant::Bun ? 8u : 5u);
    if (buckets_ > 64) throw InputError("--buckets", "must be in 1..64");
  }
  const bool arrays = v == PeelVariant::F2bFp || v == PeelVariant::DualFp || v == PeelVariant::F2bKb;
  if (arrays) {
    if (p.coplanarSlots == 0 || p.coplanarSlots > 64) throw InputError("--coplanar-slots", "must be in 1..64");
    arrayLength_ = p.coplanarSlots;
  }
  switch (v) {
    case PeelVariant::F2b2p:
    case PeelVariant::F2b3p:
    case PeelVariant::Dual:
      slotFragments_ = 2;
      break;
    case PeelVariant::Dual2p:
      slotFragments_ = 4;
      break;
    case PeelVariant::F2bFp:
    case PeelVariant::F2bKb:
      slotFragments_ = arrayLength_;
      break;
    case PeelVariant::DualFp:
      slotFragments_ = 2 * arrayLength_;
      break;
    default:
      slotFragments_ = 0;
  }
  composite_ = p.peelComposite;
  if (composite_ && v == PeelVariant::BunLl)
    throw InputError("--peel-composite", "bun_ll sorts its buckets after the store: it has no pass to composite in");
  if (composite_ && p.effect != "oit")
    throw InputError("--peel-composite", "composites transparency only; effect '" + p.effect +
                                             "' needs the kept layers (drop --peel-composite)");
  if (trim_ && p.effect.rfind("trim", 0) != 0)
    throw InputError("--effect", name_ + " renders the trim of the scene: use --effect trim:parity|positive|border");
  if (composite_ && trim_) throw InputError("--peel-composite", name_ + " trims: it has no layers to composite");
  stateWords_ = trim_ ? 28 : (v == PeelVariant::Bun ? 2 + 3 * buckets_ : 16) + (composite_ ? 8 : 0);
  if (p.culling && !shape_.zbuffer)
    throw InputError("--culling", name_ +
                                      " does not cull: geometry culling (6.4) needs the Z-buffer variants' last peeled "
                                      "depth (f2b, f2b_3p, f2b_ll, f2b_fp, f2b_kb)");
  culling_ = p.culling;
  if (culling_ && !ctx.features().conditionalRendering)
    throw InputError("--culling", "needs the conditionalRendering feature, which this device lacks");
  storageSpec_.set(10, buckets_)
      .set(11, stateWords_)
      .set(12, std::max(slotFragments_, 1u))
      .set(13, std::max(arrayLength_, 1u))
      .set(14, composite_ ? 1u : 0u)
      .set(15, v == PeelVariant::Bun ? 1u : 0u);
  fetchName_ = v == PeelVariant::BunLl ? "bun_ll" : v == PeelVariant::Bun ? "bun" : "ab_linked";
  claimsAll_ = true;  // every method here claims all fragments; what it loses is counted
  const bool image = v == PeelVariant::F2b;
  imageLayout_ = std::make_unique<gpu::DescriptorSetLayout>(
      ctx, image ? std::vector<gpu::Binding>{{0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT}}
                 : std::vector<gpu::Binding>{});
  stepLayout_ = std::make_unique<gpu::PipelineLayout>(
      ctx, std::vector<VkDescriptorSetLayout>{imageLayout_->handle(), storageLayout_.handle()}, 16,
      VK_SHADER_STAGE_COMPUTE_BIT);
  if (culling_) {
    cullLayout_ = std::make_unique<gpu::DescriptorSetLayout>(
        ctx, std::vector<gpu::Binding>{{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                                       {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                                       {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT}});
    cullCombineLayout_ = std::make_unique<gpu::PipelineLayout>(
        ctx, std::vector<VkDescriptorSetLayout>{cullLayout_->handle(), storageLayout_.handle()}, 8,
        VK_SHADER_STAGE_COMPUTE_BIT);
  }
}

PeelMethod::~PeelMethod() {
  if (boxPool_) vkDestroyQueryPool(ctx_.device(), boxPool_, nullptr);
}

uint32_t PeelMethod::geometryPassesRun(const CaptureStats& s) const {
  if (!shape_.loop) return shape_.initPasses + shape_.perIteration;
  uint32_t iterations = std::min(s.iterationsPeeled + (shape_.terminalIteration ? 1u : 0u), maxIterations_);
  if (!ctx_.features().conditionalRendering) iterations = maxIterations_;  // no GPU-side termination
  return shape_.initPasses + shape_.perIteration * iterations + shape_.finalPasses;
}

uint64_t PeelMethod::bytesNeeded(uint64_t, uint32_t w, uint32_t h) const {
  // What the method itself needs per pixel (state words and extraction slots, the Z-buffer
  // and F2B's colour target), without the layers kept for the effects and the check.
  const uint64_t pixels = uint64_t(w) * h;
  uint64_t perPixel = uint64_t(stateWords_) * 4 + uint64_t(slotFragments_) * 16;
  if (variant_ == PeelVariant::Bun) perPixel += uint64_t(buckets_) * 2 * 16;  // its slots
  if (shape_.zbuffer) perPixel += 4;
  if (variant_ == PeelVariant::F2b) perPixel += 16;
  return pixels * perPixel;
}

void PeelMethod::capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) {
  const uint32_t w = scene.width(), ht = scene.height();
  const uint64_t pixels = uint64_t(w) * ht;
  // The kept layers' pool; in composite mode only the LL variants need one, for one
  // iteration's fragments at a time (emptied by the step, reset before the next iteration).
  const bool ll = variant_ == PeelVariant::F2bLl || variant_ == PeelVariant::DualLl;
  // BUN keeps its 2 x buckets slots per pixel in the pool (no list).
  const uint64_t capacity = variant_ == PeelVariant::Bun ? pixels * 2 * buckets_
                            : (composite_ && !ll) || trim_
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
  const bool bunLl = variant_ == PeelVariant::BunLl;
  pixelWords = g.createBuffer(name_ + ".heads", {checked("list heads", pixels * 4 * (bunLl ? buckets_ : 1))});
  linkWords = g.createBuffer(name_ + ".next", {checked("node links", capacity * 4)});
  createNodes(g, name_ + ".nodes", capacity);
  sharedCounters = g.createBuffer(name_ + ".counters", {uint64_t(kPredicateBase + maxIterations_ + 2 + buckets_) * 4});
  lockWords = g.createBuffer(name_ + ".state", {checked("per-pixel state", pixels * stateWords_ * 4)});
  fillWords =
      g.createBuffer(name_ + ".slots", {checked("extraction slots", pixels * std::max(slotFragments_, 1u) * 16)});
  createStats(g);
  std::vector<std::pair<graph::BufferHandle, uint32_t>> fills = {
      {pixelWords, kNone}, {sharedCounters, 0u}, {fillWords, 0u}, {statsBuffer, 0u}};
  if (variant_ == PeelVariant::Bun) fills.push_back({nodes, 0u});  // empty slots: primitive id 0

  // Culling: one box per draw, cullable unless it reaches outside the depth range (a box
  // clipped by the near or far plane has no complete back faces to test).
  objects_ = static_cast<uint32_t>(scene.draws().size());
  if (culling_) {
    std::vector<float> boxes;
    std::vector<uint32_t> cullable;
    for (uint32_t d = 0; d < objects_; ++d) {
      auto [lo, hi] = scene.drawBounds(d);
      const glm::vec3 pad = (hi - lo) * 1e-3f + glm::vec3(1e-5f);  // conservative by a hair
      lo -= pad;
      hi += pad;
      appendBox(boxes, lo, hi);
      bool inside = true;
      for (int c = 0; c < 8; ++c) {
        const glm::vec4 q =
            scene.viewProj() * glm::vec4(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z, 1);
        inside = inside && q.w > 0 && q.z >= 0 && q.z <= q.w;
      }
      // Testing a box costs about what drawing 12 triangles does: objects with no more
      // triangles than their box are drawn, never tested.
      const bool worthIt = scene.draws()[d].indexCount / 3 > 12;
      cullable.push_back(inside && worthIt ? 1u : 0u);
    }
    boxes_ =
        std::make_unique<gpu::Buffer>(ctx_,
                                      gpu::BufferInfo{name_ + ".boxes", boxes.size() * 4,
                                                      VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, gpu::MemoryKind::HostVisible},
                                      &own_);
    boxes_->upload(boxes.data(), boxes.size() * 4);
    cullable_ =
        std::make_unique<gpu::Buffer>(ctx_,
                                      gpu::BufferInfo{name_ + ".cullable", cullable.size() * 4,
                                                      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryKind::HostVisible},
                                      &own_);
    cullable_->upload(cullable.data(), cullable.size() * 4);
    cullableHost_ = cullable;
    if (!boxPool_) {
      VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
      qi.queryType = VK_QUERY_TYPE_OCCLUSION;
      qi.queryCount = objects_;
      VK_CHECK(vkCreateQueryPool(ctx_.device(), &qi, nullptr, &boxPool_));
    }
    objectPredicates_ = g.createBuffer(name_ + ".object_predicates", {uint64_t(objects_) * 4});
    boxResults_ = g.createBuffer(name_ + ".box_samples", {uint64_t(objects_) * 4});
    fills.push_back({objectPredicates_, 1u});
    fills.push_back({boxResults_, 0u});
  }
  addClearPass(g, name_ + ".clear", fills);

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
    storageSpec_.set(20, static_cast<uint32_t>(trimRule_))
        .set(21, static_cast<uint32_t>(c.mode))
        .set(22, c.cap ? 1u : 0u)
        .set(23, classify ? 1u : 0u)
        .set(24, bits(c.a))
        .set(25, bits(c.b))
        .set(26, bits(c.c));
  }

  // Pipelines.
  auto geometry = [&](const std::string& frag, ZMode z, bool colour) {
    gpu::GraphicsPipelineDesc d;
    d.vertexShader = "zbuffer.vert";
    d.fragmentShader = (frag.rfind("trim_", 0) == 0 ? "" : "peel_") + frag + ".frag";
    d.fragmentSpec = storageSpec_;
    d.layout = geometryLayout_.handle();
    if (colour) d.colorFormats = {VK_FORMAT_R32G32B32A32_UINT};
    d.depthFormat = z == ZMode::None ? VK_FORMAT_UNDEFINED : VK_FORMAT_D32_SFLOAT;
    d.depthTest = z != ZMode::None;
    d.depthWrite = z == ZMode::Less;
    d.depthCompare = z == ZMode::Equal ? VK_COMPARE_OP_EQUAL : VK_COMPARE_OP_LESS;
    d.vertexStride = SceneGpu::kVertexStride;
    d.attributes = {{0, VK_FORMAT_R32G32B32_SFLOAT, 0}, {1, VK_FORMAT_R32G32B32_SFLOAT, 12}};
    pipelines_.push_back(std::make_unique<gpu::Pipeline>(ctx_, d));
    return pipelines_.back()->handle();
  };
  auto step = [&](const std::string& s) {
    const std::string shader = trim_ ? "trim_step_" + s + ".comp" : "peel_step_" + s + ".comp";
    pipelines_.push_back(std::make_unique<gpu::Pipeline>(ctx_, shader, stepLayout_->handle(), storageSpec_));
    return pipelines_.back()->handle();
  };
  struct GeometryPass {
    VkPipeline pipeline;
    ZMode z;
  };
  // Geometry passes before the loop, of one iteration, and after the loop.
  std::vector<GeometryPass> init, iteration, final;
  VkPipeline initStep = VK_NULL_HANDLE, iterationStep = VK_NULL_HANDLE;
  const VkPipeline reset = step("reset");
  switch (variant_) {
    case PeelVariant::TrimF2b:
    case PeelVariant::TrimDual: {
      // 8.1.2: the nearest layer (DUAL: and the farthest) and the pixel's whole count, then
      // one (DUAL: two) layer(s) counted per iteration until every pixel has its answer.
      const bool dual = variant_ == PeelVariant::TrimDual;
      init = {{geometry(dual ? "trim_init_dual" : "trim_init", ZMode::None, false), ZMode::None}};
      initStep = step(dual ? "init_dual" : "init");
      iteration = {{geometry(dual ? "trim_layer_dual" : "trim_layer", ZMode::None, false), ZMode::None}};
      iterationStep = step("walk");
      break;
    }
    case PeelVariant::Trim2pass:
      // Alg. 8.9 (index at the clip depth, classification), then Alg. 8.10 (the closest
      // fragment behind it), as the loop's single iteration.
      init = {{geometry("trim_index", ZMode::None, false), ZMode::None}};
      initStep = step("classify");
      iteration = {{geometry("trim_closest", ZMode::None, false), ZMode::None}};
      iterationStep = step("closest");
      break;
    case PeelVariant::F2b:
      iteration = {{geometry("f2b", ZMode::Less, true), ZMode::Less}};
      iterationStep = step("f2b");
      break;
    case PeelVariant::F2bLl:
    case PeelVariant::F2bFp:
    case PeelVariant::F2bKb: {
      const char* eq = variant_ == PeelVariant::F2bLl   ? "equal_ll"
                       : variant_ == PeelVariant::F2bFp ? "equal_fp"
                                                        : "equal_kb";
      iteration = {{geometry("depth", ZMode::Less, false), ZMode::Less},
                   {geometry(eq, ZMode::Equal, false), ZMode::Equal}};
      iterationStep = step(variant_ == PeelVariant::F2bLl ? "ll" : variant_ == PeelVariant::F2bFp ? "fp" : "kb");
      break;
    }
    case PeelVariant::F2b3p:
      iteration = {{geometry("depth", ZMode::Less, false), ZMode::Less},
                   {geometry("equal_count", ZMode::Equal, false), ZMode::Equal},
                   {geometry("equal_extract", ZMode::Equal, false), ZMode::Equal}};
      iterationStep = step("3p");
      break;
    case PeelVariant::F2b2p:
      init = {{geometry("init_min", ZMode::None, false), ZMode::None}};
      initStep = step("init");
      iteration = {{geometry("count_2p", ZMode::None, false), ZMode::None},
                   {geometry("extract_2p", ZMode::None, false), ZMode::None}};
      iterationStep = step("2p");
      break;
    case PeelVariant::Dual2p:
      init = {{geometry("init_minmax", ZMode::None, false), ZMode::None}};
      initStep = step("init");
      iteration = {{geometry("count_2p_dual", ZMode::None, false), ZMode::None},
                   {geometry("extract_2p_dual", ZMode::None, false), ZMode::None}};
      iterationStep = step("dual_2p");
      break;
    case PeelVariant::Dual:
    case PeelVariant::DualLl:
    case PeelVariant::DualFp: {
      const char* s = variant_ == PeelVariant::Dual ? "dual" : variant_ == PeelVariant::DualLl ? "dual_ll" : "dual_fp";
      init = {{geometry("init_minmax", ZMode::None, false), ZMode::None}};
      initStep = step("init");
      iteration = {{geometry(s, ZMode::None, false), ZMode::None}};
      iterationStep = step(s);
      break;
    }
    case PeelVariant::Bun:
      init = {{geometry("init_minmax", ZMode::None, false), ZMode::None},
              {geometry("bun_keys", ZMode::None, false), ZMode::None},
              {geometry("bun_payload", ZMode::None, false), ZMode::None}};
      initStep = step("bun");
      break;
    case PeelVariant::BunLl:
      init = {{geometry("init_minmax", ZMode::None, false), ZMode::None},
              {geometry("bun_ll", ZMode::None, false), ZMode::None}};
      break;
  }
  if (trim_) final = {{geometry("trim_shade", ZMode::None, false), ZMode::None}};
  VkPipeline boxPipeline = VK_NULL_HANDLE, combine = VK_NULL_HANDLE;
  if (culling_) {
    gpu::GraphicsPipelineDesc d;
    d.vertexShader = "peel_box.vert";
    d.fragmentShader = "peel_box.frag";
    d.layout = geometryLayout_.handle();
    d.depthFormat = VK_FORMAT_D32_SFLOAT;
    d.depthTest = true;
    d.depthWrite = false;
    d.depthCompare = VK_COMPARE_OP_GREATER_OR_EQUAL;
    d.vertexStride = 12;
    d.attributes = {{0, VK_FORMAT_R32G32B32_SFLOAT, 0}};
    pipelines_.push_back(std::make_unique<gpu::Pipeline>(ctx_, d));
    boxPipeline = pipelines_.back()->handle();
    pipelines_.push_back(
        std::make_unique<gpu::Pipeline>(ctx_, "peel_cull_combine.comp", cullCombineLayout_->handle(), storageSpec_));
    combine = pipelines_.back()->handle();
  }

  struct Data {
    graph::ImageHandle target, depth;
  };
  const bool conditional = ctx_.features().conditionalRendering;
  const bool colourTarget = variant_ == PeelVariant::F2b;
  const bool zbuffer = shape_.zbuffer;
  g.addPass<Data>(
      name_ + ".peel",
      [&](graph::PassBuilder& b, Data& data) {
        scene.declareReads(b, h);
        if (colourTarget)
          data.target = b.write(b.createImage(name_ + ".peeled", {w, ht, VK_FORMAT_R32G32B32A32_UINT}),
                                Access::ColorAttachmentStorageGeneral);
        if (zbuffer)
          data.depth =
              b.write(b.createImage(name_ + ".depth", {w, ht, VK_FORMAT_D32_SFLOAT}), Access::DepthAttachmentWrite);
        std::vector<Use> uses = {
            {pixelWords, Access::StorageReadWriteCompute}, {linkWords, Access::StorageReadWriteCompute},
            {nodes, Access::StorageReadWriteCompute},      {lockWords, Access::StorageReadWriteCompute},
            {fillWords, Access::StorageReadWriteCompute},  {sharedCounters, Access::StoragePredicateCompute}};
        if (culling_) {
          uses.push_back({objectPredicates_, Access::StoragePredicateCompute});
          uses.push_back({boxResults_, Access::StorageReadWriteCompute});
        }
        declareUses(b, uses, Access::StorageReadWriteCompute);
      },
      [this, &scene, init, iteration, final, initStep, iterationStep, reset, boxPipeline, combine, conditional,
       colourTarget, w, ht, pixels, ll](const Data& data, graph::PassContext& pc) {
        auto& vk = gpu::vulkan(pc);
        const VkCommandBuffer cmd = pc.cmd();
        const VkDescriptorSet geo[2] = {vk.allocateSet(sceneLayout_), vk.allocateSet(storageLayout_)};
        scene.writeDescriptors(ctx_, geo[0]);
        writeStorage(ctx_, geo[1], pc);
        const VkDescriptorSet stepSets[2] = {vk.allocateSet(*imageLayout_), geo[1]};
        if (colourTarget) gpu::DescriptorWriter().storageImage(0, pc.view(data.target)).update(ctx_, stepSets[0]);
        VkDescriptorSet cullSets[2] = {VK_NULL_HANDLE, geo[1]};
        VkBuffer predicates = VK_NULL_HANDLE;
        if (culling_) {
          cullSets[0] = vk.allocateSet(*cullLayout_);
          gpu::DescriptorWriter()
              .buffer(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(boxResults_))
              .buffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(objectPredicates_))
              .buffer(2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cullable_->handle())
              .update(ctx_, cullSets[0]);
          predicates = pc.buffer(objectPredicates_);
        }
        const uint32_t groups = static_cast<uint32_t>((pixels + 63) / 64);
        auto dispatchStep = [&](VkPipeline pipeline, uint32_t iter) {
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
          vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, stepLayout_->handle(), 0, 2, stepSets, 0,
                                  nullptr);
          const uint32_t push[4] = {w, ht, iter, maxIterations_};
          vkCmdPushConstants(cmd, stepLayout_->handle(), VK_SHADER_STAGE_COMPUTE_BIT, 0, 16, push);
          vkCmdDispatch(cmd, groups, 1, 1);
        };
        auto drawPass = [&](const GeometryPass& gp, bool first, bool perObject) {
          if (colourTarget) {
            const VkClearColorValue empty{};  // primitive id 0: no fragment
            beginColorDepthRendering(cmd, pc.view(data.target), VK_IMAGE_LAYOUT_GENERAL, pc.view(data.depth), w, ht,
                                     empty, culling_);  // culling tests boxes against this depth
          } else if (gp.z != ZMode::None) {
            beginDepthRendering(cmd, pc.view(data.depth), w, ht, first);
          } else {
            beginNoAttachments(cmd, w, ht);
          }
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, gp.pipeline);
          vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, geometryLayout_.handle(), 0, 2, geo, 0,
                                  nullptr);
          recordScene(cmd, scene, perObject, predicates);
          vkCmdEndRendering(cmd);
          gpu::fullMemoryBarrier(cmd);
        };
        auto beginPredicate = [&](VkBuffer buffer, uint64_t offset) {
          VkConditionalRenderingBeginInfoEXT ci{VK_STRUCTURE_TYPE_CONDITIONAL_RENDERING_BEGIN_INFO_EXT};
          ci.buffer = buffer;
          ci.offset = offset;
          ctx_.cmdBeginConditionalRendering(cmd, &ci);
        };

        // The graph orders whole passes; inside this node every step reads what the one before
        // wrote, so each is followed by a full memory barrier.
        dispatchStep(reset, 0);
        gpu::fullMemoryBarrier(cmd);
        for (size_t i = 0; i < init.size(); ++i) drawPass(init[i], i == 0, false);
        if (initStep) {
          dispatchStep(initStep, shape_.loop ? kNone : 0u);  // the loop's: iteration "-1" sets predicate 0
          gpu::fullMemoryBarrier(cmd);
        }
        for (uint32_t i = 0; shape_.loop && i < maxIterations_; ++i) {
          // Iteration i runs only if pixels are left to peel (predicate word i); the Z-buffer
          // variants always run their first iteration.
          const bool predicated = conditional && (i > 0 || !shape_.zbuffer);
          const uint64_t word = uint64_t(kPredicateBase + i) * 4;
          if (composite_ && ll && i > 0) {  // the pool starts empty for this iteration's layer
            vkCmdFillBuffer(cmd, pc.buffer(sharedCounters), 0, 12, 0);
            gpu::fullMemoryBarrier(cmd);
          }
          // With culling, each object's draws carry their own predicate (which includes the
          // iteration's): conditional rendering does not nest.
          if (predicated && !culling_) beginPredicate(pc.buffer(sharedCounters), word);
          for (size_t j = 0; j < iteration.size(); ++j) drawPass(iteration[j], j == 0, culling_);
          if (predicated && culling_) beginPredicate(pc.buffer(sharedCounters), word);
          dispatchStep(iterationStep, i);
          if (predicated) ctx_.cmdEndConditionalRendering(cmd);
          gpu::fullMemoryBarrier(cmd);
          if (culling_ && i + 1 < maxIterations_) {
            // 6.4: the boxes of the objects still drawn, tested against the peeled depth.
            vkCmdResetQueryPool(cmd, boxPool_, 0, objects_);
            beginDepthRendering(cmd, pc.view(data.depth), w, ht, false);  // the depth just peeled
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, boxPipeline);
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, geometryLayout_.handle(), 0, 2, geo, 0,
                                    nullptr);
            const VkDeviceSize zero = 0;
            const VkBuffer vb = boxes_->handle();
            vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &zero);
            for (uint32_t o = 0; o < objects_; ++o) {
              // Every query is begun and ended (the copy waits on all of them); only the
              // cullable objects' boxes are drawn, and only while the object is.
              vkCmdBeginQuery(cmd, boxPool_, o, 0);
              if (cullableHost_[o]) {
                beginPredicate(predicates, uint64_t(o) * 4);
                vkCmdDraw(cmd, 36, 1, o * 36, 0);
                ctx_.cmdEndConditionalRendering(cmd);
              }
              vkCmdEndQuery(cmd, boxPool_, o);
            }
            vkCmdEndRendering(cmd);
            vkCmdCopyQueryPoolResults(cmd, boxPool_, 0, objects_, pc.buffer(boxResults_), 0, 4,
                                      VK_QUERY_RESULT_WAIT_BIT);
            gpu::fullMemoryBarrier(cmd);
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, combine);
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, cullCombineLayout_->handle(), 0, 2, cullSets,
                                    0, nullptr);
            const uint32_t push[2] = {objects_, i};
            vkCmdPushConstants(cmd, cullCombineLayout_->handle(), VK_SHADER_STAGE_COMPUTE_BIT, 0, 8, push);
            vkCmdDispatch(cmd, (objects_ + 63) / 64, 1, 1);
            gpu::fullMemoryBarrier(cmd);
          }
        }
        for (const GeometryPass& gp : final) drawPass(gp, false, false);
      });
}

bool PeelMethod::buildTrim(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h, const TrimSetup& setup,
                           TrimOutputs& out) {
  if (!trim_ || setup.program.mode != TrimMode::Trim || setup.program.operandRule.size() != 1) return false;
  trimRule_ = setup.program.operandRule[0];
  trimClip_ = setup.clip;
  trimSet_ = true;
  out.image = build(g, scene, h);
  out.picks = trimPicks;
  return true;
}

graph::ImageHandle PeelMethod::build(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) {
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
      [this, &scene, pipeline, w, ht](const Data& d, graph::PassContext& pc) {
        auto& vk = gpu::vulkan(pc);
        const VkDescriptorSet sets[2] = {vk.allocateSet(resolveLayout_), vk.allocateSet(storageLayout_)};
        gpu::DescriptorWriter()
            .storageImage(0, pc.view(d.image))
            .buffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(trim_ ? trimPicks : statsBuffer))
            .update(ctx_, sets[0]);
        writeStorage(ctx_, sets[1], pc);
        const VkCommandBuffer cmd = pc.cmd();
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, resolveLayoutPipe_.handle(), 0, 2, sets, 0,
                                nullptr);
        struct {
          glm::vec4 background;
          uint32_t width, height, layer, pad;
        } push{scene.background(), w, ht, 0, 0};
        vkCmdPushConstants(cmd, resolveLayoutPipe_.handle(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
        vkCmdDispatch(cmd, (w + 7) / 8, (ht + 7) / 8, 1);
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
