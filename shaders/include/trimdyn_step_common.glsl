// The per-pixel steps of the dynamic-rule trim variants (passes/peel: trimdyn_f2b; thesis
// 8.1.2, Alg. 8.11-8.13, 8.14): after the initial pass (trimdyn_step_init.comp) and after
// each layer pass (trimdyn_step_walk.comp), the walk of trim_dynamic.glsl's resolve, one
// depth group per iteration: the rules and the group update are trim_dynamic_rules.glsl's.
//
// Where the walk stops: on a frame of the sequence (kind 1) with a rule other than the
// homogeneous one, at the answer (the boundary fragment or the cap; or where the answer is
// settled: the far plane passed, the bookkeeping lost); on frames that start a sequence
// (their classes of every S_t gap are kept: Alg. 8.11 lines 2-5) and with the homogeneous
// rule (a violation may lie anywhere on the ray), behind the last layer.
#ifndef STRATA_TRIMDYN_STEP_COMMON_GLSL
#define STRATA_TRIMDYN_STEP_COMMON_GLSL
layout(local_size_x = 64) in;
#include "trimdyn_peel_state.glsl"
layout(push_constant) uniform Params { uint width, height, iteration, maxIterations; } params;

void dynClearLayer(uint p) {
  for (uint s = 0u; s < 2u; ++s) {
    DSTATE(p, s, D_LWC) = 0u;
    DSTATE(p, s, D_LWR) = 0u;
    DSTATE(p, s, D_LHAS) = 0u;
  }
  TSTATE(p, D_LCUR) = kNone;
  TSTATE(p, T_NEXTF) = kNone;
}

uint dynKept(uint p, uint s) {
  const uint S = DYN_TP(12), P = DYN_TP(15);
  return s < S ? DYN_DS(4u * S * P + s * P + p) : 0u;
}
uint dynBitsAt(uint p, uint s) { return 4u * (s * DYN_TP(15) + p); }

// The pixel's answer. `walkedAll`: every layer was walked, so the kept reference groups
// must all have been passed (else the bookkeeping is lost: flagged).
void dynFinish(uint p, bool walkedAll) {
  const uint kind = DYN_TP(2), clipMode = DYN_TP(3), S = DYN_TP(12);
  const bool cap = DYN_TP(4) != 0u;
  float zc = uintBitsToFloat(TSTATE(p, D_ZC));
  bool planeOnRay = clipMode != 0u && zc >= 0.0 && zc <= 1.0;
  uint walk = TSTATE(p, D_WALK), flags = TSTATE(p, D_FLAGS), pick = TSTATE(p, T_PICK);
  bool inAll = (walk & kWalkInAll) != 0u, found = (walk & kWalkFound) != 0u;
  bool trusted = TSTATE(p, D_TRUSTED) != 0u;
  if (clipMode == 1u && (walk & kWalkNearPassed) == 0u && cap && inAll && planeOnRay && !found) {
    pick = kTrimPickCap;  // the plane lies behind every fragment
    found = true;
  }
  if (clipMode == 2u && (walk & kWalkFarPassed) == 0u && cap && inAll && planeOnRay && !found) pick = kTrimPickCap;
  if (walkedAll)
    for (uint s = 0u; s < S; ++s)
      if (!dynWalkConsistent(loadWalk(p, s), kind, dynKept(p, s))) trusted = false;  // bookkeeping lost
  if (!trusted) flags |= kTrimFlagOverflow;
  TSTATE(p, D_TRUSTED) = trusted ? 1u : 0u;
  TSTATE(p, D_FLAGS) = flags;
  trimFinish(p, pick, pick == kTrimPickCap || pick == kTrimPickNone ? 0u : TSTATE(p, T_PICKZ));
}
#endif
