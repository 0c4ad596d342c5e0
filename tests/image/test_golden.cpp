// Golden image-diff tests of the Z-buffer on lavapipe, validation on. Goldens live in
// tests/golden/; run with STRATA_UPDATE_GOLDENS=1 to rewrite them (then look at them).
// On a failure the actual, expected and diff PNGs are written next to the test log.
#include <cstdlib>
#include <filesystem>
#include <optional>

#include "bench.h"
#include "core/error.h"
#include "gpu_test.h"
#include "image/image.h"

using namespace strata;
namespace fs = std::filesystem;

namespace {

// A built-in scene or a scene file under the source tree. False (with the reason) when the
// file's inputs are not installed: assimp-testmodels or the npm bunny, which
// tools/setup/deps.sh installs. Any other problem with the scene is an error.
bool loadTestScene(const std::string& spec, Scene& scene, std::string& missing) {
  if (spec.rfind("builtin:", 0) == 0) {
    scene = builtinScene(spec.substr(8));
    return true;
  }
  try {
    scene = loadScene((fs::path(STRATA_SOURCE_DIR) / spec).string());
    return true;
  } catch (const InputError& e) {
    const std::string src = e.source();
    const bool external = src.rfind("/usr/share/assimp/", 0) == 0 || src.find("third_party/npm/") != std::string::npos;
    if (!external || fs::exists(src)) throw;
    missing = "scene input not installed (tools/setup/deps.sh installs it): " + std::string(e.what());
    return false;
  }
}

// The options of every golden image: 256x192, one frame, no warm-up.
tools::BenchOptions goldenOptions() {
  tools::BenchOptions opt;
  opt.width = 256;
  opt.height = 192;
  opt.frames = 1;
  opt.warmup = 0;
  return opt;
}

struct GoldenCase {
  const char* name;
  const char* scene;  // builtin:NAME or a path under the source tree
};

class ZBufferGolden : public strata::testing::GpuTest, public ::testing::WithParamInterface<GoldenCase> {};

TEST_P(ZBufferGolden, MatchesTheGolden) {
  const GoldenCase& c = GetParam();
  Scene scene;
  std::string missing;
  if (!loadTestScene(c.scene, scene, missing)) GTEST_SKIP() << missing;
  const tools::MethodResult r = tools::runMethod(ctx(), scene, "zbuffer", goldenOptions());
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

// Transparency, layer view, heat map and coplanarity detector of every A-buffer method against one golden per
// (effect, scene): the methods must agree with each other, not only with themselves.
struct EffectCase {
  const char* method;
  const char* effect;  // oit, layer:N, heat:N, coplanar
  const char* sceneName;
  const char* scene;
};

class EffectGolden : public strata::testing::GpuTest, public ::testing::WithParamInterface<EffectCase> {};

TEST_P(EffectGolden, MatchesTheGolden) {
  const EffectCase& c = GetParam();
  Scene scene;
  std::string missing;
  if (!loadTestScene(c.scene, scene, missing)) GTEST_SKIP() << missing;
  tools::BenchOptions opt = goldenOptions();
  opt.params.slots = 64;
  opt.params.poolPerPixel = 16;
  const std::string effect = c.effect;
  const size_t colon = effect.find(':');
  opt.params.effect = effect.substr(0, colon);
  if (colon != std::string::npos) opt.params.layer = static_cast<uint32_t>(std::stoul(effect.substr(colon + 1)));
  const tools::MethodResult r = tools::runMethod(ctx(), scene, c.method, opt);
  ASSERT_TRUE(r.supported) << r.skipReason;
  std::string tag = opt.params.effect + (colon != std::string::npos ? effect.substr(colon + 1) : "");
  const fs::path golden = fs::path(STRATA_SOURCE_DIR) / "tests/golden" / (tag + "_" + c.sceneName + ".png");
  if (std::getenv("STRATA_UPDATE_GOLDENS")) {
    if (std::string(c.method) == "ab_prefix") writePng(golden.string(), r.frame);
    GTEST_SKIP() << "golden rewritten from ab_prefix: " << golden;
  }
  ASSERT_TRUE(fs::exists(golden)) << "missing golden " << golden << " (STRATA_UPDATE_GOLDENS=1 writes it)";
  const fs::path out = fs::current_path() / "image_failures" / (std::string(c.method) + "_" + tag + "_" + c.sceneName);
  fs::create_directories(out.parent_path());
  const ImageCompareResult cmp = compareWithGolden(r.frame, golden.string(), out.string(), {1, 0.0});
  EXPECT_TRUE(cmp.passed) << cmp.summary() << "; images written to " << out << ".{actual,expected,diff}.png";
}

std::vector<EffectCase> effectCases() {
  std::vector<EffectCase> v;
  for (const char* m : {"ab_prefix", "ab_fixed", "ab_linked", "sbuffer"}) {
    v.push_back({m, "oit", "default", "builtin:default"});
    v.push_back({m, "oit", "cubes", "builtin:cubes"});
    v.push_back({m, "oit", "engine", "assets/scenes/engine.json"});
    v.push_back({m, "oit", "bunny", "assets/scenes/bunny_cube.json"});
    v.push_back({m, "layer:1", "default", "builtin:default"});
    v.push_back({m, "heat:24", "engine", "assets/scenes/engine.json"});
    v.push_back({m, "coplanar", "threecubes", "builtin:threecubes"});
  }
  return v;
}

INSTANTIATE_TEST_SUITE_P(Methods, EffectGolden, ::testing::ValuesIn(effectCases()), [](const auto& info) {
  std::string n = std::string(info.param.method) + "_" + info.param.effect + "_" + info.param.sceneName;
  for (char& ch : n)
    if (ch == ':') ch = '_';
  return n;
});

INSTANTIATE_TEST_SUITE_P(Scenes, ZBufferGolden,
                         ::testing::Values(GoldenCase{"default", "builtin:default"},
                                           GoldenCase{"cubes", "builtin:cubes"}, GoldenCase{"quads", "builtin:quads"},
                                           GoldenCase{"engine", "assets/scenes/engine.json"}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace

// Trim rendering, CSG and capping (thesis ch. 8) on ab_prefix and ab_linked against one
// golden per case: the self-crossing sphere trimmed by the alternating border, the CSG pair
// of Fig. 8.15, the capped cube minus a ball (Fig. 8.14), the self-crossing B-spline torus.
struct TrimGoldenCase {
  const char* name;
  const char* scene;
  TrimMode mode;
  std::optional<TrimRule> rule;
  float ghost;
};

class TrimGolden : public strata::testing::GpuTest, public ::testing::WithParamInterface<TrimGoldenCase> {};

TEST_P(TrimGolden, MatchesTheGolden) {
  const TrimGoldenCase& c = GetParam();
  const Scene scene = builtinScene(c.scene);
  const tools::BenchOptions opt = goldenOptions();
  passes::SceneGpu sg(ctx(), scene, opt.width, opt.height);
  const passes::TrimSetup setup = passes::trimSetupFor(scene, sg, c.mode, c.rule, std::nullopt, c.ghost);
  const fs::path golden = fs::path(STRATA_SOURCE_DIR) / "tests/golden" / (std::string("trim_") + c.name + ".png");
  for (const char* method : {"ab_prefix", "ab_linked"}) {
    tools::BenchOptions o = opt;
    o.params.poolPerPixel = 16;
    const tools::TrimRun r = tools::runTrimOn(ctx(), sg, method, o, setup);
    ASSERT_TRUE(r.supported);
    if (std::getenv("STRATA_UPDATE_GOLDENS")) {
      writePng(golden.string(), r.frame);
      GTEST_SKIP() << "golden rewritten: " << golden;
    }
    ASSERT_TRUE(fs::exists(golden)) << "missing golden " << golden << " (STRATA_UPDATE_GOLDENS=1 writes it)";
    const fs::path out = fs::current_path() / "image_failures" / (std::string("trim_") + c.name + "_" + method);
    fs::create_directories(out.parent_path());
    const ImageCompareResult cmp = compareWithGolden(r.frame, golden.string(), out.string(), {2, 0.002});
    EXPECT_TRUE(cmp.passed) << method << ": " << cmp.summary() << "; images written to " << out;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Trim, TrimGolden,
    ::testing::Values(TrimGoldenCase{"selfcross_border", "selfcross", TrimMode::Trim, TrimRule::Border, 0.0f},
                      TrimGoldenCase{"selfcross_parity", "selfcross", TrimMode::Trim, TrimRule::Parity, 0.0f},
                      TrimGoldenCase{"csgpair_ghost", "csgpair", TrimMode::Csg, std::nullopt, 0.35f},
                      TrimGoldenCase{"csgpair", "csgpair", TrimMode::Csg, std::nullopt, 0.0f},
                      TrimGoldenCase{"cubeminus_capped", "cubeminus", TrimMode::Csg, std::nullopt, 0.0f},
                      TrimGoldenCase{"nurbs_border", "nurbs?level=2", TrimMode::Trim, TrimRule::Border, 0.0f}),
    [](const ::testing::TestParamInfo<TrimGoldenCase>& i) { return std::string(i.param.name); });
