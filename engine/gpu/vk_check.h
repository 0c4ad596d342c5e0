// VK_CHECK: turns a failed Vulkan call into a strata::Error naming the call and the result.
#pragma once

#include <string>

#include <vulkan/vulkan.h>

#include "core/error.h"

namespace strata::gpu {

const char* resultName(VkResult r);

[[noreturn]] void throwVkError(VkResult r, const char* call, const char* file, int line);

}  // namespace strata::gpu

#define VK_CHECK(call)                                                                                  \
  do {                                                                                                  \
    VkResult vk_check_result_ = (call);                                                                 \
    if (vk_check_result_ < 0) ::strata::gpu::throwVkError(vk_check_result_, #call, __FILE__, __LINE__); \
  } while (0)
