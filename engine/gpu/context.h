// The Vulkan 1.3 instance and device: validation, the debug messenger that counts messages,
// device choice by name substring, and detection of the optional features that methods
// need (each reported by name so a method can say why it is skipped).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace strata::gpu {

struct ContextOptions {
  bool validation = false;  // VK_LAYER_KHRONOS_validation + debug messenger
  /// With `validation`: the layer's synchronization validation too
  /// (VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT): hazards between
  /// commands (a missing or too weak barrier) are reported as errors. On by default, so the
  /// GPU tests, CI and `--validate` runs check every barrier the graph derives.
  bool synchronizationValidation = true;
  std::string deviceSubstring;  // pick the first device whose name contains it;
                                // empty: $STRATA_DEVICE, else the first 1.3 device
  bool printMessages = true;    // echo validation messages to stderr
  /// Presenting to a window (strata-view): the instance extensions the window system
  /// needs (glfwGetRequiredInstanceExtensions), and a callback that creates the window's
  /// surface once the instance exists. With a surface, the device must have a graphics and
  /// compute queue that presents to it, and VK_KHR_swapchain is enabled. Headless use
  /// (the default) leaves both empty and enables no window extension.
  std::vector<std::string> instanceExtensions;
  std::function<VkSurfaceKHR(VkInstance)> createSurface;
};

/// Optional capabilities, detected on the physical device and enabled when present.
struct DeviceFeatures {
  bool int64BufferAtomics = false;       // shaderBufferInt64Atomics (kb_mdt64)
  bool fragmentShaderInterlock = false;  // VK_EXT_fragment_shader_interlock, pixel interlock
  bool conditionalRendering = false;     // VK_EXT_conditional_rendering
  bool float32BufferAtomics = false;     // VK_EXT_shader_atomic_float, buffer add
  bool geometryShader = false;
  bool tessellationShader = false;
  bool fragmentStoresAndAtomics = false;
  bool shaderClock = false;  // VK_KHR_shader_clock
  bool occlusionQueryPrecise = false;
  /// name -> present, for printing and JSON.
  std::vector<std::pair<std::string, bool>> list() const;
};

/// An application's own Vulkan 1.3 instance, device and queue for strata to use (issue 13,
/// embedding). strata does not destroy them. The device must have been created with
/// Vulkan 1.3's dynamicRendering, synchronization2 and maintenance4, and
/// fragmentStoresAndAtomics; `enabled` says which optional features it also enabled (strata
/// uses no other; leave false what was not enabled). The queue must support graphics and
/// compute. strata has no debug messenger on an adopted instance: the application's sees
/// the validation messages, and problemCount() stays 0.
struct ExternalDevice {
  VkInstance instance = VK_NULL_HANDLE;
  VkPhysicalDevice physicalDevice = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  uint32_t queueFamily = 0;
  struct Enabled {
    bool int64BufferAtomics = false;
    bool fragmentShaderInterlock = false;
    bool conditionalRendering = false;
    bool float32BufferAtomics = false;
    bool occlusionQueryPrecise = false;
    bool shaderClock = false;
  } enabled;
};

struct MessageCounts {
  std::atomic<uint32_t> errors{0};
  std::atomic<uint32_t> warnings{0};
  std::atomic<uint32_t> infos{0};
  std::vector<std::string> texts;  // warning and error texts, for test failure output
  mutable std::mutex mutex;        // guards texts
};

class Context {
 public:
  explicit Context(const ContextOptions& options = {});
  /// Adopts an application's instance, device and queue (not destroyed with the Context).
  /// Throws strata::Error when the device is not Vulkan 1.3 or a handle is missing.
  explicit Context(const ExternalDevice& external);
  ~Context();
  /// True when the instance and device belong to the application (ExternalDevice).
  bool adopted() const { return adopted_; }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physicalDevice() const { return physical_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  /// The surface made by ContextOptions::createSurface (VK_NULL_HANDLE when headless).
  VkSurfaceKHR surface() const { return surface_; }
  uint32_t queueFamily() const { return queueFamily_; }
  const VkPhysicalDeviceProperties& properties() const { return props_; }
  const VkPhysicalDeviceLimits& limits() const { return props_.limits; }
  const VkPhysicalDeviceMemoryProperties& memoryProperties() const { return memProps_; }
  const DeviceFeatures& features() const { return features_; }
  std::string deviceName() const { return props_.deviceName; }
  std::string driverInfo() const { return driverInfo_; }
  /// Whether compute shaders have subgroup arithmetic (VkPhysicalDeviceSubgroupProperties:
  /// the compute stage, the basic and arithmetic operations).
  bool subgroupArithmeticInCompute() const;
  bool validationEnabled() const { return validation_; }
  /// Validation with synchronization validation (ContextOptions::synchronizationValidation).
  bool synchronizationValidationEnabled() const { return syncValidation_; }
  uint32_t timestampValidBits() const { return timestampValidBits_; }
  /// VK_EXT_conditional_rendering entry points (null without the feature).
  PFN_vkCmdBeginConditionalRenderingEXT cmdBeginConditionalRendering = nullptr;
  PFN_vkCmdEndConditionalRenderingEXT cmdEndConditionalRendering = nullptr;

  /// Validation messages seen so far (warnings and errors count as failures in tests).
  const MessageCounts& messages() const { return messages_; }
  uint32_t problemCount() const { return messages_.errors + messages_.warnings; }

  /// Records commands into a one-time command buffer, submits, and waits.
  void submitAndWait(const std::function<void(VkCommandBuffer)>& record);
  VkCommandPool commandPool() const { return pool_; }

  uint32_t findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags flags) const;

  /// Debug-utils object name (shows up in validation messages); no-op without validation.
  void setName(VkObjectType type, uint64_t handle, const std::string& name) const;

 private:
  void finishDevice();
  static VKAPI_ATTR VkBool32 VKAPI_CALL onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                  VkDebugUtilsMessageTypeFlagsEXT types,
                                                  const VkDebugUtilsMessengerCallbackDataEXT* data, void* user);
  VkInstance instance_ = VK_NULL_HANDLE;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queueFamily_ = 0;
  uint32_t timestampValidBits_ = 0;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties props_{};
  VkPhysicalDeviceMemoryProperties memProps_{};
  DeviceFeatures features_;
  std::string driverInfo_;
  bool validation_ = false;
  bool syncValidation_ = false;
  bool adopted_ = false;
  bool printMessages_ = true;
  MessageCounts messages_;
  PFN_vkSetDebugUtilsObjectNameEXT setObjectName_ = nullptr;
};

}  // namespace strata::gpu
