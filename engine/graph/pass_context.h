// What a pass's execute callback sees: the command buffer and the backend objects behind the
// handles it declared. Abstract so the graph core stays backend-free; the Vulkan executor
// (gpu/graph_executor.h) implements it, and so does a recording stub for GPU-free tests.
//
// Declared access only: with graph checks on (STRATA_GRAPH_CHECKS, on in Debug builds and in
// the test build), image(), view() and buffer() refuse a handle the running pass did not
// declare in its setup, with strata::Error naming the pass and the resource. declares()
// lets a pass that binds a fixed descriptor layout (FragmentCapture's storage set) bind
// only what it declared.
#pragma once

#include <string>
#include <vector>

#include "graph/graph.h"

namespace strata::graph {

class PassContext {
 public:
  virtual ~PassContext() = default;
  virtual VkCommandBuffer cmd() = 0;
  virtual VkImage image(ImageHandle h) = 0;
  virtual VkImageView view(ImageHandle h) = 0;
  virtual VkBuffer buffer(BufferHandle h) = 0;
  virtual const std::string& passName() const = 0;

  /// The graph and the pass being recorded (null outside a pass).
  const Graph* graph() const { return graph_; }
  const Pass* pass() const { return pass_; }
  /// Whether the running pass declared the resource (any access kind).
  bool declares(BufferHandle h) const { return declares(h.index); }
  bool declares(ImageHandle h) const { return declares(h.index); }
  /// The access the running pass declared for the resource (Access::Count: none).
  Access declaredAccess(BufferHandle h) const { return declaredAccess(h.index); }
  Access declaredAccess(ImageHandle h) const { return declaredAccess(h.index); }

 protected:
  /// Called by a backend before each pass's execute callback.
  void enterPass(const Graph& g, const Pass& p) {
    graph_ = &g;
    pass_ = &p;
  }
  /// With graph checks on: throws strata::Error unless the running pass declared the
  /// resource; `what` names the use ("buffer", "image", "view").
  void requireDeclared(uint32_t resource, const char* what) const;

 private:
  bool declares(uint32_t resource) const { return declaredAccess(resource) != Access::Count; }
  Access declaredAccess(uint32_t resource) const;
  const Graph* graph_ = nullptr;
  const Pass* pass_ = nullptr;
};

/// Whether this build refuses undeclared accesses (STRATA_GRAPH_CHECKS).
bool graphChecksEnabled();

/// Runs the execute callbacks of a compiled graph in order with null backend objects and
/// returns the names of the passes that ran: the GPU-free backend for tests. With graph
/// checks on, a callback that asks for a resource its pass did not declare throws.
std::vector<std::string> executeWithoutDevice(Graph& graph);

}  // namespace strata::graph
