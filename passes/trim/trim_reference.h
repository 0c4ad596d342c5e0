// The CPU reference of self-trimming, CSG, clipping / capping and collision (thesis ch. 8,
// 8.1.1-8.1.2, 5.1.3, 7.2, 8.3). It walks the exact reference's sorted fragment lists
// (passes/reference: depth, primitive id, facing, object per fragment) and shares no code
// with the GPU effects (shaders/include/trim_effect.glsl): the GPU variants are compared
// with it pixel by pixel on the primitive id they show.
//
// Per pixel: the point index w of every gap between consecutive fragments (sect. 2.1,
// 8.1.2: a front-facing fragment in front of the point counts +1, a back-facing one -1),
// per operand; the in/out state of every gap (the static rule of each operand, then the
// CSG expression); the boundary fragment shown, the nearest one whose two sides classify
// differently. With a clip plane the walk starts at the plane's depth with w computed
// there (Alg. 8.9 with p.depth = C.z); with capping the cap is shown where the plane's
// point is interior (Fig. 8.14).
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "image/image.h"
#include "reference/reference.h"
#include "trim/trim_setup.h"

namespace strata::passes {

/// One pixel's answer, as the GPU writes it (uvec2 pick + the collide pair bits).
struct TrimPixel {
  uint32_t pick = kTrimPickNone;  // primitive id shown, kTrimPickNone, kTrimPickCap
  uint32_t flags = 0;             // kTrimFlag*
  uint64_t pairs = 0;             // collide: bit collidePairIndex(a, b) for every overlapping pair
  int32_t pickIndex = -1;         // index of the picked fragment in the sorted list (-1: none / cap)
};

/// Optional trace of the walk for the tests: w (per operand) and the in/out state of every
/// gap, gap 0 being the start (the eye, or the clip plane), gap i + 1 the one behind the
/// i-th fragment walked.
struct TrimTrace {
  std::vector<std::vector<int>> w;
  std::vector<bool> inside;
  std::vector<uint32_t> fragment;  // list index of the fragment before each gap (gap 0: none)
};

/// Bit index of the object pair (a, b), a != b, below 64 for objects < kCollideMaxObjects.
uint32_t collidePairIndex(uint32_t a, uint32_t b);

/// The walk over one sorted list f[0..n) at pixel (x, y).
TrimPixel trimPixel(const FragmentWords* f, uint32_t n, const TrimSetup& setup, uint32_t x, uint32_t y,
                    TrimTrace* trace = nullptr);

struct TrimReference {
  uint32_t width = 0, height = 0;
  std::vector<TrimPixel> pixels;
  uint64_t shownPixels = 0;                                   // a fragment is shown
  uint64_t capPixels = 0;                                     // the cap is shown
  uint64_t openPixels = 0;                                    // w != 0 at the far end for some operand (open surface)
  uint64_t collidingPixels = 0;                               // collide: two interiors overlap on the ray
  std::vector<std::pair<uint32_t, uint32_t>> collidingPairs;  // object pairs (a < b), sorted
  ImageRGBA8 image;                                           // the effect's image (the GPU's up to rounding)
};

/// Every pixel of the frame; `background` as the scene's.
TrimReference trimReferenceOf(const ReferenceFrame& ref, const TrimSetup& setup, const glm::vec4& background);

/// The colour the effect gives a pixel whose walk gave `r` (trim / CSG: the fragment shown,
/// the cap or the background, the trimmed surface in front composited with setup.ghost;
/// collide: the nearest operand fragment, half red where two interiors overlap).
std::array<float, 3> trimColor(const FragmentWords* f, uint32_t n, const TrimPixel& r, const TrimSetup& setup,
                               uint32_t x, uint32_t y, const glm::vec4& background);

}  // namespace strata::passes
