// Rendering a deforming self-crossing animation trimmed with a dynamic rule, frame by frame
// through one graph (passes/trim/dyn_run.h): whatever writes S_t (GPU skinning, the
// deformation tool, or host uploads) -> frame.class -> capture -> trimdyn resolve -> S_r
// bookkeeping -> PNG. Used by `strata-anim render` (tools/anim/render_cmd.cpp) and the
// figures; the command only parses options and wires the vertex sources.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "trim/dyn_run.h"

namespace strata::passes {

struct DynRenderJob {
  Mesh mesh;   // S_t's mesh as first uploaded (normals included)
  Scene base;  // camera, background, colour of its first object
  uint32_t width = 640, height = 480;
  std::string method = "ab_linked";
  MethodParams params;
  DynamicRule rule = DynamicRule::Confluent;
  std::optional<ClipPlane> clip;
  uint32_t frames = 1;                                      // frames 0 .. frames-1 of the job
  std::vector<uint32_t> referenceFrames;                    // frames that start a sequence (empty: every frame)
  DynVertexSource source;                                   // passes writing S_t (may be empty)
  std::function<void(uint32_t frame, SceneGpu&)> setFrame;  // before each run (host writes)
  std::string outDir;                                       // PNG per frame (empty: none)
  std::string prefix = "frame";
  bool rebuildEachFrame = false;  // exact A-buffers: size the pool for every frame
  /// Also the static rule per frame (CPU trim reference of S_t alone, `staticRule`), for the
  /// temporal-coherence figure; needs S_t's vertices back from the GPU each frame.
  bool coherence = false;
  TrimRule staticRule = TrimRule::Border;
  /// CSG of two self-trimmed surfaces (Alg. 8.14): `meshB` placed by `transformB` (objects 2,
  /// 3; SceneGpu mesh 2 is its S_t), combined with `mesh` by `csg`.
  DynCsg csg = DynCsg::None;
  std::optional<Mesh> meshB;
  glm::mat4 transformB{1.0f};
};

struct DynRenderFrame {
  uint32_t frame = 0;
  DynFrameKind kind = DynFrameKind::First;
  double gpuMs = 0.0;
  uint64_t shown = 0, flagged = 0, violations = 0, open = 0, lost = 0;
  // Temporal coherence (with `coherence`, from the second frame; coherenceFlips): pixels
  // whose shown surface was unmoved geometry (a triangle that did not move since the
  // previous frame, or the cap), and of those the flips: the pick changed to something that
  // is not moving geometry either (another unmoved triangle, the cap, the background), so
  // the change is a reclassification away from moving geometry, not moving geometry coming
  // into view. With the dynamic rule, with `staticRule`, and with each static rule
  // (indexed by TrimRule: parity, positive, border).
  uint64_t steadyDynamic = 0, flipsDynamic = 0, steadyStatic = 0, flipsStatic = 0;
  uint64_t steadyStaticRule[3] = {0, 0, 0}, flipsStaticRule[3] = {0, 0, 0};
  uint64_t differ = 0;  // pixels where the dynamic and the static rule show different surfaces
};

/// Thesis Table 8.3 style: one method's GPU time for trimming S_t with the static border rule
/// (S_t alone, the capture's trim effect) and with a dynamic rule (S_t and S_r, after S_r's
/// first frame kept its bit vectors), median of `runs`, same size and camera.
struct TrimTimingRow {
  std::string method;
  uint64_t facets = 0;            // S_t's triangles
  uint64_t fragments = 0;         // S_t alone
  uint64_t dynamicFragments = 0;  // S_t + S_r as captured (the reference copies of unmoved triangles included)
  uint32_t layers = 0;            // most fragments per pixel, S_t alone
  double staticMs = 0, dynamicMs = 0;
  uint64_t staticFlagged = 0, dynamicFlagged = 0;
};
TrimTimingRow timeStaticVsDynamic(gpu::Context& ctx, const Mesh& reference, const Mesh& current, const Scene& base,
                                  uint32_t width, uint32_t height, const std::string& method,
                                  const MethodParams& params, DynamicRule rule, uint32_t runs = 5);

/// One step of the temporal-coherence measure (DynRenderFrame): picks as S_t's triangle + 1
/// (or kTrimPickNone / kTrimPickCap) in two consecutive frames, `moved` per triangle between
/// them; adds the steady pixels and their flips.
/// `capPrevious` / `capCurrent` (may be empty: no clip plane): per pixel the triangles (+ 1, 0:
/// none) of the nearest fragments in front of and behind the clip plane, the surfaces whose
/// cross-section the cap is; a cap bounded by a moved triangle is moving geometry.
void coherenceFlips(const std::vector<uint32_t>& previous, const std::vector<uint32_t>& current,
                    const std::vector<bool>& moved, uint64_t& steady, uint64_t& flips,
                    const std::vector<std::array<uint32_t, 2>>& capPrevious = {},
                    const std::vector<std::array<uint32_t, 2>>& capCurrent = {});

/// Runs the job; throws InputError for a method without a dynamic trim variant.
std::vector<DynRenderFrame> renderDynTrim(gpu::Context& ctx, const DynRenderJob& job);

}  // namespace strata::passes
