// lavapipe tests of the Vulkan layer: features, limits, accounting, queries.
#include <cstring>

#include "core/error.h"
#include "gpu/graph_executor.h"
#include "gpu/pipeline.h"
#include "gpu/queries.h"
#include "gpu/resources.h"
#include "gpu_test.h"

using namespace strata;
using strata::testing::GpuTest;

using GpuCore = GpuTest;

TEST_F(GpuCore, DeviceIsVulkan13AndFeaturesAreReportedByName) {
  EXPECT_GE(ctx().properties().apiVersion, VK_API_VERSION_1_3);
  bool sawInterlock = false, sawInt64 = false;
  for (const auto& [name, on] : ctx().features().list()) {
    sawInterlock = sawInterlock || name == "fragmentShaderPixelInterlock";
    sawInt64 = sawInt64 || name == "shaderBufferInt64Atomics";
  }
  EXPECT_TRUE(sawInterlock);
  EXPECT_TRUE(sawInt64);
  if (ctx().deviceName().find("llvmpipe") != std::string::npos) {
    // LAVAPIPE.md: 64-bit buffer atomics yes, interlock no.
    EXPECT_TRUE(ctx().features().int64BufferAtomics);
    EXPECT_FALSE(ctx().features().fragmentShaderInterlock);
  }
}

TEST_F(GpuCore, StorageBufferOverTheBindingLimitIsRefusedWithTheLimitsName) {
  const VkDeviceSize limit = ctx().limits().maxStorageBufferRange;
  try {
    gpu::Buffer b(ctx(), {"too_big", limit + 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT});
    FAIL() << "a storage buffer over maxStorageBufferRange was created";
  } catch (const DeviceLimitError& e) {
    EXPECT_NE(std::string(e.what()).find("maxStorageBufferRange"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("too_big"), std::string::npos) << e.what();
  }
}

TEST_F(GpuCore, SplitBindingCoversTheBufferInRangesWithinTheLimit) {
  const VkDeviceSize limit = ctx().limits().maxStorageBufferRange;
  if (limit > (VkDeviceSize(1) << 28)) GTEST_SKIP() << "device limit too large to test cheaply";
  gpu::MemoryAccount acct;
  gpu::Buffer b(ctx(), {"pool", limit + limit / 2, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryKind::Device, true},
                &acct);
  const auto ranges = b.storageRanges();
  ASSERT_EQ(ranges.size(), 2u);
  VkDeviceSize covered = 0;
  for (const auto& [off, len] : ranges) {
    EXPECT_EQ(off, covered);
    EXPECT_LE(len, limit);
    EXPECT_EQ(off % ctx().limits().minStorageBufferOffsetAlignment, 0u);
    covered += len;
  }
  EXPECT_EQ(covered, b.size());
  EXPECT_GE(acct.current(), b.size());
}

TEST_F(GpuCore, EveryAllocationIsAccounted) {
  gpu::MemoryAccount acct;
  {
    gpu::Buffer a(ctx(), {"a", 1000, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT}, &acct);
    gpu::Image img(ctx(), {"img", 64, 32, VK_FORMAT_R8G8B8A8_UNORM, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT}, &acct);
    EXPECT_GE(acct.current(), 1000u + 64u * 32u * 4u);
    EXPECT_EQ(acct.current(), a.allocatedBytes() + img.allocatedBytes());
  }
  EXPECT_EQ(acct.current(), 0u);
  EXPECT_GE(acct.peak(), 1000u + 64u * 32u * 4u);
}

TEST_F(GpuCore, ImageOverMaxDimensionIsRefused) {
  const uint32_t too = ctx().limits().maxImageDimension2D + 1;
  EXPECT_THROW(gpu::Image(ctx(), {"huge", too, 4, VK_FORMAT_R8G8B8A8_UNORM, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT}),
               DeviceLimitError);
}

TEST_F(GpuCore, UploadAndDownloadRoundTrip) {
  gpu::Buffer b(ctx(), {"roundtrip", 4096, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT});
  std::vector<uint32_t> data(1024);
  for (uint32_t i = 0; i < 1024; ++i) data[i] = i * 2654435761u;
  b.upload(data.data(), 4096);
  const auto back = b.download();
  ASSERT_EQ(back.size(), 4096u);
  EXPECT_EQ(std::memcmp(back.data(), data.data(), 4096), 0);
}

TEST_F(GpuCore, TimestampScopesAreNamedAndOrdered) {
  gpu::TimestampQueries ts(ctx(), 4);
  gpu::Buffer b(ctx(), {"fill", 1 << 20, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT});
  ctx().submitAndWait([&](VkCommandBuffer cmd) {
    ts.reset(cmd);
    ts.begin(cmd, "fill");
    vkCmdFillBuffer(cmd, b.handle(), 0, VK_WHOLE_SIZE, 7u);
    ts.end(cmd, "fill");
    ts.begin(cmd, "empty");
    ts.end(cmd, "empty");
  });
  const auto r = ts.resultsMs();
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].first, "fill");
  EXPECT_EQ(r[1].first, "empty");
  EXPECT_GE(r[0].second, 0.0);
  EXPECT_LT(r[0].second, 10000.0);
  const auto bytes = b.download();
  uint32_t v;
  std::memcpy(&v, bytes.data() + 4096, 4);
  EXPECT_EQ(v, 7u);
}

