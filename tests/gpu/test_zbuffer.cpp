// The Z-buffer pass through the render graph on lavapipe, checked against analytic coverage
// and occlusion-query sample counts, with validation on.
#include <algorithm>
#include <cmath>
#include <numeric>

#include <glm/glm.hpp>

#include "common/readback.h"
#include "common/scene_gpu.h"
#include "core/error.h"
#include "gpu/graph_executor.h"
#include "gpu/queries.h"
#include "gpu/shader_names.h"
#include "gpu_test.h"
#include "scene/scene.h"
#include "zbuffer/zbuffer_pass.h"

using namespace strata;
using strata::testing::GpuTest;

namespace {

constexpr uint32_t kW = 160, kH = 120;

// Pixels whose centre lies in the screen-space rectangle of a z-constant axis-aligned quad.
uint64_t coverageOfQuad(const glm::mat4& viewProj, float z, uint32_t w, uint32_t h) {
  float xlo = 1e9f, xhi = -1e9f, ylo = 1e9f, yhi = -1e9f;
  for (glm::vec2 c : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
    const glm::vec4 clip = viewProj * glm::vec4(c, z, 1.0f);
    const float px = (clip.x / clip.w * 0.5f + 0.5f) * static_cast<float>(w);
    const float py = (clip.y / clip.w * 0.5f + 0.5f) * static_cast<float>(h);
    xlo = std::min(xlo, px), xhi = std::max(xhi, px), ylo = std::min(ylo, py), yhi = std::max(yhi, py);
  }
  auto span = [](float lo, float hi, uint32_t n) {
    uint64_t k = 0;
    for (uint32_t i = 0; i < n; ++i) {
      const float c = static_cast<float>(i) + 0.5f;
      k += (c >= lo && c < hi) ? 1 : 0;
    }
    return k;
  };
  return span(xlo, xhi, w) * span(ylo, yhi, h);
}

uint64_t nonBackgroundPixels(const ImageRGBA8& img, const glm::vec4& bg) {
  uint64_t n = 0;
  const uint8_t r = static_cast<uint8_t>(std::lround(bg.r * 255.0f));
  for (uint32_t y = 0; y < img.height; ++y)
    for (uint32_t x = 0; x < img.width; ++x) n += std::abs(img.at(x, y)[0] - r) > 1 ? 1 : 0;
  return n;
}

struct Rendered {
  ImageRGBA8 image;
  std::string dot;
  std::vector<gpu::PassTiming> timings;
};

Rendered renderZBuffer(gpu::Context& ctx, const Scene& scene, std::vector<uint32_t> order = {}) {
  passes::SceneGpu sg(ctx, scene, kW, kH, std::move(order));
  passes::ZBufferMethod z(ctx);
  graph::Graph g;
  const auto h = sg.importInto(g);
  const auto color = z.build(g, sg, h);
  passes::Readback rb(ctx, g, color);
  gpu::GraphExecutor ex(ctx, g);
  sg.bind(ex, h);
  rb.bind(ex);
  Rendered r;
  r.timings = ex.run();
  r.image = rb.image();
  r.dot = g.toDot();
  return r;
}

}  // namespace

using ZBuffer = GpuTest;

TEST_F(ZBuffer, NearestQuadCoversExactlyTheAnalyticPixels) {
  const Scene scene = builtinScene("quads");
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const Rendered r = renderZBuffer(ctx(), scene);
  const uint64_t expected = coverageOfQuad(sg.viewProj(), 0.0f, kW, kH);
  ASSERT_GT(expected, 1000u);
  EXPECT_EQ(nonBackgroundPixels(r.image, scene.background), expected);
  ASSERT_EQ(r.timings.size(), 2u);
  EXPECT_EQ(r.timings[0].pass, "zbuffer");
  EXPECT_EQ(r.timings[1].pass, "readback");
}

