// Per-pixel state of the trim variants that are their own pass nodes (passes/peel, variants
// trim_f2b, trim_dual, trim_2pass; thesis 8.1.2, Alg. 8.9, 8.10): kStateWords = 24 words per
// pixel in lockWords, the same buffers, loop and predicates as the peeling family
// (peel_state.glsl). Depths are the fragments' depth bits (unsigned order = depth order).
//
// A "layer" is one distinct depth of the pixel. Every fragment of a layer is counted (front
// facing +1, back facing -1: the point index, sect. 2.1), coplanar ones included, so the
// point index behind a layer is exact whatever arrives first; the layer is one crossing
// (the gaps between coplanar fragments have no extent) and is shown by its smallest
// primitive id (atomicMin on id << 1 | facing).
#ifndef STRATA_TRIM_PEEL_STATE_GLSL
#define STRATA_TRIM_PEEL_STATE_GLSL
#include "peel_state.glsl"
#include "trim_rules.glsl"

// Spec constants of the trim variants (passes/peel/peel.cpp).
layout(constant_id = kSpecTrimRule) const uint kTrimRule = 0u;      // kRuleParity / kRulePositive / kRuleBorder
layout(constant_id = kSpecTrimClip) const uint kTrimClip = 0u;      // 0 none, 1 near (the part in front is cut), 2 far
layout(constant_id = kSpecTrimCap) const uint kTrimCap = 0u;       // 1: capping (draw the plane where interior)
layout(constant_id = kSpecTrimClassify) const uint kTrimClassify = 0u;  // 1: classification only (Table 8.2), no walk
layout(constant_id = kSpecClipA) const float kClipA = 0.0;       // the plane's window depth at pixel centre
layout(constant_id = kSpecClipB) const float kClipB = 0.0;       //   (x + 0.5, y + 0.5): a x' + b y' + c
layout(constant_id = kSpecClipC) const float kClipC = 0.0;
const uint kClipNear = 1u, kClipFar = 2u;

// State words.
const uint T_F = 0u, T_B = 1u;           // front / back layer being counted (B = kNone: no back end)
const uint T_WF = 2u, T_WB = 3u;         // w in front of F's fragments still to walk; w behind B (int bits)
const uint T_NEXTF = 6u, T_NEXTB = 7u;   // next layer strictly between F and B (atomicMin / Max)
const uint T_FF = 8u, T_FB = 9u;         // front- / back-facing fragments at F
const uint T_FKEY = 10u;                 // smallest id << 1 | front-facing at F
const uint T_BF = 11u, T_BB = 12u;       // the same at B
const uint T_BKEY = 13u;
const uint T_TF = 14u, T_TB = 15u;       // front / back-facing fragments of the whole pixel
const uint T_CLIP = 16u;                 // the plane's depth zc at the pixel (float bits)
const uint T_DONE = 17u;                 // 1: the pixel has its answer
const uint T_PICK = 18u, T_PICKZ = 19u;  // the answer: primitive id (or kTrimPickCap / None), depth
const uint T_CROSSED = 20u;              // the front walk has started (the near cap decision is made)
const uint T_CAND = 21u, T_CANDZ = 22u;  // DUAL: the nearest boundary the back end found (id, 0: none), depth
const uint T_COLOR = 24u;                // RGBA8 of the shown fragment (shade pass)
const uint T_WFAR = 26u, T_WFARSET = 27u;  // DUAL, far plane: w in front of the plane, from the back end
const uint kTrimStateWords = 28u;

#define TSTATE(p, w) lockWords[stateIndex(p, w)]
int tInt(uint p, uint w) { return int(TSTATE(p, w)); }

// The plane's window depth at pixel (x, y): two products and two sums in this order, `precise`
// (no fused multiply-add), so that the CPU computes the same bits.
float clipDepthAt(uint x, uint y) {
  precise float ax = kClipA * (float(x) + 0.5);
  precise float by = kClipB * (float(y) + 0.5);
  precise float s = ax + by;
  precise float zc = s + kClipC;
  return zc;
}
float clipDepth(uint p) { return uintBitsToFloat(TSTATE(p, T_CLIP)); }
// Near plane: fragments at or in front of zc are only counted (Alg. 8.9 with p.depth = zc).
bool beforeWalk(uint p, uint z) { return kTrimClip == kClipNear && !(uintBitsToFloat(z) > clipDepth(p)); }
// Far plane: the walk ends at the first fragment at or behind zc.
bool pastWalkEnd(uint p, uint z) { return kTrimClip == kClipFar && !(uintBitsToFloat(z) < clipDepth(p)); }
bool planeOnRay(uint p) { return clipDepth(p) >= 0.0 && clipDepth(p) <= 1.0; }
bool inside(int w) { return staticRuleInside(w, kTrimRule); }
// Capping (Fig. 8.14): near plane, where the plane's point is interior (w there); far plane,
// where the walk reaches the plane still inside.
bool capAtStart(uint p, int w) { return kTrimCap != 0u && kTrimClip == kClipNear && planeOnRay(p) && inside(w); }
bool capAtEnd(uint p, int w) { return kTrimCap != 0u && kTrimClip == kClipFar && planeOnRay(p) && inside(w); }
uint keyOf(uint id, bool front) { return (id << 1) | (front ? 1u : 0u); }

void trimFinish(uint p, uint pick, uint z) {
  TSTATE(p, T_DONE) = 1u;
  TSTATE(p, T_PICK) = pick;
  TSTATE(p, T_PICKZ) = z;
  TSTATE(p, T_F) = kNone;
}
#endif
