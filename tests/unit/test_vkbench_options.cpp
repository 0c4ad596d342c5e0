// vkbench's command line and plan (strata_bench, GPU-free): options parse as the README
// says, usage errors are UsageError, the budget sweep sets k, slots and max-passes.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "charts.h"
#include "core/error.h"
#include "options.h"
#include "report.h"
#include "sweep.h"

namespace {
using namespace strata::bench;

ParsedCommandLine parse(std::vector<const char*> args) {
  args.insert(args.begin(), "vkbench");
  return parseCommandLine(static_cast<int>(args.size()), args.data());
}

TEST(VkbenchOptions, ValuesBothWaysAndLastWins) {
  const Options o = parse({"--size=64x48", "--k", "4", "--effect=layer:2", "--methods", "zbuffer,ab_linked", "--size",
                           "32x24", "--culling", "--no-accuracy"})
                        .options;
  EXPECT_EQ(o.width, 32u);
  EXPECT_EQ(o.height, 24u);
  EXPECT_EQ(o.params.k, 4u);
  EXPECT_EQ(o.params.effect, "layer");
  EXPECT_EQ(o.params.layer, 2u);
  EXPECT_TRUE(o.params.culling);
  EXPECT_FALSE(o.accuracy);
  EXPECT_EQ(o.methods, (std::vector<std::string>{"zbuffer", "ab_linked"}));
  EXPECT_EQ(o.commandLine.size(), 11u);  // argv[0] and the 10 arguments
}

TEST(VkbenchOptions, UsageErrorsAreUsageErrors) {
  EXPECT_THROW(parse({"--frame", "3"}), strata::UsageError);
  EXPECT_THROW(parse({"--size"}), strata::UsageError);
  EXPECT_THROW(parse({"--size", "0x10"}), strata::UsageError);
  EXPECT_THROW(parse({"--methods", "abuffer"}), strata::UsageError);
  EXPECT_THROW(parse({"--effect", "glow"}), strata::UsageError);
  EXPECT_THROW(parse({"--effect", "trim:even"}), strata::UsageError);
  EXPECT_THROW(parse({"--sweep", "k:x"}), strata::UsageError);
  EXPECT_THROW(parse({"--sweep", "colour"}), strata::UsageError);
  EXPECT_THROW(parse({"--cap"}), strata::UsageError);  // needs a trim effect
  EXPECT_THROW(parse({"--effect", "csg", "--sweep", "k"}), strata::UsageError);
  EXPECT_TRUE(parse({"--version"}).exitNow);
}

TEST(VkbenchOptions, BudgetSweepSetsEveryBudget) {
  const Options o = parse({"--sweep", "budget:2,16"}).options;
  const std::vector<SweepPoint> pts = sweepPoints(o, false, false);
  ASSERT_EQ(pts.size(), 2u);
  const strata::passes::MethodParams p = paramsAt(o, pts[1]);
  EXPECT_EQ(p.k, 16u);
  EXPECT_EQ(p.slots, 16u);
  EXPECT_EQ(p.maxPasses, 16u);
  EXPECT_EQ(pts[0].label, "budget=2");
  // A sweep of the synthetic scene's parameters needs that scene: an input problem (exit 1).
  const Options n = parse({"--sweep", "n:4,8"}).options;
  EXPECT_THROW(sweepPoints(n, false, false), strata::InputError);
  EXPECT_NO_THROW(sweepPoints(n, true, false));
}

TEST(VkbenchOptions, JsonRecordsEveryParameter) {
  const Options o = parse({"--max-passes", "7", "--buckets", "3", "--effect", "heat:9"}).options;
  const nlohmann::json p = parametersJson(o);
  EXPECT_EQ(p["max_passes"], 7);
  EXPECT_EQ(p["buckets"], 3);
  EXPECT_EQ(p["effect"], "heat");
  EXPECT_EQ(p["layer"], 9);
  EXPECT_EQ(p["culling"], false);
}

TEST(VkbenchCharts, FileStemKeepsSafeCharacters) {
  EXPECT_EQ(fileStem("R&D <test>"), "R_D__test_");
  EXPECT_EQ(fileStem("engine"), "engine");
  EXPECT_EQ(fileStem(""), "scene");
}

}  // namespace
