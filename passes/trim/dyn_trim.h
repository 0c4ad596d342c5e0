// Trim rendering with dynamic rules (thesis 8.1.1, 8.1.2, Alg. 8.11-8.13) on every capture
// that keeps whole lists: the current frame S_t and the reference frame S_r are one scene of
// two objects with the same triangles (object 0: S_t, object 1: S_r, dynTrimScene), drawn
// from one viewport into the capture; a compute pass gives every triangle its frame.class
// (bit-exact comparison of its three vertices in both copies, shaders/trimdyn/
// dyn_classify.comp); the capture's trimdyn resolve (shaders/include/trim_dynamic.glsl)
// walks the merged sorted list with the reference frame's per-pixel bit vector (4 x 32 bits,
// kept in DynTrimState across frames, rewritten on the frames that start a new sequence);
// a last pass copies S_t into S_r's vertices on those frames (dyn_ref_update.comp).
//
// Per frame: DynTrimState::setFrame(kind) (host write), then run the graph. The CPU
// reference is dyn_reference.h.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec4.hpp>

#include "common/fragment_capture.h"
#include "common/scene_gpu.h"
#include "gpu/pipeline.h"
#include "gpu/resources.h"
#include "graph/graph.h"
#include "scene/scene.h"
#include "scene/trim_dynamic.h"

namespace strata::passes {

/// What a frame does with the reference frame (Alg. 8.11 lines 2-5).
enum class DynFrameKind : uint32_t {
  First = 0,      // S_0: reference classes from the static rule; this frame becomes S_r
  Follow = 1,     // a frame of the current sequence: the kept bit vector
  Reference = 2,  // the last frame of a sequence: classified with the kept bit vector, then kept as the new S_r
};

/// CSG of two self-trimmed surfaces (Alg. 8.14): each classified by the dynamic rule with
/// its own reference bit vector, combined by a logic op.
enum class DynCsg : uint32_t { None = 0, Union = 1, Intersection = 2, Difference = 3 };
const char* dynCsgName(DynCsg op);
/// "union", "intersection", "difference"; InputError(source, ...) otherwise.
DynCsg dynCsgFromName(const std::string& name, const std::string& source);

struct DynTrimSetup {
  DynamicRule rule = DynamicRule::Confluent;
  TrimRule firstRule = TrimRule::Border;  // i(p, S_0): the alternating border rule (8.1.1)
  ClipDepth clip;
  glm::vec4 capColor{0.95f, 0.75f, 0.25f, 1.0f};
  uint32_t triangles = 0;              // per frame (surface A)
  uint32_t primitiveBase[2] = {0, 0};  // S_t's and S_r's first primitive id - 1 in the frame (A)
  // A second surface B (objects 2, 3) for CSG: A op B.
  uint32_t surfaces = 1;
  DynCsg csg = DynCsg::None;
  uint32_t triangles2 = 0;
  uint32_t primitiveBase2[2] = {0, 0};
  /// Draw an unmoved triangle once (thesis 8.1.2): S_r's copy of every frame.class-2
  /// triangle is made degenerate in the scene's index buffer before the capture
  /// (shaders/trimdyn/dyn_cull.comp) and restored after it, so the capture holds each
  /// unmoved fragment once, as S_t's, carrying class 2. false: both copies drawn (the
  /// resolve skips S_r's), for the before/after measurement.
  bool cullUnmoved = true;
};

/// The scene of one dynamic trim frame: `mesh` twice (mesh 0 / object 0 = S_t, mesh 1 /
/// object 1 = S_r), with `base`'s camera, background and colour of its first object.
Scene dynTrimScene(const Mesh& mesh, const Scene& base);

/// Two surfaces for CSG (Alg. 8.14): meshes A, A, B, B; objects 0 / 1 = A's S_t / S_r, 2 / 3 =
/// B's, B placed by `transformB` and drawn in `colorB`.
Scene dynTrimCsgScene(const Mesh& a, const Mesh& b, const Scene& base, const glm::mat4& transformB,
                      const glm::vec4& colorB);

/// The setup for a scene from dynTrimScene (or dynTrimCsgScene, with `csg`) as uploaded (`drawOrder` as given to
/// SceneGpu), with an optional clip plane (normal 0: none).
DynTrimSetup dynTrimSetupFor(const Scene& scene, const SceneGpu& gpu, DynamicRule rule,
                             const std::vector<uint32_t>& drawOrder = {}, const ClipPlane* clip = nullptr,
                             DynCsg csg = DynCsg::None);

/// The parameter words of shaders/include/trim_dynamic.glsl for frame `kind`.
std::vector<uint32_t> packDynTrimParams(const DynTrimSetup& s, DynFrameKind kind, uint32_t pixels);

/// The state a dynamic trim keeps across frames (the bit vectors) and its two compute passes.
class DynTrimState {
 public:
  /// `meshB`: the second surface of a CSG setup.
  DynTrimState(gpu::Context& ctx, const SceneGpu& scene, const Mesh& mesh, const DynTrimSetup& setup,
               const Mesh* meshB = nullptr);

