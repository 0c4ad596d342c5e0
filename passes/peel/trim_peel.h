// The trim variants that are their own pass nodes (thesis 8.1.2, Alg. 8.9, 8.10; variants
// trim_f2b, trim_dual, trim_2pass of PeelMethod): what each computes, from the exact
// reference's sorted fragment lists (no GPU code shared), and a model of the passes the
// peeling variants need. The trim answer is the one of passes/trim/trim_reference.h (the
// tests check both agree); the classification-only answer (trim_2pass) is only here.
//
// Per pixel, walking the sorted list layer by layer (a layer: the fragments at one depth,
// one crossing: classified behind all of them, shown by the first, the smallest primitive
// id) with the point index w (front facing +1, back facing -1, sect. 2.1):
//   near plane at zc: the fragments at depths <= zc are only counted (Alg. 8.9 with
//     p.depth = zc); capping shows the cap where w there is interior (and zc in [0, 1]);
//   far plane: the walk ends at the first layer at or behind zc; capping shows the cap
//     where it ends inside;
//   Trim (Table 8.3): the first layer of the walk whose two sides classify differently;
//   Classify (Table 8.2, trim_2pass): the first layer of the walk (clipping + capping of
//     the classified solid: no walk to a boundary, so it equals Trim only where that layer
//     is a boundary).
// Flags: kTrimFlagOpen where the pixel's whole count is not 0 (open surface, lost fragments).
#pragma once

#include <cstdint>
#include <vector>

#include "reference/reference.h"
#include "scene/trim.h"

namespace strata::passes {

enum class TrimWalk { Trim, Classify };

struct TrimPeelSetup {
  TrimRule rule = TrimRule::Parity;
  TrimWalk walk = TrimWalk::Trim;
  ClipDepth clip;  // engine/scene/trim.h: the plane in window space (clipDepthOf)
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
