#include "common/scene_gpu.h"

#include <cstring>
#include <limits>
#include <numeric>

#include <glm/gtc/matrix_inverse.hpp>

#include "abi/storage_abi.h"
#include "core/error.h"
#include "gpu/graph_executor.h"

namespace strata::passes {
namespace {

// Mirrors DrawRecord and FrameUniforms of shaders/include/scene_draw.glsl.
struct DrawRecordCpu {
  glm::mat4 model;
  glm::mat4 normalMatrix;
  glm::vec4 color;
  uint32_t ids[4];
};
static_assert(sizeof(DrawRecordCpu) == 160);

struct FrameUniformsCpu {
  glm::mat4 viewProj;
  glm::vec4 eye;
  glm::vec4 viewport;
};

FrameUniformsCpu frameUniforms(const Camera& camera, uint32_t width, uint32_t height) {
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  return {camera.projection(aspect) * camera.view(), glm::vec4(camera.eye, 1.0f),
          glm::vec4(static_cast<float>(width), static_cast<float>(height), 1.0f / static_cast<float>(width),
                    1.0f / static_cast<float>(height))};
}

}  // namespace

SceneGpu::SceneGpu(gpu::Context& ctx, const Scene& scene, uint32_t width, uint32_t height,
                   std::vector<uint32_t> drawOrder)
    : background_(scene.background), width_(width), height_(height) {
  if (scene.objects.empty()) throw InputError(scene.source, "scene has no objects");
  const VkPhysicalDeviceLimits& lim = ctx.limits();
  const uint32_t maxW = std::min(lim.maxFramebufferWidth, lim.maxViewportDimensions[0]);
  const uint32_t maxH = std::min(lim.maxFramebufferHeight, lim.maxViewportDimensions[1]);
  if (width == 0 || height == 0 || width > maxW || height > maxH)
    throw DeviceLimitError("viewport " + std::to_string(width) + "x" + std::to_string(height) + " is outside 1.." +
                           std::to_string(maxW) + " x 1.." + std::to_string(maxH) +
                           " (maxFramebufferWidth/Height, maxViewportDimensions)");
  if (drawOrder.empty()) {
    drawOrder.resize(scene.objects.size());
    std::iota(drawOrder.begin(), drawOrder.end(), 0u);
  }
  if (drawOrder.size() != scene.objects.size()) throw Error("SceneGpu: draw order does not match the objects");

  // One vertex and one index range per mesh; objects refer to them.
  std::vector<float> vtx;
  std::vector<uint32_t> idx;
  std::vector<std::pair<uint32_t, int32_t>> meshRange;  // firstIndex, vertexOffset
  for (const Mesh& m : scene.meshes) {
    if (m.normals.size() != m.positions.size()) throw Error("SceneGpu: mesh '" + m.name + "' has no normals");
    meshRange.emplace_back(static_cast<uint32_t>(idx.size()), static_cast<int32_t>(vtx.size() / 6));
    meshVertices_.emplace_back(static_cast<uint32_t>(vtx.size() / 6), static_cast<uint32_t>(m.positions.size()));
    for (size_t i = 0; i < m.positions.size(); ++i) {
      vtx.insert(vtx.end(), {m.positions[i].x, m.positions[i].y, m.positions[i].z});
      vtx.insert(vtx.end(), {m.normals[i].x, m.normals[i].y, m.normals[i].z});
    }
    idx.insert(idx.end(), m.indices.begin(), m.indices.end());
  }

  std::vector<DrawRecordCpu> records;
  uint32_t primitiveBase = 0;
  for (uint32_t d = 0; d < drawOrder.size(); ++d) {
    const uint32_t o = drawOrder[d];
    if (o >= scene.objects.size()) throw Error("SceneGpu: draw order names object " + std::to_string(o));
    const SceneObject& obj = scene.objects[o];
    const Mesh& m = scene.meshes.at(obj.mesh);
    // Computed in double: a scale of 1e20 has a float determinant of inf but is not singular.
    const glm::dmat3 m3(obj.transform);
    const double det = glm::determinant(m3);
    if (!std::isfinite(det)) throw InputError(scene.source, "object '" + obj.name + "' has a non-finite transform");
    if (std::abs(det) < 1e-20) throw InputError(scene.source, "object '" + obj.name + "' has a singular transform");
    const glm::mat3 nm(glm::inverseTranspose(m3));
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(nm[c].x) || !std::isfinite(nm[c].y) || !std::isfinite(nm[c].z))
        throw InputError(scene.source, "object '" + obj.name +
                                           "' has a transform whose normal matrix is not finite in 32-bit floats");
    DrawRecordCpu r{};
    r.model = obj.transform;
    r.normalMatrix = glm::mat4(nm);
    r.color = obj.color;
    r.ids[0] = primitiveBase;
    r.ids[1] = o;
    records.push_back(r);
    const uint32_t tris = static_cast<uint32_t>(m.triangleCount());
    draws_.push_back({meshRange[obj.mesh].first, tris * 3, meshRange[obj.mesh].second, primitiveBase});
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const glm::vec3& v : m.positions) {
      const glm::vec3 w = glm::vec3(obj.transform * glm::vec4(v, 1.0f));
      lo = glm::min(lo, w);
      hi = glm::max(hi, w);
    }
    drawBounds_.emplace_back(lo, hi);
    if (primitiveBase > UINT32_MAX - tris - 1) throw InputError(scene.source, "more than 2^32 triangles in one frame");
    primitiveBase += tris;
  }
  triangles_ = primitiveBase;

  const FrameUniformsCpu fu = frameUniforms(scene.camera, width, height);
  viewProj_ = fu.viewProj;

  using gpu::BufferInfo;
  vertices_ = gpu::Buffer(ctx,
                          BufferInfo{"scene.vertices", vtx.size() * 4,
                                     VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT},
                          &memory_);
  vertices_.upload(vtx.data(), vtx.size() * 4);
  indices_ = gpu::Buffer(ctx,
                         BufferInfo{"scene.indices", idx.size() * 4,
                                    VK_BUFFER_USAGE_INDEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT},
                         &memory_);
  indices_.upload(idx.data(), idx.size() * 4);
  drawRecords_ = gpu::Buffer(
      ctx, BufferInfo{"scene.draws", records.size() * sizeof(DrawRecordCpu), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT},
      &memory_);
  drawRecords_.upload(records.data(), records.size() * sizeof(DrawRecordCpu));
  frame_ = gpu::Buffer(ctx, BufferInfo{"scene.frame", sizeof(FrameUniformsCpu), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT},
                       &memory_);
  frame_.upload(&fu, sizeof(fu));
}

