// Per-pixel state of the trim variants that are their own pass nodes (passes/peel, variants
// trim_f2b, trim_dual, trim_2pass; thesis 8.1.2, Alg. 8.9, 8.10): kStateWords = 24 words per
// pixel in lockWords, the same buffers, loop and predicates as the peeling family
// (peel_state.glsl). Depths are the fragments' depth bits (unsigned order = depth order).
//
// A "layer" is one distinct depth of the pixel; every fragment at it is counted, front
// facing +1, back facing -1 (the point index, sect. 2.1), so a coplanar front + back pair
// adds 0 and a pixel never depends on which of two coplanar fragments arrives first: the
// shown fragment of a layer is its smallest primitive id (the first of the reference order).
#ifndef STRATA_TRIM_PEEL_STATE_GLSL
#define STRATA_TRIM_PEEL_STATE_GLSL
#include "peel_state.glsl"
#include "trim_rules.glsl"

// Spec constants of the trim variants (passes/peel/peel.cpp).
layout(constant_id = 20) const uint kTrimRule = 0u;      // kRuleParity / kRulePositive / kRuleBorder
layout(constant_id = 21) const uint kTrimClip = 0u;      // 1: a clipping plane is set
layout(constant_id = 22) const uint kTrimCap = 0u;       // 1: capping (draw the plane where interior)
layout(constant_id = 23) const uint kTrimClassify = 0u;  // 1: classification only (Table 8.2), no walk
layout(constant_id = 24) const float kClipA = 0.0;       // the plane in normalized device coordinates:
layout(constant_id = 25) const float kClipB = 0.0;       //   a x + b y + c z + d > 0 is cut away
layout(constant_id = 26) const float kClipC = -1.0;
layout(constant_id = 27) const float kClipD = 0.0;

// State words.
const uint T_F = 0u, T_B = 1u;           // front / back layer being counted (kNone: none)
const uint T_WF = 2u, T_WB = 3u;         // w in front of F; w behind B (int bits)
const uint T_NEXTF = 6u, T_NEXTB = 7u;   // next layer strictly between F and B (atomicMin / Max)
const uint T_FF = 8u, T_FB = 9u;         // front-facing / back-facing fragments at F
const uint T_FID = 10u;                  // smallest primitive id at F
const uint T_BF = 11u, T_BB = 12u;       // the same at B
const uint T_BID = 13u;
const uint T_TF = 14u, T_TB = 15u;       // front / back-facing fragments of the whole pixel
const uint T_CLIP = 16u;                 // clip depth d0 (float bits; -1: none, 2: all cut)
const uint T_DONE = 17u;                 // 1: the pixel has its answer
const uint T_PICK = 18u, T_PICKZ = 19u;  // the answer: primitive id (or kTrimPickCap / None), depth
const uint T_CROSSED = 20u;              // the front has passed d0 (the cap decision is made)
const uint T_CAND = 21u, T_CANDZ = 22u;  // DUAL: nearest classification change the back end found
const uint T_COLOR = 23u;                // RGBA8 of the shown fragment (shade pass)
const uint kTrimStateWords = 24u;

#define TSTATE(p, w) lockWords[stateIndex(p, w)]
int tInt(uint p, uint w) { return int(TSTATE(p, w)); }

// The clip depth at pixel (x, y) of a width x height frame: the window depth where the ray
// leaves the cut-away half-space; -1 where the ray starts outside it (nothing clipped), 2
// where the whole ray is cut. `precise`: no fused multiply-add, so the CPU's float
// arithmetic (passes/peel/trim_peel.h, clipDepthAt) gives the same bits.
float clipDepthAt(uint x, uint y, uint width, uint height) {
  if (kTrimClip == 0u) return -1.0;
  precise float nx = float(2u * x + 1u) / float(width) - 1.0;
  precise float ny = float(2u * y + 1u) / float(height) - 1.0;
  precise float g0 = kClipA * nx + kClipB * ny + kClipD;  // at window depth 0
  if (g0 <= 0.0) return -1.0;
  if (kClipC >= 0.0) return 2.0;
  precise float z = g0 / -kClipC;
  return min(z, 2.0);
}
bool behindClip(uint p, uint z) { return uintBitsToFloat(z) > uintBitsToFloat(TSTATE(p, T_CLIP)); }

void trimFinish(uint p, uint pick, uint z) {
  TSTATE(p, T_DONE) = 1u;
  TSTATE(p, T_PICK) = pick;
  TSTATE(p, T_PICKZ) = z;
  TSTATE(p, T_F) = kNone;
}
bool inside(int w) { return staticRuleInside(w, kTrimRule); }
#endif
