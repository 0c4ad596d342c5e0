#include "ui.h"

#include <algorithm>

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>
#include <imgui.h>

#include "core/error.h"
#include "gpu/vk_check.h"
#include "swapchain.h"

namespace strata::view {
namespace {
void checkResult(VkResult r) {
  if (r != VK_SUCCESS) throw Error("Dear ImGui Vulkan backend: VkResult " + std::to_string(static_cast<int>(r)));
}
}  // namespace

Ui::Ui(gpu::Context& ctx, GLFWwindow* window, VkFormat format, uint32_t imageCount)
    : ctx_(ctx), imageCount_(std::max(imageCount, 3u)) {
  VkAttachmentDescription color{};
  color.format = format;
  color.samples = VK_SAMPLE_COUNT_1_BIT;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;  // over the method's frame
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  color.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  color.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  color.initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;  // the graph's barrier put it there
  color.finalLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;    // the graph releases it to present
  VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription sub{};
  sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  sub.colorAttachmentCount = 1;
  sub.pColorAttachments = &ref;
  VkRenderPassCreateInfo rci{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  rci.attachmentCount = 1;
  rci.pAttachments = &color;
  rci.subpassCount = 1;
  rci.pSubpasses = &sub;
  VK_CHECK(vkCreateRenderPass(ctx.device(), &rci, nullptr, &renderPass_));

  const VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4};
  VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pci.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  pci.maxSets = 4;
  pci.poolSizeCount = 1;
  pci.pPoolSizes = &size;
  VK_CHECK(vkCreateDescriptorPool(ctx.device(), &pci, nullptr, &pool_));

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to the user's files
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForVulkan(window, true);
  ImGui_ImplVulkan_InitInfo info{};
  info.Instance = ctx.instance();
  info.PhysicalDevice = ctx.physicalDevice();
  info.Device = ctx.device();
  info.QueueFamily = ctx.queueFamily();
  info.Queue = ctx.queue();
  info.DescriptorPool = pool_;
  info.MinImageCount = 2;
  // The backend cycles its vertex buffers over ImageCount frames: more than the frames in
  // flight, so it never rewrites a buffer a pending frame reads.
  info.ImageCount = imageCount_;
  info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
  info.CheckVkResultFn = checkResult;
  ImGui_ImplVulkan_Init(&info, renderPass_);
  ctx.submitAndWait([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
  ImGui_ImplVulkan_DestroyFontUploadObjects();
}

Ui::~Ui() {
  vkDeviceWaitIdle(ctx_.device());
  ImGui_ImplVulkan_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  destroyFramebuffers();
  vkDestroyDescriptorPool(ctx_.device(), pool_, nullptr);
  vkDestroyRenderPass(ctx_.device(), renderPass_, nullptr);
}

void Ui::destroyFramebuffers() {
  for (auto& [view, fb] : framebuffers_) vkDestroyFramebuffer(ctx_.device(), fb, nullptr);
  framebuffers_.clear();
}

void Ui::setSwapchain(const Swapchain& swapchain) {
  destroyFramebuffers();
  for (uint32_t i = 0; i < swapchain.imageCount(); ++i) {
    VkImageView view = swapchain.view(i);
    VkFramebufferCreateInfo fci{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fci.renderPass = renderPass_;
    fci.attachmentCount = 1;
    fci.pAttachments = &view;
    fci.width = swapchain.extent().width;
    fci.height = swapchain.extent().height;
    fci.layers = 1;
    VkFramebuffer fb;
    VK_CHECK(vkCreateFramebuffer(ctx_.device(), &fci, nullptr, &fb));
    framebuffers_[view] = fb;
  }
}

bool Ui::wantsMouse() const { return ImGui::GetIO().WantCaptureMouse; }
bool Ui::wantsKeyboard() const { return ImGui::GetIO().WantCaptureKeyboard; }

void Ui::beginFrame() {
  ImGui_ImplVulkan_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void Ui::endFrame() {
  ImGui::Render();
  rendered_ = true;
}

void Ui::record(VkCommandBuffer cmd, VkImageView view, VkExtent2D extent) const {
  const auto fb = framebuffers_.find(view);
  if (fb == framebuffers_.end()) throw Error("ui: no framebuffer for the swapchain image");
  VkRenderPassBeginInfo bi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  bi.renderPass = renderPass_;
  bi.framebuffer = fb->second;
  bi.renderArea.extent = extent;
  vkCmdBeginRenderPass(cmd, &bi, VK_SUBPASS_CONTENTS_INLINE);
  if (rendered_) ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
  vkCmdEndRenderPass(cmd);
}

}  // namespace strata::view
