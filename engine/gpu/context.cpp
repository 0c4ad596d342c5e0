#include "gpu/context.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#if defined(STRATA_KEEP_VULKAN_DRIVERS)
#include <dlfcn.h>
#endif

#include "gpu/vk_check.h"

namespace strata::gpu {

const char* resultName(VkResult r) {
  switch (r) {
#define STRATA_RESULT(x) \
  case x:                \
    return #x;
    STRATA_RESULT(VK_SUCCESS)
    STRATA_RESULT(VK_NOT_READY)
    STRATA_RESULT(VK_TIMEOUT)
    STRATA_RESULT(VK_INCOMPLETE)
    STRATA_RESULT(VK_ERROR_OUT_OF_HOST_MEMORY)
    STRATA_RESULT(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    STRATA_RESULT(VK_ERROR_INITIALIZATION_FAILED)
    STRATA_RESULT(VK_ERROR_DEVICE_LOST)
    STRATA_RESULT(VK_ERROR_MEMORY_MAP_FAILED)
    STRATA_RESULT(VK_ERROR_LAYER_NOT_PRESENT)
    STRATA_RESULT(VK_ERROR_EXTENSION_NOT_PRESENT)
    STRATA_RESULT(VK_ERROR_FEATURE_NOT_PRESENT)
    STRATA_RESULT(VK_ERROR_INCOMPATIBLE_DRIVER)
    STRATA_RESULT(VK_ERROR_TOO_MANY_OBJECTS)
    STRATA_RESULT(VK_ERROR_FORMAT_NOT_SUPPORTED)
    STRATA_RESULT(VK_ERROR_OUT_OF_POOL_MEMORY)
#undef STRATA_RESULT
    default:
      return "VkResult(unknown)";
  }
}

void throwVkError(VkResult r, const char* call, const char* file, int line) {
  throw Error(std::string("Vulkan call failed: ") + call + " returned " + resultName(r) + " (" + file + ":" +
              std::to_string(line) + ")");
}

std::vector<std::pair<std::string, bool>> DeviceFeatures::list() const {
  return {{"shaderBufferInt64Atomics", int64BufferAtomics},
          {"fragmentShaderPixelInterlock", fragmentShaderInterlock},
          {"conditionalRendering", conditionalRendering},
          {"shaderBufferFloat32AtomicAdd", float32BufferAtomics},
          {"geometryShader", geometryShader},
          {"tessellationShader", tessellationShader},
          {"fragmentStoresAndAtomics", fragmentStoresAndAtomics},
          {"shaderDeviceClock", shaderClock},
          {"occlusionQueryPrecise", occlusionQueryPrecise}};
}

namespace {

bool hasExtension(const std::vector<VkExtensionProperties>& exts, const char* name) {
  for (const auto& e : exts)
    if (std::strcmp(e.extensionName, name) == 0) return true;
  return false;
}

bool hasLayer(const char* name) {
  uint32_t n = 0;
  vkEnumerateInstanceLayerProperties(&n, nullptr);
  std::vector<VkLayerProperties> layers(n);
  vkEnumerateInstanceLayerProperties(&n, layers.data());
  for (const auto& l : layers)
    if (std::strcmp(l.layerName, name) == 0) return true;
  return false;
}

}  // namespace

VKAPI_ATTR VkBool32 VKAPI_CALL Context::onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                  VkDebugUtilsMessageTypeFlagsEXT,
                                                  const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  auto* self = static_cast<Context*>(user);
  const char* kind = "info";
  if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
    ++self->messages_.errors;
    kind = "error";
  } else if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
    ++self->messages_.warnings;
    kind = "warning";
  } else {
    ++self->messages_.infos;
    return VK_FALSE;
  }
  const std::string text = std::string("[vulkan ") + kind + "] " + (data->pMessage ? data->pMessage : "");
  {
    std::lock_guard<std::mutex> lock(self->messages_.mutex);
    self->messages_.texts.push_back(text);
  }
  if (self->printMessages_) std::fprintf(stderr, "%s\n", text.c_str());
  return VK_FALSE;
}

