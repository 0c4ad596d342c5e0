#include "gpu/pipeline.h"

#include <cstring>

#include "gpu/context.h"
#include "gpu/shader_code.h"
#include "gpu/vk_check.h"

namespace strata::gpu {

SpecConstants& SpecConstants::set(uint32_t id, uint32_t value) {
  for (auto& e : entries_)
    if (e.constantID == id) {
      data_[e.offset / 4] = value;
      return *this;
    }
  entries_.push_back({id, static_cast<uint32_t>(data_.size() * 4), 4});
  data_.push_back(value);
  return *this;
}

SpecConstants& SpecConstants::set(uint32_t id, float value) {
  uint32_t bits;
  std::memcpy(&bits, &value, 4);
  return set(id, bits);
}

const VkSpecializationInfo* SpecConstants::info() const {
  if (entries_.empty()) return nullptr;
  info_.mapEntryCount = static_cast<uint32_t>(entries_.size());
  info_.pMapEntries = entries_.data();
  info_.dataSize = data_.size() * 4;
  info_.pData = data_.data();
  return &info_;
}

ShaderModule::ShaderModule(Context& ctx, const std::string& name) : ctx_(ctx) {
  const ShaderCode code = shaderCode(name);
  VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  ci.codeSize = code.count * 4;
  ci.pCode = code.words;
  VK_CHECK(vkCreateShaderModule(ctx.device(), &ci, nullptr, &module_));
  ctx.setName(VK_OBJECT_TYPE_SHADER_MODULE, reinterpret_cast<uint64_t>(module_), name);
}

ShaderModule::~ShaderModule() { vkDestroyShaderModule(ctx_.device(), module_, nullptr); }

DescriptorSetLayout::DescriptorSetLayout(Context& ctx, const std::vector<Binding>& bindings)
    : ctx_(ctx), bindings_(bindings) {
  std::vector<VkDescriptorSetLayoutBinding> b;
  for (const Binding& x : bindings) b.push_back({x.binding, x.type, x.count, x.stages, nullptr});
  VkDescriptorSetLayoutCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  ci.bindingCount = static_cast<uint32_t>(b.size());
  ci.pBindings = b.data();
  VK_CHECK(vkCreateDescriptorSetLayout(ctx.device(), &ci, nullptr, &layout_));
}

DescriptorSetLayout::~DescriptorSetLayout() { vkDestroyDescriptorSetLayout(ctx_.device(), layout_, nullptr); }

PipelineLayout::PipelineLayout(Context& ctx, const std::vector<VkDescriptorSetLayout>& sets, uint32_t pushConstantBytes,
                               VkShaderStageFlags pushStages)
    : ctx_(ctx) {
  if (pushConstantBytes > ctx.limits().maxPushConstantsSize)
    throw DeviceLimitError("push constants of " + std::to_string(pushConstantBytes) +
                           " bytes exceed maxPushConstantsSize = " + std::to_string(ctx.limits().maxPushConstantsSize));
  VkPushConstantRange range{pushStages, 0, pushConstantBytes};
  VkPipelineLayoutCreateInfo ci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  ci.setLayoutCount = static_cast<uint32_t>(sets.size());
  ci.pSetLayouts = sets.data();
  ci.pushConstantRangeCount = pushConstantBytes ? 1 : 0;
  ci.pPushConstantRanges = &range;
  VK_CHECK(vkCreatePipelineLayout(ctx.device(), &ci, nullptr, &layout_));
}

PipelineLayout::~PipelineLayout() { vkDestroyPipelineLayout(ctx_.device(), layout_, nullptr); }

Pipeline::Pipeline(Context& ctx, const GraphicsPipelineDesc& d) : ctx_(ctx) {
  ShaderModule vs(ctx, d.vertexShader);
  ShaderModule fs(ctx, d.fragmentShader);
  VkPipelineShaderStageCreateInfo stages[2]{};
  stages[0] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO,
               nullptr,
               0,
               VK_SHADER_STAGE_VERTEX_BIT,
               vs.handle(),
               "main",
               d.vertexSpec.info()};
  stages[1] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO,
               nullptr,
               0,
               VK_SHADER_STAGE_FRAGMENT_BIT,
               fs.handle(),
               "main",
               d.fragmentSpec.info()};

  VkVertexInputBindingDescription vib{0, d.vertexStride, VK_VERTEX_INPUT_RATE_VERTEX};
  std::vector<VkVertexInputAttributeDescription> attrs;
  for (const auto& a : d.attributes) attrs.push_back({a.location, 0, a.format, a.offset});
  VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  if (d.vertexStride) {
    vi.vertexBindingDescriptionCount = 1;
    vi.pVertexBindingDescriptions = &vib;
    vi.vertexAttributeDescriptionCount = static_cast<uint32_t>(attrs.size());
    vi.pVertexAttributeDescriptions = attrs.data();
  }
  VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  vp.viewportCount = 1;
  vp.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  rs.polygonMode = VK_POLYGON_MODE_FILL;
  rs.cullMode = d.cull;
  rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  rs.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  ds.depthTestEnable = d.depthTest && d.depthFormat != VK_FORMAT_UNDEFINED;
  ds.depthWriteEnable = d.depthWrite && d.depthFormat != VK_FORMAT_UNDEFINED;
  ds.depthCompareOp = d.depthCompare;
  std::vector<VkPipelineColorBlendAttachmentState> blends(d.colorFormats.size());
  for (auto& b : blends) {
    b.colorWriteMask = d.colorWriteMask;
    if (d.blend) {
      // Premultiplied alpha "over" (back to front): C = Cs + (1 - As) Cd.
      b.blendEnable = VK_TRUE;
      b.srcColorBlendFactor = VK_BLEND_FACTOR_ONE;
      b.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
      b.colorBlendOp = VK_BLEND_OP_ADD;
      b.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
      b.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
      b.alphaBlendOp = VK_BLEND_OP_ADD;
    }
  }
  VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  cb.attachmentCount = static_cast<uint32_t>(blends.size());
  cb.pAttachments = blends.data();
  const VkDynamicState dyn[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dy{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dy.dynamicStateCount = 2;
  dy.pDynamicStates = dyn;
  VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  ri.colorAttachmentCount = static_cast<uint32_t>(d.colorFormats.size());
  ri.pColorAttachmentFormats = d.colorFormats.data();
  ri.depthAttachmentFormat = d.depthFormat;

  VkGraphicsPipelineCreateInfo ci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &ri};
  ci.stageCount = 2;
  ci.pStages = stages;
  ci.pVertexInputState = &vi;
  ci.pInputAssemblyState = &ia;
  ci.pViewportState = &vp;
  ci.pRasterizationState = &rs;
  ci.pMultisampleState = &ms;
  ci.pDepthStencilState = &ds;
  ci.pColorBlendState = &cb;
  ci.pDynamicState = &dy;
  ci.layout = d.layout;
  VK_CHECK(vkCreateGraphicsPipelines(ctx.device(), VK_NULL_HANDLE, 1, &ci, nullptr, &pipeline_));
}

