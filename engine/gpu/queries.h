// Timestamp and occlusion queries addressed by name, never by a magic index. A scope is
// opened and closed in a command buffer; results are read back by the same name.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace strata::gpu {

class Context;

class TimestampQueries {
 public:
  TimestampQueries(Context& ctx, uint32_t maxScopes);
  ~TimestampQueries();
  TimestampQueries(const TimestampQueries&) = delete;
  TimestampQueries& operator=(const TimestampQueries&) = delete;

  /// Resets the pool and forgets all scopes; record before the first begin().
  void reset(VkCommandBuffer cmd);
  void begin(VkCommandBuffer cmd, const std::string& scope);
  void end(VkCommandBuffer cmd, const std::string& scope);
  /// Milliseconds of every scope of the last submission, in the order they were opened.
  std::vector<std::pair<std::string, double>> resultsMs() const;

 private:
  struct Scope {
    std::string name;
    uint32_t first;
    bool closed;
  };
  Context& ctx_;
  VkQueryPool pool_ = VK_NULL_HANDLE;
  uint32_t capacity_;
  std::vector<Scope> scopes_;
};

class OcclusionQueries {
 public:
  OcclusionQueries(Context& ctx, uint32_t maxScopes);
  ~OcclusionQueries();
  OcclusionQueries(const OcclusionQueries&) = delete;
  OcclusionQueries& operator=(const OcclusionQueries&) = delete;

  void reset(VkCommandBuffer cmd);  // outside a render pass
  void begin(VkCommandBuffer cmd, const std::string& scope, bool precise = true);
  void end(VkCommandBuffer cmd, const std::string& scope);
  /// Samples that passed the depth test in each scope of the last submission.
  std::map<std::string, uint64_t> results() const;
  uint32_t indexOf(const std::string& scope) const;

 private:
  Context& ctx_;
  VkQueryPool pool_ = VK_NULL_HANDLE;
  uint32_t capacity_;
  std::vector<std::string> scopes_;
};

/// A plain query pool owned RAII (created with `count` queries of `type`, destroyed with the
/// object), for passes that address queries by index (one per scene object: peeling's
/// bounding-box culling). Reset, begin / end and copies are recorded by the pass that owns it.
class QueryPool {
 public:
  QueryPool(Context& ctx, VkQueryType type, uint32_t count);
  ~QueryPool();
  QueryPool(const QueryPool&) = delete;
  QueryPool& operator=(const QueryPool&) = delete;
  VkQueryPool handle() const { return pool_; }
  uint32_t count() const { return count_; }

 private:
  Context& ctx_;
  VkQueryPool pool_ = VK_NULL_HANDLE;
  uint32_t count_;
};

}  // namespace strata::gpu
