// GPU-free tests of the render graph core: ordering, culling, barrier derivation, dot dump.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.h"
#include "graph/graph.h"
#include "graph/pass_context.h"

using namespace strata::graph;

namespace {
struct Empty {};
const ImageDesc kColor{64, 64, VK_FORMAT_R8G8B8A8_UNORM};
const ImageDesc kDepth{64, 64, VK_FORMAT_D32_SFLOAT};

std::vector<std::string> orderNames(const Graph& g) {
  std::vector<std::string> out;
  for (uint32_t p : g.order()) out.push_back(g.passes()[p].name);
  return out;
}

const Barrier* barrierFor(const Graph& g, const std::string& pass, uint32_t resource) {
  for (const Barrier& b : g.findPass(pass)->barriers)
    if (b.resource == resource) return &b;
  return nullptr;
}
}  // namespace

TEST(Graph, CullsPassesNoRootNeeds) {
  Graph g;
  ImageHandle color = g.createImage("color", kColor);
  ImageHandle unused = g.createImage("heat", kColor);
  BufferHandle host = g.importBuffer("readback", {64 * 64 * 4});
  g.addPass<Empty>(
      "draw", [&](PassBuilder& b, Empty&) { b.write(color, Access::ColorAttachmentWrite); },
      [](const Empty&, PassContext&) {});
  g.addPass<Empty>(
      "heatmap", [&](PassBuilder& b, Empty&) { b.write(unused, Access::StorageWriteCompute); },
      [](const Empty&, PassContext&) {});
  g.addPass<Empty>(
      "readback",
      [&](PassBuilder& b, Empty&) {
        b.read(color, Access::TransferSrc);
        b.write(host, Access::TransferDst);
      },
      [](const Empty&, PassContext&) {});
  g.compile();
  EXPECT_EQ(orderNames(g), (std::vector<std::string>{"draw", "readback"}));
  EXPECT_TRUE(g.findPass("heatmap")->culled);
  EXPECT_FALSE(g.resource(unused).used);
  // The dump names the culled pass as such.
  const std::string dot = g.toDot();
  EXPECT_NE(dot.find("heatmap\\n(culled)"), std::string::npos);
  EXPECT_EQ(dot.find("draw\\n(culled)"), std::string::npos);
}

TEST(Graph, SideEffectAndOutputAreRoots) {
  Graph g;
  ImageHandle a = g.createImage("a", kColor);
  ImageHandle b = g.createImage("b", kColor);
  g.addPass<Empty>(
      "query", [&](PassBuilder& pb, Empty&) { pb.sideEffect(); }, [](const Empty&, PassContext&) {});
  g.addPass<Empty>(
      "writeA", [&](PassBuilder& pb, Empty&) { pb.write(a, Access::ColorAttachmentWrite); },
      [](const Empty&, PassContext&) {});
  g.addPass<Empty>(
      "writeB", [&](PassBuilder& pb, Empty&) { pb.write(b, Access::ColorAttachmentWrite); },
      [](const Empty&, PassContext&) {});
  g.markOutput(b);
  g.compile();
  EXPECT_FALSE(g.findPass("query")->culled);
  EXPECT_TRUE(g.findPass("writeA")->culled);
  EXPECT_FALSE(g.findPass("writeB")->culled);
}

TEST(Graph, ImportedWriteIsSideEffectSoUploadIsNotCulled) {
  // A pass that only writes an imported buffer (skinned vertices) must survive (STYLE.md).
  Graph g;
  BufferHandle verts = g.importBuffer("skinned_vertices", {1024});
  g.addPass<Empty>(
      "skin", [&](PassBuilder& pb, Empty&) { pb.write(verts, Access::StorageWriteCompute); },
      [](const Empty&, PassContext&) {});
  g.compile();
  EXPECT_FALSE(g.findPass("skin")->culled);
}

