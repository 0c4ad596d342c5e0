// The render graph, backend-free. Passes declare the resources they read and write, with an
// access kind (graph/access.h), in a setup callback, and record commands in an execute
// callback. compile() orders the passes by their dependencies, culls every pass that no root
// needs, and derives the barriers between passes from the access table. A backend (the
// Vulkan executor in gpu/, or a recording stub in tests) then creates the transient
// resources and runs the execute callbacks in order.
//
// Roots (what keeps a pass alive): a pass marked as a side effect, a pass that writes an
// imported resource (its contents outlive the graph), and a pass that writes a resource
// marked as an output (readback, present).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "graph/access.h"

namespace strata::graph {

enum class ResourceType : uint8_t { Image, Buffer };

template <ResourceType T>
struct Handle {
  uint32_t index = UINT32_MAX;
  bool valid() const { return index != UINT32_MAX; }
  friend bool operator==(Handle a, Handle b) { return a.index == b.index; }
};
using ImageHandle = Handle<ResourceType::Image>;
using BufferHandle = Handle<ResourceType::Buffer>;

struct ImageDesc {
  uint32_t width = 0;
  uint32_t height = 0;
  VkFormat format = VK_FORMAT_UNDEFINED;
};

struct BufferDesc {
  VkDeviceSize size = 0;
  bool splitStorageBinding = false;  // may exceed one storage binding; bound as ranges
};

/// What an imported resource holds when the graph starts, so the first barrier is right.
struct ImportState {
  Access lastAccess = Access::TransferDst;
  bool undefined = true;  // contents may be discarded (layout UNDEFINED)
  /// With `undefined`: the stages an external wait already covers (a swapchain image's
  /// acquire semaphore, waited at these stages), so the first barrier chains to that wait.
  VkPipelineStageFlags2 externalStages = VK_PIPELINE_STAGE_2_NONE;
};

struct Resource {
  std::string name;
  ResourceType type = ResourceType::Image;
  ImageDesc image;
  BufferDesc buffer;
  bool imported = false;
  bool output = false;
  ImportState importState;
  /// Imported resources only: the access the resource is released to after the last pass
  /// (Access::Count: none, it stays as the last pass left it).
  Access finalAccess = Access::Count;
  // Filled by compile(): usage flags from every live access, and whether any live pass uses it.
  VkImageUsageFlags imageUsage = 0;
  VkBufferUsageFlags bufferUsage = 0;
  bool used = false;
};

struct ResourceAccess {
  uint32_t resource;  // index into resources (images and buffers share one index space)
  Access access;
};

/// One barrier derived by compile(); for buffers the layouts are UNDEFINED and ignored.
struct Barrier {
  uint32_t resource;
  VkPipelineStageFlags2 srcStages;
  VkAccessFlags2 srcAccess;
  VkPipelineStageFlags2 dstStages;
  VkAccessFlags2 dstAccess;
  VkImageLayout oldLayout;
  VkImageLayout newLayout;
};

class PassContext;  // defined by the backend that executes the graph

/// A pass's conditional-rendering predicate (VK_EXT_conditional_rendering): the backend
/// records the pass's commands between begin and end of conditional rendering on the 32-bit
/// word at `offset` of buffer `resource`, so its draws and dispatches run only where that
/// word is non-zero when the GPU reaches them (barriers, timestamps, copies and attachment
/// load / store operations are not conditional). A backend without the feature runs the pass
/// unconditionally. Declared with PassBuilder::conditionalOn.
struct PassPredicate {
  uint32_t resource = UINT32_MAX;
  uint64_t offset = 0;
  bool valid() const { return resource != UINT32_MAX; }
};

struct Pass {
  std::string name;
  std::vector<ResourceAccess> accesses;
  bool sideEffect = false;
  PassPredicate predicate;  // invalid: unconditional
  std::function<void(PassContext&)> execute;
  // Filled by compile():
  bool culled = true;
  std::vector<uint32_t> dependsOn;  // passes this one must follow
  std::vector<Barrier> barriers;    // to record before the pass
};

class Graph;

/// Handed to a pass's setup callback: the only way to declare what the pass touches.
class PassBuilder {
 public:
  ImageHandle read(ImageHandle h, Access a);
  ImageHandle write(ImageHandle h, Access a);
  BufferHandle read(BufferHandle h, Access a);
  BufferHandle write(BufferHandle h, Access a);
  ImageHandle createImage(const std::string& name, const ImageDesc& desc);
  BufferHandle createBuffer(const std::string& name, const BufferDesc& desc);
  /// The pass has effects outside the graph (a query, a host write): never culled.
  void sideEffect();
  /// Records the whole pass under conditional rendering on the 32-bit word at `offset` of
  /// `h` (see PassPredicate). The pass must already have declared `h` with an access kind
  /// that the conditional-rendering stage reads (Access::ConditionalRenderingRead,
  /// StoragePredicateCompute, StoragePredicateFragment); `offset` a multiple of 4 inside
  /// the buffer. Throws strata::Error otherwise. Commands that begin their own conditional
  /// rendering cannot be in such a pass (conditional rendering does not nest).
  void conditionalOn(BufferHandle h, uint64_t offset);