void SceneGpu::setCamera(const Camera& camera) {
  const FrameUniformsCpu fu = frameUniforms(camera, width_, height_);
  viewProj_ = fu.viewProj;
  frame_.upload(&fu, sizeof(fu));
}

void SceneGpu::recordCameraUpdate(VkCommandBuffer cmd, const Camera& camera) const {
  const FrameUniformsCpu fu = frameUniforms(camera, width_, height_);
  vkCmdUpdateBuffer(cmd, frame_.handle(), 0, sizeof(fu), &fu);
}

void SceneGpu::updateMeshVertices(uint32_t mesh, const std::vector<float>& positionNormal) {
  const auto [first, count] = meshVertices_.at(mesh);
  if (positionNormal.size() != static_cast<size_t>(count) * 6)
    throw Error("SceneGpu: mesh " + std::to_string(mesh) + " has " + std::to_string(count) + " vertices, got " +
                std::to_string(positionNormal.size() / 6));
  vertices_.upload(positionNormal.data(), positionNormal.size() * 4, static_cast<VkDeviceSize>(first) * kVertexStride);
}

SceneGpu::Handles SceneGpu::importInto(graph::Graph& g) const {
  // The uploads above were transfers, finished before the graph runs (submitAndWait).
  const graph::ImportState uploaded{graph::Access::TransferDst, false};
  return {g.importBuffer("scene.vertices", {vertices_.size()}, uploaded),
          g.importBuffer("scene.indices", {indices_.size()}, uploaded),
          g.importBuffer("scene.draws", {drawRecords_.size()}, uploaded),
          g.importBuffer("scene.frame", {frame_.size()}, uploaded)};
}

void SceneGpu::bind(gpu::GraphExecutor& ex, const Handles& h) const {
  ex.bind(h.vertices, vertices_);
  ex.bind(h.indices, indices_);
  ex.bind(h.draws, drawRecords_);
  ex.bind(h.frame, frame_);
}

void SceneGpu::declareReads(graph::PassBuilder& b, const Handles& h) const {
  b.read(h.vertices, graph::Access::VertexBuffer);
  b.read(h.indices, graph::Access::IndexBuffer);
  b.read(h.draws, graph::Access::StorageReadVertex);
  b.read(h.frame, graph::Access::UniformBuffer);
}

