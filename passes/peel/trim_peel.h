// The trim variants that are their own pass nodes (thesis 8.1.2, Alg. 8.9, 8.10; variants
// trim_f2b, trim_dual, trim_2pass of PeelMethod): the clip plane in window space, exactly as
// the GPU evaluates it, and the CPU reference of what each variant computes, from the exact
// reference's sorted fragment lists (no GPU code shared).
//
// Per pixel, walking the sorted list (depth, primitive id) with the point index w (front
// facing +1, back facing -1, sect. 2.1):
//   near plane at zc: the fragments at depths <= zc are only counted (Alg. 8.9 with
//     p.depth = zc); capping shows the cap where w there is interior (and zc in [0, 1]);
//   far plane: the walk ends at the first fragment at or behind zc; capping shows the cap
//     where it ends inside;
//   Trim (Table 8.3): the first fragment of the walk whose two sides classify differently;
//   Classify (Table 8.2, trim_2pass): the first fragment of the walk (clipping + capping of
//     the classified solid: no walk to a boundary, so it equals Trim only where that
//     fragment is a boundary).
// Flags: kTrimFlagOpen where the pixel's whole count is not 0 (open surface, lost fragments).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

#include "reference/reference.h"
#include "scene/trim.h"

namespace strata::passes {

/// The plane's window depth at pixel centre (x + 0.5, y + 0.5): a x' + b y' + c.
struct PeelClip {
  enum class Mode : uint32_t { None = 0, Near = 1, Far = 2 };  // near: the part in front is cut; far: behind
  Mode mode = Mode::None;
  float a = 0.0f, b = 0.0f, c = 0.0f;
  bool cap = false;
};
/// Throws InputError(source, ...) for a zero or non-finite normal, or a plane through the eye.
PeelClip peelClipOf(const ClipPlane& plane, const glm::mat4& viewProj, uint32_t width, uint32_t height,
                    const std::string& source);
/// zc at pixel (x, y): the same float operations as trim_peel_state.glsl's clipDepthAt.
float peelClipDepthAt(const PeelClip& c, uint32_t x, uint32_t y);

enum class TrimWalk { Trim, Classify };

struct TrimPeelSetup {
  TrimRule rule = TrimRule::Parity;
  TrimWalk walk = TrimWalk::Trim;
  PeelClip clip;
};

struct TrimPeelPixel {
  uint32_t pick = kTrimPickNone;  // primitive id shown, kTrimPickNone, kTrimPickCap
  uint32_t flags = 0;
  uint32_t layers = 0;             // distinct depths of the pixel
  uint32_t f2bIterations = 0;      // iterations trim_f2b needs for the pixel (its layer profile)
  uint32_t dualIterations = 0;     // iterations trim_dual needs
  uint32_t f2bFragmentSteps = 0;   // of trim_f2b's: spent walking a coplanar layer fragment by fragment
  uint32_t dualFragmentSteps = 0;  // the same for trim_dual's front end
  bool dualHandOver = false;       // trim_dual's back end left an undecided layer to the front walk
};

/// The answer of every pixel of `ref` (W x H, row-major), from the walk above, and the
/// iterations the two peeling variants need, from a model of their layer-by-layer walk.
std::vector<TrimPeelPixel> trimPeelReference(const ReferenceFrame& ref, const TrimPeelSetup& setup);

}  // namespace strata::passes
