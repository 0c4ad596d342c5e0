// The shared skeleton of every method that stores a pixel's fragments (A-buffers now, the
// k-buffers later): the set-1 storage of shaders/include/capture_storage.glsl, geometry
// passes that draw the scene into it, and resolve passes that pair the capture's fetch
// include with an effect include (resolve_<capture>_<effect>.comp). Subclasses add only what
// differs: their buffers and their capture passes.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "abi/storage_abi.h"
#include "gpu/pipeline.h"
#include "gpu/queries.h"
#include "method.h"

namespace strata::gpu {
class GraphExecutor;
}

namespace strata::passes {

class SizingGraph;  // common/exact_sizing.h

/// Over: the transparency kept premultiplied (rgb = C, a = 1 - T) for compositing over
/// another image (passes/frame); not offered by effectFromName.
enum class Effect { Transparency, Layer, Heatmap, Coplanar, Digest, Trim, Csg, Collide, Over };
const char* effectName(Effect e);
/// "oit", "layer", "heat", "coplanar", "trim", "csg", "collide" (the image effects); throws
/// InputError for others.
Effect effectFromName(const std::string& name);

/// The counters of capture_stats.glsl after a run: one named word per meaning, declared in
/// shaders/abi/storage_abi.json ("stats") and generated for both sides.
using CaptureStats = abi::CaptureStats;

struct ResolveOutputs {
  graph::ImageHandle image;     // RGBA8 (not for Effect::Digest)
  graph::BufferHandle digests;  // uvec4 per pixel (Effect::Digest only)
  graph::BufferHandle picks;    // uvec2 per pixel (Trim, Csg, Collide): engine/scene/trim.h
  graph::BufferHandle pairs;    // uvec2 per pixel (Collide): the overlapping object pairs' bits
};

class FragmentCapture : public Method {
 public:
  FragmentCapture(gpu::Context& ctx, std::string captureName, const MethodParams& params);
  ~FragmentCapture() override;

  /// Capture, then transparency.
  graph::ImageHandle build(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) override;
  /// Adds the capture passes (once per graph).
  virtual void capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) = 0;
  /// Adds a resolve pass with `effect` reading the capture; `layer` is the layer view's
  /// layer or the heat map's full-scale count.
  ResolveOutputs resolve(graph::Graph& g, const SceneGpu& scene, Effect effect, uint32_t layer = 0);
  /// Adds a trim / CSG / collide resolve (thesis ch. 8) reading the capture, with `setup`
  /// (its mode picks the effect): the image, the pick buffer, for collide the pair bits.
  ResolveOutputs resolveTrim(graph::Graph& g, const SceneGpu& scene, const TrimSetup& setup);
  /// Adds the dynamic-rule trim resolve (thesis 8.1.2, Alg. 8.11-8.13; passes/trim/dyn_trim.h,
  /// implemented in passes/trim/dyn_resolve.cpp): `params` host-written, `state` the kept
  /// bit vectors and frame classes (read and written). The image and the pick buffer.
  ResolveOutputs resolveDynTrim(graph::Graph& g, const SceneGpu& scene, const gpu::Buffer& params,
                                graph::BufferHandle state);
  /// Capture, then resolveTrim (Method::buildTrim); false for methods that keep no lists or
  /// no primitive ids.
  bool buildTrim(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h, const TrimSetup& setup,
                 TrimOutputs& out) override;

  /// Tests every geometry pass against `depth` (D32_SFLOAT, LESS, no write), so only the
  /// fragments in front of it are captured: the frame builder's transparent objects against
  /// the opaque objects' Z-buffer (passes/frame). Call before capture(); the capture shaders
  /// run the test early (capture_frag.glsl), so a rejected fragment stores nothing.
  void testAgainstDepth(graph::ImageHandle depth) { depthTest_ = depth; }

  /// Counts the samples of the first geometry pass in this occlusion scope ("generated").
  void countSamplesWith(gpu::OcclusionQueries* q) { occlusion_ = q; }
  CaptureStats stats(const gpu::GraphExecutor& ex) const;
  bool captureStats(const gpu::GraphExecutor& ex, CaptureStats& out) const override;
  /// Geometry passes the last run executed, for methods whose count depends on the scene
  /// (peeling); 0 for methods with a fixed number.
  virtual uint32_t geometryPassesRun(const CaptureStats&) const { return 0; }
  /// Bytes exact storage of `fragments` fragments would need with this method's layout.
  virtual uint64_t bytesNeeded(uint64_t fragments, uint32_t width, uint32_t height) const = 0;
  const std::string& captureName() const { return name_; }
  const graph::Graph* sizingGraph() const override;