TEST_F(GpuCore, QueryScopeMisuseIsAnError) {
  gpu::TimestampQueries ts(ctx(), 1);
  ctx().submitAndWait([&](VkCommandBuffer cmd) {
    ts.reset(cmd);
    ts.begin(cmd, "a");
    EXPECT_THROW(ts.begin(cmd, "a"), Error);
    EXPECT_THROW(ts.begin(cmd, "b"), Error);  // pool of one scope
    EXPECT_THROW(ts.end(cmd, "c"), Error);
    ts.end(cmd, "a");
  });
}

TEST(GpuValidation, TheMessengerCountsAnInvalidCall) {
  // Proves the fixture's zero-message check can fail: a second context, a deliberate misuse.
  gpu::ContextOptions o;
  o.validation = true;
  o.printMessages = false;
  gpu::Context c(o);
  ASSERT_EQ(c.problemCount(), 0u);
  VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bci.size = 0;  // VUID-VkBufferCreateInfo-size-00912
  bci.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  VkBuffer b = VK_NULL_HANDLE;
  vkCreateBuffer(c.device(), &bci, nullptr, &b);
  if (b) vkDestroyBuffer(c.device(), b, nullptr);
  EXPECT_GT(c.messages().errors.load(), 0u);
}

TEST_F(GpuCore, ComputePipelineWithSpecializationConstants) {
  // fill_u32.comp takes its workgroup size from constant 0 (LocalSizeId: needs maintenance4,
  // LAVAPIPE.md) and its default value from constant 1.
  gpu::DescriptorSetLayout setLayout(ctx(), {{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT}});
  gpu::PipelineLayout layout(ctx(), {setLayout.handle()}, 12, VK_SHADER_STAGE_COMPUTE_BIT);
  gpu::Pipeline fill(ctx(), "fill_u32.comp", layout.handle(), gpu::SpecConstants().set(0, 64u).set(1, 0xdeadbeefu));
  gpu::DescriptorPool pool(ctx(), 2);
  const uint32_t n = 1000;
  gpu::Buffer b(ctx(), {"words", n * 4 + 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT});
  VkDescriptorSet set = pool.allocate(setLayout);
  gpu::DescriptorWriter().buffer(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, b.handle()).update(ctx(), set);
  ctx().submitAndWait([&](VkCommandBuffer cmd) {
    vkCmdFillBuffer(cmd, b.handle(), 0, VK_WHOLE_SIZE, 1u);
    gpu::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                       VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, fill.handle());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout.handle(), 0, 1, &set, 0, nullptr);
    const uint32_t params[3] = {n, 1u, 0u};
    vkCmdPushConstants(cmd, layout.handle(), VK_SHADER_STAGE_COMPUTE_BIT, 0, 12, params);
    vkCmdDispatch(cmd, (n + 63) / 64, 1, 1);
  });
  const auto bytes = b.download();
  std::vector<uint32_t> w(bytes.size() / 4);
  std::memcpy(w.data(), bytes.data(), bytes.size());
  for (uint32_t i = 0; i < n; ++i) ASSERT_EQ(w[i], 0xdeadbeefu) << i;
  for (uint32_t i = n; i < w.size(); ++i) EXPECT_EQ(w[i], 1u) << "wrote past count at " << i;
}
