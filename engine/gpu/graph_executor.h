// Runs a compiled render graph on a Vulkan device: creates the transient resources with the
// usages derived from the declared accesses, binds the imported ones, records every live
// pass with its barriers and a named timestamp pair into one command buffer, and submits it
// as often as asked (vkbench's frames) reading the per-pass GPU times after each.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "gpu/context.h"
#include "gpu/pipeline.h"
#include "gpu/queries.h"
#include "gpu/resources.h"
#include "graph/graph.h"
#include "graph/pass_context.h"

namespace strata::gpu {

/// A global memory barrier (synchronization2). The executor's own: every barrier between
/// passes is derived from their declarations. Outside the executor only passes/peel still
/// records one (its loop node; to be replaced by one graph pass per iteration).
void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 srcStages, VkAccessFlags2 srcAccess,
                   VkPipelineStageFlags2 dstStages, VkAccessFlags2 dstAccess);
/// From everything before to everything after (all stages, all memory): at the start of a
/// resubmitted frame (and, until passes/peel is split into passes, between its loop steps).
void fullMemoryBarrier(VkCommandBuffer cmd);

/// A primary command buffer from the context's pool, freed with it.
class CommandBuffer {
 public:
  CommandBuffer() = default;
  explicit CommandBuffer(Context& ctx);
  ~CommandBuffer();
  CommandBuffer(CommandBuffer&& o) noexcept : ctx_(o.ctx_), cmd_(o.cmd_) { o.cmd_ = VK_NULL_HANDLE; }
  CommandBuffer& operator=(CommandBuffer&& o) noexcept;
  CommandBuffer(const CommandBuffer&) = delete;
  CommandBuffer& operator=(const CommandBuffer&) = delete;
  VkCommandBuffer handle() const { return cmd_; }
  explicit operator bool() const { return cmd_ != VK_NULL_HANDLE; }

 private:
  Context* ctx_ = nullptr;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
};

/// A fence, destroyed with it.
class Fence {
 public:
  Fence() = default;
  explicit Fence(Context& ctx);
  ~Fence();
  Fence(Fence&& o) noexcept : ctx_(o.ctx_), fence_(o.fence_) { o.fence_ = VK_NULL_HANDLE; }
  Fence& operator=(Fence&& o) noexcept;
  Fence(const Fence&) = delete;
  Fence& operator=(const Fence&) = delete;
  VkFence handle() const { return fence_; }
  const VkFence* ptr() const { return &fence_; }

 private:
  Context* ctx_ = nullptr;
  VkFence fence_ = VK_NULL_HANDLE;
};

struct PassTiming {
  std::string pass;
  double gpuMs = 0.0;
};

class GraphExecutor {
 public:
  GraphExecutor(Context& ctx, graph::Graph& graph);
  ~GraphExecutor();
  GraphExecutor(const GraphExecutor&) = delete;
  GraphExecutor& operator=(const GraphExecutor&) = delete;

  /// Binds an imported resource to its backend object (before record()).
  void bind(graph::ImageHandle h, const Image& image);
  void bind(graph::BufferHandle h, const Buffer& buffer);
  /// Binds an imported image to an object the engine does not own (a swapchain image). It
  /// may be rebound between recordings of a frame slot (the image acquired for that frame).
  void bindExternal(graph::ImageHandle h, VkImage image, VkImageView view,
                    VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT);

  /// Creates the transient resources (record() and recordSlot() do it when needed).
  void allocate();

  // ---- frames in flight --------------------------------------------------------------
  // `count` frame slots, each with its own command buffer, fence, descriptor pool and
  // timestamp queries, recorded anew for every frame with the bindings current then (an
  // external image rebound to the frame's swapchain image). The slots share the graph's
  // transient resources: every recording starts with a full barrier after everything
  // submitted before it, so frames run one after the other on the queue while the host
  // records the next; the graph's final barriers (Graph::releaseAs) end every recording.
  void createFrameSlots(uint32_t count);
  uint32_t frameSlotCount() const { return static_cast<uint32_t>(slots_.size()); }
  /// Waits for the slot's last submission and returns its pass times (empty if none).
  std::vector<PassTiming> waitSlot(uint32_t slot);
  /// Records the slot's commands (waits for its last submission first).
  void recordSlot(uint32_t slot);
  struct SlotSync {
    VkSemaphore wait = VK_NULL_HANDLE;  // e.g. the swapchain image's acquire semaphore
    VkPipelineStageFlags2 waitStages = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    VkSemaphore signal = VK_NULL_HANDLE;  // e.g. the semaphore the present waits for
  };
  /// Submits the slot's recorded commands without waiting.
  void submitSlot(uint32_t slot, const SlotSync& sync);
  /// Waits for every slot.
  void waitAllSlots();

