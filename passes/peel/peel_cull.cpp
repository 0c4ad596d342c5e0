// Geometry culling of the Z-buffer peeling variants (thesis 6.4, --culling): after each
// iteration every cullable object's world-space bounding box is drawn inside an occlusion
// query against the depth of the layer just peeled (GREATER_OR_EQUAL, no writes, an empty
// fragment shader: early-z decides). A query with no sample means the whole object lies in
// front of the peeled depth: it is culled for every later iteration (results reused). The
// query results are copied into a buffer and folded with the next iteration's predicate
// into one predicate word per object by a small dispatch (conditional rendering does not
// nest), so there is no CPU round trip. Two graph passes per iteration: the box test (with
// the query copy) and the combine.
#include "gpu/graph_executor.h"

#include "abi/storage_abi.h"
#include "peel/peel.h"

namespace strata::passes {

using graph::Access;

namespace {

// The 12 triangles of an axis-aligned box, as 36 vertices.
void appendBox(std::vector<float>& out, glm::vec3 lo, glm::vec3 hi) {
  const glm::vec3 c[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                          {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
  const int faces[6][4] = {{0, 1, 2, 3}, {5, 4, 7, 6}, {4, 0, 3, 7}, {1, 5, 6, 2}, {3, 2, 6, 7}, {4, 5, 1, 0}};
  for (const auto& f : faces)
    for (int i : {f[0], f[1], f[2], f[0], f[2], f[3]}) out.insert(out.end(), {c[i].x, c[i].y, c[i].z});
}

}  // namespace

void PeelMethod::setUpCulling(graph::Graph& g, const SceneGpu& scene,
                              std::vector<std::pair<graph::BufferHandle, uint32_t>>& fills) {
  // One box per draw, cullable unless it reaches outside the depth range (a box clipped by
  // the near or far plane has no complete back faces to test).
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
  if (!boxQueries_ || boxQueries_->count() != objects_)
    boxQueries_ = std::make_unique<gpu::QueryPool>(ctx_, VK_QUERY_TYPE_OCCLUSION, objects_);
  // Iteration i's object predicates are objectPredicates_[i % 2]; the combine after i writes
  // the other one, so every write follows the reads of the one before (no write after an
  // untracked predicate read).
  objectPredicates_[0] = g.createBuffer(name_ + ".object_predicates0", {uint64_t(objects_) * 4});
  objectPredicates_[1] = g.createBuffer(name_ + ".object_predicates1", {uint64_t(objects_) * 4});
  boxResults_ = g.createBuffer(name_ + ".box_samples", {uint64_t(objects_) * 4});
  fills.push_back({objectPredicates_[0], 1u});
  fills.push_back({boxResults_, 0u});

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
  boxPipeline_ = pipelines_.back()->handle();
  pipelines_.push_back(
      std::make_unique<gpu::Pipeline>(ctx_, "peel_cull_combine.comp", cullCombineLayout_->handle(), storageSpec_));
  combinePipeline_ = pipelines_.back()->handle();
}

void PeelMethod::addCullPasses(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h, uint32_t i,
                               const std::shared_ptr<LoopSets>& sets) {
  const uint32_t w = scene.width(), ht = scene.height();
  const std::string it = name_ + ".it" + std::to_string(i) + ".";
  const graph::BufferHandle current = objectPredicates_[i % 2], next = objectPredicates_[(i + 1) % 2];
  struct Data {};
  // The boxes of the objects still drawn, tested against the depth just peeled; the sample
  // counts copied out (the copy waits for every query: each is begun and ended).
  g.addPass<Data>(
      it + "cull_boxes",
      [&](graph::PassBuilder& b, Data&) {
        scene.declareReads(b, h);
        b.write(depth_, Access::DepthAttachmentWrite);  // loaded and tested; the layout of the peel passes
        b.read(current, Access::ConditionalRenderingRead);
        b.write(boxResults_, Access::TransferDst);
      },
      [this, sets, current, w, ht](const Data&, graph::PassContext& pc) {
        const VkCommandBuffer cmd = pc.cmd();
        const VkQueryPool pool = boxQueries_->handle();
        const VkBuffer predicates = pc.buffer(current);
        vkCmdResetQueryPool(cmd, pool, 0, objects_);
        beginDepthRendering(cmd, pc.view(depth_), w, ht, false);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, boxPipeline_);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, geometryLayout_.handle(), 0, 2, sets->geometry, 0,
                                nullptr);
        const VkDeviceSize zero = 0;
        const VkBuffer vb = boxes_->handle();
        vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &zero);
        for (uint32_t o = 0; o < objects_; ++o) {
          // Only the cullable objects' boxes are drawn, and only while the object is.
          vkCmdBeginQuery(cmd, pool, o, 0);
          if (cullableHost_[o]) {
            VkConditionalRenderingBeginInfoEXT ci{VK_STRUCTURE_TYPE_CONDITIONAL_RENDERING_BEGIN_INFO_EXT};
            ci.buffer = predicates;
            ci.offset = uint64_t(o) * 4;
            ctx_.cmdBeginConditionalRendering(cmd, &ci);
            vkCmdDraw(cmd, 36, 1, o * 36, 0);
            ctx_.cmdEndConditionalRendering(cmd);
          }
          vkCmdEndQuery(cmd, pool, o);
        }
        vkCmdEndRendering(cmd);
        vkCmdCopyQueryPoolResults(cmd, pool, 0, objects_, pc.buffer(boxResults_), 0, 4, VK_QUERY_RESULT_WAIT_BIT);
      });
  // Object o's predicate for iteration i + 1: that iteration runs, o was drawn in i, and its
  // box passed samples (peel_cull_combine.comp).
  g.addPass<Data>(
      it + "cull_combine",
      [&](graph::PassBuilder& b, Data&) {
        b.read(boxResults_, Access::StorageReadCompute);
        b.read(current, Access::StorageReadCompute);
        b.write(next, Access::StorageWriteCompute);
        b.read(sharedCounters, Access::StorageReadCompute);
        b.write(statsBuffer, Access::StorageReadWriteCompute);
      },
      [this, sets, i, current, next](const Data&, graph::PassContext& pc) {
        const uint32_t parity = i % 2;
        if (!sets->cullWritten[parity]) {
          auto& vk = gpu::vulkan(pc);
          sets->cull[parity][0] = vk.allocateSet(*cullLayout_);
          sets->cull[parity][1] = sets->geometry[1];
          gpu::DescriptorWriter()
              .buffer(abi::kBindingCullBoxSamples, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(boxResults_))
              .buffer(abi::kBindingCullObjectPredicates, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(current))
              .buffer(abi::kBindingCullCullable, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cullable_->handle())
              .buffer(abi::kBindingCullNextPredicates, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(next))
              .update(ctx_, sets->cull[parity][0]);
          sets->cullWritten[parity] = true;
        }
        const VkCommandBuffer cmd = pc.cmd();
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, combinePipeline_);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, cullCombineLayout_->handle(), 0, 2,
                                sets->cull[parity], 0, nullptr);
        const uint32_t push[2] = {objects_, i};
        vkCmdPushConstants(cmd, cullCombineLayout_->handle(), VK_SHADER_STAGE_COMPUTE_BIT, 0, 8, push);
        vkCmdDispatch(cmd, (objects_ + 63) / 64, 1, 1);
      });
}

}  // namespace strata::passes
