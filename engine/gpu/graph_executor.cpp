#include "gpu/graph_executor.h"

#include <algorithm>

#include "gpu/vk_check.h"

namespace strata::gpu {

void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 srcStages, VkAccessFlags2 srcAccess,
                   VkPipelineStageFlags2 dstStages, VkAccessFlags2 dstAccess) {
  VkMemoryBarrier2 mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
  mb.srcStageMask = srcStages;
  mb.srcAccessMask = srcAccess;
  mb.dstStageMask = dstStages;
  mb.dstAccessMask = dstAccess;
  VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  di.memoryBarrierCount = 1;
  di.pMemoryBarriers = &mb;
  vkCmdPipelineBarrier2(cmd, &di);
}

void fullMemoryBarrier(VkCommandBuffer cmd) {
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT);
}

using graph::ResourceType;

CommandBuffer::CommandBuffer(Context& ctx) : ctx_(&ctx) {
  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  ai.commandPool = ctx.commandPool();
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  VK_CHECK(vkAllocateCommandBuffers(ctx.device(), &ai, &cmd_));
}
CommandBuffer::~CommandBuffer() {
  if (cmd_) vkFreeCommandBuffers(ctx_->device(), ctx_->commandPool(), 1, &cmd_);
}
CommandBuffer& CommandBuffer::operator=(CommandBuffer&& o) noexcept {
  if (this != &o) {
    if (cmd_) vkFreeCommandBuffers(ctx_->device(), ctx_->commandPool(), 1, &cmd_);
    ctx_ = o.ctx_;
    cmd_ = o.cmd_;
    o.cmd_ = VK_NULL_HANDLE;
  }
  return *this;
}

Fence::Fence(Context& ctx) : ctx_(&ctx) {
  VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VK_CHECK(vkCreateFence(ctx.device(), &fci, nullptr, &fence_));
}
Fence::~Fence() {
  if (fence_) vkDestroyFence(ctx_->device(), fence_, nullptr);
}
Fence& Fence::operator=(Fence&& o) noexcept {
  if (this != &o) {
    if (fence_) vkDestroyFence(ctx_->device(), fence_, nullptr);
    ctx_ = o.ctx_;
    fence_ = o.fence_;
    o.fence_ = VK_NULL_HANDLE;
  }
  return *this;
}

VulkanPassContext& vulkan(graph::PassContext& ctx) {
  auto* v = dynamic_cast<VulkanPassContext*>(&ctx);
  if (!v) throw Error("pass '" + ctx.passName() + "' needs a Vulkan device but runs on the no-device backend");
  return *v;
}

GraphExecutor::GraphExecutor(Context& ctx, graph::Graph& graph) : ctx_(ctx), graph_(graph) {
  descriptors_ = std::make_unique<DescriptorPool>(ctx, 512);
  currentPool_ = descriptors_.get();
}

GraphExecutor::~GraphExecutor() {
  // Pending frames still use the command buffers and the resources: wait for them (the
  // command buffers and fences are freed by their owners after this).
  for (Slot& s : slots_)
    if (s.pending) vkWaitForFences(ctx_.device(), 1, s.fence.ptr(), VK_TRUE, UINT64_MAX);
}

void GraphExecutor::bindExternal(graph::ImageHandle h, VkImage image, VkImageView view, VkImageAspectFlags aspect) {
  if (!graph_.resource(h).imported) throw Error("bind: '" + graph_.resource(h).name + "' is not imported");
  bound_[h.index] = Bound{image, view, aspect, VK_NULL_HANDLE};
}

void GraphExecutor::createFrameSlots(uint32_t count) {
  if (!slots_.empty()) throw Error("createFrameSlots: the executor already has frame slots");
  if (!graph_.compiled()) graph_.compile();
  slots_.resize(count);
  for (Slot& s : slots_) {
    s.cmd = CommandBuffer(ctx_);
    s.fence = Fence(ctx_);
    s.pool = std::make_unique<DescriptorPool>(ctx_, 512);
    s.timestamps = std::make_unique<TimestampQueries>(ctx_, static_cast<uint32_t>(graph_.order().size()) + 1);
  }
}

