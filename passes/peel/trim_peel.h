// The trim variants that are their own pass nodes (thesis 8.1.2, Alg. 8.9, 8.10; variants
// trim_f2b, trim_dual, trim_2pass of PeelMethod): the clip depth per pixel, exactly as the
// GPU computes it, and the CPU reference of what each variant computes, from the exact
// reference's sorted fragment lists (no GPU code shared).
//
// Per pixel: d0 = the clip depth (none: -1); w(d) = front-facing fragments at depths <= d
// minus back-facing ones. A layer is one distinct depth; its change is (front - back) of its
// fragments, so a coplanar front + back pair changes nothing. Then
//   Trim (Table 8.3): the first layer behind d0 with inside(w in front) != inside(w behind);
//     with capping, the cap where inside(w(d0)); shown: the layer's smallest primitive id;
//   Classify (Table 8.2, trim_2pass): the cap where capping and inside(w(d0)), else the
//     nearest layer behind d0 (clipping + capping of the classified solid: no walk to a
//     boundary, so it equals Trim only where that layer is a boundary).
// Flags: kTrimFlagOpen where the pixel's whole count is not 0 (open surface or lost
// fragments).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "reference/reference.h"
#include "scene/trim.h"

namespace strata::passes {

/// The plane in normalized device coordinates: a x + b y + c z + d > 0 is cut away.
/// Throws InputError(source, ...) for a zero or non-finite normal.
glm::vec4 clipPlaneNdc(const ClipPlane& plane, const glm::mat4& viewProj, const std::string& source);

/// The clip depth of pixel (x, y) (shaders/include/trim_peel_state.glsl, clipDepthAt, in
/// the same float operations): -1 where nothing is clipped, 2 where the whole ray is cut.
float clipDepthAt(const glm::vec4& ndcPlane, uint32_t x, uint32_t y, uint32_t width, uint32_t height);

enum class TrimMode { Trim, Classify };

struct TrimPick {
  uint32_t pick = kTrimPickNone;  // primitive id shown, kTrimPickNone, kTrimPickCap
  uint32_t flags = 0;
  uint32_t frontLayers = 0;     // layers a front-to-back walk counts to reach the answer
  uint32_t layers = 0;          // distinct depths of the pixel
  uint32_t dualIterations = 0;  // iterations of the two-ended walk (trim_dual) to the answer
};

struct TrimSetup {
  TrimRule rule = TrimRule::Parity;
  TrimMode mode = TrimMode::Trim;
  bool clip = false;  // with `ndcPlane`
  bool cap = false;
  glm::vec4 ndcPlane{0.0f};
};

/// The answer of every pixel of `ref` (W x H, row-major).
std::vector<TrimPick> trimPeelReference(const ReferenceFrame& ref, const TrimSetup& setup);

}  // namespace strata::passes
