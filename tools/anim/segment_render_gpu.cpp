#include <glm/glm.hpp>

#include "common/readback.h"
#include "common/scene_gpu.h"
#include "gpu/graph_executor.h"
#include "image/image.h"
#include "scene/scene.h"
#include "segment_render.h"
#include "zbuffer/zbuffer_pass.h"

namespace strata::tools {

void renderSegmentFrames(const Eigen::Matrix3Xi& faces, const std::vector<SegmentFrame>& frames, uint32_t width,
                         uint32_t height) {
  if (frames.empty()) return;
  gpu::Context ctx;
  passes::ZBufferMethod zbuffer(ctx);
  // One camera for all frames, framing the union of their bounds (the animation may travel).
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const SegmentFrame& fr : frames)
    for (Eigen::Index v = 0; v < fr.positions->cols(); ++v) {
      const glm::vec3 p(static_cast<float>((*fr.positions)(0, v)), static_cast<float>((*fr.positions)(1, v)),
                        static_cast<float>((*fr.positions)(2, v)));
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
  const Camera camera = frameBounds(lo, hi, {0.9f, 0.35f, 1.0f}, 40.0f);
  for (size_t f = 0; f < frames.size(); ++f) {
    const SegmentFrame& fr = frames[f];
    // One mesh (and object) per segment label, faces by their first vertex's label. Each mesh
    // holds only the vertices its faces use (remapped), so the vertex storage grows with the
    // mesh, not with mesh x segments (a 42K-vertex animation with ~100 segments needed 416 MiB).
    int labels = 0;
    for (int l : *fr.labels) labels = std::max(labels, l + 1);
    Scene scene;
    scene.name = "segments";
    scene.source = fr.file;
    scene.background = {1.0f, 1.0f, 1.0f, 1.0f};
    std::vector<int> meshOf(static_cast<size_t>(labels), -1);
    std::vector<std::vector<uint32_t>> localIndex;  // per mesh: global vertex -> local index + 1 (0 = absent)
    const size_t vertexCount = static_cast<size_t>(fr.positions->cols());
    for (Eigen::Index t = 0; t < faces.cols(); ++t) {
      const int l = (*fr.labels)[static_cast<size_t>(faces(0, t))];
      if (meshOf[static_cast<size_t>(l)] < 0) {
        meshOf[static_cast<size_t>(l)] = static_cast<int>(scene.meshes.size());
        scene.meshes.emplace_back();
        scene.meshes.back().name = "segment" + std::to_string(l);
        localIndex.emplace_back(vertexCount, 0u);
        const anim::Rgb c = static_cast<size_t>(l) < fr.colours->colour.size()
                                ? fr.colours->colour[static_cast<size_t>(l)]
                                : anim::Rgb{0.5f, 0.5f, 0.5f};
        scene.objects.push_back(SceneObject{"segment" + std::to_string(l),
                                            static_cast<uint32_t>(scene.meshes.size() - 1),
                                            glm::mat4(1.0f),
                                            {c.r, c.g, c.b, 1.0f}});
      }
      const size_t mi = static_cast<size_t>(meshOf[static_cast<size_t>(l)]);
      Mesh& m = scene.meshes[mi];
      std::vector<uint32_t>& local = localIndex[mi];
      for (int k = 0; k < 3; ++k) {
        const Eigen::Index v = faces(k, t);
        uint32_t& slot = local[static_cast<size_t>(v)];
        if (slot == 0u) {
          m.positions.emplace_back(static_cast<float>((*fr.positions)(0, v)), static_cast<float>((*fr.positions)(1, v)),
                                   static_cast<float>((*fr.positions)(2, v)));
          slot = static_cast<uint32_t>(m.positions.size());
        }
        m.indices.push_back(slot - 1u);
      }
    }
    for (Mesh& m : scene.meshes) computeNormals(m);
    scene.camera = camera;
    passes::SceneGpu sg(ctx, scene, width, height);
    graph::Graph g;
    const auto h = sg.importInto(g);
    const auto color = zbuffer.build(g, sg, h);
    passes::Readback rb(ctx, g, color);
    gpu::GraphExecutor ex(ctx, g);
    sg.bind(ex, h);
    rb.bind(ex);
    ex.run();
    writePng(fr.file, rb.image());
  }
}

}  // namespace strata::tools
