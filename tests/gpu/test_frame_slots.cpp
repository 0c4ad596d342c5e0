// The executor's frame slots with an external image rebound per frame (what strata-view
// does with swapchain images): each slot records the graph with the image bound when it is
// recorded, the graph's final barrier releases the image, and two frames are in flight.
#include <cstring>

#include "core/error.h"
#include "gpu/graph_executor.h"
#include "gpu_test.h"

using namespace strata;

namespace {

class FrameSlots : public strata::testing::GpuTest {};

struct Clear {
  graph::ImageHandle target;
};

// Adds an external 4x4 RGBA8 image cleared to `shade` (read when the pass is recorded).
graph::ImageHandle addClear(graph::Graph& g, const uint32_t& shade) {
  const graph::ImageHandle ext =
      g.importImage("external", {4, 4, VK_FORMAT_R8G8B8A8_UNORM},
                    graph::ImportState{graph::Access::TransferDst, true, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT});
  g.releaseAs(ext, graph::Access::TransferSrc);
  g.addPass<Clear>(
      "clear", [&](graph::PassBuilder& b, Clear& d) { d.target = b.write(ext, graph::Access::TransferDst); },
      [&shade](const Clear& d, graph::PassContext& pc) {
        VkClearColorValue c{};
        c.float32[0] = static_cast<float>(shade) / 255.0f;
        c.float32[3] = 1.0f;
        const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        vkCmdClearColorImage(pc.cmd(), pc.image(d.target), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &c, 1, &range);
      });
  return ext;
}

// The first texel's red byte of an image the graph released to TRANSFER_SRC_OPTIMAL.
uint8_t firstRed(gpu::Context& ctx, const gpu::Image& image) {
  gpu::Buffer host(ctx, {"readback", 4 * 4 * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryKind::HostVisible});
  ctx.submitAndWait([&](VkCommandBuffer cmd) {
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {4, 4, 1};
    vkCmdCopyImageToBuffer(cmd, image.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, host.handle(), 1, &region);
  });
  return static_cast<const uint8_t*>(host.mapped())[0];
}

}  // namespace

TEST_F(FrameSlots, ExternalImageReboundPerFrameIsWrittenAndReleased) {
  // As a swapchain image: a colour target that transfers write and read.
  const VkImageUsageFlags usage =
      VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  gpu::Image images[2] = {gpu::Image(ctx(), {"ext0", 4, 4, VK_FORMAT_R8G8B8A8_UNORM, usage}),
                          gpu::Image(ctx(), {"ext1", 4, 4, VK_FORMAT_R8G8B8A8_UNORM, usage})};
  uint32_t shade = 0;
  graph::Graph g;
  const graph::ImageHandle ext = addClear(g, shade);
  g.compile();
  ASSERT_EQ(g.finalBarriers().size(), 1u);
  gpu::GraphExecutor ex(ctx(), g);
  ex.createFrameSlots(2);
  bool timed = false;
  for (uint32_t frame = 0; frame < 6; ++frame) {
    const uint32_t slot = frame % 2;
    for (const gpu::PassTiming& t : ex.waitSlot(slot)) timed = timed || t.pass == "clear";
    const gpu::Image& target = images[frame % 2];
    ex.bindExternal(ext, target.handle(), target.view());
    shade = 10 * (frame + 1);
    ex.recordSlot(slot);
    ex.submitSlot(slot, {});  // no semaphores: the next frame is submitted before this one is waited
  }
  ex.waitAllSlots();
  EXPECT_TRUE(timed);
  EXPECT_EQ(firstRed(ctx(), images[0]), 50);  // frame 4
  EXPECT_EQ(firstRed(ctx(), images[1]), 60);  // frame 5
}

TEST_F(FrameSlots, AnUnboundExternalImageIsAnErrorAndSlotsAreChecked) {
  uint32_t shade = 0;
  graph::Graph g;
  addClear(g, shade);
  gpu::GraphExecutor ex(ctx(), g);
  ex.createFrameSlots(1);
  EXPECT_THROW(ex.recordSlot(0), Error);
  EXPECT_THROW(ex.submitSlot(0, {}), Error);  // never recorded
  EXPECT_THROW(ex.createFrameSlots(1), Error);
}
