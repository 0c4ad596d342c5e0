/* Reproducer for the one validation-layer leak tools/setup/lsan.supp suppresses.
 *
 * Debian 12's VK_LAYER_KHRONOS_validation (vulkan-validationlayers 1.3.239) never frees the
 * state it keeps per submitted command buffer when synchronization validation is enabled:
 * this program (no strata code: instance, device, pool, two empty command buffers submitted
 * and freed, everything destroyed) leaks 6,560 bytes in 10 allocations under LeakSanitizer
 * with "sync", and nothing without it. strata's GPU tests leak the same blocks, all allocated
 * inside the layer under vkAllocateCommandBuffers / vkQueueSubmit2, and none with
 * STRATA_SYNC_VALIDATION=0.
 *
 *   gcc -fsanitize=address -g tools/setup/vvl_sync_leak.c -o /tmp/vvl_sync_leak -lvulkan
 *   /tmp/vvl_sync_leak sync     # LeakSanitizer: 6560 byte(s) leaked in 10 allocation(s)
 *   /tmp/vvl_sync_leak plain    # no report
 */
#include <vulkan/vulkan.h>
#include <stdio.h>
#include <string.h>
int main(int argc,char**argv){
  int sync = argc>1 && strcmp(argv[1],"sync")==0;
  const char* layers[]={"VK_LAYER_KHRONOS_validation"};
  VkValidationFeatureEnableEXT en[]={VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
  VkValidationFeaturesEXT vf={VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT,NULL,1,en,0,NULL};
  VkApplicationInfo ai={VK_STRUCTURE_TYPE_APPLICATION_INFO,NULL,"lk",1,"lk",1,VK_API_VERSION_1_3};
  VkInstanceCreateInfo ici={VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO,sync?&vf:NULL,0,&ai,1,layers,0,NULL};
  VkInstance inst; if(vkCreateInstance(&ici,NULL,&inst)){puts("inst fail");return 2;}
  uint32_t n=1; VkPhysicalDevice pd; vkEnumeratePhysicalDevices(inst,&n,&pd);
  float pr=1; VkDeviceQueueCreateInfo q={VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO,NULL,0,0,1,&pr};
  VkDeviceCreateInfo dci={VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO,NULL,0,1,&q,0,NULL,0,NULL,NULL};
  VkDevice dev; if(vkCreateDevice(pd,&dci,NULL,&dev)){puts("dev fail");return 2;}
  VkQueue queue; vkGetDeviceQueue(dev,0,0,&queue);
  VkCommandPoolCreateInfo pci={VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO,NULL,0,0};
  VkCommandPool pool; vkCreateCommandPool(dev,&pci,NULL,&pool);
  for(int it=0;it<2;++it){
  VkCommandBufferAllocateInfo ai2={VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO,NULL,pool,VK_COMMAND_BUFFER_LEVEL_PRIMARY,1};
  VkCommandBuffer cmd; vkAllocateCommandBuffers(dev,&ai2,&cmd);
  VkCommandBufferBeginInfo bi={VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO,NULL,VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT,NULL};
  vkBeginCommandBuffer(cmd,&bi); vkEndCommandBuffer(cmd);
  VkFenceCreateInfo fci={VK_STRUCTURE_TYPE_FENCE_CREATE_INFO,NULL,0}; VkFence f; vkCreateFence(dev,&fci,NULL,&f);
  VkSubmitInfo si={VK_STRUCTURE_TYPE_SUBMIT_INFO,NULL,0,NULL,NULL,1,&cmd,0,NULL};
  vkQueueSubmit(queue,1,&si,f); vkWaitForFences(dev,1,&f,VK_TRUE,UINT64_MAX);
  vkDestroyFence(dev,f,NULL); vkFreeCommandBuffers(dev,pool,1,&cmd);}
  vkDeviceWaitIdle(dev); vkDestroyCommandPool(dev,pool,NULL);
  vkDestroyDevice(dev,NULL); vkDestroyInstance(inst,NULL); puts("ok"); return 0;}
