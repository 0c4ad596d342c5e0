// What a pass's execute callback sees: the command buffer and the backend objects behind the
// handles it declared. Abstract so the graph core stays backend-free; the Vulkan executor
// (gpu/graph_executor.h) implements it, and so does a recording stub for GPU-free tests.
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
};

/// Runs the execute callbacks of a compiled graph in order with null backend objects and
/// returns the names of the passes that ran: the GPU-free backend for tests.
std::vector<std::string> executeWithoutDevice(Graph& graph);

}  // namespace strata::graph
