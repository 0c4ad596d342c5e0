// The peeling loop as graph passes (thesis 2.4.2, 6.4): a row of peel_table.cpp unrolled to
// the bound on geometry passes. Every geometry pass, per-pixel step, culling box test and
// combine dispatch of every iteration is one graph pass that declares what it touches, so
// the graph derives every barrier between them and the executor times each one. Iteration
// i's passes are conditional on predicate word i (sharedCounters[4 + i]: the pixels the
// previous step left to peel), so the loop still ends on the GPU.
#include <algorithm>

#include "abi/storage_abi.h"

#include "gpu/graph_executor.h"
#include "peel/peel.h"

namespace strata::passes {

using graph::Access;

namespace {
// Dynamic rendering into the depth target (and the GENERAL colour target when given) with
// both loaded, for a pass that clears them itself (clearInPass).
void beginLoadedRendering(VkCommandBuffer cmd, VkImageView colourView, VkImageView depthView, uint32_t w, uint32_t h,
                          bool keepDepth) {
  VkRenderingAttachmentInfo colour{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  colour.imageView = colourView;
  colour.imageLayout = VK_IMAGE_LAYOUT_GENERAL;
  colour.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
  colour.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  depth.imageView = depthView;
  depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
  depth.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
  depth.storeOp =
      colourView == VK_NULL_HANDLE || keepDepth ? VK_ATTACHMENT_STORE_OP_STORE : VK_ATTACHMENT_STORE_OP_DONT_CARE;
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {w, h}};
  ri.layerCount = 1;
  ri.colorAttachmentCount = colourView == VK_NULL_HANDLE ? 0 : 1;
  ri.pColorAttachments = colourView == VK_NULL_HANDLE ? nullptr : &colour;
  ri.pDepthAttachment = &depth;
  vkCmdBeginRendering(cmd, &ri);
  setViewport(cmd, w, h);
}

// What the load-op clear of the depth did, as a command that conditional rendering skips:
// depth 1.0. F2B's layer target is cleared by the first iteration only: its step tells a
// fragment that landed from an earlier layer left in the target by its depth
// (peel_step_f2b.comp), so a later iteration does not write 16 bytes per pixel to clear it.
void clearInPass(VkCommandBuffer cmd, uint32_t w, uint32_t h) {
  VkClearAttachment clear{};
  clear.aspectMask = VK_IMAGE_ASPECT_DEPTH_BIT;
  clear.clearValue.depthStencil = {1.0f, 0};
  const VkClearRect rect{{{0, 0}, {w, h}}, 0, 1};
  vkCmdClearAttachments(cmd, 1, &clear, 1, &rect);
}
}  // namespace

void PeelMethod::addLoopPasses(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) {
  const uint32_t w = scene.width(), ht = scene.height();
  const uint64_t pixels = uint64_t(w) * ht;
  const uint32_t groups = static_cast<uint32_t>((pixels + 63) / 64);
  auto sets = std::make_shared<LoopSets>();

  std::vector<GeometryPipeline> init, iteration, firstIteration, final;
  for (const PeelGeometryPass& gp : row_.init) init.push_back(geometryPipeline(gp));
  for (const PeelGeometryPass& gp : row_.iteration) iteration.push_back(geometryPipeline(gp));
  // F2B's first iteration has nothing peeled to test against: its own pipeline without the
  // test (and so without the discard: early depth test, as the Z-buffer pass).
  for (const PeelGeometryPass& gp : row_.iteration)
    firstIteration.push_back(row_.colourTarget ? geometryPipeline(gp, true) : iteration[firstIteration.size()]);
  for (const PeelGeometryPass& gp : row_.final) final.push_back(geometryPipeline(gp));
  const VkPipeline reset = stepPipeline(trim_ ? "trim_step_reset.comp" : "peel_step_reset.comp");
  const VkPipeline initStep = row_.initStep[0] ? stepPipeline(row_.initStep) : VK_NULL_HANDLE;
  const VkPipeline iterationStep = loops() ? stepPipeline(row_.iterationStep) : VK_NULL_HANDLE;

  auto storageUses = [this](Access a, Access counters) {
    return std::vector<Use>{{pixelWords, a}, {linkWords, a}, {nodes, a},
                            {lockWords, a},  {fillWords, a}, {sharedCounters, counters}};
  };
  auto predicateWord = [](uint32_t i) { return uint64_t(kPredicateBase + i) * 4; };

  // A compute step over every pixel; `iter` is the iteration it ends (kNone: the init step,
  // which sets predicate 0), `predicate` the word it is conditional on (kNone: none).
  auto addStep = [&](const std::string& pass, VkPipeline pipeline, uint32_t iter, uint32_t predicate, bool first) {
    struct Data {};
    g.addPass<Data>(
        pass,
        [&](graph::PassBuilder& b, Data&) {
          declareUses(b, storageUses(Access::StorageReadWriteCompute, Access::StoragePredicateCompute),
                      Access::StorageReadWriteCompute);
          if (row_.colourTarget && !first && iter != kNone) {
            b.read(target_, Access::StorageReadCompute);
            // the first step writes the last layer's depth, the later ones compare with it
            b.write(last_, iter == 0 ? Access::StorageWriteCompute : Access::StorageReadWriteCompute);
          }
          if (predicate != kNone) b.conditionalOn(sharedCounters, predicateWord(predicate));
        },
        [this, &scene, sets, pipeline, iter, first, groups, w, ht](const Data&, graph::PassContext& pc) {
          auto& vk = gpu::vulkan(pc);
          if (first) {  // the loop's first pass: this recording's sets
            *sets = LoopSets{};
            sets->geometry[0] = vk.allocateSet(sceneLayout_);
            sets->geometry[1] = vk.allocateSet(storageLayout_);
            scene.writeDescriptors(ctx_, sets->geometry[0]);
            writeStorage(ctx_, sets->geometry[1], pc);
            sets->step[0] = vk.allocateSet(*imageLayout_);
            sets->step[1] = sets->geometry[1];
            if (row_.colourTarget) sets->last = vk.allocateSet(*lastLayout_);
          }
          if (row_.colourTarget && !first && !sets->stepImageWritten && iter != kNone) {
            gpu::DescriptorWriter()
                .storageImage(abi::kBindingPeeledImage, pc.view(target_))
                .storageImage(abi::kBindingPeelLastImage, pc.view(last_))
                .update(ctx_, sets->step[0]);
            sets->stepImageWritten = true;
          }
          const VkCommandBuffer cmd = pc.cmd();
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
          vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, stepLayout_->handle(), 0, 2, sets->step, 0,
                                  nullptr);
          const uint32_t push[4] = {w, ht, iter, maxIterations_};
          vkCmdPushConstants(cmd, stepLayout_->handle(), VK_SHADER_STAGE_COMPUTE_BIT, 0, 16, push);
          vkCmdDispatch(cmd, groups, 1, 1);
        });
  };

