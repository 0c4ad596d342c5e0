// lavapipe tests of the Vulkan layer: features, limits, accounting, queries.
#include <algorithm>
#include <cstring>
#include <utility>
#include <vector>

#include "abi/storage_abi.h"
#include "core/error.h"
#include "gpu/graph_executor.h"
#include "gpu/pipeline.h"
#include "gpu/queries.h"
#include "gpu/resources.h"
#include "gpu/shader_names.h"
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
  // Bound as ranges of rangeBytes (as FragmentCapture binds its node pool).
  std::vector<std::pair<VkDeviceSize, VkDeviceSize>> ranges;
  const VkDeviceSize step = gpu::Buffer::rangeBytes(ctx(), 4);
  for (VkDeviceSize off = 0; off < b.size(); off += step) ranges.emplace_back(off, std::min(step, b.size() - off));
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
  gpu::Pipeline fill(
      ctx(), gpu::shader("fill_u32.comp"), layout.handle(),
      gpu::SpecConstants().set(strata::abi::kSpecWorkgroupSize, 64u).set(strata::abi::kSpecDefaultValue, 0xdeadbeefu));
  gpu::DescriptorPool pool(ctx(), 2);
  const uint32_t n = 1000;
  gpu::Buffer b(ctx(), {"words", n * 4 + 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT});
  VkDescriptorSet set = pool.allocate(setLayout);
  gpu::DescriptorWriter().buffer(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, b.handle()).update(ctx(), set);
  ctx().submitAndWait([&](VkCommandBuffer cmd) {
    vkCmdFillBuffer(cmd, b.handle(), 0, VK_WHOLE_SIZE, 1u);
    // vkCmdFillBuffer is a transfer-class write (synchronization validation files it under
    // COPY): the barrier's source scope is every transfer stage, not CLEAR alone.
    gpu::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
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

// ---- the graph sees all GPU work: declared access only, sync validation live ------------

TEST_F(GpuCore, ExecutorRefusesABufferThePassDidNotDeclare) {
  if (!graph::graphChecksEnabled()) GTEST_SKIP() << "built without STRATA_GRAPH_CHECKS";
  graph::Graph g;
  gpu::Buffer hostA(ctx(), {"a", 256, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryKind::HostVisible});
  gpu::Buffer hostB(ctx(), {"b", 256, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryKind::HostVisible});
  const graph::BufferHandle a = g.importBuffer("a", {256});
  const graph::BufferHandle b = g.importBuffer("b", {256});
  struct Data {};
  g.addPass<Data>(
      "clear_a", [&](graph::PassBuilder& pb, Data&) { pb.write(a, graph::Access::TransferDst); },
      [&](const Data&, graph::PassContext& pc) {
        vkCmdFillBuffer(pc.cmd(), pc.buffer(a), 0, VK_WHOLE_SIZE, 1u);
        vkCmdFillBuffer(pc.cmd(), pc.buffer(b), 0, VK_WHOLE_SIZE, 2u);  // b: not declared
      });
  g.addPass<Data>(
      "touch_b", [&](graph::PassBuilder& pb, Data&) { pb.write(b, graph::Access::TransferDst); },
      [&](const Data&, graph::PassContext& pc) { vkCmdFillBuffer(pc.cmd(), pc.buffer(b), 0, 4, 3u); });
  gpu::GraphExecutor ex(ctx(), g);
  ex.bind(a, hostA);
  ex.bind(b, hostB);
  try {
    ex.record();
    FAIL() << "an undeclared buffer was handed to a pass";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("pass 'clear_a'"), std::string::npos) << what;
    EXPECT_NE(what.find("'b'"), std::string::npos) << what;
    EXPECT_NE(what.find("did not declare"), std::string::npos) << what;
  }
  // The refused recording left the command buffer open: the executor is dropped unsubmitted.
}

TEST_F(GpuCore, SynchronizationValidationReportsTheHazardOfASuppressedBarrier) {
  // Two passes write one buffer: the graph derives a write-after-write barrier between them.
  // With that barrier suppressed (test-only hook), synchronization validation must report the
  // hazard, proving it is on in every GPU test; with the barrier, nothing is reported.
  ASSERT_TRUE(ctx().synchronizationValidationEnabled());
  for (const bool suppress : {false, true}) {
    graph::Graph g;
    gpu::Buffer host(ctx(), {"words", 4096, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryKind::HostVisible});
    const graph::BufferHandle words = g.importBuffer("words", {4096});
    struct Data {};
    for (const uint32_t value : {1u, 2u})
      g.addPass<Data>(
          "fill_" + std::to_string(value),
          [&](graph::PassBuilder& pb, Data&) { pb.write(words, graph::Access::TransferDst); },
          [words, value](const Data&, graph::PassContext& pc) {
            vkCmdFillBuffer(pc.cmd(), pc.buffer(words), 0, VK_WHOLE_SIZE, value);
          });
    g.releaseAs(words, graph::Access::HostRead);
    g.compile();
    ASSERT_FALSE(g.findPass("fill_2")->barriers.empty());
    gpu::GraphExecutor ex(ctx(), g);
    ex.bind(words, host);
    if (suppress) ex.suppressBarriersBeforeForTest("fill_2");
    ex.run();
    EXPECT_EQ(static_cast<const uint32_t*>(host.mapped())[1023], 2u);
    const std::vector<std::string> messages = takeMessages();
    if (!suppress) {
      EXPECT_TRUE(messages.empty()) << messages.front();
      continue;
    }
    ASSERT_FALSE(messages.empty()) << "no hazard reported without the barrier";
    bool waw = false;
    for (const std::string& m : messages) waw = waw || m.find("SYNC-HAZARD-WRITE-AFTER-WRITE") != std::string::npos;
    EXPECT_TRUE(waw) << messages.front();
  }
}

TEST_F(GpuCore, RecordTwiceReusesTheExecutorsCommandBuffer) {
  graph::Graph g;
  gpu::Buffer host(ctx(), {"words", 256, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryKind::HostVisible});
  const graph::BufferHandle words = g.importBuffer("words", {256});
  struct Data {};
  uint32_t value = 5;
  g.addPass<Data>(
      "fill", [&](graph::PassBuilder& pb, Data&) { pb.write(words, graph::Access::TransferDst); },
      [&value, words](const Data&, graph::PassContext& pc) {
        vkCmdFillBuffer(pc.cmd(), pc.buffer(words), 0, VK_WHOLE_SIZE, value);
      });
  g.releaseAs(words, graph::Access::HostRead);
  gpu::GraphExecutor ex(ctx(), g);
  ex.bind(words, host);
  ex.record();
  ex.run();
  EXPECT_EQ(static_cast<const uint32_t*>(host.mapped())[0], 5u);
  value = 9;
  ex.record();  // re-records into the same command buffer (no second allocation to leak)
  ex.run();
  EXPECT_EQ(static_cast<const uint32_t*>(host.mapped())[0], 9u);
}
