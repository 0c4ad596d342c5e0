// One table turns every declared access into the synchronization2 stage and access masks,
// the image layout, and the usage flags the resource must be created with. Passes only say
// what they do with a resource; barriers and usages are derived from here.
#pragma once

#include <cstdint>
#include <string_view>

#include <vulkan/vulkan_core.h>

namespace strata::graph {

enum class Access : uint8_t {
  ColorAttachmentWrite,      // colour target, overwritten or cleared
  ColorAttachmentReadWrite,  // colour target with blending / load
  DepthAttachmentWrite,      // depth test and write
  DepthAttachmentRead,       // depth test, no write
  VertexBuffer,
  IndexBuffer,
  IndirectBuffer,
  UniformBuffer,         // read in vertex, fragment or compute shaders
  StorageReadFragment,   // storage buffer or image read in fragment shaders
  StorageWriteFragment,  // written (including atomics) in fragment shaders
  StorageReadWriteFragment,
  StorageReadCompute,
  StorageWriteCompute,
  StorageReadWriteCompute,
  StorageReadVertex,  // e.g. skinned positions fetched from a storage buffer
  SampledFragment,
  SampledCompute,
  TransferSrc,
  TransferDst,
  HostRead,                       // a host-visible buffer read on the CPU after the graph ran
  ColorAttachmentStorageGeneral,  // rendered to and read as a storage image in one pass (GENERAL)
  StoragePredicateCompute,        // storage read-write in compute and a conditional-rendering predicate
  Present,                        // handed to the presentation engine (PRESENT_SRC_KHR); final access only
  ConditionalRenderingRead,       // read only as a conditional-rendering predicate (PassBuilder::conditionalOn)
  StoragePredicateFragment,       // storage read-write in fragment shaders and a conditional-rendering predicate
  Count
};

struct AccessInfo {
  std::string_view name;
  VkPipelineStageFlags2 stages;
  VkAccessFlags2 access;
  VkImageLayout layout;  // for images; storage images are buffer-like: always GENERAL
  bool writes;
  VkImageUsageFlags imageUsage;
  VkBufferUsageFlags bufferUsage;
};

/// The table entry of an access kind.
const AccessInfo& accessInfo(Access a);

inline bool isWrite(Access a) { return accessInfo(a).writes; }

}  // namespace strata::graph
