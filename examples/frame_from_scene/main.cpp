// Embedding strata, example 1: a frame from a scene file. The scene's materials and requests
// decide the graph (opaque objects through the Z-buffer, transparent ones through a capture
// chosen automatically for the scene's accuracy requirement, effects only where asked); the
// camera and the size are set through the Frame. Exits non-zero on a validation message.
//   frame_from_scene SCENE.json OUT.png [METHOD (default auto)]
#include <cstdio>

#include <strata/strata.h>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: frame_from_scene SCENE.json OUT.png [METHOD]\n");
    return 2;
  }
  try {
    strata::gpu::ContextOptions opts;
    opts.validation = true;
    strata::gpu::Context ctx(opts);
    const strata::Scene scene = strata::loadScene(argv[1]);

    strata::passes::FrameOptions fo;
    fo.width = 320;
    fo.height = 240;
    fo.method = argc > 3 ? argv[3] : "auto";
    strata::passes::Frame frame(ctx, scene, fo);
    std::printf("%s", frame.plan().summary().c_str());
    std::printf("passes: %u built, %zu live\n", frame.passesBuilt(), frame.livePasses().size());
    frame.run();
    const strata::ImageRGBA8 first = frame.image();
    strata::writePng(argv[2], first);

    // The camera and viewport API: orbit a little, then resize; each rebuilds the graph.
    strata::Camera cam = scene.camera;
    cam.eye = cam.target + 0.9f * (cam.eye - cam.target);
    frame.setCamera(cam);
    frame.run();
    const bool moved = frame.image().pixels != first.pixels;
    frame.resize(160, 120);
    frame.run();
    const strata::ImageRGBA8 small = frame.image();
    std::printf("validation messages: %u, camera moved the image: %s, resized to %ux%u\n", ctx.problemCount(),
                moved ? "yes" : "no", small.width, small.height);
    return ctx.problemCount() == 0 && moved && small.width == 160 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "frame_from_scene: %s\n", e.what());
    return 1;
  }
}
