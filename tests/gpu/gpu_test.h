// Fixture of every GPU test: one Vulkan context per test binary with the validation layer
// and its synchronization validation on (ContextOptions::synchronizationValidation, the
// default); a test fails if any warning or error message arrived while it ran, a hazard
// between two commands included.
#pragma once

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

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
  /// For tests that provoke a validation message on purpose: the messages since SetUp (or
  /// the last call), which no longer fail the test. The caller checks they are the expected ones.
  std::vector<std::string> takeMessages() {
    std::vector<std::string> out;
    {
      std::lock_guard<std::mutex> lock(context().messages().mutex);
      const auto& texts = context().messages().texts;
      const size_t fresh = std::min<size_t>(texts.size(), context().problemCount() - before_);
      out.assign(texts.end() - static_cast<std::ptrdiff_t>(fresh), texts.end());
    }
    before_ = context().problemCount();
    return out;
  }

 private:
  uint32_t before_ = 0;
};

}  // namespace strata::testing
