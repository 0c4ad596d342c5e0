// Embedding strata: build a render graph with the Z-buffer pass on a built-in scene, run it
// with validation on, and write the frame. Exits non-zero on any validation message.
#include <cstdio>

#include "common/readback.h"
#include "common/scene_gpu.h"
#include "gpu/graph_executor.h"
#include "scene/scene.h"
#include "zbuffer/zbuffer_pass.h"

int main(int argc, char** argv) {
  try {
    strata::gpu::ContextOptions opts;
    opts.validation = true;
    strata::gpu::Context ctx(opts);
    const strata::Scene scene = strata::builtinScene("cubes");
    strata::passes::SceneGpu sceneGpu(ctx, scene, 320, 240);
    strata::passes::ZBufferMethod zbuffer(ctx);

    strata::graph::Graph graph;
    const auto handles = sceneGpu.importInto(graph);
    const auto color = zbuffer.build(graph, sceneGpu, handles);
    strata::passes::Readback readback(ctx, graph, color);

    strata::gpu::GraphExecutor executor(ctx, graph);
    sceneGpu.bind(executor, handles);
    readback.bind(executor);
    for (const auto& t : executor.run()) std::printf("%s: %.3f ms\n", t.pass.c_str(), t.gpuMs);
    const strata::ImageRGBA8 frame = readback.image();
    strata::writePng(argc > 1 ? argv[1] : "embed.png", frame);
    // Something was drawn: the centre pixel is not the background.
    const uint8_t* centre = frame.at(frame.width / 2, frame.height / 2);
    const bool drew = centre[0] != static_cast<uint8_t>(scene.background.r * 255.0f + 0.5f);
    std::printf("validation messages: %u, centre drawn: %s\n", ctx.problemCount(), drew ? "yes" : "no");
    return ctx.problemCount() == 0 && drew ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "embed_example: %s\n", e.what());
    return 1;
  }
}