Pipeline::Pipeline(Context& ctx, const std::string& computeShader, VkPipelineLayout layout, const SpecConstants& spec)
    : ctx_(ctx), bindPoint_(VK_PIPELINE_BIND_POINT_COMPUTE) {
  ShaderModule cs(ctx, computeShader);
  VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  ci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO,
              nullptr,
              0,
              VK_SHADER_STAGE_COMPUTE_BIT,
              cs.handle(),
              "main",
              spec.info()};
  ci.layout = layout;
  VK_CHECK(vkCreateComputePipelines(ctx.device(), VK_NULL_HANDLE, 1, &ci, nullptr, &pipeline_));
}

Pipeline::~Pipeline() { vkDestroyPipeline(ctx_.device(), pipeline_, nullptr); }

DescriptorPool::DescriptorPool(Context& ctx, uint32_t maxSets) : ctx_(ctx) {
  const VkDescriptorPoolSize sizes[] = {
      {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, maxSets * 2},
      {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, maxSets * 8},
      {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, maxSets * 4},
      {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, maxSets * 2},
  };
  VkDescriptorPoolCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  ci.maxSets = maxSets;
  ci.poolSizeCount = 4;
  ci.pPoolSizes = sizes;
  VK_CHECK(vkCreateDescriptorPool(ctx.device(), &ci, nullptr, &pool_));
}

DescriptorPool::~DescriptorPool() { vkDestroyDescriptorPool(ctx_.device(), pool_, nullptr); }

void DescriptorPool::reset() { VK_CHECK(vkResetDescriptorPool(ctx_.device(), pool_, 0)); }

VkDescriptorSet DescriptorPool::allocate(const DescriptorSetLayout& layout) {
  VkDescriptorSetLayout l = layout.handle();
  VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  ai.descriptorPool = pool_;
  ai.descriptorSetCount = 1;
  ai.pSetLayouts = &l;
  VkDescriptorSet set;
  VK_CHECK(vkAllocateDescriptorSets(ctx_.device(), &ai, &set));
  return set;
}

DescriptorWriter& DescriptorWriter::buffer(uint32_t binding, VkDescriptorType type, VkBuffer buf, VkDeviceSize offset,
                                           VkDeviceSize range, uint32_t arrayElement) {
  pending_.push_back({binding, arrayElement, type, {buf, offset, range}, {}, false});
  return *this;
}

DescriptorWriter& DescriptorWriter::storageImage(uint32_t binding, VkImageView view) {
  pending_.push_back(
      {binding, 0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, {}, {VK_NULL_HANDLE, view, VK_IMAGE_LAYOUT_GENERAL}, true});
  return *this;
}

void DescriptorWriter::update(Context& ctx, VkDescriptorSet set) {
  std::vector<VkWriteDescriptorSet> writes;
  for (const Pending& p : pending_) {
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = set;
    w.dstBinding = p.binding;
    w.dstArrayElement = p.element;
    w.descriptorCount = 1;
    w.descriptorType = p.type;
    if (p.isImage)
      w.pImageInfo = &p.imageInfo;
    else
      w.pBufferInfo = &p.bufferInfo;
    writes.push_back(w);
  }
  vkUpdateDescriptorSets(ctx.device(), static_cast<uint32_t>(writes.size()), writes.data(), 0, nullptr);
  pending_.clear();
}

}  // namespace strata::gpu
