// The frame builder (issue 13): a scene and a target size in, one render graph and one image
// out, computing only what the scene asks for. Opaque objects go through the Z-buffer pass;
// transparent ones through a fragment capture tested against the opaque depth (only their
// fragments in front of it are stored), resolved premultiplied and composited over the
// Z-buffer image; the trim / CSG / collide effect runs over the objects that ask for it and
// what it shows enters the frame's colour and depth by a depth test against the opaque
// objects (before the transparent capture, which is then tested against both and composited
// over both); the coplanarity detector runs over the objects that ask for it as a second
// image. No transparent object: no capture pass; no request: no effect pass. The graph's culling removes whatever nobody reads.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/scene_gpu.h"
#include "frame/auto_method.h"
#include "gpu/context.h"
#include "gpu/graph_executor.h"
#include "graph/graph.h"
#include "image/image.h"
#include "method.h"
#include "scene/scene.h"

namespace strata::passes {

class Readback;

struct FrameOptions {
  uint32_t width = 1024, height = 768;
  /// The capture of the transparent objects: "auto" (the policy of auto_method.h) or a
  /// registry name (then `params` are its parameters).
  std::string method = "auto";
  MethodParams params;
  std::optional<AccuracyRequirement> accuracy;  // replaces the scene's "frame.accuracy"
  std::optional<uint64_t> memoryBudget;         // replaces "frame.memory_budget_mib" (bytes, 0: none)
  const CostModel* costModel = nullptr;         // auto: nullptr loads (or calibrates) this device's
  /// Submission order of the scene's objects (a permutation; empty: as in the scene).
  std::vector<uint32_t> drawOrder;
  /// What a fixed-method frame does (vkbench's methods): every object, opaque or not,
  /// through the capture; for comparing graph sizes and times with the scene-driven frame.
  bool captureEverything = false;
};

/// What the builder decided, object by object and pass by pass.
struct FramePlan {
  std::vector<uint32_t> opaque, transparent, effect, coplanar;  // object indices of the scene
  std::optional<TrimMode> effectMode;
  std::string transparentMethod, effectMethod, coplanarMethod;  // empty: that part is absent
  MethodParams transparentParams;
  std::optional<AutoChoice> choice;       // when the transparent capture was chosen automatically
  std::vector<std::string> collidePairs;  // "a/b" requested by collide_with
  std::string summary() const;            // one line per part
};

/// A copy of `scene` with only `objects` (in that order) and the meshes they use; the CSG
/// expression is kept, remapped, when every operand is among them.
Scene subScene(const Scene& scene, const std::vector<uint32_t>& objects);

class Frame {
 public:
  /// Builds the plan and the graph. Throws InputError naming the scene for a request it
  /// cannot meet (no method meets the accuracy within the budget, a fixed method without
  /// a trim variant for an effect).
  Frame(gpu::Context& ctx, const Scene& scene, FrameOptions options = {});
  ~Frame();
  Frame(const Frame&) = delete;
  Frame& operator=(const Frame&) = delete;

  const FramePlan& plan() const { return plan_; }
  const graph::Graph& graph() const { return *graph_; }
  /// Graphviz of the compiled graph (culled passes grey and dashed).
  std::string dot() const { return graph_->toDot(); }
  /// Passes added to the graph, and those compile() kept.
  uint32_t passesBuilt() const;
  std::vector<std::string> livePasses() const;

  /// Runs the graph `frames` times; returns the pass times of the last run.
  std::vector<gpu::PassTiming> run(uint32_t frames = 1);
  /// The frame as the last run left it.
  ImageRGBA8 image() const;
  /// The coplanarity detector's image (thesis Fig. 6.9) of the objects with
  /// "check_coplanarity"; empty when none asked.
  ImageRGBA8 coplanarityImage() const;
  /// The effect's pick buffer (engine/scene/trim.h: pick, flags per pixel); empty without one.
  std::vector<std::array<uint32_t, 2>> picks() const;
  /// Bytes of the graph's transient resources and the methods' own.
  uint64_t bytesHeld() const;

  /// A new camera (the scene's is replaced) or a new size: the plan and the graph are built
  /// again, since exact captures are sized for one view.
  void setCamera(const Camera& camera);
  void resize(uint32_t width, uint32_t height);

 private:
  void build();

  gpu::Context& ctx_;
  Scene scene_;
  FrameOptions opt_;
  FramePlan plan_;
  CostModel ownModel_;
  std::unique_ptr<graph::Graph> graph_;
  std::vector<std::unique_ptr<SceneGpu>> scenes_;
  std::vector<std::unique_ptr<Method>> methods_;
  std::vector<std::unique_ptr<gpu::Pipeline>> pipelines_;
  std::vector<std::unique_ptr<gpu::DescriptorSetLayout>> setLayouts_;
  std::vector<std::unique_ptr<gpu::PipelineLayout>> layouts_;
  std::unique_ptr<Readback> readback_, coplanarReadback_;
  graph::BufferHandle picks_;
  std::unique_ptr<gpu::GraphExecutor> executor_;
  struct Bound {
    const SceneGpu* scene;
    SceneGpu::Handles handles;
  };
  std::vector<Bound> bound_;
  uint32_t built_ = 0;
};

}  // namespace strata::passes