std::vector<PassTiming> GraphExecutor::waitSlot(uint32_t slot) {
  Slot& s = slots_.at(slot);
  std::vector<PassTiming> out;
  if (!s.pending) return out;
  VK_CHECK(vkWaitForFences(ctx_.device(), 1, s.fence.ptr(), VK_TRUE, UINT64_MAX));
  s.pending = false;
  for (const auto& [name, ms] : s.timestamps->resultsMs()) out.push_back({name, ms});
  return out;
}

void GraphExecutor::waitAllSlots() {
  for (uint32_t i = 0; i < slots_.size(); ++i) waitSlot(i);
}

void GraphExecutor::recordSlot(uint32_t slot) {
  Slot& s = slots_.at(slot);
  waitSlot(slot);
  allocate();
  s.pool->reset();
  currentPool_ = s.pool.get();
  VK_CHECK(vkResetCommandBuffer(s.cmd.handle(), 0));
  try {
    recordCommands(s.cmd.handle(), *s.timestamps);
  } catch (...) {
    currentPool_ = descriptors_.get();
    throw;
  }
  currentPool_ = descriptors_.get();
  s.recorded = true;
}

void GraphExecutor::submitSlot(uint32_t slot, const SlotSync& sync) {
  Slot& s = slots_.at(slot);
  if (!s.recorded) throw Error("submitSlot: slot " + std::to_string(slot) + " was not recorded");
  if (s.pending) throw Error("submitSlot: slot " + std::to_string(slot) + " is still pending");
  VkCommandBufferSubmitInfo cbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  cbi.commandBuffer = s.cmd.handle();
  VkSemaphoreSubmitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
  wait.semaphore = sync.wait;
  wait.stageMask = sync.waitStages;
  VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
  signal.semaphore = sync.signal;
  signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  si.commandBufferInfoCount = 1;
  si.pCommandBufferInfos = &cbi;
  si.waitSemaphoreInfoCount = sync.wait ? 1 : 0;
  si.pWaitSemaphoreInfos = &wait;
  si.signalSemaphoreInfoCount = sync.signal ? 1 : 0;
  si.pSignalSemaphoreInfos = &signal;
  VK_CHECK(vkResetFences(ctx_.device(), 1, s.fence.ptr()));
  VK_CHECK(vkQueueSubmit2(ctx_.queue(), 1, &si, s.fence.handle()));
  s.pending = true;
}

void GraphExecutor::bind(graph::ImageHandle h, const Image& image) {
  if (!graph_.resource(h).imported) throw Error("bind: '" + graph_.resource(h).name + "' is not imported");
  bound_[h.index] = Bound{image.handle(), image.view(), image.aspect(), VK_NULL_HANDLE};
}

void GraphExecutor::bind(graph::BufferHandle h, const Buffer& buffer) {
  if (!graph_.resource(h).imported) throw Error("bind: '" + graph_.resource(h).name + "' is not imported");
  if (buffer.size() < graph_.resource(h).buffer.size)
    throw Error("bind: buffer for '" + graph_.resource(h).name + "' is smaller than declared");
  bound_[h.index] = Bound{VK_NULL_HANDLE, VK_NULL_HANDLE, 0, buffer.handle()};
}

const Image& GraphExecutor::transientImage(graph::ImageHandle h) const {
  auto it = images_.find(h.index);
  if (it == images_.end()) throw Error("'" + graph_.resource(h).name + "' is not a live transient image");
  return it->second;
}

const Buffer& GraphExecutor::transientBuffer(graph::BufferHandle h) const {
  auto it = buffers_.find(h.index);
  if (it == buffers_.end()) throw Error("'" + graph_.resource(h).name + "' is not a live transient buffer");
  return it->second;
}