TEST(Graph, SkinPassWritingImportedVerticesIsKeptAndOrdersTheDraw) {
  // The GPU skinning pass (passes/skinning) alone in a graph, writing the imported scene
  // vertex buffer: a root, never culled. A draw reading the same buffer as vertex input
  // follows it with a compute-write -> vertex-attribute-read barrier.
  Graph g;
  BufferHandle verts = g.importBuffer("scene.vertices", {24 * 100}, ImportState{Access::TransferDst, false});
  BufferHandle bones = g.importBuffer("skin.bones", {48 * 4}, ImportState{Access::TransferDst, false});
  g.addPass<Empty>(
      "skin",
      [&](PassBuilder& b, Empty&) {
        b.read(bones, Access::StorageReadCompute);
        b.write(verts, Access::StorageWriteCompute);
      },
      [](const Empty&, PassContext&) {});
  g.compile();
  EXPECT_FALSE(g.findPass("skin")->culled);
  EXPECT_EQ(orderNames(g), (std::vector<std::string>{"skin"}));

  Graph g2;
  verts = g2.importBuffer("scene.vertices", {24 * 100}, ImportState{Access::TransferDst, false});
  g2.addPass<Empty>(
      "skin", [&](PassBuilder& b, Empty&) { b.write(verts, Access::StorageWriteCompute); },
      [](const Empty&, PassContext&) {});
  ImageHandle color;
  g2.addPass<Empty>(
      "draw",
      [&](PassBuilder& b, Empty&) {
        b.read(verts, Access::VertexBuffer);
        color = b.write(b.createImage("color", kColor), Access::ColorAttachmentWrite);
      },
      [](const Empty&, PassContext&) {});
  g2.markOutput(color);
  g2.compile();
  EXPECT_EQ(orderNames(g2), (std::vector<std::string>{"skin", "draw"}));
  const Barrier* b = barrierFor(g2, "draw", verts.index);
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->srcStages, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
  EXPECT_TRUE(b->srcAccess & VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  EXPECT_TRUE(b->dstStages & VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT);
  EXPECT_TRUE(b->dstAccess & VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT);
  EXPECT_EQ(g2.findPass("draw")->dependsOn, (std::vector<uint32_t>{0}));
}

TEST(Graph, ProducersOfLivePassesAreKeptTransitively) {
  Graph g;
  BufferHandle counts = g.createBuffer("counts", {256});
  BufferHandle offsets = g.createBuffer("offsets", {256});
  ImageHandle color = g.createImage("color", kColor);
  g.addPass<Empty>(
      "count", [&](PassBuilder& b, Empty&) { b.write(counts, Access::StorageReadWriteFragment); },
      [](const Empty&, PassContext&) {});
  g.addPass<Empty>(
      "prefix",
      [&](PassBuilder& b, Empty&) {
        b.read(counts, Access::StorageReadCompute);
        b.write(offsets, Access::StorageWriteCompute);
      },
      [](const Empty&, PassContext&) {});
  g.addPass<Empty>(
      "resolve",
      [&](PassBuilder& b, Empty&) {
        b.read(offsets, Access::StorageReadFragment);
        b.write(color, Access::ColorAttachmentWrite);
      },
      [](const Empty&, PassContext&) {});
  g.markOutput(color);
  g.compile();
  EXPECT_EQ(orderNames(g), (std::vector<std::string>{"count", "prefix", "resolve"}));
  EXPECT_EQ(g.findPass("resolve")->dependsOn, (std::vector<uint32_t>{1}));
}

TEST(Graph, ReadingAnUnwrittenTransientIsAnError) {
  Graph g;
  BufferHandle b = g.createBuffer("nothing", {16});
  ImageHandle c = g.createImage("c", kColor);
  g.addPass<Empty>(
      "reader",
      [&](PassBuilder& pb, Empty&) {
        pb.read(b, Access::StorageReadFragment);
        pb.write(c, Access::ColorAttachmentWrite);
      },
      [](const Empty&, PassContext&) {});
  g.markOutput(c);
  EXPECT_THROW(g.compile(), strata::Error);
}

TEST(Graph, DuplicatePassNamesAndMismatchedAccessAreRejected) {
  Graph g;
  ImageHandle c = g.createImage("c", kColor);
  g.addPass<Empty>(
      "p", [&](PassBuilder&, Empty&) {}, [](const Empty&, PassContext&) {});
  EXPECT_THROW(g.addPass<Empty>(
                   "p", [&](PassBuilder&, Empty&) {}, [](const Empty&, PassContext&) {}),
               strata::Error);
  EXPECT_THROW(g.addPass<Empty>(
                   "q", [&](PassBuilder& b, Empty&) { b.read(c, Access::ColorAttachmentWrite); },
                   [](const Empty&, PassContext&) {}),
               strata::Error);
}

TEST(Graph, BarriersFromTheAccessTable) {
  Graph g;
  ImageHandle color = g.createImage("color", kColor);
  ImageHandle depth = g.createImage("depth", kDepth);
  BufferHandle host = g.importBuffer("host", {64 * 64 * 4});
  g.addPass<Empty>(
      "draw",
      [&](PassBuilder& b, Empty&) {
        b.write(color, Access::ColorAttachmentWrite);
        b.write(depth, Access::DepthAttachmentWrite);
      },
      [](const Empty&, PassContext&) {});
  g.addPass<Empty>(
      "copy",
      [&](PassBuilder& b, Empty&) {
        b.read(color, Access::TransferSrc);
        b.write(host, Access::TransferDst);
      },
      [](const Empty&, PassContext&) {});
  g.addPass<Empty>(
      "host",
      [&](PassBuilder& b, Empty&) {
        b.read(host, Access::HostRead);
        b.sideEffect();
      },
      [](const Empty&, PassContext&) {});
  g.compile();

  // First use of a transient image: UNDEFINED -> attachment layout, nothing to wait for.
  const Barrier* first = barrierFor(g, "draw", color.index);
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->oldLayout, VK_IMAGE_LAYOUT_UNDEFINED);
  EXPECT_EQ(first->newLayout, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
  EXPECT_EQ(first->srcStages, VK_PIPELINE_STAGE_2_NONE);
  EXPECT_EQ(barrierFor(g, "draw", depth.index)->newLayout, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL);

  // Colour write -> transfer read: wait on colour output, make its writes visible, transition.
  const Barrier* toCopy = barrierFor(g, "copy", color.index);
  ASSERT_NE(toCopy, nullptr);
  EXPECT_EQ(toCopy->srcStages, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT);
  EXPECT_EQ(toCopy->srcAccess, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  EXPECT_EQ(toCopy->dstAccess, VK_ACCESS_2_TRANSFER_READ_BIT);
  EXPECT_EQ(toCopy->newLayout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  // First write of a buffer: no barrier.
  EXPECT_EQ(barrierFor(g, "copy", host.index), nullptr);
  // Transfer write -> host read.
  const Barrier* toHost = barrierFor(g, "host", host.index);
  ASSERT_NE(toHost, nullptr);
  EXPECT_EQ(toHost->srcAccess, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  EXPECT_EQ(toHost->dstStages, VK_PIPELINE_STAGE_2_HOST_BIT);
  // Usage flags come from the accesses.
  EXPECT_TRUE(g.resource(color).imageUsage & VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT);
  EXPECT_TRUE(g.resource(color).imageUsage & VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
}

TEST(Graph, StorageImagesAreBufferLikeAndReadsAfterReadsNeedNoBarrier) {
  Graph g;
  ImageHandle counter = g.createImage("counter", {64, 64, VK_FORMAT_R32_UINT});
  ImageHandle out = g.createImage("out", kColor);
  g.addPass<Empty>(
      "clear", [&](PassBuilder& b, Empty&) { b.write(counter, Access::TransferDst); },
      [](const Empty&, PassContext&) {});
  g.addPass<Empty>(
      "count", [&](PassBuilder& b, Empty&) { b.write(counter, Access::StorageReadWriteFragment); },
      [](const Empty&, PassContext&) {});
  g.addPass<Empty>(
      "store", [&](PassBuilder& b, Empty&) { b.write(counter, Access::StorageReadWriteFragment); },
      [](const Empty&, PassContext&) {});
  g.addPass<Empty>(
      "resolveA", [&](PassBuilder& b, Empty&) { b.read(counter, Access::StorageReadFragment); },
      [](const Empty&, PassContext&) {});
  g.addPass<Empty>(
      "resolveB",
      [&](PassBuilder& b, Empty&) {
        b.read(counter, Access::StorageReadFragment);
        b.write(out, Access::ColorAttachmentWrite);
      },
      [](const Empty&, PassContext&) {});
  g.markOutput(out);
  g.compile();
  // resolveA has no output: culled. The rest run in order.
  EXPECT_EQ(orderNames(g), (std::vector<std::string>{"clear", "count", "store", "resolveB"}));
  const Barrier* rmw = barrierFor(g, "store", counter.index);
  ASSERT_NE(rmw, nullptr);  // atomics after atomics: write-after-write memory barrier
  EXPECT_EQ(rmw->oldLayout, VK_IMAGE_LAYOUT_GENERAL);
  EXPECT_EQ(rmw->newLayout, VK_IMAGE_LAYOUT_GENERAL);  // buffer-like: no transition
  EXPECT_EQ(rmw->srcStages, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT);
  const Barrier* toRead = barrierFor(g, "resolveB", counter.index);
  ASSERT_NE(toRead, nullptr);
  EXPECT_EQ(toRead->dstAccess, VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
}

TEST(Graph, ReadInANewStageAfterAWriteGetsItsOwnBarrier) {
  Graph g;
  BufferHandle verts = g.createBuffer("verts", {1024});
  ImageHandle out = g.createImage("out", kColor);
  g.addPass<Empty>(
      "skin", [&](PassBuilder& b, Empty&) { b.write(verts, Access::StorageWriteCompute); },
      [](const Empty&, PassContext&) {});
  g.addPass<Empty>(
      "fetchFrag",
      [&](PassBuilder& b, Empty&) {
        b.read(verts, Access::StorageReadFragment);
        b.write(out, Access::ColorAttachmentWrite);
      },
      [](const Empty&, PassContext&) {});
  g.addPass<Empty>(
      "fetchVert",
      [&](PassBuilder& b, Empty&) {
        b.read(verts, Access::VertexBuffer);
        b.write(out, Access::ColorAttachmentReadWrite);
      },
      [](const Empty&, PassContext&) {});
  g.addPass<Empty>(
      "fetchFrag2",
      [&](PassBuilder& b, Empty&) {
        b.read(verts, Access::StorageReadFragment);
        b.write(out, Access::ColorAttachmentReadWrite);
      },
      [](const Empty&, PassContext&) {});
  g.markOutput(out);
  g.compile();
  ASSERT_NE(barrierFor(g, "fetchFrag", verts.index), nullptr);
  const Barrier* v = barrierFor(g, "fetchVert", verts.index);
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->srcStages, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
  EXPECT_EQ(v->dstAccess, VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT);
  // A second fragment read is already covered.
  EXPECT_EQ(barrierFor(g, "fetchFrag2", verts.index), nullptr);
  // Colour read-write after a colour write in the same layout still needs a memory barrier.
  ASSERT_NE(barrierFor(g, "fetchVert", out.index), nullptr);
}

TEST(Graph, WriteAfterReadIsAnExecutionDependency) {
  Graph g;
  BufferHandle buf = g.importBuffer("buf", {64}, ImportState{Access::TransferDst, false});
  g.addPass<Empty>(
      "read",
      [&](PassBuilder& b, Empty&) {
        b.read(buf, Access::StorageReadCompute);
        b.sideEffect();
      },
      [](const Empty&, PassContext&) {});
  g.addPass<Empty>(
      "overwrite", [&](PassBuilder& b, Empty&) { b.write(buf, Access::TransferDst); },
      [](const Empty&, PassContext&) {});
  g.compile();
  const Barrier* r = barrierFor(g, "read", buf.index);
  ASSERT_NE(r, nullptr);  // the imported state was a transfer write
  EXPECT_EQ(r->srcAccess, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  const Barrier* w = barrierFor(g, "overwrite", buf.index);
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->srcStages, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
  EXPECT_EQ(g.findPass("overwrite")->dependsOn, (std::vector<uint32_t>{0}));
}

TEST(Graph, NoDeviceBackendRunsOnlyLivePassesInOrder) {
  Graph g;
  ImageHandle color = g.createImage("color", kColor);
  ImageHandle heat = g.createImage("heat", kColor);
  std::vector<std::string> calls;
  struct Data {
    ImageHandle target;
  };
  g.addPass<Data>(
      "heat", [&](PassBuilder& b, Data& d) { d.target = b.write(heat, Access::ColorAttachmentWrite); },
      [&](const Data&, PassContext& ctx) { calls.push_back(ctx.passName()); });
  g.addPass<Data>(
      "draw", [&](PassBuilder& b, Data& d) { d.target = b.write(color, Access::ColorAttachmentWrite); },
      [&](const Data& d, PassContext& ctx) {
        EXPECT_EQ(d.target, color);
        calls.push_back(ctx.passName());
      });
  g.markOutput(color);
  const auto ran = executeWithoutDevice(g);
  EXPECT_EQ(ran, (std::vector<std::string>{"draw"}));
  EXPECT_EQ(calls, (std::vector<std::string>{"draw"}));
}

// An external image (a swapchain image): imported with discarded contents behind an acquire
// wait, written by a copy, drawn over, then released to the presentation engine.
TEST(Graph, ExternalImageChainsToItsAcquireWaitAndIsReleasedAfterTheLastPass) {
  Graph g;
  ImageHandle color = g.createImage("color", kColor);
  ImageHandle swap =
      g.importImage("swapchain", kColor, ImportState{Access::TransferDst, true, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT});
  g.releaseAs(swap, Access::Present);
  g.addPass<Empty>(
      "draw", [&](PassBuilder& b, Empty&) { b.write(color, Access::ColorAttachmentWrite); },
      [](const Empty&, PassContext&) {});
  g.addPass<Empty>(
      "blit",
      [&](PassBuilder& b, Empty&) {
        b.read(color, Access::TransferSrc);
        b.write(swap, Access::TransferDst);
      },
      [](const Empty&, PassContext&) {});
  g.addPass<Empty>(
      "ui", [&](PassBuilder& b, Empty&) { b.write(swap, Access::ColorAttachmentReadWrite); },
      [](const Empty&, PassContext&) {});
  g.compile();
  EXPECT_EQ(orderNames(g), (std::vector<std::string>{"draw", "blit", "ui"}));

  const Barrier* first = barrierFor(g, "blit", swap.index);
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->oldLayout, VK_IMAGE_LAYOUT_UNDEFINED);
  EXPECT_EQ(first->newLayout, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  EXPECT_EQ(first->srcStages, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);  // chained to the acquire wait
  EXPECT_EQ(first->srcAccess, VK_ACCESS_2_NONE);
  const Barrier* second = barrierFor(g, "ui", swap.index);
  ASSERT_NE(second, nullptr);
  EXPECT_EQ(second->oldLayout, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  EXPECT_EQ(second->newLayout, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
  EXPECT_EQ(second->srcAccess, VK_ACCESS_2_TRANSFER_WRITE_BIT);

  ASSERT_EQ(g.finalBarriers().size(), 1u);
  const Barrier& release = g.finalBarriers()[0];
  EXPECT_EQ(release.resource, swap.index);
  EXPECT_EQ(release.oldLayout, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
  EXPECT_EQ(release.newLayout, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR);
  EXPECT_EQ(release.srcStages, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT);
  EXPECT_EQ(release.srcAccess, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT);
  EXPECT_EQ(g.resource(swap).imageUsage, VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT);
}

TEST(Graph, ReleaseAfterReadsWaitsForTheReadsAndOnlyImportedImagesRelease) {
  Graph g;
  ImageHandle color = g.createImage("color", kColor);
  EXPECT_THROW(g.releaseAs(color, Access::Present), strata::Error);
  ImageHandle ext = g.importImage("external", kColor, ImportState{Access::ColorAttachmentWrite, false});
  BufferHandle host = g.importBuffer("readback", {64 * 64 * 4});
  g.releaseAs(ext, Access::SampledFragment);  // e.g. handed to another renderer that samples it
  g.addPass<Empty>(
      "copy",
      [&](PassBuilder& b, Empty&) {
        b.read(ext, Access::TransferSrc);
        b.write(host, Access::TransferDst);
      },
      [](const Empty&, PassContext&) {});
  g.compile();
  const Barrier* in = barrierFor(g, "copy", ext.index);
  ASSERT_NE(in, nullptr);
  EXPECT_EQ(in->oldLayout, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);  // kept from the import state
  EXPECT_EQ(in->srcStages, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT);
  ASSERT_EQ(g.finalBarriers().size(), 1u);
  const Barrier& out = g.finalBarriers()[0];
  EXPECT_EQ(out.oldLayout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  EXPECT_EQ(out.newLayout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  EXPECT_EQ(out.srcStages, VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_BLIT_BIT);  // after the read
  EXPECT_EQ(out.srcAccess, VK_ACCESS_2_NONE);
  EXPECT_EQ(out.dstStages, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT);

  // A released image nothing touches still gets its release (and keeps the graph a root).
  Graph idle;
  ImageHandle swap = idle.importImage("swapchain", kColor, ImportState{Access::TransferDst, true});
  idle.releaseAs(swap, Access::Present);
  idle.compile();
  ASSERT_EQ(idle.finalBarriers().size(), 1u);
  EXPECT_EQ(idle.finalBarriers()[0].oldLayout, VK_IMAGE_LAYOUT_UNDEFINED);
  EXPECT_EQ(idle.finalBarriers()[0].newLayout, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR);
}

// ---- declared access only ------------------------------------------------------------

TEST(GraphChecks, AnUndeclaredAccessIsRefusedWithThePassAndTheResourceNamed) {
  if (!graphChecksEnabled()) GTEST_SKIP() << "built without STRATA_GRAPH_CHECKS";
  Graph g;
  BufferHandle counts = g.importBuffer("counts", {256});
  BufferHandle secret = g.importBuffer("secret", {256});
  ImageHandle color = g.createImage("color", kColor);
  g.addPass<Empty>(
      "count",
      [&](PassBuilder& b, Empty&) {
        b.write(counts, Access::StorageWriteCompute);
        b.write(color, Access::StorageWriteCompute);
      },
      [&](const Empty&, PassContext& pc) {
        EXPECT_TRUE(pc.declares(counts));
        EXPECT_FALSE(pc.declares(secret));
        EXPECT_EQ(pc.declaredAccess(counts), Access::StorageWriteCompute);
        pc.buffer(counts);  // declared: fine
        pc.view(color);
        pc.buffer(secret);  // not declared: refused
      });
  g.addPass<Empty>(
      "other", [&](PassBuilder& b, Empty&) { b.write(secret, Access::TransferDst); },
      [](const Empty&, PassContext&) {});
  try {
    executeWithoutDevice(g);
    FAIL() << "an undeclared buffer was handed to a pass";
  } catch (const strata::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("pass 'count'"), std::string::npos) << what;
    EXPECT_NE(what.find("'secret'"), std::string::npos) << what;
  }
}

TEST(GraphChecks, AnUndeclaredImageIsRefusedToo) {
  if (!graphChecksEnabled()) GTEST_SKIP() << "built without STRATA_GRAPH_CHECKS";
  Graph g;
  ImageHandle color = g.createImage("color", kColor);
  ImageHandle depth = g.createImage("depth", kDepth);
  BufferHandle host = g.importBuffer("host", {64 * 64 * 4});
  g.addPass<Empty>(
      "draw", [&](PassBuilder& b, Empty&) { b.write(color, Access::ColorAttachmentWrite); },
      [&](const Empty&, PassContext& pc) { pc.view(depth); });
  g.addPass<Empty>(
      "copy",
      [&](PassBuilder& b, Empty&) {
        b.read(color, Access::TransferSrc);
        b.write(host, Access::TransferDst);
      },
      [](const Empty&, PassContext&) {});
  EXPECT_THROW(executeWithoutDevice(g), strata::Error);
}

TEST(Graph, AReleasedBufferGetsAFinalBarrierToTheHost) {
  Graph g;
  ImageHandle color = g.createImage("color", kColor);
  BufferHandle host = g.importBuffer("host", {64 * 64 * 4});
  g.addPass<Empty>(
      "draw", [&](PassBuilder& b, Empty&) { b.write(color, Access::ColorAttachmentWrite); },
      [](const Empty&, PassContext&) {});
  g.addPass<Empty>(
      "copy",
      [&](PassBuilder& b, Empty&) {
        b.read(color, Access::TransferSrc);
        b.write(host, Access::TransferDst);
      },
      [](const Empty&, PassContext&) {});
  g.releaseAs(host, Access::HostRead);
  g.compile();
  ASSERT_EQ(g.finalBarriers().size(), 1u);
  const Barrier& b = g.finalBarriers()[0];
  EXPECT_EQ(b.resource, host.index);
  EXPECT_NE(b.srcAccess & VK_ACCESS_2_TRANSFER_WRITE_BIT, 0u);
  EXPECT_EQ(b.dstStages, VK_PIPELINE_STAGE_2_HOST_BIT);
  EXPECT_EQ(b.dstAccess, VK_ACCESS_2_HOST_READ_BIT);
  // Only imported buffers can be released.
  BufferHandle transient = g.createBuffer("transient", {16});
  EXPECT_THROW(g.releaseAs(transient, Access::HostRead), strata::Error);
}