  /// Compiles the graph if needed, allocates transient resources and records the commands.
  /// A second call records anew into the same command buffer (after the last run ended).
  void record();
  /// Submits the recorded commands, waits, and returns the time of each live pass.
  std::vector<PassTiming> run();

  /// Bytes held by the graph's transient resources.
  VkDeviceSize transientBytes() const { return memory_.current(); }
  const Image& transientImage(graph::ImageHandle h) const;
  const Buffer& transientBuffer(graph::BufferHandle h) const;
  DescriptorPool& descriptors() { return *currentPool_; }
  Context& context() { return ctx_; }

  /// Test only: record no barrier before the named pass (the derived ones are dropped), so a
  /// test can prove that synchronization validation sees the hazard the graph prevents.
  void suppressBarriersBeforeForTest(const std::string& pass) { suppressed_.push_back(pass); }

 private:
  friend class VulkanPassContext;
  Context& ctx_;
  graph::Graph& graph_;
  MemoryAccount memory_;
  std::map<uint32_t, Image> images_;
  std::map<uint32_t, Buffer> buffers_;
  struct Bound {
    VkImage image = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    VkImageAspectFlags aspect = 0;
    VkBuffer buffer = VK_NULL_HANDLE;
  };
  std::map<uint32_t, Bound> bound_;
  std::unique_ptr<DescriptorPool> descriptors_;
  DescriptorPool* currentPool_ = nullptr;  // where execute callbacks allocate their sets
  std::unique_ptr<TimestampQueries> timestamps_;
  CommandBuffer cmd_;
  Fence fence_;
  bool allocated_ = false;
  std::vector<std::string> suppressed_;
  struct Slot {
    CommandBuffer cmd;
    Fence fence;
    std::unique_ptr<DescriptorPool> pool;
    std::unique_ptr<TimestampQueries> timestamps;
    bool recorded = false, pending = false;
  };
  std::vector<Slot> slots_;
  void recordCommands(VkCommandBuffer cmd, TimestampQueries& timestamps);
  // The backend objects behind a resource, unchecked (barriers, bindings).
  VkImage imageOf(uint32_t resource) const;
  VkImageView viewOf(uint32_t resource) const;
  VkBuffer bufferOf(uint32_t resource) const;
};

/// The PassContext the executor hands to execute callbacks; gpu-specific extras on top.
class VulkanPassContext final : public graph::PassContext {
 public:
  VulkanPassContext(GraphExecutor& ex, VkCommandBuffer cmd) : ex_(ex), cmd_(cmd) {}
  // With graph checks on, a handle the running pass did not declare is refused (Error).
  VkCommandBuffer cmd() override { return cmd_; }
  VkImage image(graph::ImageHandle h) override;
  VkImageView view(graph::ImageHandle h) override;
  VkBuffer buffer(graph::BufferHandle h) override;
  const std::string& passName() const override { return name_; }
  Context& context() { return ex_.ctx_; }
  /// A descriptor set from the executor's pool (lives as long as the executor).
  VkDescriptorSet allocateSet(const DescriptorSetLayout& layout) { return ex_.currentPool_->allocate(layout); }

 private:
  friend class GraphExecutor;
  GraphExecutor& ex_;
  VkCommandBuffer cmd_;
  std::string name_;
};

/// The Vulkan pass context behind a graph::PassContext (the executor is the only backend
/// that records real commands).
VulkanPassContext& vulkan(graph::PassContext& ctx);

}  // namespace strata::gpu
