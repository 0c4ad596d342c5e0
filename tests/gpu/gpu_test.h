// Fixture of every GPU test: one Vulkan context per test binary with the validation layer
// on; a test fails if any warning or error message arrived while it ran.
#pragma once

#include <memory>

#include <gtest/gtest.h>

#include "gpu/context.h"

namespace strata::testing {

class GpuTest : public ::testing::Test {
 public:
  static gpu::Context& context() {
    static std::unique_ptr<gpu::Context> ctx = [] {
      gpu::ContextOptions o;
      o.validation = true;
      return std::make_unique<gpu::Context>(o);
    }();
    return *ctx;
  }

 protected:
  void SetUp() override { before_ = context().problemCount(); }
  void TearDown() override {
    const uint32_t now = context().problemCount();
    if (now != before_) {
      std::string texts;
      {
        std::lock_guard<std::mutex> lock(context().messages().mutex);
        for (const auto& t : context().messages().texts) texts += t + "\n";
      }
      ADD_FAILURE() << (now - before_) << " validation warning(s)/error(s) during this test:\n" << texts;
    }
  }
  gpu::Context& ctx() { return context(); }

 private:
  uint32_t before_ = 0;
};

}  // namespace strata::testing