  /// How many fragments per pixel the method reports at most (the k of a k-buffer); the
  /// accuracy is measured against the reference's k nearest.
  uint32_t keptPerPixel() const { return keep_; }
  /// What the accuracy is measured against: the k nearest for k-buffers, every fragment for
  /// methods that claim all of them (peeling, whose slots only bound the storage).
  uint32_t claimedPerPixel() const { return claimsAll_ ? UINT32_MAX : keep_; }
  /// False for methods whose fragments carry no primitive id (kb_mdt64): their lists are
  /// compared with the reference by depth alone.
  bool keepsPrimitiveIds() const { return keepsPrimitiveIds_; }
  /// False for methods that composite as they go and keep no fragment lists (peeling with
  /// --peel-composite): no resolve can read them; the accuracy is the image's.
  virtual bool keepsFragments() const { return true; }

  // The storage buffers, for tests and the reference (invalid when the method has none).
  graph::BufferHandle pixelWords, nodes, linkWords, sharedCounters, statsBuffer, lockWords, fillWords;

 protected:
  struct Use {
    graph::BufferHandle buffer;
    graph::Access access;
  };
  /// A pass that clears storage: each buffer filled with its word.
  void addClearPass(graph::Graph& g, const std::string& pass,
                    std::vector<std::pair<graph::BufferHandle, uint32_t>> fills);
  /// k-buffer parameters: k (abi::kSpecK), the spin bound (kSpecSpinLimit), array / heap /
  /// per pixel (kSpecUseHeap).
  void setK(uint32_t k, uint32_t heapMode);
  /// A geometry pass drawing the scene with `fragmentShader` into the storage it declares.
  void addGeometryPass(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h, const std::string& pass,
                       const std::string& fragmentShader, std::vector<Use> uses);
  /// A compute pass over the storage (set 1), one dispatch of `groups` workgroups.
  void addComputePass(graph::Graph& g, const std::string& pass, const std::string& shader, std::vector<Use> uses,
                      uint32_t groups, std::vector<uint32_t> pushWords);
  void declareUses(graph::PassBuilder& b, const std::vector<Use>& uses, graph::Access statsAccess) const;
  void writeStorage(gpu::Context& ctx, VkDescriptorSet set, graph::PassContext& pc) const;
  /// One dispatch of a resolve-layout compute shader over the w x h image: set 0 as the
  /// caller wrote it, set 1 the storage, the push constants (background, size, layer).
  void recordResolveDispatch(graph::PassContext& pc, VkPipeline pipeline, VkDescriptorSet set0,
                             const glm::vec4& background, uint32_t w, uint32_t h, uint32_t layer) const;
  graph::BufferHandle createStats(graph::Graph& g);
  /// The node pool of `count` fragments, bound as up to four ranges of one binding's limit
  /// each; larger pools are refused with a DeviceLimitError naming the limit.
  graph::BufferHandle createNodes(graph::Graph& g, const std::string& name, uint64_t count);
  /// Sets the node pool's capacity (abi::kSpecCapacity, at least 1); node indices are 32-bit, so a pool
  /// of 2^32 - 1 nodes or more is refused with InputError(source, what + ...).
  void setCapacity(uint64_t nodes, const std::string& source, const std::string& what);
  static constexpr uint32_t kMaxNodeRanges = 4;
  /// Exact sizing (thesis 5.1.1): builds, keeps and runs the SizingGraph of `scene`; the sum
  /// over pixels of min(f(p), bound).
  uint64_t countExact(const SceneGpu& scene, uint32_t bound = UINT32_MAX);
  std::unique_ptr<SizingGraph> sizing_;

  gpu::Context& ctx_;
  std::string name_;
  MethodParams params_;
  gpu::SpecConstants storageSpec_;  // the kSpec* ids of capture_storage.glsl
  gpu::DescriptorSetLayout sceneLayout_;
  gpu::DescriptorSetLayout storageLayout_;
  gpu::DescriptorSetLayout emptyLayout_;
  gpu::DescriptorSetLayout resolveLayout_;
  gpu::PipelineLayout geometryLayout_;
  gpu::PipelineLayout computeLayout_;
  gpu::PipelineLayout resolveLayoutPipe_;
  std::vector<std::unique_ptr<gpu::Pipeline>> pipelines_;
  gpu::OcclusionQueries* occlusion_ = nullptr;
  graph::ImageHandle depthTest_;  // testAgainstDepth
  bool firstGeometryPass_ = true;
  std::string fetchName_;       // the capture include of its resolves (default: name_)
  uint32_t keep_ = UINT32_MAX;  // k: what the method reports per pixel at most
  bool keepInResolve_ = false;  // kb_ab_*: the resolve cuts the sorted list to keep_
  bool keepsPrimitiveIds_ = true;
  bool claimsAll_ = false;
  uint64_t nodeBytes_ = 0;
  uint64_t rangeBytes_ = 0;
  std::vector<std::unique_ptr<gpu::Buffer>> trimParams_;  // one per trim resolve, host-written

 private:
  ResolveOutputs addResolve(graph::Graph& g, const SceneGpu& scene, Effect effect, uint32_t layer,
                            const gpu::Buffer* trimParams);
};

}  // namespace strata::passes