VkImage GraphExecutor::imageOf(uint32_t r) const {
  auto b = bound_.find(r);
  if (b != bound_.end()) return b->second.image;
  return transientImage(graph::ImageHandle{r}).handle();
}
VkImageView GraphExecutor::viewOf(uint32_t r) const {
  auto b = bound_.find(r);
  if (b != bound_.end()) return b->second.view;
  return transientImage(graph::ImageHandle{r}).view();
}
VkBuffer GraphExecutor::bufferOf(uint32_t r) const {
  auto b = bound_.find(r);
  if (b != bound_.end()) return b->second.buffer;
  return transientBuffer(graph::BufferHandle{r}).handle();
}

VkImage VulkanPassContext::image(graph::ImageHandle h) {
  requireDeclared(h.index, "image");
  return ex_.imageOf(h.index);
}
VkImageView VulkanPassContext::view(graph::ImageHandle h) {
  requireDeclared(h.index, "image view");
  return ex_.viewOf(h.index);
}
VkBuffer VulkanPassContext::buffer(graph::BufferHandle h) {
  requireDeclared(h.index, "buffer");
  return ex_.bufferOf(h.index);
}

void GraphExecutor::allocate() {
  if (!graph_.compiled()) graph_.compile();
  if (allocated_) return;
  const auto& resources = graph_.resources();
  // Transient resources, created with exactly the usages their live accesses need.
  for (uint32_t r = 0; r < resources.size(); ++r) {
    const graph::Resource& res = resources[r];
    if (!res.used || res.imported) continue;
    if (res.type == ResourceType::Image) {
      images_.emplace(
          r, Image(ctx_, {res.name, res.image.width, res.image.height, res.image.format, res.imageUsage}, &memory_));
    } else {
      buffers_.emplace(
          r,
          Buffer(ctx_, {res.name, res.buffer.size, res.bufferUsage, MemoryKind::Device, res.buffer.splitStorageBinding},
                 &memory_));
    }
  }
  allocated_ = true;
}

void GraphExecutor::record() {
  allocate();
  timestamps_ = std::make_unique<TimestampQueries>(ctx_, static_cast<uint32_t>(graph_.order().size()) + 1);
  // One command buffer and fence for the executor's life: a second record() re-records
  // into them (run() waits for each submission, so none is pending here).
  if (!cmd_) {
    cmd_ = CommandBuffer(ctx_);
    fence_ = Fence(ctx_);
  } else {
    VK_CHECK(vkResetCommandBuffer(cmd_.handle(), 0));
  }
  recordCommands(cmd_.handle(), *timestamps_);
}

