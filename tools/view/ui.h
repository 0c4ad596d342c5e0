// The Dear ImGui panel of strata-view (Debian libimgui-dev 1.86: headers and a static
// library that holds the GLFW and Vulkan backends). The Vulkan backend of 1.86 draws inside
// a render pass: one pass that loads the swapchain image in COLOR_ATTACHMENT_OPTIMAL and
// leaves it there (the render graph's "ui" pass declares the access, so the graph derives
// the barriers around it), and one framebuffer per swapchain image.
#pragma once

#include <map>

#include <vulkan/vulkan.h>

#include "gpu/context.h"

struct GLFWwindow;

namespace strata::view {

class Swapchain;

class Ui {
 public:
  /// After the viewer's own GLFW callbacks are set (the backend chains them).
  Ui(gpu::Context& ctx, GLFWwindow* window, VkFormat format, uint32_t imageCount);
  ~Ui();
  Ui(const Ui&) = delete;
  Ui& operator=(const Ui&) = delete;

  /// Framebuffers for a new swapchain (same format); no frame may be in flight.
  void setSwapchain(const Swapchain& swapchain);
  bool wantsMouse() const;
  bool wantsKeyboard() const;
  /// ImGui::NewFrame with both backends; build widgets, then endFrame() (ImGui::Render).
  void beginFrame();
  void endFrame();
  /// Draws the last endFrame()'s data over `view` (COLOR_ATTACHMENT_OPTIMAL, kept).
  void record(VkCommandBuffer cmd, VkImageView view, VkExtent2D extent) const;

 private:
  void destroyFramebuffers();
  gpu::Context& ctx_;
  VkRenderPass renderPass_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  std::map<VkImageView, VkFramebuffer> framebuffers_;
  uint32_t imageCount_;
  bool rendered_ = false;
};

}  // namespace strata::view
