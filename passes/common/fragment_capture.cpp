#include "common/fragment_capture.h"

#include <algorithm>
#include <cstring>

#include "common/exact_sizing.h"
#include "core/error.h"
#include "core/parameter_error.h"
#include "gpu/graph_executor.h"
#include "gpu/shader_names.h"
#include "trim/trim_setup.h"

namespace strata::passes {

using graph::Access;

const char* effectName(Effect e) {
  switch (e) {
    case Effect::Transparency:
      return "oit";
    case Effect::Layer:
      return "layer";
    case Effect::Heatmap:
      return "heat";
    case Effect::Coplanar:
      return "coplanar";
    case Effect::Digest:
      return "digest";
    case Effect::Trim:
      return "trim";
    case Effect::Csg:
      return "csg";
    case Effect::Collide:
      return "collide";
    case Effect::Over:
      return "over";
  }
  return "?";
}

namespace {
constexpr VkShaderStageFlags kStorageStages = VK_SHADER_STAGE_FRAGMENT_BIT | VK_SHADER_STAGE_COMPUTE_BIT;
std::vector<gpu::Binding> storageBindings() {
  std::vector<gpu::Binding> b;
  using namespace abi;
  for (uint32_t i : {kBindingPixelWords, kBindingNodes0, kBindingLinkWords, kBindingSharedCounters, kBindingNodes1,
                     kBindingNodes2, kBindingNodes3, kBindingStats, kBindingLockWords, kBindingFillWords})
    b.push_back({i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStorageStages});
  return b;
}
constexpr uint32_t kResolvePushBytes = 32;  // vec4 background, width, height, layer, pad
}  // namespace

FragmentCapture::FragmentCapture(gpu::Context& ctx, std::string captureName, const MethodParams& params)
    : ctx_(ctx),
      name_(std::move(captureName)),
      params_(params),
      sceneLayout_(ctx, SceneGpu::bindings(VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT)),
      storageLayout_(ctx, storageBindings()),
      emptyLayout_(ctx, {}),
      resolveLayout_(ctx,
                     {{abi::kBindingResolveImage, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT},
                      {abi::kBindingResolvePicks, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                      {abi::kBindingResolveTrimParams, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                      {abi::kBindingResolvePairs, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT}}),
      geometryLayout_(ctx, {sceneLayout_.handle(), storageLayout_.handle()}, sizeof(uint32_t)),
      computeLayout_(ctx, {emptyLayout_.handle(), storageLayout_.handle()}, 16, VK_SHADER_STAGE_COMPUTE_BIT),
      resolveLayoutPipe_(ctx, {resolveLayout_.handle(), storageLayout_.handle()}, kResolvePushBytes,
                         VK_SHADER_STAGE_COMPUTE_BIT) {
  fetchName_ = name_;
  if (params.maxResolve == 0 || params.maxResolve > 1024)
    throw ParameterError("MethodParams::maxResolve", "must be in 1..1024 (per-pixel local array of the resolve)");
}

FragmentCapture::~FragmentCapture() = default;

const graph::Graph* FragmentCapture::sizingGraph() const { return sizing_ ? &sizing_->graph() : nullptr; }

uint64_t FragmentCapture::countExact(const SceneGpu& scene, uint32_t bound) {
  sizing_ = std::make_unique<SizingGraph>(ctx_, scene);
  return sizing_->run(bound);
}

graph::ImageHandle FragmentCapture::build(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) {
  capture(g, scene, h);
  return resolve(g, scene, effectFromName(params_.effect), params_.layer).image;
}

Effect effectFromName(const std::string& name) {
  if (name == "oit") return Effect::Transparency;
  if (name == "layer") return Effect::Layer;
  if (name == "heat") return Effect::Heatmap;
  if (name == "coplanar") return Effect::Coplanar;
  if (name == "trim") return Effect::Trim;
  if (name == "csg") return Effect::Csg;
  if (name == "collide") return Effect::Collide;
  throw ParameterError(
      "MethodParams::effect",
      "unknown effect '" + name + "' (oit, layer:N, heat:N, coplanar, trim:parity|positive|border, csg, collide)");
}

graph::BufferHandle FragmentCapture::createNodes(graph::Graph& g, const std::string& name, uint64_t count) {
  rangeBytes_ = gpu::Buffer::rangeBytes(ctx_, 16);
  if (params_.bindingLimit)
    rangeBytes_ = std::min<uint64_t>(rangeBytes_, params_.bindingLimit - params_.bindingLimit % 256);
  nodeBytes_ = std::max<uint64_t>(count, 1) * 16;
  if (nodeBytes_ > kMaxNodeRanges * rangeBytes_)
    throw DeviceLimitError("node pool '" + name + "' needs " + std::to_string(nodeBytes_ >> 20) + " MiB, more than " +
                           std::to_string(kMaxNodeRanges) + " storage bindings of maxStorageBufferRange (" +
                           std::to_string(rangeBytes_ >> 20) + " MiB each) can address");
  storageSpec_.set(abi::kSpecNodesPerRange, static_cast<uint32_t>(rangeBytes_ / 16));
  // kNodeRanges (capture_storage.glsl): the ranges in use, so one-range pools skip the rest.
  storageSpec_.set(abi::kSpecNodeRanges, static_cast<uint32_t>((nodeBytes_ + rangeBytes_ - 1) / rangeBytes_));
  nodes = g.createBuffer(name, {nodeBytes_, true});
  return nodes;
}

void FragmentCapture::setCapacity(uint64_t count, const std::string& source, const std::string& what) {
  if (count >= 0xffffffffull) {
    const std::string problem =
        what + " of " + std::to_string(count) + " nodes: more than 32-bit node indices (2^32 - 1)";
    if (source.rfind("MethodParams::", 0) == 0) throw ParameterError(source, problem);  // a parameter's value
    throw InputError(source, problem);
  }
  storageSpec_.set(abi::kSpecCapacity, static_cast<uint32_t>(std::max<uint64_t>(count, 1)));
}

graph::BufferHandle FragmentCapture::createStats(graph::Graph& g) {
  statsBuffer = g.createBuffer(name_ + ".stats", {sizeof(CaptureStats)});
  return statsBuffer;
}

void FragmentCapture::writeStorage(gpu::Context& ctx, VkDescriptorSet set, graph::PassContext& pc) const {
  // Descriptor writes follow declarations: a binding gets its buffer only when the running
  // pass declared that buffer. Every other binding of the fixed set-1 layout gets a stand-in
  // the pass did declare (the stats buffer, which declareUses adds to every pass, else the
  // first declared storage buffer), so a shader can never reach a buffer behind the graph's
  // back: an undeclared binding it uses reads and writes the stand-in, and with graph checks
  // on pc.buffer() refuses any undeclared handle outright.
  const graph::BufferHandle handles[] = {pixelWords, linkWords, sharedCounters, statsBuffer, lockWords, fillWords};
  graph::BufferHandle standIn = pc.declares(statsBuffer) ? statsBuffer : graph::BufferHandle{};
  for (const graph::BufferHandle hnd : handles)
    if (!standIn.valid() && hnd.valid() && pc.declares(hnd)) standIn = hnd;
  if (!standIn.valid() && nodes.valid() && pc.declares(nodes)) standIn = nodes;
  if (!standIn.valid())
    throw Error("pass '" + pc.passName() + "' binds the capture storage but declares none of its buffers");
  auto declared = [&](graph::BufferHandle hnd) { return hnd.valid() && pc.declares(hnd); };
  gpu::DescriptorWriter w;
  const uint32_t bindings[] = {abi::kBindingPixelWords, abi::kBindingLinkWords, abi::kBindingSharedCounters,
                               abi::kBindingStats,      abi::kBindingLockWords, abi::kBindingFillWords};
  for (int i = 0; i < 6; ++i)
    w.buffer(bindings[i], VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(declared(handles[i]) ? handles[i] : standIn));
  // The node pool as ranges; ranges past its end repeat the first.
  const uint32_t nodeBindings[kMaxNodeRanges] = {abi::kBindingNodes0, abi::kBindingNodes1, abi::kBindingNodes2,
                                                 abi::kBindingNodes3};
  for (uint32_t r = 0; r < kMaxNodeRanges; ++r) {
    if (!declared(nodes)) {
      w.buffer(nodeBindings[r], VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(standIn));
      continue;
    }
    const uint64_t off = uint64_t(r) * rangeBytes_ < nodeBytes_ ? uint64_t(r) * rangeBytes_ : 0;
    w.buffer(nodeBindings[r], VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(nodes), off,
             std::min<uint64_t>(rangeBytes_, nodeBytes_ - off));
  }
  w.update(ctx, set);
}

void FragmentCapture::declareUses(graph::PassBuilder& b, const std::vector<Use>& uses, Access statsAccess) const {
  // The stats buffer is bound in every set (it stands in for unused bindings): declare it.
  bool statsDeclared = false;
  for (const Use& u : uses) {
    if (isWrite(u.access))
      b.write(u.buffer, u.access);
    else
      b.read(u.buffer, u.access);
    statsDeclared = statsDeclared || u.buffer == statsBuffer;
  }
  if (!statsDeclared) b.write(statsBuffer, statsAccess);
}

void FragmentCapture::setK(uint32_t k, uint32_t heapMode) {
  if (k == 0 || k > 1024) throw ParameterError("MethodParams::k", "k must be in 1..1024");
  keep_ = k;
  storageSpec_.set(abi::kSpecK, k).set(abi::kSpecSpinLimit, 4096u).set(abi::kSpecUseHeap, heapMode);
}

void FragmentCapture::addClearPass(graph::Graph& g, const std::string& pass,
                                   std::vector<std::pair<graph::BufferHandle, uint32_t>> fills) {
  struct Data {};
  g.addPass<Data>(
      pass,
      [&](graph::PassBuilder& b, Data&) {
        for (const auto& [buf, word] : fills) b.write(buf, Access::TransferDst);
      },
      [fills](const Data&, graph::PassContext& pc) {
        for (const auto& [buf, word] : fills) vkCmdFillBuffer(pc.cmd(), pc.buffer(buf), 0, VK_WHOLE_SIZE, word);
      });
}

void FragmentCapture::addGeometryPass(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h,
                                      const std::string& pass, const std::string& fragmentShader,
                                      std::vector<Use> uses) {
  gpu::GraphicsPipelineDesc d;
  d.vertexShader = gpu::shader("zbuffer.vert");
  d.fragmentShader = fragmentShader;
  d.fragmentSpec = storageSpec_;
  d.layout = geometryLayout_.handle();
  const graph::ImageHandle depth = depthTest_;
  d.depthTest = depth.valid();
  d.depthWrite = false;
  d.depthCompare = VK_COMPARE_OP_LESS;
  if (depth.valid()) d.depthFormat = VK_FORMAT_D32_SFLOAT;
  d.vertexStride = SceneGpu::kVertexStride;
  d.attributes = {{0, VK_FORMAT_R32G32B32_SFLOAT, 0}, {1, VK_FORMAT_R32G32B32_SFLOAT, 12}};
  pipelines_.push_back(std::make_unique<gpu::Pipeline>(ctx_, d));
  const VkPipeline pipeline = pipelines_.back()->handle();
  gpu::OcclusionQueries* query = firstGeometryPass_ ? occlusion_ : nullptr;
  firstGeometryPass_ = false;
  struct Data {};
  g.addPass<Data>(
      pass,
      [&](graph::PassBuilder& b, Data&) {
        scene.declareReads(b, h);
        declareUses(b, uses, Access::StorageReadWriteFragment);
        if (depth.valid()) b.read(depth, Access::DepthAttachmentRead);
        if (query) b.sideEffect();
      },
      [this, &scene, pipeline, query, depth](const Data&, graph::PassContext& pc) {
        auto& vk = gpu::vulkan(pc);
        const VkDescriptorSet sets[2] = {vk.allocateSet(sceneLayout_), vk.allocateSet(storageLayout_)};
        scene.writeDescriptors(ctx_, sets[0]);
        writeStorage(ctx_, sets[1], pc);
        const VkCommandBuffer cmd = pc.cmd();
        if (query) query->reset(cmd);
        if (depth.valid())
          beginDepthTestRendering(cmd, pc.view(depth), scene.width(), scene.height());
        else
          beginNoAttachments(cmd, scene.width(), scene.height());
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, geometryLayout_.handle(), 0, 2, sets, 0, nullptr);
        if (query) query->begin(cmd, "generated");
        scene.recordDraws(cmd, geometryLayout_.handle());
        if (query) query->end(cmd, "generated");
        vkCmdEndRendering(cmd);
      });
}

void FragmentCapture::addComputePass(graph::Graph& g, const std::string& pass, const std::string& shader,
                                     std::vector<Use> uses, uint32_t groups, std::vector<uint32_t> pushWords) {
  pipelines_.push_back(std::make_unique<gpu::Pipeline>(ctx_, shader, computeLayout_.handle(), storageSpec_));
  const VkPipeline pipeline = pipelines_.back()->handle();
  struct Data {};
  g.addPass<Data>(
      pass, [&](graph::PassBuilder& b, Data&) { declareUses(b, uses, Access::StorageReadWriteCompute); },
      [this, pipeline, groups, pushWords](const Data&, graph::PassContext& pc) {
        auto& vk = gpu::vulkan(pc);
        const VkDescriptorSet set = vk.allocateSet(storageLayout_);
        writeStorage(ctx_, set, pc);
        const VkCommandBuffer cmd = pc.cmd();
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, computeLayout_.handle(), 1, 1, &set, 0, nullptr);
        if (!pushWords.empty())
          vkCmdPushConstants(cmd, computeLayout_.handle(), VK_SHADER_STAGE_COMPUTE_BIT, 0,
                             static_cast<uint32_t>(pushWords.size() * 4), pushWords.data());
        vkCmdDispatch(cmd, groups, 1, 1);
      });
}

ResolveOutputs FragmentCapture::resolve(graph::Graph& g, const SceneGpu& scene, Effect effect, uint32_t layer) {
  if (effect == Effect::Trim || effect == Effect::Csg || effect == Effect::Collide)
    throw Error("FragmentCapture::resolve: the trim effects need a TrimSetup (resolveTrim)");
  return addResolve(g, scene, effect, layer, nullptr);
}

ResolveOutputs FragmentCapture::resolveTrim(graph::Graph& g, const SceneGpu& scene, const TrimSetup& setup) {
  const Effect effect = setup.program.mode == TrimMode::Trim  ? Effect::Trim
                        : setup.program.mode == TrimMode::Csg ? Effect::Csg
                                                              : Effect::Collide;
  const std::vector<uint32_t> words = packTrimParams(setup);
  trimParams_.push_back(std::make_unique<gpu::Buffer>(
      ctx_, gpu::BufferInfo{name_ + ".trim_params", words.size() * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                            gpu::MemoryKind::HostVisible}));
  trimParams_.back()->upload(words.data(), words.size() * 4);
  return addResolve(g, scene, effect, 0, trimParams_.back().get());
}

bool FragmentCapture::buildTrim(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h,
                                const TrimSetup& setup, TrimOutputs& out) {
  // No lists (peeling with --peel-composite) or no primitive ids (kb_mdt64): nothing to pick.
  if (!keepsFragments() || !keepsPrimitiveIds()) return false;
  capture(g, scene, h);
  const ResolveOutputs r = resolveTrim(g, scene, setup);
  out = {r.image, r.picks, r.pairs};
  return true;
}

ResolveOutputs FragmentCapture::addResolve(graph::Graph& g, const SceneGpu& scene, Effect effect, uint32_t layer,
                                           const gpu::Buffer* trimParams) {
  const bool trim = trimParams != nullptr;
  gpu::SpecConstants spec = storageSpec_;
  spec.set(abi::kSpecMaxFragments, params_.maxResolve);
  if (keepInResolve_) spec.set(abi::kSpecKeepNearest, keep_);
  const std::string shader = "resolve_" + fetchName_ + "_" + effectName(effect) + ".comp";
  pipelines_.push_back(std::make_unique<gpu::Pipeline>(ctx_, shader, resolveLayoutPipe_.handle(), spec));
  const VkPipeline pipeline = pipelines_.back()->handle();
  const uint32_t w = scene.width(), hgt = scene.height();
  struct Data {
    graph::ImageHandle image;
    graph::BufferHandle digests, picks, pairs;
  };
  const std::string pass = (keepInResolve_ ? "kb_" : "") + name_ + ".resolve_" + effectName(effect) +
                           (effect == Effect::Layer ? std::to_string(layer) : "");
  const Data& out = g.addPass<Data>(
      pass,
      [&](graph::PassBuilder& b, Data& d) {
        for (graph::BufferHandle hnd : {pixelWords, nodes, linkWords, sharedCounters, lockWords, fillWords})
          if (hnd.valid()) b.read(hnd, Access::StorageReadCompute);
        b.write(statsBuffer, Access::StorageReadWriteCompute);
        if (effect == Effect::Digest) {
          d.digests = b.write(b.createBuffer(pass + ".digests", {uint64_t(w) * hgt * 16}), Access::StorageWriteCompute);
        } else {
          if (trim)
            d.picks = b.write(b.createBuffer(pass + ".picks", {uint64_t(w) * hgt * 8}), Access::StorageWriteCompute);
          if (effect == Effect::Collide)
            d.pairs = b.write(b.createBuffer(pass + ".pairs", {uint64_t(w) * hgt * 8}), Access::StorageWriteCompute);
          d.image =
              b.write(b.createImage(pass + ".image", {w, hgt, VK_FORMAT_R8G8B8A8_UNORM}), Access::StorageWriteCompute);
        }
      },
      [this, &scene, pipeline, w, hgt, layer, trimParams](const Data& d, graph::PassContext& pc) {
        auto& vk = gpu::vulkan(pc);
        const VkDescriptorSet set0 = vk.allocateSet(resolveLayout_);
        // The digest variant writes no image and the others no digests: bind what exists,
        // and the stats buffer / a transient image stand-in never used by that variant.
        gpu::DescriptorWriter wr;
        wr.buffer(abi::kBindingResolvePicks, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                  pc.buffer(d.digests.valid() ? d.digests
                            : d.picks.valid() ? d.picks
                                              : statsBuffer));
        // The trim parameters are host-written before the run (visible at submission), so
        // the graph does not track them; the other variants get the stats buffer.
        wr.buffer(abi::kBindingResolveTrimParams, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                  trimParams ? trimParams->handle() : pc.buffer(statsBuffer));
        wr.buffer(abi::kBindingResolvePairs, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                  pc.buffer(d.pairs.valid() ? d.pairs : statsBuffer));
        if (d.image.valid()) wr.storageImage(abi::kBindingResolveImage, pc.view(d.image));
        wr.update(ctx_, set0);
        recordResolveDispatch(pc, pipeline, set0, glm::vec4(glm::vec3(scene.background()), 1.0f), w, hgt, layer);
      });
  return {out.image, out.digests, out.picks, out.pairs};
}

void FragmentCapture::recordResolveDispatch(graph::PassContext& pc, VkPipeline pipeline, VkDescriptorSet set0,
                                            const glm::vec4& background, uint32_t w, uint32_t h, uint32_t layer) const {
  const VkDescriptorSet sets[2] = {set0, gpu::vulkan(pc).allocateSet(storageLayout_)};
  writeStorage(ctx_, sets[1], pc);
  const VkCommandBuffer cmd = pc.cmd();
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, resolveLayoutPipe_.handle(), 0, 2, sets, 0, nullptr);
  struct {
    glm::vec4 background;
    uint32_t width, height, layer, pad;
  } push{background, w, h, layer, 0};
  vkCmdPushConstants(cmd, resolveLayoutPipe_.handle(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
  vkCmdDispatch(cmd, (w + 7) / 8, (h + 7) / 8, 1);
}

bool FragmentCapture::captureStats(const gpu::GraphExecutor& ex, CaptureStats& out) const {
  if (!statsBuffer.valid()) return false;
  out = stats(ex);
  return true;
}

CaptureStats FragmentCapture::stats(const gpu::GraphExecutor& ex) const {
  const auto bytes = ex.transientBuffer(statsBuffer).download();
  CaptureStats s;
  std::memcpy(&s, bytes.data(), sizeof(s));
  return s;
}

}  // namespace strata::passes
