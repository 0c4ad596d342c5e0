// GPU-free checks of the peeling family's table (passes/peel/peel_table.cpp): every row's
// shaders are embedded under the names it gives, the list of methods that cull is the rows
// that cull, and the method registry's peeling entries are the table's rows.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "core/error.h"
#include "gpu/shader_code.h"
#include "method.h"
#include "peel/peel_table.h"

using namespace strata::passes;

TEST(PeelTable, EveryRowsShadersAreEmbedded) {
  for (const PeelRow& r : peelTable()) {
    std::vector<std::string> names;
    for (const auto* passes : {&r.init, &r.iteration, &r.final})
      for (const PeelGeometryPass& gp : *passes) names.push_back(gp.shader);
    if (r.initStep[0]) names.push_back(r.initStep);
    if (r.iterationStep[0]) names.push_back(r.iterationStep);
    EXPECT_FALSE(names.empty()) << r.name;
    for (const std::string& n : names) EXPECT_NO_THROW(strata::gpu::shaderCode(n)) << r.name << ": " << n;
  }
  EXPECT_NO_THROW(strata::gpu::shaderCode("peel_step_reset.comp"));
  EXPECT_NO_THROW(strata::gpu::shaderCode("trim_step_reset.comp"));
}

TEST(PeelTable, TheCullingListIsTheRowsThatCullAndTheyAllUseTheDepthTest) {
  std::string expected;
  for (const PeelRow& r : peelTable()) {
    bool zbuffer = false;
    for (const PeelGeometryPass& gp : r.iteration) zbuffer = zbuffer || gp.depth != PeelDepth::None;
    // 6.4: culling tests boxes against the last peeled depth, which only the Z-buffer variants have.
    EXPECT_EQ(r.caps.culls, zbuffer) << r.name;
    if (r.caps.culls) expected += (expected.empty() ? "" : ", ") + std::string(r.name);
  }
  EXPECT_EQ(cullingVariantNames(), expected);
  EXPECT_EQ(expected, "f2b, f2b_3p, f2b_ll, f2b_fp, f2b_kb");
}

TEST(PeelTable, TheRegistryHoldsEveryRowOnceWithItsCapabilities) {
  std::set<std::string> seen;
  for (const PeelRow& r : peelTable()) {
    EXPECT_TRUE(seen.insert(r.name).second) << "two rows named " << r.name;
    const MethodInfo& m = findMethod(r.name);
    EXPECT_EQ(m.family, r.family);
    EXPECT_EQ(m.thesis, r.thesis);
    EXPECT_EQ(m.caps.culls, r.caps.culls);
    EXPECT_EQ(m.caps.exact, r.caps.exact);
    EXPECT_EQ(&peelRow(r.variant), &r);
  }
  EXPECT_EQ(seen.size(), 17u);
}