  // A geometry pass: the scene drawn with `gp` into the storage (and the depth / layer
  // target it needs). `clearDepth`: the iteration's first depth pass starts from 1.0;
  // `perObject`: culling, every object's draws on its own predicate; `predicate`: the word
  // the whole pass is conditional on (kNone: none); `clearOn`: the iteration's predicate
  // word when the iteration is conditional (kNone: it always runs).
  //
  // A skipped iteration must cost about nothing (issue 17): attachment load-op clears are not
  // subject to conditional rendering, and a 1024x768 depth clear cost ~1.3 ms per skipped
  // iteration on lavapipe (49 skipped iterations on the default scene: ~65 ms). So the
  // attachments of a conditional iteration are loaded and cleared inside the pass with
  // vkCmdClearAttachments, which conditional rendering does skip: the pass's own predicate,
  // or with culling (per-object predicates, no nesting) a conditional block on clearOn
  // around the clear alone.
  auto addGeometry = [&](const std::string& pass, const GeometryPipeline& gp, bool clearDepth, bool perObject,
                         uint32_t predicate, uint32_t iter, uint32_t clearOn) {
    const graph::BufferHandle objects = perObject ? objectPredicates_[iter % 2] : graph::BufferHandle{};
    struct Data {};
    g.addPass<Data>(
        pass,
        [&](graph::PassBuilder& b, Data&) {
          scene.declareReads(b, h);
          if (row_.colourTarget) {
            b.write(target_, Access::ColorAttachmentStorageGeneral);
            if (iter > 0) b.read(last_, Access::StorageReadFragment);  // the first iteration does not test
          }
          if (gp.depth != PeelDepth::None || row_.colourTarget) b.write(depth_, Access::DepthAttachmentWrite);
          std::vector<Use> uses = storageUses(Access::StorageReadWriteFragment, Access::StoragePredicateFragment);
          if (perObject) uses.push_back({objects, Access::ConditionalRenderingRead});
          declareUses(b, uses, Access::StorageReadWriteFragment);
          if (predicate != kNone) b.conditionalOn(sharedCounters, predicateWord(predicate));
        },
        [this, &scene, sets, gp, clearDepth, perObject, objects, w, ht, predicate, clearOn, predicateWord, iter](
            const Data&, graph::PassContext& pc) {
          const VkCommandBuffer cmd = pc.cmd();
          const bool colour = row_.colourTarget, depth = colour || gp.depth != PeelDepth::None;
          const bool clears = colour || (depth && clearDepth);
          if (clears && clearOn != kNone) {
            beginLoadedRendering(cmd, colour ? pc.view(target_) : VK_NULL_HANDLE, pc.view(depth_), w, ht,
                                 culling_);  // culling tests boxes against this depth
            const bool ownBlock = predicate == kNone && ctx_.features().conditionalRendering;
            if (ownBlock) {
              VkConditionalRenderingBeginInfoEXT ci{VK_STRUCTURE_TYPE_CONDITIONAL_RENDERING_BEGIN_INFO_EXT};
              ci.buffer = pc.buffer(sharedCounters);
              ci.offset = predicateWord(clearOn);
              ctx_.cmdBeginConditionalRendering(cmd, &ci);
            }
            clearInPass(cmd, w, ht);  // depth 1.0 (F2B's target: see clearInPass)
            if (ownBlock) ctx_.cmdEndConditionalRendering(cmd);
          } else if (colour) {
            const VkClearColorValue empty{};  // primitive id 0: no fragment
            beginColorDepthRendering(cmd, pc.view(target_), VK_IMAGE_LAYOUT_GENERAL, pc.view(depth_), w, ht, empty,
                                     culling_);  // culling tests boxes against this depth
          } else if (depth) {
            beginDepthRendering(cmd, pc.view(depth_), w, ht, clearDepth);
          } else {
            beginNoAttachments(cmd, w, ht);
          }
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, gp.pipeline);
          if (colour && iter > 0) {  // F2B: set 2, the last layer's depth, written before its first bind
            if (!sets->lastWritten) {
              gpu::DescriptorWriter().storageImage(abi::kBindingPeelLastImage, pc.view(last_)).update(ctx_, sets->last);
              sets->lastWritten = true;
            }
            const VkDescriptorSet all[3] = {sets->geometry[0], sets->geometry[1], sets->last};
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, f2bGeometryLayout_->handle(), 0, 3, all, 0,
                                    nullptr);
          } else {
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS,
                                    colour ? f2bGeometryLayout_->handle() : geometryLayout_.handle(), 0, 2,
                                    sets->geometry, 0, nullptr);
          }
          recordScene(cmd, scene, perObject, perObject ? pc.buffer(objects) : VK_NULL_HANDLE);
          vkCmdEndRendering(cmd);
        });
  };

  addStep(name_ + ".reset", reset, 0, kNone, true);
  for (size_t j = 0; j < init.size(); ++j)
    addGeometry(name_ + "." + init[j].kind, init[j], j == 0, false, kNone, 0, kNone);
  // The loop's init step is iteration "-1": it sets predicate 0.
  if (initStep) addStep(name_ + ".init_step", initStep, loops() ? kNone : 0u, kNone, false);
  for (uint32_t i = 0; loops() && i < maxIterations_; ++i) {
    // Iteration i runs only if pixels are left to peel (predicate word i); the Z-buffer
    // variants always run their first iteration. With culling, each object's draws carry
    // their own predicate (which includes the iteration's): conditional rendering does not
    // nest, so those geometry passes are not conditional as a whole.
    const uint32_t predicate = i > 0 || !zbuffer() ? i : kNone;
    const std::string it = name_ + ".it" + std::to_string(i) + ".";
    for (size_t j = 0; j < iteration.size(); ++j)
      addGeometry(it + iteration[j].kind, i == 0 ? firstIteration[j] : iteration[j], j == 0, culling_,
                  culling_ ? kNone : predicate, i, predicate);
    addStep(it + "step", iterationStep, i, predicate, false);
    if (culling_ && i + 1 < maxIterations_) addCullPasses(g, scene, h, i, sets);
  }
  for (const GeometryPipeline& gp : final) addGeometry(name_ + "." + gp.kind, gp, false, false, kNone, 0, kNone);
}

}  // namespace strata::passes