Context::Context(const ContextOptions& options) : printMessages_(options.printMessages) {
#if defined(STRATA_KEEP_VULKAN_DRIVERS)
  // Sanitizer builds (STRATA_SANITIZE): keep the driver and the validation layer mapped
  // until exit. The loader unloads them at vkDestroyInstance, and LeakSanitizer then cannot
  // name the frames of the driver's own never-freed globals, so tools/setup/lsan.supp could
  // not suppress them by library name. RTLD_NODELETE: the loader's dlclose leaves them.
  static const bool kept = [] {
    for (const char* lib : {"libvulkan_lvp.so", "libVkLayer_khronos_validation.so"})
      dlopen(lib, RTLD_NOW | RTLD_NODELETE);
    return true;
  }();
  (void)kept;
#endif
  validation_ = options.validation;
  if (validation_ && !hasLayer("VK_LAYER_KHRONOS_validation"))
    throw Error(
        "validation requested but VK_LAYER_KHRONOS_validation is not installed (Debian package "
        "vulkan-validationlayers)");

  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "strata";
  app.pEngineName = "strata";
  app.apiVersion = VK_API_VERSION_1_3;

  std::vector<const char*> layers, instanceExts;
  if (validation_) {
    layers.push_back("VK_LAYER_KHRONOS_validation");
    instanceExts.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    instanceExts.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
  }
  for (const std::string& e : options.instanceExtensions) instanceExts.push_back(e.c_str());
  VkDebugUtilsMessengerCreateInfoEXT dbg{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  dbg.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  dbg.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                    VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  dbg.pfnUserCallback = &Context::onMessage;
  dbg.pUserData = this;

  VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ici.pApplicationInfo = &app;
  ici.enabledLayerCount = static_cast<uint32_t>(layers.size());
  ici.ppEnabledLayerNames = layers.data();
  ici.enabledExtensionCount = static_cast<uint32_t>(instanceExts.size());
  ici.ppEnabledExtensionNames = instanceExts.data();
  // Synchronization validation: every hazard the graph's barriers do not cover is an error.
  const VkValidationFeatureEnableEXT syncValidation = VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = &syncValidation;
  // $STRATA_SYNC_VALIDATION=0 turns it off for a run (e.g. to time a test without it).
  const char* syncEnv = std::getenv("STRATA_SYNC_VALIDATION");
  syncValidation_ = validation_ && options.synchronizationValidation && !(syncEnv && std::strcmp(syncEnv, "0") == 0);
  if (validation_) ici.pNext = &dbg;  // messages during instance creation too
  if (syncValidation_) {
    features.pNext = ici.pNext;  // dbg itself keeps pNext null: it also creates the messenger
    ici.pNext = &features;
  }
  VkResult r = vkCreateInstance(&ici, nullptr, &instance_);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
    throw Error("no Vulkan 1.3 driver found (install mesa-vulkan-drivers for lavapipe)");
  VK_CHECK(r);

  if (validation_) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    if (create) VK_CHECK(create(instance_, &dbg, nullptr, &messenger_));
    setObjectName_ = reinterpret_cast<PFN_vkSetDebugUtilsObjectNameEXT>(
        vkGetInstanceProcAddr(instance_, "vkSetDebugUtilsObjectNameEXT"));
  }

  if (options.createSurface) {
    surface_ = options.createSurface(instance_);
    if (!surface_) throw Error("could not create a window surface");
  }

  // ---- physical device ----
  uint32_t count = 0;
  VK_CHECK(vkEnumeratePhysicalDevices(instance_, &count, nullptr));
  std::vector<VkPhysicalDevice> devices(count);
  VK_CHECK(vkEnumeratePhysicalDevices(instance_, &count, devices.data()));
  std::string want = options.deviceSubstring;
  if (want.empty())
    if (const char* env = std::getenv("STRATA_DEVICE")) want = env;
  std::string seen;
  for (VkPhysicalDevice d : devices) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(d, &p);
    seen += std::string(seen.empty() ? "" : ", ") + p.deviceName;
    if (p.apiVersion < VK_API_VERSION_1_3) continue;
    if (!want.empty() && std::string(p.deviceName).find(want) == std::string::npos) continue;
    physical_ = d;
    props_ = p;
    break;
  }
  if (!physical_)
    throw Error(want.empty() ? "no Vulkan 1.3 device (found: " + (seen.empty() ? std::string("none") : seen) + ")"
                             : "no Vulkan 1.3 device whose name contains '" + want + "' (found: " + seen + ")");
  vkGetPhysicalDeviceMemoryProperties(physical_, &memProps_);

  VkPhysicalDeviceDriverProperties driverProps{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
  VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &driverProps};
  vkGetPhysicalDeviceProperties2(physical_, &props2);
  driverInfo_ = std::string(driverProps.driverName) + " " + driverProps.driverInfo;

  uint32_t qn = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &qn, nullptr);
  std::vector<VkQueueFamilyProperties> qf(qn);
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &qn, qf.data());
  bool found = false;
  for (uint32_t i = 0; i < qn; ++i) {
    VkBool32 presents = VK_TRUE;
    if (surface_) VK_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(physical_, i, surface_, &presents));
    if ((qf[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) && (qf[i].queueFlags & VK_QUEUE_COMPUTE_BIT) && presents) {
      queueFamily_ = i;
      timestampValidBits_ = qf[i].timestampValidBits;
      found = true;
      break;
    }
  }
  if (!found)
    throw Error(std::string("device ") + props_.deviceName + " has no graphics+compute queue" +
                (surface_ ? " that presents to the window" : ""));

  uint32_t en = 0;
  vkEnumerateDeviceExtensionProperties(physical_, nullptr, &en, nullptr);
  std::vector<VkExtensionProperties> exts(en);
  vkEnumerateDeviceExtensionProperties(physical_, nullptr, &en, exts.data());

  // ---- features: query what is there, require the 1.3 core set, enable the optional ----
  VkPhysicalDeviceFragmentShaderInterlockFeaturesEXT interlock{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FRAGMENT_SHADER_INTERLOCK_FEATURES_EXT};
  VkPhysicalDeviceConditionalRenderingFeaturesEXT condRender{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_CONDITIONAL_RENDERING_FEATURES_EXT};
  VkPhysicalDeviceShaderAtomicFloatFeaturesEXT atomicFloat{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_ATOMIC_FLOAT_FEATURES_EXT};
  VkPhysicalDeviceShaderClockFeaturesKHR clock{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_CLOCK_FEATURES_KHR};
  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, &f13};
  VkPhysicalDeviceVulkan11Features f11{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES, &f12};
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f11};
  std::vector<const char*> deviceExts;
  if (surface_) {
    if (!hasExtension(exts, VK_KHR_SWAPCHAIN_EXTENSION_NAME))
      throw Error(std::string("device ") + props_.deviceName + " lacks VK_KHR_swapchain");
    deviceExts.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
  }
  void** tail = &f13.pNext;
  auto chainOptional = [&](const char* ext, auto& s) {
    if (!hasExtension(exts, ext)) return false;
    deviceExts.push_back(ext);
    *tail = &s;
    tail = &s.pNext;
    return true;
  };
  const bool hasInterlock = chainOptional(VK_EXT_FRAGMENT_SHADER_INTERLOCK_EXTENSION_NAME, interlock);
  const bool hasCond = chainOptional(VK_EXT_CONDITIONAL_RENDERING_EXTENSION_NAME, condRender);
  const bool hasFloat = chainOptional(VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME, atomicFloat);
  const bool hasClock = chainOptional(VK_KHR_SHADER_CLOCK_EXTENSION_NAME, clock);
  vkGetPhysicalDeviceFeatures2(physical_, &f2);

  if (!f13.dynamicRendering || !f13.synchronization2 || !f13.maintenance4)
    throw Error(std::string("device ") + props_.deviceName +
                " lacks a required Vulkan 1.3 feature (dynamicRendering, synchronization2, maintenance4)");

  features_.int64BufferAtomics = f12.shaderBufferInt64Atomics;
  features_.fragmentShaderInterlock = hasInterlock && interlock.fragmentShaderPixelInterlock;
  features_.conditionalRendering = hasCond && condRender.conditionalRendering;
  features_.float32BufferAtomics = hasFloat && atomicFloat.shaderBufferFloat32AtomicAdd;
  features_.geometryShader = f2.features.geometryShader;
  features_.tessellationShader = f2.features.tessellationShader;
  features_.fragmentStoresAndAtomics = f2.features.fragmentStoresAndAtomics;
  features_.shaderClock = hasClock && clock.shaderDeviceClock;
  features_.occlusionQueryPrecise = f2.features.occlusionQueryPrecise;
  if (!features_.fragmentStoresAndAtomics)
    throw Error(std::string("device ") + props_.deviceName + " lacks fragmentStoresAndAtomics");

  // Enable exactly what we use: keep the queried structs but clear what we do not want.
  VkPhysicalDeviceFeatures2 en2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  en2.features.geometryShader = f2.features.geometryShader;
  en2.features.tessellationShader = f2.features.tessellationShader;
  en2.features.fragmentStoresAndAtomics = VK_TRUE;
  en2.features.vertexPipelineStoresAndAtomics = f2.features.vertexPipelineStoresAndAtomics;
  en2.features.independentBlend = f2.features.independentBlend;
  en2.features.shaderInt64 = f2.features.shaderInt64;
  en2.features.pipelineStatisticsQuery = f2.features.pipelineStatisticsQuery;
  en2.features.occlusionQueryPrecise = f2.features.occlusionQueryPrecise;
  en2.features.logicOp = f2.features.logicOp;
  en2.features.fillModeNonSolid = f2.features.fillModeNonSolid;
  VkPhysicalDeviceVulkan13Features e13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  e13.dynamicRendering = VK_TRUE;
  e13.synchronization2 = VK_TRUE;
  e13.maintenance4 = VK_TRUE;  // glslang emits LocalSizeId for compute (LAVAPIPE.md)
  VkPhysicalDeviceVulkan12Features e12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, &e13};
  e12.shaderBufferInt64Atomics = f12.shaderBufferInt64Atomics;
  e12.timelineSemaphore = f12.timelineSemaphore;
  e12.hostQueryReset = f12.hostQueryReset;
  e12.scalarBlockLayout = f12.scalarBlockLayout;
  e12.bufferDeviceAddress = VK_FALSE;
  VkPhysicalDeviceVulkan11Features e11{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES, &e12};
  en2.pNext = &e11;
  // The optional extension structs already hold the queried (supported) values.
  e13.pNext = f13.pNext;

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  qci.queueFamilyIndex = queueFamily_;
  qci.queueCount = 1;
  qci.pQueuePriorities = &priority;
  VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &en2};
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  dci.enabledExtensionCount = static_cast<uint32_t>(deviceExts.size());
  dci.ppEnabledExtensionNames = deviceExts.data();
  VK_CHECK(vkCreateDevice(physical_, &dci, nullptr, &device_));
  vkGetDeviceQueue(device_, queueFamily_, 0, &queue_);
  finishDevice();
}

