#include "skinning/skinning_pass.h"

#include <cmath>
#include <cstring>
#include <string>

#include "abi/storage_abi.h"
#include "core/error.h"
#include "gpu/graph_executor.h"
#include "gpu/shader_names.h"

namespace strata::passes {
namespace {

struct ParamsCpu {  // Params of shaders/skin.comp (std140, 16 bytes)
  uint32_t frame;
  uint32_t fromRest;
  uint32_t pad0, pad1;
};

struct PushCpu {  // Push of shaders/skin.comp
  uint32_t vertexCount;
  uint32_t boneCount;
  uint32_t firstVertex;
};

uint32_t floatsPerBone(SkinningModel m) { return m == SkinningModel::Lbs ? 12u : 8u; }

// Validates the input and returns the vertex count.
uint32_t checkInput(const SkinningInput& in) {
  const size_t v = in.restPositions.size() / 3;
  if (v == 0 || in.restPositions.size() != 3 * v)
    throw Error("SkinningPass: rest positions must be 3 floats per vertex");
  if (in.restNormals.size() != 3 * v) throw Error("SkinningPass: expected one normal per rest vertex");
  if (in.bones.size() != 4 * v || in.weights.size() != 4 * v)
    throw Error("SkinningPass: expected 4 bone indices and 4 weights per vertex");
  if (in.boneCount == 0) throw Error("SkinningPass: no bones");
  for (uint32_t b : in.bones)
    if (b >= in.boneCount) throw Error("SkinningPass: bone index " + std::to_string(b) + " >= bone count");
  for (float w : in.weights)
    if (!std::isfinite(w)) throw Error("SkinningPass: non-finite weight");
  const size_t perFrame = static_cast<size_t>(floatsPerBone(in.model)) * in.boneCount;
  if (in.frames.empty() || in.frames.size() % perFrame != 0)
    throw Error("SkinningPass: bone data is not a whole number of frames of " + std::to_string(in.boneCount) +
                " bones x " + std::to_string(floatsPerBone(in.model)) + " floats");
  return static_cast<uint32_t>(v);
}

}  // namespace

SkinningPass::SkinningPass(gpu::Context& ctx, const SkinningInput& in)
    : ctx_(ctx),
      model_(in.model),
      sequential_(in.sequential),
      vertexCount_(checkInput(in)),
      boneCount_(in.boneCount),
      frameCount_(static_cast<uint32_t>(in.frames.size() / (floatsPerBone(in.model) * in.boneCount))),
      setLayout_(ctx, {{abi::kBindingSkinRest, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                       {abi::kBindingSkinInfluences, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                       {abi::kBindingSkinBones, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                       {abi::kBindingSkinParams, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                       {abi::kBindingSkinOut, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT}}),
      layout_(ctx, {setLayout_.handle()}, sizeof(PushCpu), VK_SHADER_STAGE_COMPUTE_BIT),
      pipeline_(ctx, gpu::shader("skin.comp"), layout_.handle(),
                gpu::SpecConstants()
                    .set(abi::kSpecWorkgroupSize, kWorkgroupSize)
                    .set(abi::kSpecModel, static_cast<uint32_t>(in.model))) {
  using gpu::BufferInfo;
  // Rest pose as vec4 pairs (position w=1, normal w=0): aligned loads in the shader.
  std::vector<float> rest(8 * static_cast<size_t>(vertexCount_));
  for (size_t v = 0; v < vertexCount_; ++v) {
    for (size_t i = 0; i < 3; ++i) {
      rest[8 * v + i] = in.restPositions[3 * v + i];
      rest[8 * v + 4 + i] = in.restNormals[3 * v + i];
    }
    rest[8 * v + 3] = 1.0f;
  }
  // Influence = { uvec4 bone; vec4 weight; } (32 bytes).
  std::vector<uint32_t> inf(8 * static_cast<size_t>(vertexCount_));
  for (size_t v = 0; v < vertexCount_; ++v)
    for (size_t s = 0; s < 4; ++s) {
      inf[8 * v + s] = in.bones[4 * v + s];
      std::memcpy(&inf[8 * v + 4 + s], &in.weights[4 * v + s], 4);
    }
  rest_ = gpu::Buffer(ctx, BufferInfo{"skin.rest", rest.size() * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT}, &memory_);
  rest_.upload(rest.data(), rest.size() * 4);
  influences_ =
      gpu::Buffer(ctx, BufferInfo{"skin.influences", inf.size() * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT}, &memory_);
  influences_.upload(inf.data(), inf.size() * 4);
  bones_ =
      gpu::Buffer(ctx, BufferInfo{"skin.bones", in.frames.size() * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT}, &memory_);
  bones_.upload(in.frames.data(), in.frames.size() * 4);
  params_ = gpu::Buffer(
      ctx,
      BufferInfo{"skin.params", sizeof(ParamsCpu), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, gpu::MemoryKind::HostVisible},
      &memory_);
  setFrame(0, true);
}

void SkinningPass::setFrame(uint32_t frame, bool fromRest) {
  if (frame >= frameCount_)
    throw Error("SkinningPass: frame " + std::to_string(frame) + " of " + std::to_string(frameCount_));
  const ParamsCpu p{frame, (fromRest || !sequential_) ? 1u : 0u, 0, 0};
  params_.upload(&p, sizeof p);  // host visible: a coherent write, seen by the next submit
}

SkinningPass::Handles SkinningPass::importInto(graph::Graph& g) const {
  const graph::ImportState uploaded{graph::Access::TransferDst, false};
  return {g.importBuffer("skin.rest", {rest_.size()}, uploaded),
          g.importBuffer("skin.influences", {influences_.size()}, uploaded),
          g.importBuffer("skin.bones", {bones_.size()}, uploaded),
          g.importBuffer("skin.params", {params_.size()}, uploaded)};
}

void SkinningPass::bind(gpu::GraphExecutor& ex, const Handles& h) const {
  ex.bind(h.rest, rest_);
  ex.bind(h.influences, influences_);
  ex.bind(h.bones, bones_);
  ex.bind(h.params, params_);
}

void SkinningPass::build(graph::Graph& g, const Handles& h, graph::BufferHandle target, uint32_t firstVertex,
                         const char* name) {
  const VkDeviceSize need = (static_cast<VkDeviceSize>(firstVertex) + vertexCount_) * 24u;
  if (g.resource(target).buffer.size < need)
    throw Error("SkinningPass: target '" + g.resource(target).name + "' holds fewer than " +
                std::to_string(firstVertex + vertexCount_) + " vertices");
  struct Data {
    graph::BufferHandle target;
  };
  g.addPass<Data>(
      name,
      [&](graph::PassBuilder& b, Data& d) {
        b.read(h.rest, graph::Access::StorageReadCompute);
        b.read(h.influences, graph::Access::StorageReadCompute);
        b.read(h.bones, graph::Access::StorageReadCompute);
        b.read(h.params, graph::Access::UniformBuffer);
        // An imported target: the pass is a culling root (STYLE.md, the Filament bug). In
        // place (pose-to-pose) it also reads the previous frame's output.
        d.target =
            b.write(target, sequential_ ? graph::Access::StorageReadWriteCompute : graph::Access::StorageWriteCompute);
      },
      [this, h, firstVertex](const Data& d, graph::PassContext& pc) {
        gpu::VulkanPassContext& vk = gpu::vulkan(pc);
        const VkDescriptorSet set = vk.allocateSet(setLayout_);
        gpu::DescriptorWriter()
            .buffer(abi::kBindingSkinRest, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(h.rest))
            .buffer(abi::kBindingSkinInfluences, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(h.influences))
            .buffer(abi::kBindingSkinBones, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(h.bones))
            .buffer(abi::kBindingSkinParams, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, pc.buffer(h.params))
            .buffer(abi::kBindingSkinOut, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(d.target))
            .update(ctx_, set);
        const VkCommandBuffer cmd = pc.cmd();
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.handle());
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_.handle(), 0, 1, &set, 0, nullptr);
        const PushCpu push{vertexCount_, boneCount_, firstVertex};
        vkCmdPushConstants(cmd, layout_.handle(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        vkCmdDispatch(cmd, (vertexCount_ + kWorkgroupSize - 1) / kWorkgroupSize, 1, 1);
      });
}

}  // namespace strata::passes
