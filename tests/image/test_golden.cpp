// Golden image-diff tests of the Z-buffer on lavapipe, validation on. Goldens live in
// tests/golden/; run with STRATA_UPDATE_GOLDENS=1 to rewrite them (then look at them).
// On a failure the actual, expected and diff PNGs are written next to the test log.
#include <cstdlib>
#include <filesystem>

#include "bench.h"
#include "core/error.h"
#include "gpu_test.h"
#include "image/image.h"

using namespace strata;
namespace fs = std::filesystem;

namespace {

struct GoldenCase {
  const char* name;
  const char* scene;  // builtin:NAME or a path under the source tree
};

class ZBufferGolden : public strata::testing::GpuTest, public ::testing::WithParamInterface<GoldenCase> {};

TEST_P(ZBufferGolden, MatchesTheGolden) {
  const GoldenCase& c = GetParam();
  const std::string spec = c.scene;
  Scene scene;
  if (spec.rfind("builtin:", 0) == 0) {
    scene = builtinScene(spec.substr(8));
  } else {
    const fs::path file = fs::path(STRATA_SOURCE_DIR) / spec;
    try {
      scene = loadScene(file.string());
    } catch (const InputError& e) {
      if (!fs::exists("/usr/share/assimp/models")) GTEST_SKIP() << "assimp-testmodels not installed: " << e.what();
      throw;
    }
  }
  tools::BenchOptions opt;
  opt.width = 256;
  opt.height = 192;
  opt.frames = 1;
  opt.warmup = 0;
  const tools::MethodResult r = tools::runMethod(ctx(), scene, "zbuffer", opt);
  ASSERT_TRUE(r.supported);
  const fs::path golden = fs::path(STRATA_SOURCE_DIR) / "tests/golden" / (std::string("zbuffer_") + c.name + ".png");
  if (std::getenv("STRATA_UPDATE_GOLDENS")) {
    writePng(golden.string(), r.frame);
    GTEST_SKIP() << "golden rewritten: " << golden;
  }
  ASSERT_TRUE(fs::exists(golden)) << "missing golden " << golden << " (STRATA_UPDATE_GOLDENS=1 writes it)";
  const fs::path out = fs::current_path() / "image_failures" / (std::string("zbuffer_") + c.name);
  fs::create_directories(out.parent_path());
  // lavapipe is deterministic; the tolerance covers other rasterizers' rounding only.
  const ImageCompareResult cmp = compareWithGolden(r.frame, golden.string(), out.string(), {2, 0.002});
  EXPECT_TRUE(cmp.passed) << cmp.summary() << "; images written to " << out << ".{actual,expected,diff}.png";
}

INSTANTIATE_TEST_SUITE_P(Scenes, ZBufferGolden,
                         ::testing::Values(GoldenCase{"default", "builtin:default"}, GoldenCase{"cubes", "builtin:cubes"},
                                           GoldenCase{"quads", "builtin:quads"},
                                           GoldenCase{"engine", "assets/scenes/engine.json"}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
