// The per-pixel steps of the trim variants (passes/peel: trim_f2b, trim_dual, trim_2pass;
// thesis 8.1.2), one compute shader each (shaders/trim/trim_step_*.comp), run by the peeling loop after each pass.
//
// What a pixel computes (the CPU reference: passes/trim/trim_reference.h; classification
// only: passes/peel/trim_peel.h):
//   trim (Table 8.3): walking the layers front to back (a layer: the fragments at one depth,
//     one crossing), those at or in front of a near plane only counted (Alg. 8.9 with
//     p.depth = zc), up to a far plane: the first layer whose two sides classify differently
//     under the static rule, shown by its smallest primitive id; with capping, the plane
//     where its point is interior (near: w at the plane; far: the walk reaches it inside);
//   classification only (Table 8.2, and trim_2pass always): the same cap, else the nearest
//     fragment of the walk (clipping + capping of the classified solid, no walk to a
//     boundary).
#ifndef STRATA_TRIM_STEP_COMMON_GLSL
#define STRATA_TRIM_STEP_COMMON_GLSL
layout(local_size_x = 64) in;
#include "trim_peel_state.glsl"
layout(push_constant) uniform Params { uint width, height, iteration, maxIterations; } params;

// The front walk at layer F (w = T_WF in front of F's fragments not walked yet).
const uint kAdvance = 0u, kDone = 2u;
uint frontLayer(uint p, uint F) {
  int w = tInt(p, T_WF);
  int nf = int(TSTATE(p, T_FF)), nb = int(TSTATE(p, T_FB));
  if (pastWalkEnd(p, F)) {  // far plane: the walk ends here
    trimFinish(p, capAtEnd(p, w) ? kTrimPickCap : kTrimPickNone, 0u);
    return kDone;
  }
  if (beforeWalk(p, F)) {  // in front of the near plane: counted only (Alg. 8.9, p.depth = zc)
    TSTATE(p, T_WF) = uint(w + nf - nb);
    return kAdvance;
  }
  if (TSTATE(p, T_CROSSED) == 0u) {
    TSTATE(p, T_CROSSED) = 1u;
    if (capAtStart(p, w)) {  // w here is w(zc): the plane's point is interior
      trimFinish(p, kTrimPickCap, 0u);
      return kDone;
    }
  }
  // A layer is one crossing (its fragments share the depth: the gaps between them have no
  // extent): classified behind all of them, shown by its first fragment in the reference
  // order, the smallest primitive id.
  if (kTrimClassify != 0u || inside(w) != inside(w + nf - nb)) {
    trimFinish(p, TSTATE(p, T_FKEY) >> 1, F);
    return kDone;
  }
  TSTATE(p, T_WF) = uint(w + nf - nb);
  return kAdvance;
}

// The walk ran out of layers: the cap where the plane's point is interior (near plane, never
// reached: every layer lies in front of it) or where the walk ends inside (far plane).
void finishWalk(uint p, int w) {
  bool cap = (TSTATE(p, T_CROSSED) == 0u && capAtStart(p, w)) || capAtEnd(p, w);
  trimFinish(p, cap ? kTrimPickCap : kTrimPickNone, 0u);
}

// DUAL: every layer of the walk has been counted (the ends met, or the back end passed the
// near plane) and the front walk found no boundary: the nearest boundary the back end found.
void finishFromBack(uint p, int wStart, int wEnd) {
  if (TSTATE(p, T_CROSSED) == 0u && capAtStart(p, wStart)) {
    trimFinish(p, kTrimPickCap, 0u);
    return;
  }
  uint cand = TSTATE(p, T_CAND);
  if (cand != 0u) trimFinish(p, cand, TSTATE(p, T_CANDZ));
  else trimFinish(p, capAtEnd(p, wEnd) ? kTrimPickCap : kTrimPickNone, 0u);
}

// DUAL's back end at layer B (w behind it = T_WB, exact: the pixel's whole count minus the
// layers behind): keeps B when its two sides classify differently (the nearest such layer
// so far). Returns true when the back end has passed the near plane.
bool backLayer(uint p, uint B) {
  int wb = tInt(p, T_WB), before = wb - (int(TSTATE(p, T_BF)) - int(TSTATE(p, T_BB)));
  if (beforeWalk(p, B)) return true;
  if (!pastWalkEnd(p, B)) {
    if (kTrimClassify != 0u || inside(before) != inside(wb)) {
      TSTATE(p, T_CAND) = TSTATE(p, T_BKEY) >> 1;
      TSTATE(p, T_CANDZ) = B;
    }
    if (kTrimClip == kClipFar && TSTATE(p, T_WFARSET) == 0u) {  // w in front of the far plane
      TSTATE(p, T_WFARSET) = 1u;
      TSTATE(p, T_WFAR) = uint(wb);
    }
  }
  TSTATE(p, T_WB) = uint(before);
  return false;
}

void clearLayerWords(uint p) {
  TSTATE(p, T_FF) = 0u;
  TSTATE(p, T_FB) = 0u;
  TSTATE(p, T_FKEY) = kNone;
  TSTATE(p, T_BF) = 0u;
  TSTATE(p, T_BB) = 0u;
  TSTATE(p, T_BKEY) = kNone;
  TSTATE(p, T_NEXTF) = kNone;
  TSTATE(p, T_NEXTB) = 0u;
}

#endif
