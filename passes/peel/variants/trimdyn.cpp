// trimdyn_f2b, trimdyn_dual (thesis 8.1.2 "Rendering using Dynamic Rules", Alg. 8.11-8.13; CSG of
// self-trimmed surfaces, Alg. 8.14): the dynamic rules on multi-pass peeling. The capture
// draws S_t + S_r (passes/trim/dyn_trim.h: one scene, one viewport) layer by layer, front
// to back, with no fragment kept: each iteration's pass counts one depth group of the merged
// list per surface by frame.class (Alg. 8.12's +-1 into S_t's and S_r's index), and its
// step runs the group update of the trimdyn resolve (shaders/include/trim_dynamic_rules.glsl,
// the same GLSL), so the pixel stops at its boundary fragment (GPU-side termination by the
// peeling loop's conditional rendering) on the frames of a sequence, and walks every layer
// on the frames that start one (their classes are kept: Alg. 8.11 lines 2-5) or with the
// homogeneous rule (its violations may lie behind the answer). trimdyn_dual adds, on the
// frames of a sequence, a back end walking from the far end (DUAL, 2.4.2): the classes
// behind a layer follow from the whole counts and the kept group count (dynWalkGroupBack),
// the pixel ends at the front walk's answer, where the back end reaches a near plane, or
// where the ends meet (the back end's nearest boundary). Pixels still walking at
// --max-passes are flagged kTrimFlagUnresolved and counted (stats.pixelsLeftAtBound).
//
// Passes: `<m>.dyn_input` copies the parameter words and the dynamic trim state (frame
// classes, kept bit vectors) into fillWords, so the geometry passes and steps read them
// through the capture storage set (their layouts are the peeling family's); the output
// pass binds the state itself and writes the new reference classes there.
#include "abi/storage_abi.h"
#include "core/error.h"
#include "core/parameter_error.h"
#include "gpu/graph_executor.h"
#include "peel/peel.h"
#include "peel/peel_table.h"

namespace strata::passes {

using graph::Access;

void configureTrimDyn(const MethodParams& p, PeelLayout& l) {
  if (p.peelComposite)
    throw ParameterError("MethodParams::peelComposite", "the trim variants trim: they have no layers to composite");
  if (p.trimClassifyOnly)
    throw ParameterError("MethodParams::trimClassifyOnly", "the dynamic-rule trim variants walk to the boundary");
  l.stateWords = 68;  // trimdyn_peel_state.glsl kTrimDynStateWords
  l.keepsPool = false;
  l.trim = true;
  l.dynTrim = true;
}

void configureTrimDynDual(const MethodParams& p, PeelLayout& l) {
  configureTrimDyn(p, l);
  l.stateWords = 88;  // kTrimDynDualStateWords: the back end's words
}

void PeelMethod::addDynInputPass(graph::Graph& g) {
  if (!dynParams_ || !dynState_.valid())
    throw Error(name_ + ": the dynamic-rule trim variants are built by buildDynTrim (passes/trim/dyn_run.h)");
  const gpu::Buffer* params = dynParams_;
  const graph::BufferHandle state = dynState_, input = fillWords;
  const uint64_t stateBytes = dynStateBytes_;
  struct Data {};
  g.addPass<Data>(
      name_ + ".dyn_input",
      [&](graph::PassBuilder& b, Data&) {
        b.read(state, Access::TransferSrc);
        b.write(input, Access::TransferDst);
      },
      [params, state, input, stateBytes](const Data&, graph::PassContext& pc) {
        // The parameter words are host-written before the submission (visible to it), so
        // the graph does not track that buffer.
        const VkBufferCopy words{0, 0, params->size()};
        vkCmdCopyBuffer(pc.cmd(), params->handle(), pc.buffer(input), 1, &words);
        const VkBufferCopy st{0, kDynInputBytes, stateBytes};
        vkCmdCopyBuffer(pc.cmd(), pc.buffer(state), pc.buffer(input), 1, &st);
      });
}

ResolveOutputs PeelMethod::buildDynTrim(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h,
                                        const gpu::Buffer& params, graph::BufferHandle state, uint64_t stateBytes) {
  if (!layout_.dynTrim) throw InputError(name_, "no dynamic-rule trim variant (trimdyn_f2b, trimdyn_dual)");
  if (params.size() > kDynInputBytes) throw Error(name_ + ": the dynamic trim's parameter words outgrew their copy");
  dynParams_ = &params;
  dynState_ = state;
  dynStateBytes_ = stateBytes;
  capture(g, scene, h);
  const uint32_t w = scene.width(), ht = scene.height();
  trimPicks = g.createBuffer(name_ + ".picks", {uint64_t(w) * ht * 8});
  pipelines_.push_back(
      std::make_unique<gpu::Pipeline>(ctx_, "trimdyn_output.comp", resolveLayoutPipe_.handle(), storageSpec_));
  const VkPipeline pipeline = pipelines_.back()->handle();
  struct Data {
    graph::ImageHandle image;
    graph::BufferHandle state;
  };
  const Data& out = g.addPass<Data>(
      name_ + ".output",
      [&](graph::PassBuilder& b, Data& d) {
        b.read(lockWords, Access::StorageReadCompute);
        b.write(trimPicks, Access::StorageWriteCompute);
        d.state = b.write(state, Access::StorageReadWriteCompute);
        d.image =
            b.write(b.createImage(name_ + ".frame", {w, ht, VK_FORMAT_R8G8B8A8_UNORM}), Access::StorageWriteCompute);
      },
      [this, &scene, &params, pipeline](const Data& d, graph::PassContext& pc) {
        auto& vk = gpu::vulkan(pc);
        const VkDescriptorSet set0 = vk.allocateSet(resolveLayout_);
        gpu::DescriptorWriter()
            .storageImage(abi::kBindingResolveImage, pc.view(d.image))
            .buffer(abi::kBindingResolvePicks, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(trimPicks))
            .buffer(abi::kBindingResolveTrimParams, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, params.handle())
            .buffer(abi::kBindingResolveDynState, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(d.state))
            .update(ctx_, set0);
        recordResolveDispatch(pc, pipeline, set0, scene.background(), scene.width(), scene.height(), 0);
      });
  return {out.image, {}, trimPicks, {}};
}

}  // namespace strata::passes
