// Reading a graph buffer back to the CPU (the documented way, engine/graph/README.md
// "Reading results back"): a copy pass from the buffer into an imported host-visible buffer.
// Writing an imported resource makes the pass a culling root, so the producers of the
// buffer stay alive; after GraphExecutor::run() returns, bytes() holds what the run wrote.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "gpu/resources.h"
#include "graph/graph.h"

namespace strata::gpu {
class GraphExecutor;
}

namespace strata::passes {

class BufferReadback {
 public:
  /// Adds the copy pass of `buffer`'s first `bytes` bytes (0: all of it) to `g`.
  BufferReadback(gpu::Context& ctx, graph::Graph& g, graph::BufferHandle buffer, uint64_t bytes = 0,
                 const std::string& name = "readback.buffer");
  void bind(gpu::GraphExecutor& ex) const;
  std::vector<uint8_t> bytes() const;
  /// The contents as 32-bit words.
  std::vector<uint32_t> words() const;

 private:
  uint64_t bytes_ = 0;
  graph::BufferHandle handle_;
  std::unique_ptr<gpu::Buffer> host_;
};

}  // namespace strata::passes
