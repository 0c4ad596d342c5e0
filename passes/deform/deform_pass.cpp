#include "deform/deform_pass.h"

#include "abi/storage_abi.h"

#include <algorithm>
#include <cstring>
#include <set>
#include <string>

#include "core/error.h"
#include "gpu/graph_executor.h"

namespace strata::passes {

namespace {
struct PushCpu {
  uint32_t first, count, strokes, iteration;
};
constexpr uint32_t kGroup = 64;
uint32_t bitsOf(float x) {
  uint32_t u;
  std::memcpy(&u, &x, 4);
  return u;
}
gpu::Buffer storage(gpu::Context& ctx, const char* name, const void* data, size_t bytes, gpu::MemoryAccount* acc) {
  gpu::Buffer b(ctx, gpu::BufferInfo{name, std::max<size_t>(bytes, 4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT}, acc);
  if (bytes) b.upload(data, bytes);
  return b;
}
}  // namespace

DeformPass::DeformPass(gpu::Context& ctx, const DeformInput& in, std::string name)
    : ctx_(ctx),
      name_(std::move(name)),
      vertexCount_(in.vertexCount),
      strokeCount_(static_cast<uint32_t>(in.strokes.size())),
      setLayout_(
          ctx,
          [] {
            std::vector<gpu::Binding> b;
            for (uint32_t i : {abi::kBindingDeformVertices, abi::kBindingDeformScratch, abi::kBindingDeformFields,
                               abi::kBindingDeformAdjacency, abi::kBindingDeformVertexFaces,
                               abi::kBindingDeformTriangles, abi::kBindingDeformStrokes})
              b.push_back({i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT});
            return b;
          }()),
      layout_(ctx, {setLayout_.handle()}, sizeof(PushCpu), VK_SHADER_STAGE_COMPUTE_BIT),
      warp_(ctx, "deform_warp.comp", layout_.handle()),
      smooth_(ctx, "deform_smooth.comp", layout_.handle()),
      copy_(ctx, "deform_copy.comp", layout_.handle()),
      normals_(ctx, "deform_normals.comp", layout_.handle()) {
  const uint32_t n = vertexCount_;
  if (n == 0 || in.indices.empty() || in.indices.size() % 3) throw Error("DeformPass: no triangles");
  for (uint32_t i : in.indices)
    if (i >= n) throw Error("DeformPass: index " + std::to_string(i) + " out of range");
  std::vector<float> fields(2ull * strokeCount_ * n);
  for (uint32_t s = 0; s < strokeCount_; ++s) {
    const DeformStroke& st = in.strokes[s];
    if (st.weight.size() != n || st.distance.size() != n) throw Error("DeformPass: one weight and distance per vertex");
    std::copy(st.weight.begin(), st.weight.end(), fields.begin() + size_t(s) * n);
    std::copy(st.distance.begin(), st.distance.end(), fields.begin() + size_t(strokeCount_ + s) * n);
    maxSmooth_ = std::max(maxSmooth_, st.smooth);
    DeformStroke copy = st;
    copy.weight.clear();
    copy.distance.clear();
    strokes_.push_back(copy);
  }
  // CSR neighbours (sorted, as anim::evaluateStrokes sums them) and vertex faces (ascending).
  std::vector<std::set<uint32_t>> nb(n);
  std::vector<std::vector<uint32_t>> faces(n);
  for (size_t t = 0; t < in.indices.size() / 3; ++t)
    for (int c = 0; c < 3; ++c) {
      const uint32_t a = in.indices[3 * t + c], b = in.indices[3 * t + (c + 1) % 3];
      nb[a].insert(b);
      nb[b].insert(a);
      if (faces[a].empty() || faces[a].back() != t) faces[a].push_back(static_cast<uint32_t>(t));
    }
  auto csr = [n](auto&& lists) {
    std::vector<uint32_t> out(n + 1, 0);
    for (uint32_t v = 0; v < n; ++v) out[v + 1] = out[v] + static_cast<uint32_t>(lists[v].size());
    for (uint32_t v = 0; v < n; ++v) out.insert(out.end(), lists[v].begin(), lists[v].end());
    return out;
  };
  const std::vector<uint32_t> adj = csr(nb), vf = csr(faces);
  fields_ = storage(ctx, "deform.fields", fields.data(), fields.size() * 4, &memory_);
  adjacency_ = storage(ctx, "deform.adjacency", adj.data(), adj.size() * 4, &memory_);
  vertexFaces_ = storage(ctx, "deform.vertex_faces", vf.data(), vf.size() * 4, &memory_);
  triangles_ = storage(ctx, "deform.triangles", in.indices.data(), in.indices.size() * 4, &memory_);
  params_ = gpu::Buffer(ctx,
                        gpu::BufferInfo{"deform.strokes", (4 + 8ull * std::max(strokeCount_, 1u)) * 4,
                                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryKind::HostVisible},
                        &memory_);
  setFrame(0);
}

void DeformPass::setFrame(uint32_t t, bool cumulative) {
  std::vector<uint32_t> w(4 + 8ull * std::max(strokeCount_, 1u), 0u);
  uint32_t iterations = 0;
  w[1] = strokeCount_;
  for (uint32_t s = 0; s < strokeCount_; ++s) {
    const DeformStroke& st = strokes_[s];
    const bool active = t >= st.firstFrame && (cumulative || t <= st.lastFrame);
    const float steps = static_cast<float>(st.lastFrame - st.firstFrame + 1);
    const float share = cumulative ? std::min(1.0f, static_cast<float>(t - st.firstFrame + 1) / steps) : 1.0f / steps;
    uint32_t* o = &w[4 + 8 * s];
    o[0] = active ? 1u : 0u;
    o[1] = bitsOf(st.radius);
    for (int k = 0; k < 3; ++k) o[2 + k] = bitsOf(cumulative ? st.displacement[k] * share : st.displacement[k] / steps);
    o[5] = st.smooth;
    if (active) iterations = std::max(iterations, st.smooth);
  }
  w[0] = iterations;
  params_.upload(w.data(), w.size() * 4);
}

DeformPass::Handles DeformPass::importInto(graph::Graph& g) const {
  const graph::ImportState uploaded{graph::Access::TransferDst, false};
  return {g.importBuffer(name_ + ".fields", {fields_.size()}, uploaded),
          g.importBuffer(name_ + ".adjacency", {adjacency_.size()}, uploaded),
          g.importBuffer(name_ + ".vertex_faces", {vertexFaces_.size()}, uploaded),
          g.importBuffer(name_ + ".triangles", {triangles_.size()}, uploaded),
          g.importBuffer(name_ + ".strokes", {params_.size()}, uploaded)};
}

void DeformPass::bind(gpu::GraphExecutor& ex, const Handles& h) const {
  ex.bind(h.fields, fields_);
  ex.bind(h.adjacency, adjacency_);
  ex.bind(h.vertexFaces, vertexFaces_);
  ex.bind(h.triangles, triangles_);
  ex.bind(h.strokes, params_);
}

void DeformPass::build(graph::Graph& g, const Handles& h, graph::BufferHandle target, uint32_t firstVertex) {
  if (g.resource(target).buffer.size < (uint64_t(firstVertex) + vertexCount_) * 24u)
    throw Error("DeformPass: target '" + g.resource(target).name + "' holds fewer vertices than the mesh");
  const graph::BufferHandle scratch =
      maxSmooth_ ? g.createBuffer(name_ + ".scratch", {uint64_t(vertexCount_) * 12}) : graph::BufferHandle{};
  auto add = [&](const std::string& name, const gpu::Pipeline& pipe, uint32_t iteration, bool readsScratch,
                 bool writesScratch) {
    struct Data {};
    g.addPass<Data>(
        name,
        [&](graph::PassBuilder& b, Data&) {
          for (graph::BufferHandle in : {h.fields, h.adjacency, h.vertexFaces, h.triangles, h.strokes})
            b.read(in, graph::Access::StorageReadCompute);
          if (writesScratch) {
            b.read(target, graph::Access::StorageReadCompute);
            b.write(scratch, graph::Access::StorageWriteCompute);
          } else {
            b.write(target, graph::Access::StorageReadWriteCompute);
            if (readsScratch) b.read(scratch, graph::Access::StorageReadCompute);
          }
        },
        [this, h, target, scratch, &pipe, iteration, firstVertex, readsScratch, writesScratch](const Data&,
                                                                                               graph::PassContext& pc) {
          gpu::VulkanPassContext& vk = gpu::vulkan(pc);
          const VkDescriptorSet set = vk.allocateSet(setLayout_);
          const bool scratchBound = readsScratch || writesScratch;
          gpu::DescriptorWriter()
              .buffer(abi::kBindingDeformVertices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(target))
              .buffer(abi::kBindingDeformScratch, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                      pc.buffer(scratchBound ? scratch : h.fields))
              .buffer(abi::kBindingDeformFields, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(h.fields))
              .buffer(abi::kBindingDeformAdjacency, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(h.adjacency))
              .buffer(abi::kBindingDeformVertexFaces, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(h.vertexFaces))
              .buffer(abi::kBindingDeformTriangles, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(h.triangles))
              .buffer(abi::kBindingDeformStrokes, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(h.strokes))
              .update(ctx_, set);
          const VkCommandBuffer cmd = pc.cmd();
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipe.handle());
          vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_.handle(), 0, 1, &set, 0, nullptr);
          const PushCpu push{firstVertex, vertexCount_, strokeCount_, iteration};
          vkCmdPushConstants(cmd, layout_.handle(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
          vkCmdDispatch(cmd, (vertexCount_ + kGroup - 1) / kGroup, 1, 1);
        });
  };
  add(name_ + ".warp", warp_, 0, false, false);
  for (uint32_t i = 0; i < maxSmooth_; ++i) {
    add(name_ + ".smooth" + std::to_string(i), smooth_, i, false, true);
    add(name_ + ".smooth_copy" + std::to_string(i), copy_, i, true, false);
  }
  add(name_ + ".normals", normals_, 0, false, false);
}

}  // namespace strata::passes
