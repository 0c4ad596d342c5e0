#include "trim/dyn_trim.h"

#include <cstring>
#include <string>

#include "abi/storage_abi.h"
#include "core/error.h"
#include "gpu/graph_executor.h"
#include "gpu/shader_names.h"

namespace strata::passes {

namespace {
struct PushCpu {  // Push of shaders/trimdyn/*.comp (dyn_cull.comp reads all; the others the first five)
  uint32_t curFirst, refFirst, count, classOffset, indexOffset, drawFirst, mode;
};
// First index of the draw whose primitives start at `primitiveBase` (S_r's object).
uint32_t drawFirstIndex(const SceneGpu& scene, uint32_t primitiveBase) {
  for (const DrawRange& d : scene.draws())
    if (d.primitiveBase == primitiveBase) return d.firstIndex;
  throw Error("DynTrimState: no draw starts at primitive " + std::to_string(primitiveBase));
}
constexpr uint32_t kGroup = 64;
uint32_t bitsOf(float x) {
  uint32_t u;
  std::memcpy(&u, &x, 4);
  return u;
}
}  // namespace

Scene dynTrimScene(const Mesh& mesh, const Scene& base) {
  Scene s;
  s.name = base.name.empty() ? "dyntrim" : base.name;
  s.source = base.source;
  s.camera = base.camera;
  s.background = base.background;
  s.meshes = {mesh, mesh};
  s.meshes[0].name = mesh.name + ".current";
  s.meshes[1].name = mesh.name + ".reference";
  const glm::vec4 color = base.objects.empty() ? glm::vec4(0.8f, 0.8f, 0.8f, 1.0f) : base.objects[0].color;
  SceneObject cur;
  cur.name = "current";
  cur.mesh = 0;
  cur.color = color;
  SceneObject ref = cur;
  ref.name = "reference";
  ref.mesh = 1;
  s.objects = {cur, ref};
  return s;
}

const char* dynCsgName(DynCsg op) {
  switch (op) {
    case DynCsg::None:
      return "none";
    case DynCsg::Union:
      return "union";
    case DynCsg::Intersection:
      return "intersection";
    case DynCsg::Difference:
      return "difference";
  }
  return "?";
}

DynCsg dynCsgFromName(const std::string& name, const std::string& source) {
  if (name == "union") return DynCsg::Union;
  if (name == "intersection") return DynCsg::Intersection;
  if (name == "difference") return DynCsg::Difference;
  throw InputError(source, "unknown CSG operation '" + name + "' (union, intersection, difference)");
}

Scene dynTrimCsgScene(const Mesh& a, const Mesh& b, const Scene& base, const glm::mat4& transformB,
                      const glm::vec4& colorB) {
  Scene s = dynTrimScene(a, base);
  s.meshes.push_back(b);
  s.meshes.push_back(b);
  s.meshes[2].name = b.name + ".current";
  s.meshes[3].name = b.name + ".reference";
  for (uint32_t k = 0; k < 2; ++k) {
    SceneObject o;
    o.name = k == 0 ? "b.current" : "b.reference";
    o.mesh = 2 + k;
    o.transform = transformB;
    o.color = colorB;
    s.objects.push_back(o);
  }
  return s;
}

DynTrimSetup dynTrimSetupFor(const Scene& scene, const SceneGpu& gpu, DynamicRule rule,
                             const std::vector<uint32_t>& drawOrder, const ClipPlane* clip, DynCsg csg) {
  const size_t objects = csg == DynCsg::None ? 2 : 4;
  if (scene.objects.size() != objects || scene.meshes.size() < objects)
    throw InputError(scene.source, csg == DynCsg::None
                                       ? "a dynamic trim scene holds S_t and S_r: two objects with one connectivity"
                                       : "a dynamic CSG scene holds S_t and S_r of two surfaces: four objects");
  for (size_t m = 0; m < objects; m += 2)
    if (scene.meshes[m].indices != scene.meshes[m + 1].indices ||
        scene.meshes[m].positions.size() != scene.meshes[m + 1].positions.size())
      throw InputError(scene.source, "the reference frame's connectivity differs from the frame's (surface " +
                                         std::to_string(m / 2) + "): dynamic rules need one connectivity");
  DynTrimSetup s;
  s.rule = rule;
  s.firstRule = TrimRule::Border;
  s.triangles = static_cast<uint32_t>(scene.meshes[0].triangleCount());
  s.surfaces = csg == DynCsg::None ? 1 : 2;
  s.csg = csg;
  if (csg != DynCsg::None) s.triangles2 = static_cast<uint32_t>(scene.meshes[2].triangleCount());
  const auto& draws = gpu.draws();
  if (draws.size() != objects) throw Error("dynTrimSetupFor: expected one draw per object");
  for (uint32_t d = 0; d < objects; ++d) {
    const uint32_t object = drawOrder.empty() ? d : drawOrder.at(d);
    if (object < 2)
      s.primitiveBase[object] = draws[d].primitiveBase;
    else
      s.primitiveBase2[object - 2] = draws[d].primitiveBase;
  }
  if (clip && clip->normal != glm::vec3(0.0f))
    s.clip = clipDepthOf(*clip, gpu.viewProj(), gpu.width(), gpu.height(), scene.source);
  return s;
}

std::vector<uint32_t> packDynTrimParams(const DynTrimSetup& s, DynFrameKind kind, uint32_t pixels) {
  std::vector<uint32_t> w(24, 0u);
  w[0] = static_cast<uint32_t>(s.rule);
  w[1] = static_cast<uint32_t>(s.firstRule);
  w[2] = static_cast<uint32_t>(kind);
  w[3] = static_cast<uint32_t>(s.clip.mode);
  w[4] = s.clip.cap ? 1u : 0u;
  w[5] = bitsOf(s.clip.a);
  w[6] = bitsOf(s.clip.b);
  w[7] = bitsOf(s.clip.c);
  for (int i = 0; i < 4; ++i) w[8 + i] = bitsOf(s.capColor[i]);
  w[12] = s.surfaces;
  w[13] = static_cast<uint32_t>(s.csg);
  w[15] = pixels;
  const uint32_t classes = 5 * s.surfaces * pixels;  // after the bit vectors and the counts
  w[16] = s.triangles;
  w[17] = s.primitiveBase[0];
  w[18] = s.primitiveBase[1];
  w[19] = classes;
  w[20] = s.triangles2;
  w[21] = s.primitiveBase2[0];
  w[22] = s.primitiveBase2[1];
  w[23] = classes + s.triangles;
  return w;
}

DynTrimState::DynTrimState(gpu::Context& ctx, const SceneGpu& scene, const Mesh& mesh, const DynTrimSetup& setup,
                           const Mesh* meshB)
    : ctx_(ctx),
      setup_(setup),
      pixels_(scene.width() * scene.height()),
      setLayout_(ctx, {{abi::kBindingDynVertices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                       {abi::kBindingDynTriangles, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                       {abi::kBindingDynState, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                       {abi::kBindingDynParams, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                       {abi::kBindingDynDrawIndices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT}}),
      layout_(ctx, {setLayout_.handle()}, sizeof(PushCpu), VK_SHADER_STAGE_COMPUTE_BIT),
      classify_(ctx, gpu::shader("dyn_classify.comp"), layout_.handle()),
      refUpdate_(ctx, gpu::shader("dyn_ref_update.comp"), layout_.handle()),
      cull_(ctx, gpu::shader("dyn_cull.comp"), layout_.handle()) {
  if ((setup.surfaces == 2) != (meshB != nullptr)) throw Error("DynTrimState: one mesh per surface");
  const uint32_t classes = 5 * setup.surfaces * pixels_;
  std::vector<uint32_t> indices = mesh.indices;
  surfaces_.push_back({static_cast<uint32_t>(mesh.positions.size()), scene.meshFirstVertex(0), scene.meshFirstVertex(1),
                       setup.triangles, classes, 0, drawFirstIndex(scene, setup.primitiveBase[1])});
  if (meshB) {
    surfaces_.push_back({static_cast<uint32_t>(meshB->positions.size()), scene.meshFirstVertex(2),
                         scene.meshFirstVertex(3), setup.triangles2, classes + setup.triangles,
                         static_cast<uint32_t>(indices.size()), drawFirstIndex(scene, setup.primitiveBase2[1])});
    indices.insert(indices.end(), meshB->indices.begin(), meshB->indices.end());
  }
  for (uint32_t k = 0; k < surfaces_.size(); ++k) {
    const Surface& sf = surfaces_[k];
    const Mesh& m = k == 0 ? mesh : *meshB;
    if (scene.meshVertexCount(2 * k) != sf.vertices || scene.meshVertexCount(2 * k + 1) != sf.vertices ||
        m.triangleCount() != sf.triangles)
      throw Error("DynTrimState: the scene's two copies do not match the mesh");
  }
  using gpu::BufferInfo;
  const uint64_t words = uint64_t(classes) + setup.triangles + setup.triangles2;
  state_ = gpu::Buffer(
      ctx,
      BufferInfo{"dyntrim.state", words * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT},
      &memory_);
  std::vector<uint32_t> init(words, 0u);
  for (uint32_t p = 0; p < setup.surfaces * pixels_; ++p) init[4ull * setup.surfaces * pixels_ + p] = kDynCountInvalid;
  state_.upload(init.data(), init.size() * 4);
  params_ = gpu::Buffer(
      ctx, BufferInfo{"dyntrim.params", 24 * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryKind::HostVisible},
      &memory_);
  triangles_ = gpu::Buffer(ctx, BufferInfo{"dyntrim.triangles", indices.size() * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT},
                           &memory_);
  triangles_.upload(indices.data(), indices.size() * 4);
  setFrame(DynFrameKind::First);
}

void DynTrimState::setFrame(DynFrameKind kind) {
  kind_ = kind;
  const std::vector<uint32_t> w = packDynTrimParams(setup_, kind, pixels_);
  params_.upload(w.data(), w.size() * 4);  // host visible: seen by the next submit
}

DynTrimState::Handles DynTrimState::importInto(graph::Graph& g) const {
  const graph::ImportState uploaded{graph::Access::TransferDst, false};
  return {g.importBuffer("dyntrim.state", {state_.size()}, uploaded),
          g.importBuffer("dyntrim.triangles", {triangles_.size()}, uploaded)};
}

void DynTrimState::bind(gpu::GraphExecutor& ex, const Handles& h) const {
  ex.bind(h.state, state_);
  ex.bind(h.triangles, triangles_);
}

void DynTrimState::addClassifyPass(graph::Graph& g, const SceneGpu::Handles& sh, const Handles& h) {
  // frame.class per triangle: reads both frames' vertices, writes the class words.
  addPerSurfacePasses(g, "dyntrim.classify", classify_, sh, h, graph::Access::StorageReadCompute,
                      graph::Access::StorageReadWriteCompute, false);
  if (setup_.cullUnmoved) addCullPasses(g, "dyntrim.cull", sh, h, false);
}

ResolveOutputs DynTrimState::addResolve(graph::Graph& g, FragmentCapture& capture, const SceneGpu& scene,
                                        const Handles& h) {
  return capture.resolveDynTrim(g, scene, params_, h.state);
}

void DynTrimState::addReferenceUpdatePass(graph::Graph& g, const SceneGpu::Handles& sh, const Handles& h) {
  // S_r <- S_t on a frame that starts a sequence; reads the state after the resolve that
  // keeps the bit vectors.
  addPerSurfacePasses(g, "dyntrim.reference_update", refUpdate_, sh, h, graph::Access::StorageReadWriteCompute,
                      graph::Access::StorageReadCompute, true);
  if (setup_.cullUnmoved) addCullPasses(g, "dyntrim.cull_restore", sh, h, true);
}

// S_r's index range per surface: degenerate where frame.class is 2 (before the capture), or
// as uploaded (restore, after the last geometry pass: its write follows their IndexBuffer
// reads, so the graph orders it after them).
void DynTrimState::addCullPasses(graph::Graph& g, const std::string& name, const SceneGpu::Handles& sh,
                                 const Handles& h, bool restore) {
  struct Data {};
  for (size_t i = 0; i < surfaces_.size(); ++i) {
    const Surface sf = surfaces_[i];
    g.addPass<Data>(
        surfaces_.size() == 1 ? name : name + "." + std::to_string(i),
        [&](graph::PassBuilder& b, Data&) {
          b.read(h.triangles, graph::Access::StorageReadCompute);
          b.read(h.state, graph::Access::StorageReadCompute);  // statically read by the shader in both modes
          b.write(sh.indices, graph::Access::StorageWriteCompute);
        },
        [this, sh, h, sf, restore](const Data&, graph::PassContext& pc) {
          gpu::VulkanPassContext& vk = gpu::vulkan(pc);
          const VkDescriptorSet set = vk.allocateSet(setLayout_);
          gpu::DescriptorWriter()
              .buffer(abi::kBindingDynTriangles, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(h.triangles))
              .buffer(abi::kBindingDynState, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(h.state))
              .buffer(abi::kBindingDynDrawIndices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(sh.indices))
              .update(ctx_, set);
          const VkCommandBuffer cmd = pc.cmd();
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, cull_.handle());
          vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_.handle(), 0, 1, &set, 0, nullptr);
          const PushCpu push{sf.curFirst,    sf.refFirst,     sf.triangles,     sf.classOffset,
                             sf.indexOffset, sf.refDrawFirst, restore ? 1u : 0u};
          vkCmdPushConstants(cmd, layout_.handle(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
          vkCmdDispatch(cmd, (sf.triangles + kGroup - 1) / kGroup, 1, 1);
        });
  }
}

// One pass per surface (its own dispatch over its triangles or vertices): the surfaces
// touch disjoint words of the same buffers, and the graph derives the barrier between the
// passes, so no pass places one of its own.
void DynTrimState::addPerSurfacePasses(graph::Graph& g, const std::string& name, const gpu::Pipeline& pipeline,
                                       const SceneGpu::Handles& sh, const Handles& h, graph::Access vertexAccess,
                                       graph::Access stateAccess, bool perVertex) {
  struct Data {};
  for (size_t i = 0; i < surfaces_.size(); ++i) {
    const Surface sf = surfaces_[i];
    g.addPass<Data>(
        surfaces_.size() == 1 ? name : name + "." + std::to_string(i),
        [&](graph::PassBuilder& b, Data&) {
          if (vertexAccess == graph::Access::StorageReadCompute)
            b.read(sh.vertices, vertexAccess);
          else
            b.write(sh.vertices, vertexAccess);
          b.read(h.triangles, graph::Access::StorageReadCompute);
          if (stateAccess == graph::Access::StorageReadCompute)
            b.read(h.state, stateAccess);
          else
            b.write(h.state, stateAccess);
        },
        [this, sh, h, sf, perVertex, &pipeline](const Data&, graph::PassContext& pc) {
          gpu::VulkanPassContext& vk = gpu::vulkan(pc);
          const VkDescriptorSet set = vk.allocateSet(setLayout_);
          gpu::DescriptorWriter()
              .buffer(abi::kBindingDynVertices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(sh.vertices))
              .buffer(abi::kBindingDynTriangles, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(h.triangles))
              .buffer(abi::kBindingDynState, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(h.state))
              .buffer(abi::kBindingDynParams, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, params_.handle())
              .update(ctx_, set);
          const VkCommandBuffer cmd = pc.cmd();
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.handle());
          vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_.handle(), 0, 1, &set, 0, nullptr);
          const uint32_t count = perVertex ? sf.vertices : sf.triangles;
          const PushCpu push{sf.curFirst, sf.refFirst, count, sf.classOffset, sf.indexOffset, sf.refDrawFirst, 0u};
          vkCmdPushConstants(cmd, layout_.handle(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
          vkCmdDispatch(cmd, (count + kGroup - 1) / kGroup, 1, 1);
        });
  }
}

std::vector<bool> movedTriangles(const std::vector<glm::vec3>& current, const std::vector<glm::vec3>& reference,
                                 const std::vector<uint32_t>& indices) {
  if (current.size() != reference.size())
    throw Error("movedTriangles: the frames have " + std::to_string(current.size()) + " and " +
                std::to_string(reference.size()) + " vertices");
  std::vector<bool> moved(indices.size() / 3, false);
  for (size_t t = 0; t < moved.size(); ++t)
    for (int c = 0; c < 3; ++c) {
      const uint32_t v = indices[3 * t + c];
      moved[t] = moved[t] || std::memcmp(&current[v], &reference[v], sizeof(glm::vec3)) != 0;
    }
  return moved;
}

}  // namespace strata::passes
