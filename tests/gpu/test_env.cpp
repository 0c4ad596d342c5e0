// The GPU tests' process environment, set before any test runs.
//
// STRATA_COST_MODEL: the auto method choice's cost model is calibrated once per build tree
// (STRATA_TEST_COST_MODEL, a file in the build directory) instead of the user's cache, so a
// build of another branch or version never hands these tests its model. An environment that
// already names a model (a CI job, a developer) is kept. It is set here rather than as a ctest
// ENVIRONMENT property: gtest_discover_tests passes one variable per property list only.
#include <cstdlib>

namespace {
const bool kCostModelSet = [] {
  ::setenv("STRATA_COST_MODEL", STRATA_TEST_COST_MODEL, /*overwrite=*/0);
  return true;
}();
}  // namespace