// The device-level entry points of optional features and the command pool: the last step
// of both constructors (a created and an adopted device alike).
void Context::finishDevice() {
  if (features_.conditionalRendering) {
    cmdBeginConditionalRendering = reinterpret_cast<PFN_vkCmdBeginConditionalRenderingEXT>(
        vkGetDeviceProcAddr(device_, "vkCmdBeginConditionalRenderingEXT"));
    cmdEndConditionalRendering = reinterpret_cast<PFN_vkCmdEndConditionalRenderingEXT>(
        vkGetDeviceProcAddr(device_, "vkCmdEndConditionalRenderingEXT"));
    if (!cmdBeginConditionalRendering || !cmdEndConditionalRendering) features_.conditionalRendering = false;
  }
  VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pci.queueFamilyIndex = queueFamily_;
  VK_CHECK(vkCreateCommandPool(device_, &pci, nullptr, &pool_));
}

Context::Context(const ExternalDevice& e) : adopted_(true) {
  if (!e.instance || !e.physicalDevice || !e.device || !e.queue)
    throw Error("gpu::Context(ExternalDevice): instance, physical device, device and queue are all needed");
  instance_ = e.instance;
  physical_ = e.physicalDevice;
  device_ = e.device;
  queue_ = e.queue;
  queueFamily_ = e.queueFamily;
  vkGetPhysicalDeviceProperties(physical_, &props_);
  if (props_.apiVersion < VK_API_VERSION_1_3)
    throw Error(std::string("gpu::Context(ExternalDevice): ") + props_.deviceName + " is not a Vulkan 1.3 device");
  vkGetPhysicalDeviceMemoryProperties(physical_, &memProps_);
  VkPhysicalDeviceDriverProperties driverProps{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
  VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
  props2.pNext = &driverProps;
  vkGetPhysicalDeviceProperties2(physical_, &props2);
  driverInfo_ = std::string(driverProps.driverName) + " " + driverProps.driverInfo;
  uint32_t qn = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &qn, nullptr);
  std::vector<VkQueueFamilyProperties> qf(qn);
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &qn, qf.data());
  if (queueFamily_ >= qn || !(qf[queueFamily_].queueFlags & VK_QUEUE_GRAPHICS_BIT) ||
      !(qf[queueFamily_].queueFlags & VK_QUEUE_COMPUTE_BIT))
    throw Error("gpu::Context(ExternalDevice): queue family " + std::to_string(queueFamily_) +
                " does not support graphics and compute");
  timestampValidBits_ = qf[queueFamily_].timestampValidBits;
  VkPhysicalDeviceFeatures f{};
  vkGetPhysicalDeviceFeatures(physical_, &f);
  features_.int64BufferAtomics = e.enabled.int64BufferAtomics;
  features_.fragmentShaderInterlock = e.enabled.fragmentShaderInterlock;
  features_.conditionalRendering = e.enabled.conditionalRendering;
  features_.float32BufferAtomics = e.enabled.float32BufferAtomics;
  features_.geometryShader = f.geometryShader;
  features_.tessellationShader = f.tessellationShader;
  features_.fragmentStoresAndAtomics = f.fragmentStoresAndAtomics;
  features_.shaderClock = e.enabled.shaderClock;
  features_.occlusionQueryPrecise = e.enabled.occlusionQueryPrecise;
  finishDevice();
}

