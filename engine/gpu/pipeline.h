// Shader modules from the embedded SPIR-V, specialization constants for per-method
// parameters (k, S, ...), descriptor-set and pipeline layouts, graphics pipelines for
// dynamic rendering, and compute pipelines. RAII throughout.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace strata::gpu {

class Context;

/// Specialization constants: (constant_id, 32-bit value) pairs.
class SpecConstants {
 public:
  SpecConstants& set(uint32_t id, uint32_t value);
  SpecConstants& set(uint32_t id, int32_t value) { return set(id, static_cast<uint32_t>(value)); }
  SpecConstants& set(uint32_t id, float value);
  const VkSpecializationInfo* info() const;  // nullptr when empty; valid while this lives

 private:
  std::vector<VkSpecializationMapEntry> entries_;
  std::vector<uint32_t> data_;
  mutable VkSpecializationInfo info_{};
};

class ShaderModule {
 public:
  ShaderModule(Context& ctx, const std::string& name);
  ~ShaderModule();
  ShaderModule(const ShaderModule&) = delete;
  ShaderModule& operator=(const ShaderModule&) = delete;
  VkShaderModule handle() const { return module_; }

 private:
  Context& ctx_;
  VkShaderModule module_ = VK_NULL_HANDLE;
};

struct Binding {
  uint32_t binding;
  VkDescriptorType type;
  VkShaderStageFlags stages;
  uint32_t count = 1;
};

class DescriptorSetLayout {
 public:
  DescriptorSetLayout(Context& ctx, const std::vector<Binding>& bindings);
  ~DescriptorSetLayout();
  DescriptorSetLayout(const DescriptorSetLayout&) = delete;
  DescriptorSetLayout& operator=(const DescriptorSetLayout&) = delete;
  VkDescriptorSetLayout handle() const { return layout_; }
  const std::vector<Binding>& bindings() const { return bindings_; }

 private:
  Context& ctx_;
  VkDescriptorSetLayout layout_ = VK_NULL_HANDLE;
  std::vector<Binding> bindings_;
};

class PipelineLayout {
 public:
  PipelineLayout(Context& ctx, const std::vector<VkDescriptorSetLayout>& sets, uint32_t pushConstantBytes,
                 VkShaderStageFlags pushStages = VK_SHADER_STAGE_ALL);
  ~PipelineLayout();
  PipelineLayout(const PipelineLayout&) = delete;
  PipelineLayout& operator=(const PipelineLayout&) = delete;
  VkPipelineLayout handle() const { return layout_; }

 private:
  Context& ctx_;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
};

struct VertexAttribute {
  uint32_t location;
  VkFormat format;
  uint32_t offset;
};

struct GraphicsPipelineDesc {
  std::string vertexShader;
  std::string fragmentShader;
  SpecConstants vertexSpec;
  SpecConstants fragmentSpec;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  std::vector<VkFormat> colorFormats;
  VkFormat depthFormat = VK_FORMAT_UNDEFINED;
  bool depthTest = true;
  bool depthWrite = true;
  VkCompareOp depthCompare = VK_COMPARE_OP_LESS;
  VkCullModeFlags cull = VK_CULL_MODE_NONE;
  bool blend = false;  // premultiplied "over" on every colour target when set
  VkColorComponentFlags colorWriteMask =
      VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
  uint32_t vertexStride = 0;  // 0: no vertex input (full-screen passes)
  std::vector<VertexAttribute> attributes;
};

class Pipeline {
 public:
  Pipeline(Context& ctx, const GraphicsPipelineDesc& desc);
  Pipeline(Context& ctx, const std::string& computeShader, VkPipelineLayout layout, const SpecConstants& spec = {});
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;
  VkPipeline handle() const { return pipeline_; }
  VkPipelineBindPoint bindPoint() const { return bindPoint_; }

 private:
  Context& ctx_;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  VkPipelineBindPoint bindPoint_ = VK_PIPELINE_BIND_POINT_GRAPHICS;
};

/// A descriptor pool that hands out sets for the lifetime of the pool.
class DescriptorPool {
 public:
  explicit DescriptorPool(Context& ctx, uint32_t maxSets = 256);
  ~DescriptorPool();
  DescriptorPool(const DescriptorPool&) = delete;
  DescriptorPool& operator=(const DescriptorPool&) = delete;
  VkDescriptorSet allocate(const DescriptorSetLayout& layout);
  /// Frees every set allocated from the pool (none may be in use by pending commands).
  void reset();

 private:
  Context& ctx_;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
};

/// Writes descriptors into a set: buffers (whole or a range) and storage images (GENERAL).
class DescriptorWriter {
 public:
  DescriptorWriter& buffer(uint32_t binding, VkDescriptorType type, VkBuffer buffer, VkDeviceSize offset = 0,
                           VkDeviceSize range = VK_WHOLE_SIZE, uint32_t arrayElement = 0);
  DescriptorWriter& storageImage(uint32_t binding, VkImageView view);
  void update(Context& ctx, VkDescriptorSet set);

 private:
  struct Pending {
    uint32_t binding;
    uint32_t element;
    VkDescriptorType type;
    VkDescriptorBufferInfo bufferInfo;
    VkDescriptorImageInfo imageInfo;
    bool isImage;
  };
  std::vector<Pending> pending_;
};

}  // namespace strata::gpu