  struct Handles {
    graph::BufferHandle state, triangles;
  };
  Handles importInto(graph::Graph& g) const;
  void bind(gpu::GraphExecutor& ex, const Handles& h) const;

  /// frame.class of every triangle: reads the scene's vertices, writes the state buffer. Add
  /// after whatever writes S_t's vertices (skinning, the deformation tool), before capture.
  /// With `cullUnmoved` it also adds `dyntrim.cull` (S_r's unmoved triangles made degenerate
  /// in the scene's index buffer); addReferenceUpdatePass then restores the index buffer, so
  /// a graph that calls this must call that after its last geometry pass.
  void addClassifyPass(graph::Graph& g, const SceneGpu::Handles& sh, const Handles& h);
  /// Capture's trimdyn resolve: image + picks.
  ResolveOutputs addResolve(graph::Graph& g, FragmentCapture& capture, const SceneGpu& scene, const Handles& h);
  /// Copies S_t's vertices into S_r's on First / Reference frames (after the capture); with
  /// `cullUnmoved` also `dyntrim.cull_restore` (S_r's index range as uploaded again).
  void addReferenceUpdatePass(graph::Graph& g, const SceneGpu::Handles& sh, const Handles& h);

  /// Host write of the frame kind, between runs.
  void setFrame(DynFrameKind kind);
  DynFrameKind frameKind() const { return kind_; }
  const DynTrimSetup& setup() const { return setup_; }
  const gpu::Buffer& paramsBuffer() const { return params_; }
  uint64_t stateBytes() const { return state_.size(); }
  VkDeviceSize bytesHeld() const { return memory_.current(); }

 private:
  void addCullPasses(graph::Graph& g, const std::string& name, const SceneGpu::Handles& sh, const Handles& h,
                     bool restore);
  void addPerSurfacePasses(graph::Graph& g, const std::string& name, const gpu::Pipeline& pipeline,
                           const SceneGpu::Handles& sh, const Handles& h, graph::Access vertexAccess,
                           graph::Access stateAccess, bool perVertex);
  gpu::Context& ctx_;
  DynTrimSetup setup_;
  uint32_t pixels_;
  struct Surface {
    uint32_t vertices, curFirst, refFirst, triangles, classOffset, indexOffset;
    uint32_t refDrawFirst;  // first index of S_r's draw in the scene's index buffer
  };
  std::vector<Surface> surfaces_;
  DynFrameKind kind_ = DynFrameKind::First;
  gpu::MemoryAccount memory_;
  gpu::Buffer state_, params_, triangles_;
  gpu::DescriptorSetLayout setLayout_;
  gpu::PipelineLayout layout_;
  gpu::Pipeline classify_, refUpdate_, cull_;
};

/// Bit-exact frame.class of every triangle on the host (the CPU reference's, independent of
/// the GPU pass): true where a vertex of the triangle differs between `current` and `reference`.
std::vector<bool> movedTriangles(const std::vector<glm::vec3>& current, const std::vector<glm::vec3>& reference,
                                 const std::vector<uint32_t>& indices);

}  // namespace strata::passes