Context::~Context() {
  if (adopted_) {  // the application's instance and device: only what strata made goes
    if (device_) {
      vkDeviceWaitIdle(device_);
      vkDestroyCommandPool(device_, pool_, nullptr);
    }
    return;
  }
  if (device_) {
    vkDeviceWaitIdle(device_);
    vkDestroyCommandPool(device_, pool_, nullptr);
    vkDestroyDevice(device_, nullptr);
  }
  if (surface_) vkDestroySurfaceKHR(instance_, surface_, nullptr);
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
}

void Context::submitAndWait(const std::function<void(VkCommandBuffer)>& record) {
  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  ai.commandPool = pool_;
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  VkCommandBuffer cmd;
  VK_CHECK(vkAllocateCommandBuffers(device_, &ai, &cmd));
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(cmd, &bi));
  record(cmd);
  VK_CHECK(vkEndCommandBuffer(cmd));
  VkCommandBufferSubmitInfo cbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  cbi.commandBuffer = cmd;
  VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  si.commandBufferInfoCount = 1;
  si.pCommandBufferInfos = &cbi;
  VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence fence;
  VK_CHECK(vkCreateFence(device_, &fci, nullptr, &fence));
  VkResult r = vkQueueSubmit2(queue_, 1, &si, fence);
  if (r == VK_SUCCESS) r = vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX);
  vkDestroyFence(device_, fence, nullptr);
  vkFreeCommandBuffers(device_, pool_, 1, &cmd);
  VK_CHECK(r);
}

uint32_t Context::findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags flags) const {
  for (uint32_t i = 0; i < memProps_.memoryTypeCount; ++i)
    if ((typeBits & (1u << i)) && (memProps_.memoryTypes[i].propertyFlags & flags) == flags) return i;
  throw Error("no memory type with the requested properties");
}

void Context::setName(VkObjectType type, uint64_t handle, const std::string& name) const {
  if (!setObjectName_ || name.empty()) return;
  VkDebugUtilsObjectNameInfoEXT ni{VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT};
  ni.objectType = type;
  ni.objectHandle = handle;
  ni.pObjectName = name.c_str();
  setObjectName_(device_, &ni);
}

bool Context::subgroupArithmeticInCompute() const {
  VkPhysicalDeviceSubgroupProperties sub{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
  VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &sub};
  vkGetPhysicalDeviceProperties2(physical_, &props2);
  const VkSubgroupFeatureFlags need = VK_SUBGROUP_FEATURE_BASIC_BIT | VK_SUBGROUP_FEATURE_ARITHMETIC_BIT;
  return (sub.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) && (sub.supportedOperations & need) == need;
}

}  // namespace strata::gpu
