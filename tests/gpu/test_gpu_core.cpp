// lavapipe tests of the Vulkan layer: features, limits, accounting, queries.
#include <cstring>

#include "core/error.h"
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
