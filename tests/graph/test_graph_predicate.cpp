// GPU-free tests of conditional passes (graph::PassBuilder::conditionalOn) and the
// conditional-rendering access kinds: what peeling's unrolled iterations rely on.
#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "graph/graph.h"
#include "graph/pass_context.h"

using namespace strata::graph;

namespace {
struct Empty {};

const Barrier* barrierFor(const Graph& g, const std::string& pass, uint32_t resource) {
  for (const Barrier& b : g.findPass(pass)->barriers)
    if (b.resource == resource) return &b;
  return nullptr;
}
}  // namespace

TEST(GraphPredicate, AConditionalPassKeepsItsWordAndGetsABarrierToTheConditionalStage) {
  Graph g;
  BufferHandle predicates = g.createBuffer("predicates", {64});
  BufferHandle state = g.importBuffer("state", {256}, ImportState{Access::StorageReadWriteCompute, false});
  g.addPass<Empty>(
      "count",
      [&](PassBuilder& b, Empty&) {
        b.write(predicates, Access::StoragePredicateCompute);
        b.write(state, Access::StorageReadWriteCompute);
      },
      [](const Empty&, PassContext&) {});
  g.addPass<Empty>(
      "iteration1",
      [&](PassBuilder& b, Empty&) {
        b.write(state, Access::StorageReadWriteFragment);
        b.read(predicates, Access::ConditionalRenderingRead);
        b.conditionalOn(predicates, 4);
      },
      [](const Empty&, PassContext&) {});
  g.compile();
  const Pass* it = g.findPass("iteration1");
  ASSERT_TRUE(it->predicate.valid());
  EXPECT_EQ(it->predicate.resource, predicates.index);
  EXPECT_EQ(it->predicate.offset, 4u);
  EXPECT_FALSE(g.findPass("count")->predicate.valid());
  // The compute step's writes are made visible to the conditional-rendering read.
  const Barrier* b = barrierFor(g, "iteration1", predicates.index);
  ASSERT_NE(b, nullptr);
  EXPECT_NE(b->srcStages & VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, 0u);
  EXPECT_NE(b->srcAccess & VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, 0u);
  EXPECT_EQ(b->dstStages, VK_PIPELINE_STAGE_2_CONDITIONAL_RENDERING_BIT_EXT);
  EXPECT_EQ(b->dstAccess, VK_ACCESS_2_CONDITIONAL_RENDERING_READ_BIT_EXT);
  // The predicate buffer gets the usage conditional rendering needs, and the dot dump says so.
  EXPECT_NE(g.resource(predicates).bufferUsage & VK_BUFFER_USAGE_CONDITIONAL_RENDERING_BIT_EXT, 0u);
  EXPECT_NE(g.toDot().find("(if predicates @4)"), std::string::npos);
  EXPECT_EQ(executeWithoutDevice(g), (std::vector<std::string>{"count", "iteration1"}));
}

TEST(GraphPredicate, AFragmentPassReadingAndWritingThePredicateBufferUsesOneAccessKind) {
  Graph g;
  BufferHandle counters = g.createBuffer("counters", {64});
  g.addPass<Empty>(
      "clear", [&](PassBuilder& b, Empty&) { b.write(counters, Access::TransferDst); },
      [](const Empty&, PassContext&) {});
  g.addPass<Empty>(
      "draw",
      [&](PassBuilder& b, Empty&) {
        b.write(counters, Access::StoragePredicateFragment);
        b.conditionalOn(counters, 16);
        b.sideEffect();
      },
      [](const Empty&, PassContext&) {});
  g.compile();
  const Barrier* b = barrierFor(g, "draw", counters.index);
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->srcAccess, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  EXPECT_NE(b->dstStages & VK_PIPELINE_STAGE_2_CONDITIONAL_RENDERING_BIT_EXT, 0u);
  EXPECT_NE(b->dstStages & VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, 0u);
  EXPECT_NE(b->dstAccess & VK_ACCESS_2_CONDITIONAL_RENDERING_READ_BIT_EXT, 0u);
  EXPECT_NE(b->dstAccess & VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, 0u);
}

TEST(GraphPredicate, MisusesAreRefusedNamingThePassAndTheBuffer) {
  Graph g;
  BufferHandle words = g.importBuffer("words", {16});
  BufferHandle other = g.importBuffer("other", {16});
  auto refused = [&](const std::string& pass, auto&& setup, const std::string& needle) {
    try {
      g.addPass<Empty>(pass, setup, [](const Empty&, PassContext&) {});
    } catch (const strata::Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(pass), std::string::npos) << what;
      EXPECT_NE(what.find(needle), std::string::npos) << what;
      return;
    }
    ADD_FAILURE() << pass << " was not refused";
  };
  // Declared, but with an access the conditional-rendering stage does not read.
  refused(
      "storage_only",
      [&](PassBuilder& b, Empty&) {
        b.read(words, Access::StorageReadCompute);
        b.conditionalOn(words, 0);
      },
      "words");
  // Not declared at all.
  refused(
      "undeclared",
      [&](PassBuilder& b, Empty&) {
        b.read(other, Access::ConditionalRenderingRead);
        b.conditionalOn(words, 0);
      },
      "words");
  // Outside the buffer, or not a word boundary.
  refused(
      "outside",
      [&](PassBuilder& b, Empty&) {
        b.read(words, Access::ConditionalRenderingRead);
        b.conditionalOn(words, 16);
      },
      "offset 16");
  refused(
      "misaligned",
      [&](PassBuilder& b, Empty&) {
        b.read(words, Access::ConditionalRenderingRead);
        b.conditionalOn(words, 2);
      },
      "offset 2");
  // Twice: conditional rendering does not nest.
  refused(
      "twice",
      [&](PassBuilder& b, Empty&) {
        b.read(words, Access::ConditionalRenderingRead);
        b.conditionalOn(words, 0);
        b.conditionalOn(words, 4);
      },
      "twice");
}