 private:
  friend class Graph;
  PassBuilder(Graph& g, uint32_t pass) : graph_(g), pass_(pass) {}
  void declare(uint32_t resource, Access a, bool expectWrite);
  Graph& graph_;
  uint32_t pass_;
};

class Graph {
 public:
  ImageHandle createImage(const std::string& name, const ImageDesc& desc);
  BufferHandle createBuffer(const std::string& name, const BufferDesc& desc);
  ImageHandle importImage(const std::string& name, const ImageDesc& desc, ImportState state = {});
  BufferHandle importBuffer(const std::string& name, const BufferDesc& desc, ImportState state = {});
  /// A resource whose final contents are wanted (readback, present): a culling root.
  void markOutput(ImageHandle h) { resources_.at(h.index).output = true; }
  void markOutput(BufferHandle h) { resources_.at(h.index).output = true; }
  /// An external image (imported, e.g. a swapchain image): after the last pass it is
  /// transitioned to the layout of `a` and made available to `a` (Access::Present for a
  /// swapchain image); also a culling root. Throws strata::Error for a transient image.
  void releaseAs(ImageHandle h, Access a);
  /// An imported buffer read after the graph (Access::HostRead for a readback buffer): one
  /// more barrier after the last pass makes its last writes available to `a`; a culling root.
  void releaseAs(BufferHandle h, Access a);
  /// The barriers compile() derived to record after the last pass (one per released resource).
  const std::vector<Barrier>& finalBarriers() const { return finalBarriers_; }

  /// Adds a pass. `setup(builder, data)` declares accesses and fills the pass's data;
  /// `execute(data, ctx)` records commands, reading the handles kept in data.
  template <typename Data, typename Setup, typename Execute>
  const Data& addPass(const std::string& name, Setup&& setup, Execute&& execute) {
    auto data = std::make_shared<Data>();
    const uint32_t index = beginPass(name);
    PassBuilder builder(*this, index);
    setup(builder, *data);
    passes_[index].execute = [data, exec = std::forward<Execute>(execute)](PassContext& ctx) { exec(*data, ctx); };
    return *data;
  }

  /// Orders, culls and derives barriers. Throws strata::Error on a misuse (a pass that reads a
  /// transient resource nothing wrote before it).
  void compile();

  /// Indices of the live passes in execution order (valid after compile()).
  const std::vector<uint32_t>& order() const { return order_; }
  const std::vector<Pass>& passes() const { return passes_; }
  const std::vector<Resource>& resources() const { return resources_; }
  const Resource& resource(ImageHandle h) const { return resources_.at(h.index); }
  const Resource& resource(BufferHandle h) const { return resources_.at(h.index); }
  const Pass* findPass(const std::string& name) const;
  bool compiled() const { return compiled_; }

  /// Graphviz dump: passes as boxes (culled ones grey and dashed), resources as ellipses,
  /// edges labelled with the access kind.
  std::string toDot() const;

 private:
  friend class PassBuilder;
  uint32_t beginPass(const std::string& name);
  uint32_t addResource(Resource r);

  std::vector<Resource> resources_;
  std::vector<Pass> passes_;
  std::vector<uint32_t> order_;
  std::vector<Barrier> finalBarriers_;
  bool compiled_ = false;
};

}  // namespace strata::graph
