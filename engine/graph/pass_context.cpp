#include "graph/pass_context.h"

#include "core/error.h"

namespace strata::graph {

bool graphChecksEnabled() {
#if defined(STRATA_GRAPH_CHECKS)
  return true;
#else
  return false;
#endif
}

Access PassContext::declaredAccess(uint32_t resource) const {
  if (!pass_) return Access::Count;
  for (const ResourceAccess& ra : pass_->accesses)
    if (ra.resource == resource) return ra.access;
  return Access::Count;
}

void PassContext::requireDeclared(uint32_t resource, const char* what) const {
#if defined(STRATA_GRAPH_CHECKS)
  if (!pass_ || declares(resource)) return;
  const std::string name = graph_ && resource < graph_->resources().size()
                               ? "'" + graph_->resources()[resource].name + "'"
                               : "resource #" + std::to_string(resource);
  throw Error("render graph: pass '" + pass_->name + "' asks for the " + what + " of " + name +
              ", which its setup did not declare (declare it with PassBuilder::read or write)");
#else
  (void)resource;
  (void)what;
#endif
}

namespace {

class NullPassContext final : public PassContext {
 public:
  VkCommandBuffer cmd() override { return VK_NULL_HANDLE; }
  VkImage image(ImageHandle h) override {
    requireDeclared(h.index, "image");
    return VK_NULL_HANDLE;
  }
  VkImageView view(ImageHandle h) override {
    requireDeclared(h.index, "image view");
    return VK_NULL_HANDLE;
  }
  VkBuffer buffer(BufferHandle h) override {
    requireDeclared(h.index, "buffer");
    return VK_NULL_HANDLE;
  }
  const std::string& passName() const override { return name; }
  void enter(const Graph& g, const Pass& p) {
    name = p.name;
    enterPass(g, p);
  }
  std::string name;
};

}  // namespace

std::vector<std::string> executeWithoutDevice(Graph& graph) {
  if (!graph.compiled()) graph.compile();
  std::vector<std::string> ran;
  NullPassContext ctx;
  for (uint32_t p : graph.order()) {
    const Pass& pass = graph.passes()[p];
    ctx.enter(graph, pass);
    pass.execute(ctx);
    ran.push_back(pass.name);
  }
  return ran;
}

}  // namespace strata::graph
