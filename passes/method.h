// The method registry: every multi-fragment method the engine offers registers its name,
// family, thesis section, geometry passes, memory formula and capabilities here, so vkbench,
// the tests and a scene's method selection all read one table.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "abi/storage_abi.h"
#include "common/scene_gpu.h"
#include "gpu/context.h"
#include "graph/graph.h"
#include "scene/trim.h"

namespace strata::gpu {
class GraphExecutor;
}

namespace strata::passes {

/// The counters of capture_stats.glsl (shaders/abi/storage_abi.json "stats"), also in
/// common/fragment_capture.h.
using CaptureStats = abi::CaptureStats;

struct Capabilities {
  bool exact = false;             // reports exactly the rasterized fragments it claims to
  bool bounded = false;           // keeps at most a fixed number per pixel (counts the rest)
  bool coplanarityAware = false;  // keeps coplanar fragments apart by primitive id
  bool needsInt64Atomics = false;
  bool needsInterlock = false;
  bool needsConditionalRendering = false;
  bool culls = false;  // geometry culling of completely peeled objects (thesis 6.4, --culling)
};

/// Per-method parameters (specialization constants in the shaders).
struct MethodParams {
  uint32_t k = 8;              // k-buffer depth
  uint32_t slots = 16;         // fixed A-buffer slots per pixel
  uint32_t counters = 30;      // S-buffer shared counters S
  bool tileHash = true;        // S-buffer H: by screen tile (sbuffer_hash.glsl); false: eq. 5.1 p mod S
  uint32_t counterTile = 8;    // S-buffer tile hash: tile side in pixels
  uint32_t poolPerPixel = 8;   // ab_linked: node pool sized for this many fragments per pixel
  uint32_t maxResolve = 256;   // resolve: the longest per-pixel list it sorts (the rest is counted)
  uint64_t bindingLimit = 0;   // bytes per storage binding range; 0: the device's maxStorageBufferRange
  uint32_t maxPasses = 64;     // peeling: the bound on geometry passes (reaching it is reported)
  uint32_t coplanarSlots = 4;  // f2b_fp, dual_fp, f2b_kb: coplanar fragments per layer (per end)
  uint32_t buckets = 0;        // bun, bun_ll: depth buckets per pixel (0: the method's default, 8 / 5)
  bool culling = false;        // peeling: skip objects peeled completely (thesis 6.4)
  bool peelComposite = false;  // peeling: composite transparency pass by pass, keep no layers
  bool keepNearest = false;    // A-buffers: report only the k nearest (kb_ab_*)
  std::string effect = "oit";  // what build() resolves to: oit, layer, heat
  uint32_t layer = 0;          // layer view: which layer; heat map: the count shown as full scale
  // Trim variants that are their own pass nodes (trim_f2b, trim_dual, trim_2pass; 8.1.2).
  TrimRule trimRule = TrimRule::Parity;  // the static rule (8.1.1)
  bool trimClip = false;                 // a clipping plane is set: trimPlane (its cap flag: capping)
  ClipPlane trimPlane;
  bool trimClassifyOnly = false;  // classification only (Table 8.2): no walk to the boundary fragment
};

struct TrimSetup;  // trim/trim_setup.h
/// What a trim / CSG / collide variant produces (thesis ch. 8): the effect's image, the
/// per-pixel pick buffer (uvec2 per pixel: primitive id shown / kTrimPickNone /
/// kTrimPickCap, flags; engine/scene/trim.h) and, for collide, the pair bits (uvec2 per
/// pixel, bit collidePairIndex(a, b) of passes/trim/trim_reference.h; may be invalid).
struct TrimOutputs {
  graph::ImageHandle image;
  graph::BufferHandle picks;
  graph::BufferHandle pairs;
};

/// A method instance: adds its passes to a graph and returns the colour image it produces.
class Method {
 public:
  virtual ~Method() = default;
  /// Work that must precede building the graph (e.g. a count pass that sizes exact storage).
  virtual void prepare(const SceneGpu& /*scene*/) {}
  /// The graph prepare() ran, if any (exact sizing: common/exact_sizing.h), so every GPU
  /// command the method records is in a graph the caller can see (vkbench --dot).
  virtual const graph::Graph* sizingGraph() const { return nullptr; }
  virtual graph::ImageHandle build(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) = 0;
  /// Trim / CSG / collide with `setup` (its mode): adds the passes that produce `out`, or
  /// returns false when the method has no such variant. vkbench compares `out.picks` with
  /// the CPU trim reference pixel by pixel, so any method that yields a pick buffer (the
  /// captures' resolve here, peeling or two-pass trim nodes) plugs in by overriding this.
  virtual bool buildTrim(graph::Graph& /*g*/, const SceneGpu& /*scene*/, const SceneGpu::Handles& /*h*/,
                         const TrimSetup& /*setup*/, TrimOutputs& /*out*/) {
    return false;
  }
  /// Bytes the method holds outside the graph's transient resources.
  virtual VkDeviceSize ownBytes() const { return 0; }
  /// The capture's counters after a run of `ex` (fragments stored, lost at capture and at
  /// resolve): true with `out` filled for methods that keep fragments (every
  /// FragmentCapture), false for the others; no cast to FragmentCapture needed.
  virtual bool captureStats(const gpu::GraphExecutor& /*ex*/, CaptureStats& /*out*/) const { return false; }
};

struct MethodInfo {
  std::string name;
  std::string family;
  std::string thesis;  // section of the thesis
  std::string passes;  // geometry passes, as a formula
  std::string memory;  // per-pixel storage, as a formula
  Capabilities caps;
  std::function<std::unique_ptr<Method>(gpu::Context&, const MethodParams&)> create;
};

const std::vector<MethodInfo>& methodRegistry();
/// Throws ParameterError("method", ...) naming the known methods when `name` is unknown.
const MethodInfo& findMethod(const std::string& name);
/// Empty if the device can run the method, else why not (the missing feature by name).
std::string unsupportedReason(const MethodInfo& m, const gpu::DeviceFeatures& f);
/// As above, and also why not with these parameters (--culling on a method that cannot cull).
std::string unsupportedReason(const MethodInfo& m, const gpu::DeviceFeatures& f, const MethodParams& p);

}  // namespace strata::passes
