#include "graph/pass_context.h"

namespace strata::graph {
namespace {

class NullPassContext final : public PassContext {
 public:
  VkCommandBuffer cmd() override { return VK_NULL_HANDLE; }
  VkImage image(ImageHandle) override { return VK_NULL_HANDLE; }
  VkImageView view(ImageHandle) override { return VK_NULL_HANDLE; }
  VkBuffer buffer(BufferHandle) override { return VK_NULL_HANDLE; }
  const std::string& passName() const override { return name; }
  std::string name;
};

}  // namespace

std::vector<std::string> executeWithoutDevice(Graph& graph) {
  if (!graph.compiled()) graph.compile();
  std::vector<std::string> ran;
  NullPassContext ctx;
  for (uint32_t p : graph.order()) {
    const Pass& pass = graph.passes()[p];
    ctx.name = pass.name;
    pass.execute(ctx);
    ran.push_back(pass.name);
  }
  return ran;
}

}  // namespace strata::graph
