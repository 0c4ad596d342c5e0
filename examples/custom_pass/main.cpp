// Embedding strata, example 2: a custom compute pass with the application's own SPIR-V
// (strata_add_shaders() in CMakeLists.txt registers it; gpu::Pipeline finds it by name) that
// consumes a strata capture: ab_fixed's per-pixel counts become a depth-complexity histogram,
// read back through a BufferReadback pass. The total must equal strata's own count pass, and
// the capture's stats come through Method::captureStats (no cast). Exits non-zero otherwise.
#include <cstdio>

#include <strata/strata.h>

#include "ab_fixed/ab_fixed.h"

int main(int argc, char** argv) {
  using namespace strata;
  try {
    gpu::ContextOptions opts;
    opts.validation = true;
    gpu::Context ctx(opts);
    const Scene scene = argc > 1 ? loadScene(argv[1]) : builtinScene("default");
    const uint32_t w = 320, h = 240, bins = 32;
    passes::SceneGpu sceneGpu(ctx, scene, w, h);
    passes::MethodParams params;
    params.slots = 32;
    passes::AbFixedMethod capture(ctx, params);

    graph::Graph g;
    const auto handles = sceneGpu.importInto(g);
    capture.capture(g, sceneGpu, handles);  // its storage handles are public: pixelWords, nodes, ...

    // The application's pass: declared accesses only, so the graph orders it after the capture.
    gpu::DescriptorSetLayout setLayout(ctx, {{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                                             {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT}});
    gpu::PipelineLayout layout(ctx, {setLayout.handle()}, 8, VK_SHADER_STAGE_COMPUTE_BIT);
    gpu::Pipeline pipeline(ctx, "layer_histogram.comp", layout.handle());
    const graph::BufferHandle histogram = g.createBuffer("app.histogram", {(bins + 1) * 4});
    struct Empty {};
    g.addPass<Empty>(
        "app.clear", [&](graph::PassBuilder& b, Empty&) { b.write(histogram, graph::Access::TransferDst); },
        [histogram](const Empty&, graph::PassContext& pc) {
          vkCmdFillBuffer(pc.cmd(), pc.buffer(histogram), 0, VK_WHOLE_SIZE, 0);
        });
    const graph::BufferHandle counts = capture.pixelWords;
    g.addPass<Empty>(
        "app.histogram",
        [&](graph::PassBuilder& b, Empty&) {
          b.read(counts, graph::Access::StorageReadCompute);
          b.write(histogram, graph::Access::StorageReadWriteCompute);
        },
        [&, counts, histogram](const Empty&, graph::PassContext& pc) {
          const VkDescriptorSet set = gpu::vulkan(pc).allocateSet(setLayout);
          gpu::DescriptorWriter()
              .buffer(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(counts))
              .buffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(histogram))
              .update(ctx, set);
          vkCmdBindPipeline(pc.cmd(), VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.handle());
          vkCmdBindDescriptorSets(pc.cmd(), VK_PIPELINE_BIND_POINT_COMPUTE, layout.handle(), 0, 1, &set, 0, nullptr);
          const uint32_t push[2] = {w * h, bins};
          vkCmdPushConstants(pc.cmd(), layout.handle(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, push);
          vkCmdDispatch(pc.cmd(), (w * h + 63) / 64, 1, 1);
        });
    passes::BufferReadback readback(ctx, g, histogram);

    gpu::GraphExecutor executor(ctx, g);
    sceneGpu.bind(executor, handles);
    readback.bind(executor);
    executor.run();
    const std::vector<uint32_t> words = readback.words();
    const uint64_t expected = passes::countFragments(ctx, sceneGpu);
    passes::CaptureStats stats;
    const bool haveStats = static_cast<const passes::Method&>(capture).captureStats(executor, stats);
    std::printf("custom pass: %u fragments (strata's count pass: %llu), capture lost %u\n", words[0],
                static_cast<unsigned long long>(expected), haveStats ? stats.geometryOverflow : 0u);
    for (uint32_t b = 0; b < bins; ++b)
      if (words[1 + b]) std::printf("  %2u%s fragments: %u pixels\n", b, b + 1 == bins ? "+" : "", words[1 + b]);
    std::printf("validation messages: %u\n", ctx.problemCount());
    return words[0] == expected && haveStats && ctx.problemCount() == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "custom_pass: %s\n", e.what());
    return 1;
  }
}