void GraphExecutor::recordCommands(VkCommandBuffer cmd, TimestampQueries& timestamps) {
  const auto& resources = graph_.resources();
  for (uint32_t r = 0; r < resources.size(); ++r) {
    const graph::Resource& res = resources[r];
    if ((res.used || res.finalAccess != graph::Access::Count) && res.imported && !bound_.count(r))
      throw Error("imported resource '" + res.name + "' is not bound to the executor");
  }
  VulkanPassContext pctx(*this, cmd);
  auto recordBarriers = [&](const std::vector<graph::Barrier>& barriers) {
    std::vector<VkImageMemoryBarrier2> imageBarriers;
    std::vector<VkBufferMemoryBarrier2> bufferBarriers;
    for (const graph::Barrier& b : barriers) {
      const graph::Resource& res = resources[b.resource];
      if (res.type == ResourceType::Image) {
        VkImageMemoryBarrier2 ib{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
        ib.srcStageMask = b.srcStages;
        ib.srcAccessMask = b.srcAccess;
        ib.dstStageMask = b.dstStages;
        ib.dstAccessMask = b.dstAccess;
        ib.oldLayout = b.oldLayout;
        ib.newLayout = b.newLayout;
        ib.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        ib.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        graph::ImageHandle h{b.resource};
        ib.image = imageOf(b.resource);
        const VkImageAspectFlags aspect =
            bound_.count(b.resource) ? bound_[b.resource].aspect : transientImage(h).aspect();
        ib.subresourceRange = {aspect, 0, 1, 0, 1};
        imageBarriers.push_back(ib);
      } else {
        VkBufferMemoryBarrier2 bb{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
        bb.srcStageMask = b.srcStages;
        bb.srcAccessMask = b.srcAccess;
        bb.dstStageMask = b.dstStages;
        bb.dstAccessMask = b.dstAccess;
        bb.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        bb.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        bb.buffer = bufferOf(b.resource);
        bb.size = VK_WHOLE_SIZE;
        bufferBarriers.push_back(bb);
      }
    }
    if (!imageBarriers.empty() || !bufferBarriers.empty()) {
      VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
      di.imageMemoryBarrierCount = static_cast<uint32_t>(imageBarriers.size());
      di.pImageMemoryBarriers = imageBarriers.data();
      di.bufferMemoryBarrierCount = static_cast<uint32_t>(bufferBarriers.size());
      di.pBufferMemoryBarriers = bufferBarriers.data();
      vkCmdPipelineBarrier2(cmd, &di);
    }
  };

  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  VK_CHECK(vkBeginCommandBuffer(cmd, &bi));
  timestamps.reset(cmd);
  // The same commands are submitted frame after frame: order this frame after everything
  // the previous submission did to any resource (its last accesses are not the ones the
  // graph's first barriers assume for transient and imported resources).
  fullMemoryBarrier(cmd);
  for (uint32_t p : graph_.order()) {
    const graph::Pass& pass = graph_.passes()[p];
    if (std::find(suppressed_.begin(), suppressed_.end(), pass.name) == suppressed_.end())
      recordBarriers(pass.barriers);
    pctx.name_ = pass.name;
    pctx.enterPass(graph_, pass);
    timestamps.begin(cmd, pass.name);
    // A conditional pass (graph::PassPredicate): its commands run only where the predicate
    // word is non-zero; without the device feature the pass runs unconditionally.
    const bool conditional = pass.predicate.valid() && ctx_.features().conditionalRendering;
    if (conditional) {
      VkConditionalRenderingBeginInfoEXT ci{VK_STRUCTURE_TYPE_CONDITIONAL_RENDERING_BEGIN_INFO_EXT};
      ci.buffer = pctx.buffer(graph::BufferHandle{pass.predicate.resource});
      ci.offset = pass.predicate.offset;
      ctx_.cmdBeginConditionalRendering(cmd, &ci);
    }
    pass.execute(pctx);
    if (conditional) ctx_.cmdEndConditionalRendering(cmd);
    timestamps.end(cmd, pass.name);
  }
  // Released external images (a swapchain image to PRESENT_SRC).
  recordBarriers(graph_.finalBarriers());
  VK_CHECK(vkEndCommandBuffer(cmd));
}

std::vector<PassTiming> GraphExecutor::run() {
  if (!cmd_) record();
  VkCommandBufferSubmitInfo cbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  cbi.commandBuffer = cmd_.handle();
  VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  si.commandBufferInfoCount = 1;
  si.pCommandBufferInfos = &cbi;
  VK_CHECK(vkResetFences(ctx_.device(), 1, fence_.ptr()));
  VK_CHECK(vkQueueSubmit2(ctx_.queue(), 1, &si, fence_.handle()));
  VK_CHECK(vkWaitForFences(ctx_.device(), 1, fence_.ptr(), VK_TRUE, UINT64_MAX));
  std::vector<PassTiming> out;
  for (const auto& [name, ms] : timestamps_->resultsMs()) out.push_back({name, ms});
  return out;
}

}  // namespace strata::gpu