std::vector<gpu::Binding> SceneGpu::bindings(VkShaderStageFlags stages) {
  return {{abi::kBindingFrameUniforms, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, stages},
          {abi::kBindingDrawRecords, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, stages}};
}

void SceneGpu::writeDescriptors(gpu::Context& ctx, VkDescriptorSet set) const {
  gpu::DescriptorWriter()
      .buffer(abi::kBindingFrameUniforms, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, frame_.handle())
      .buffer(abi::kBindingDrawRecords, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, drawRecords_.handle())
      .update(ctx, set);
}

void SceneGpu::recordDraws(VkCommandBuffer cmd, VkPipelineLayout layout) const {
  bindGeometry(cmd);
  for (uint32_t d = 0; d < draws_.size(); ++d) recordDraw(cmd, layout, d);
}

void SceneGpu::bindGeometry(VkCommandBuffer cmd) const {
  VkDeviceSize zero = 0;
  VkBuffer vb = vertices_.handle();
  vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &zero);
  vkCmdBindIndexBuffer(cmd, indices_.handle(), 0, VK_INDEX_TYPE_UINT32);
}

void SceneGpu::recordDraw(VkCommandBuffer cmd, VkPipelineLayout layout, uint32_t d) const {
  vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_ALL, 0, sizeof(uint32_t), &d);
  vkCmdDrawIndexed(cmd, draws_[d].indexCount, 1, draws_[d].firstIndex, draws_[d].vertexOffset, 0);
}

void setViewport(VkCommandBuffer cmd, uint32_t width, uint32_t height) {
  VkViewport vp{0.0f, 0.0f, static_cast<float>(width), static_cast<float>(height), 0.0f, 1.0f};
  VkRect2D sc{{0, 0}, {width, height}};
  vkCmdSetViewport(cmd, 0, 1, &vp);
  vkCmdSetScissor(cmd, 0, 1, &sc);
}

void beginColorDepthRendering(VkCommandBuffer cmd, VkImageView colorView, VkImageView depthView, uint32_t width,
                              uint32_t height, const glm::vec4& clearColor, bool keepDepth) {
  VkClearColorValue clear;
  clear.float32[0] = clearColor.r;
  clear.float32[1] = clearColor.g;
  clear.float32[2] = clearColor.b;
  clear.float32[3] = clearColor.a;
  beginColorDepthRendering(cmd, colorView, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, depthView, width, height, clear,
                           keepDepth);
}

void beginColorDepthRendering(VkCommandBuffer cmd, VkImageView colorView, VkImageLayout colorLayout,
                              VkImageView depthView, uint32_t width, uint32_t height, const VkClearColorValue& clear,
                              bool keepDepth) {
  VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  color.imageView = colorView;
  color.imageLayout = colorLayout;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  color.clearValue.color = clear;
  VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  depth.imageView = depthView;
  depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
  depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  depth.storeOp = keepDepth ? VK_ATTACHMENT_STORE_OP_STORE : VK_ATTACHMENT_STORE_OP_DONT_CARE;
  depth.clearValue.depthStencil = {1.0f, 0};
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {width, height}};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &color;
  ri.pDepthAttachment = &depth;
  vkCmdBeginRendering(cmd, &ri);
  setViewport(cmd, width, height);
}

void beginDepthRendering(VkCommandBuffer cmd, VkImageView depth, uint32_t w, uint32_t h, bool clear) {
  VkRenderingAttachmentInfo d{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  d.imageView = depth;
  d.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
  d.loadOp = clear ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_LOAD;
  d.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  d.clearValue.depthStencil = {1.0f, 0};
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {w, h}};
  ri.layerCount = 1;
  ri.pDepthAttachment = &d;
  vkCmdBeginRendering(cmd, &ri);
  setViewport(cmd, w, h);
}

void beginDepthTestRendering(VkCommandBuffer cmd, VkImageView depth, uint32_t w, uint32_t h) {
  VkRenderingAttachmentInfo d{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  d.imageView = depth;
  d.imageLayout = VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL;
  d.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
  d.storeOp = VK_ATTACHMENT_STORE_OP_NONE;
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {w, h}};
  ri.layerCount = 1;
  ri.pDepthAttachment = &d;
  vkCmdBeginRendering(cmd, &ri);
  setViewport(cmd, w, h);
}

void beginNoAttachments(VkCommandBuffer cmd, uint32_t w, uint32_t h) {
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {w, h}};
  ri.layerCount = 1;
  vkCmdBeginRendering(cmd, &ri);
  setViewport(cmd, w, h);
}

}  // namespace strata::passes