TEST_F(ZBuffer, OcclusionQueriesCountEveryFragmentWithoutDepthTestAndTheNearestWithIt) {
  // A graph with a counting pass beside the Z-buffer: one occlusion scope without depth
  // test (all layers) and the Z-buffer's own image for the nearest layer.
  const Scene scene = builtinScene("quads");
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  gpu::DescriptorSetLayout setLayout(
      ctx(), passes::SceneGpu::bindings(VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT));
  gpu::PipelineLayout layout(ctx(), {setLayout.handle()}, 4);
  gpu::GraphicsPipelineDesc d;
  d.vertexShader = gpu::shader("scene_flat.vert");
  d.fragmentShader = gpu::shader("zbuffer.frag");
  d.layout = layout.handle();
  d.colorFormats = {VK_FORMAT_R8G8B8A8_UNORM};
  d.depthFormat = VK_FORMAT_D32_SFLOAT;
  d.depthTest = false;
  d.depthWrite = false;
  d.vertexStride = passes::SceneGpu::kVertexStride;
  d.attributes = {{0, VK_FORMAT_R32G32B32_SFLOAT, 0}, {1, VK_FORMAT_R32G32B32_SFLOAT, 12}};
  gpu::Pipeline noDepth(ctx(), d);
  d.depthTest = true;
  d.depthWrite = true;
  gpu::Pipeline withDepth(ctx(), d);
  gpu::OcclusionQueries occ(ctx(), 2);

  graph::Graph g;
  const auto h = sg.importInto(g);
  struct Data {
    graph::ImageHandle color, depth;
  };
  g.addPass<Data>(
      "count",
      [&](graph::PassBuilder& b, Data& data) {
        sg.declareReads(b, h);
        data.color =
            b.write(b.createImage("scratch", {kW, kH, VK_FORMAT_R8G8B8A8_UNORM}), graph::Access::ColorAttachmentWrite);
        data.depth =
            b.write(b.createImage("depth", {kW, kH, VK_FORMAT_D32_SFLOAT}), graph::Access::DepthAttachmentWrite);
        b.sideEffect();  // the queries are its output
      },
      [&](const Data& data, graph::PassContext& pc) {
        auto& vk = gpu::vulkan(pc);
        VkDescriptorSet set = vk.allocateSet(setLayout);
        sg.writeDescriptors(ctx(), set);
        VkCommandBuffer cmd = pc.cmd();
        occ.reset(cmd);
        passes::beginColorDepthRendering(cmd, pc.view(data.color), pc.view(data.depth), kW, kH, glm::vec4(0.0f), true);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout.handle(), 0, 1, &set, 0, nullptr);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, noDepth.handle());
        occ.begin(cmd, "all_fragments");
        sg.recordDraws(cmd, layout.handle());
        occ.end(cmd, "all_fragments");
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, withDepth.handle());
        occ.begin(cmd, "nearest");
        sg.recordDraws(cmd, layout.handle());
        occ.end(cmd, "nearest");
        vkCmdEndRendering(cmd);
      });
  gpu::GraphExecutor ex(ctx(), g);
  sg.bind(ex, h);
  ex.run();
  const auto counts = occ.results();
  uint64_t all = 0;
  for (int i = 0; i < 16; ++i) all += coverageOfQuad(sg.viewProj(), -0.1f * static_cast<float>(i), kW, kH);
  EXPECT_EQ(counts.at("all_fragments"), all);
  // Quads are drawn front to back in one draw, so with LESS only the nearest passes.
  EXPECT_EQ(counts.at("nearest"), coverageOfQuad(sg.viewProj(), 0.0f, kW, kH));
}

TEST_F(ZBuffer, ImageDoesNotDependOnDrawOrder) {
  const Scene scene = builtinScene("cubes");
  const Rendered a = renderZBuffer(ctx(), scene, {0, 1, 2});
  const Rendered b = renderZBuffer(ctx(), scene, {2, 0, 1});
  const auto cmp = compareImages(a.image, b.image, {0, 0.0});
  EXPECT_EQ(cmp.differentPixels, 0u) << cmp.summary();
}

TEST_F(ZBuffer, CulledPassNeverRunsAndTheDumpSaysSo) {
  const Scene scene = builtinScene("cubes");
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  passes::ZBufferMethod z(ctx());
  graph::Graph g;
  const auto h = sg.importInto(g);
  const auto color = z.build(g, sg, h);
  bool heatRan = false;
  struct Empty {};
  g.addPass<Empty>(
      "unused_heatmap",
      [&](graph::PassBuilder& b, Empty&) {
        b.write(b.createImage("heat", {kW, kH, VK_FORMAT_R8G8B8A8_UNORM}), graph::Access::TransferDst);
      },
      [&](const Empty&, graph::PassContext&) { heatRan = true; });
  passes::Readback rb(ctx(), g, color);
  gpu::GraphExecutor ex(ctx(), g);
  sg.bind(ex, h);
  rb.bind(ex);
  const auto timings = ex.run();
  EXPECT_FALSE(heatRan);
  EXPECT_TRUE(g.findPass("unused_heatmap")->culled);
  for (const auto& t : timings) EXPECT_NE(t.pass, "unused_heatmap");
  EXPECT_NE(g.toDot().find("unused_heatmap\\n(culled)"), std::string::npos);
  // The culled pass's image was never allocated: only the Z-buffer's colour and depth.
  EXPECT_LE(ex.transientBytes(), 2ull * kW * kH * 4 + 65536);
}

TEST_F(ZBuffer, MissingBindingOfAnImportedResourceIsAnError) {
  const Scene scene = builtinScene("cubes");
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  passes::ZBufferMethod z(ctx());
  graph::Graph g;
  const auto h = sg.importInto(g);
  const auto color = z.build(g, sg, h);
  passes::Readback rb(ctx(), g, color);
  gpu::GraphExecutor ex(ctx(), g);
  sg.bind(ex, h);  // the readback buffer is not bound
  EXPECT_THROW(ex.record(), strata::Error);
}
