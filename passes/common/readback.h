// Reading a graph's colour image back to the CPU: a copy pass into an imported host-visible
// buffer released to Access::HostRead (a culling root: the graph derives the barrier that
// makes the copy available to the host), then a conversion to an RGBA8 image.
#pragma once

#include <memory>

#include "gpu/resources.h"
#include "graph/graph.h"
#include "image/image.h"

namespace strata::gpu {
class GraphExecutor;
}

namespace strata::passes {

class Readback {
 public:
  /// Adds the copy pass for `image` (RGBA8) to `g`.
  Readback(gpu::Context& ctx, graph::Graph& g, graph::ImageHandle image, const std::string& name = "readback");
  void bind(gpu::GraphExecutor& ex) const;
  /// The image as the last run of the graph left it.
  ImageRGBA8 image() const;

 private:
  uint32_t width_, height_;
  graph::BufferHandle handle_;
  std::unique_ptr<gpu::Buffer> host_;
};

}  // namespace strata::passes
