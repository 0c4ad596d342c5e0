// The window's swapchain: FIFO present mode, a B8G8R8A8 UNORM format (so a frame copied in
// is presented byte for byte, as vkbench writes it), colour-attachment, transfer-dst (the
// frame is blitted in) and transfer-src (screenshots) usage, and one "render finished"
// semaphore per image. Recreated whole on resize or VK_ERROR_OUT_OF_DATE_KHR.
#pragma once

#include <cstdint>
#include <vector>

#include <vulkan/vulkan.h>

#include "gpu/context.h"

namespace strata::view {

class Swapchain {
 public:
  /// `width` x `height`: the window's framebuffer size (clamped to the surface's extent).
  Swapchain(gpu::Context& ctx, uint32_t width, uint32_t height);
  ~Swapchain();
  Swapchain(const Swapchain&) = delete;
  Swapchain& operator=(const Swapchain&) = delete;

  VkSwapchainKHR handle() const { return swapchain_; }
  VkFormat format() const { return format_; }
  VkExtent2D extent() const { return extent_; }
  uint32_t imageCount() const { return static_cast<uint32_t>(images_.size()); }
  VkImage image(uint32_t i) const { return images_.at(i); }
  VkImageView view(uint32_t i) const { return views_.at(i); }
  /// Signalled by the frame that renders image i, waited by its present.
  VkSemaphore renderFinished(uint32_t i) const { return renderFinished_.at(i); }

 private:
  gpu::Context& ctx_;
  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
  VkFormat format_ = VK_FORMAT_UNDEFINED;
  VkExtent2D extent_{};
  std::vector<VkImage> images_;
  std::vector<VkImageView> views_;
  std::vector<VkSemaphore> renderFinished_;
};

}  // namespace strata::view
