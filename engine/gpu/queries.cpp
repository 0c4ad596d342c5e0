#include "gpu/queries.h"

#include "gpu/context.h"
#include "gpu/vk_check.h"

namespace strata::gpu {

TimestampQueries::TimestampQueries(Context& ctx, uint32_t maxScopes) : ctx_(ctx), capacity_(maxScopes * 2) {
  if (ctx.timestampValidBits() == 0) throw Error("device " + ctx.deviceName() + " has no timestamps on its queue");
  VkQueryPoolCreateInfo ci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  ci.queryType = VK_QUERY_TYPE_TIMESTAMP;
  ci.queryCount = capacity_;
  VK_CHECK(vkCreateQueryPool(ctx.device(), &ci, nullptr, &pool_));
}

TimestampQueries::~TimestampQueries() { vkDestroyQueryPool(ctx_.device(), pool_, nullptr); }

void TimestampQueries::reset(VkCommandBuffer cmd) {
  vkCmdResetQueryPool(cmd, pool_, 0, capacity_);
  scopes_.clear();
}

void TimestampQueries::begin(VkCommandBuffer cmd, const std::string& scope) {
  for (const Scope& s : scopes_)
    if (s.name == scope) throw Error("timestamp scope '" + scope + "' opened twice");
  const uint32_t first = static_cast<uint32_t>(scopes_.size() * 2);
  if (first + 2 > capacity_) throw Error("timestamp pool full: more than " + std::to_string(capacity_ / 2) + " scopes");
  scopes_.push_back({scope, first, false});
  vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, pool_, first);
}

void TimestampQueries::end(VkCommandBuffer cmd, const std::string& scope) {
  for (Scope& s : scopes_)
    if (s.name == scope && !s.closed) {
      vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT, pool_, s.first + 1);
      s.closed = true;
      return;
    }
  throw Error("timestamp scope '" + scope + "' closed without being open");
}

std::vector<std::pair<std::string, double>> TimestampQueries::resultsMs() const {
  std::vector<std::pair<std::string, double>> out;
  if (scopes_.empty()) return out;
  std::vector<uint64_t> ticks(scopes_.size() * 2);
  VK_CHECK(vkGetQueryPoolResults(ctx_.device(), pool_, 0, static_cast<uint32_t>(ticks.size()),
                                 ticks.size() * sizeof(uint64_t), ticks.data(), sizeof(uint64_t),
                                 VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  const double period = ctx_.limits().timestampPeriod;  // ns per tick
  const uint64_t mask = ctx_.timestampValidBits() >= 64 ? ~0ull : ((1ull << ctx_.timestampValidBits()) - 1);
  for (const Scope& s : scopes_) {
    if (!s.closed) throw Error("timestamp scope '" + s.name + "' was never closed");
    const uint64_t dt = (ticks[s.first + 1] - ticks[s.first]) & mask;
    out.emplace_back(s.name, static_cast<double>(dt) * period * 1e-6);
  }
  return out;
}

OcclusionQueries::OcclusionQueries(Context& ctx, uint32_t maxScopes) : ctx_(ctx), capacity_(maxScopes) {
  VkQueryPoolCreateInfo ci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  ci.queryType = VK_QUERY_TYPE_OCCLUSION;
  ci.queryCount = capacity_;
  VK_CHECK(vkCreateQueryPool(ctx.device(), &ci, nullptr, &pool_));
}

OcclusionQueries::~OcclusionQueries() { vkDestroyQueryPool(ctx_.device(), pool_, nullptr); }

void OcclusionQueries::reset(VkCommandBuffer cmd) {
  vkCmdResetQueryPool(cmd, pool_, 0, capacity_);
  scopes_.clear();
}

uint32_t OcclusionQueries::indexOf(const std::string& scope) const {
  for (uint32_t i = 0; i < scopes_.size(); ++i)
    if (scopes_[i] == scope) return i;
  throw Error("no occlusion query scope named '" + scope + "'");
}

void OcclusionQueries::begin(VkCommandBuffer cmd, const std::string& scope, bool precise) {
  for (const auto& s : scopes_)
    if (s == scope) throw Error("occlusion scope '" + scope + "' opened twice");
  if (scopes_.size() >= capacity_) throw Error("occlusion query pool full");
  scopes_.push_back(scope);
  vkCmdBeginQuery(cmd, pool_, static_cast<uint32_t>(scopes_.size() - 1),
                  precise && ctx_.features().occlusionQueryPrecise ? VK_QUERY_CONTROL_PRECISE_BIT : 0);
}

void OcclusionQueries::end(VkCommandBuffer cmd, const std::string& scope) { vkCmdEndQuery(cmd, pool_, indexOf(scope)); }

std::map<std::string, uint64_t> OcclusionQueries::results() const {
  std::map<std::string, uint64_t> out;
  if (scopes_.empty()) return out;
  std::vector<uint64_t> v(scopes_.size());
  VK_CHECK(vkGetQueryPoolResults(ctx_.device(), pool_, 0, static_cast<uint32_t>(v.size()), v.size() * 8, v.data(), 8,
                                 VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  for (size_t i = 0; i < scopes_.size(); ++i) out[scopes_[i]] = v[i];
  return out;
}

QueryPool::QueryPool(Context& ctx, VkQueryType type, uint32_t count) : ctx_(ctx), count_(count) {
  if (count == 0) throw Error("query pool: needs at least one query");
  VkQueryPoolCreateInfo ci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  ci.queryType = type;
  ci.queryCount = count;
  VK_CHECK(vkCreateQueryPool(ctx.device(), &ci, nullptr, &pool_));
}

QueryPool::~QueryPool() { vkDestroyQueryPool(ctx_.device(), pool_, nullptr); }

}  // namespace strata::gpu
