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
  if (kStateWords >= kTrimDynDualStateWords) {  // DUAL: layer B's words, the next back layer
    for (uint s = 0u; s < 2u; ++s) {
      BSTATE(p, s, D_LWCB) = 0u;
      BSTATE(p, s, D_LWRB) = 0u;
      BSTATE(p, s, D_LHASB) = 0u;
    }
    TSTATE(p, D_LCURB) = kNone;
    TSTATE(p, T_NEXTB) = 0u;
  }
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
// The front walk at layer F (one depth group of Alg. 8.13's walk): the clip plane's cap
// decisions in front of it, each surface's group update, the combined class (Alg. 8.14) and
// the trim: the layer's first S_t fragment where the combined class changes (CL_a != CL_b).
// Returns true when the pixel's answer is settled: on a frame of a sequence (nothing is
// kept) unless the homogeneous rule still looks for violations behind it.
bool dynFrontLayer(uint p, uint F) {
  const uint rule = DYN_TP(0), kind = DYN_TP(2), clipMode = DYN_TP(3), S = DYN_TP(12);
  const bool cap = DYN_TP(4) != 0u;
  float zc = uintBitsToFloat(TSTATE(p, D_ZC));
  bool planeOnRay = clipMode != 0u && zc >= 0.0 && zc <= 1.0;
  float depth = uintBitsToFloat(F);
  uint walk = TSTATE(p, D_WALK), flags = TSTATE(p, D_FLAGS), pick = TSTATE(p, T_PICK), pickZ = TSTATE(p, T_PICKZ);
  bool inAll = (walk & kWalkInAll) != 0u, found = (walk & kWalkFound) != 0u;
  bool nearPassed = (walk & kWalkNearPassed) != 0u, farPassed = (walk & kWalkFarPassed) != 0u;
  bool trusted = TSTATE(p, D_TRUSTED) != 0u;
  // Near plane: the class at the plane is the one in front of the first layer behind it.
  if (!nearPassed && depth > zc) {
    nearPassed = true;
    if (cap && inAll && planeOnRay && !found) {
      pick = kTrimPickCap;
      found = true;
    }
  }
  if (clipMode == 2u && !farPassed && !(depth < zc)) {
    farPassed = true;
    if (cap && inAll && planeOnRay && !found) {
      pick = kTrimPickCap;
      found = true;
    }
  }
  bool before = inAll;
  DynWalk sw[2];
  for (uint s = 0u; s < 2u; ++s) {
    sw[s] = loadWalk(p, s);
    if (s >= S) continue;
    uint has = DSTATE(p, s, D_LHAS);
    dynWalkGroup(sw[s], int(DSTATE(p, s, D_LWC)), int(DSTATE(p, s, D_LWR)), (has & 1u) != 0u, (has & 2u) != 0u,
                 (has & 4u) != 0u, kind, dynKept(p, s), dynBitsAt(p, s), rule, trusted, flags);
    storeWalk(p, s, sw[s]);
  }
  inAll = dynCombine(sw[0].inCur, sw[1].inCur);
  uint cur = TSTATE(p, D_LCUR);
  bool candidate = (clipMode != 1u || depth > zc) && (clipMode != 2u || depth < zc);
  if (cur != kNone && candidate && !found && inAll != before) {  // CL_a != CL_b: the trim
    pick = cur;
    pickZ = F;
    found = true;
  }
  TSTATE(p, D_WALK) = (inAll ? kWalkInAll : 0u) | (found ? kWalkFound : 0u) | (nearPassed ? kWalkNearPassed : 0u) |
                      (farPassed ? kWalkFarPassed : 0u);
  TSTATE(p, D_FLAGS) = flags;
  TSTATE(p, D_TRUSTED) = trusted ? 1u : 0u;
  TSTATE(p, T_PICK) = pick;
  TSTATE(p, T_PICKZ) = pickZ;
  // The answer is settled on a frame of the sequence (nothing is kept) unless the
  // homogeneous rule still looks for violations behind it.
  bool settled = kind == 1u && rule != kDynRuleHomogeneous && (found || !trusted || farPassed);
  return settled;
}

// DUAL's back end (frames of a sequence): surface s's state behind layer B.
DynWalk loadBack(uint p, uint s) {
  DynWalk w;
  w.wc = int(BSTATE(p, s, D_WCB));
  w.wr = int(BSTATE(p, s, D_WRB));
  w.rk = BSTATE(p, s, D_RKB);
  w.nc = 0u;
  w.newOverflow = false;
  w.newBits = uvec4(0u);
  w.inRef = s < DYN_TP(12) && w.rk <= kDynMaxGroups && dynBit(dynBitsAt(p, s), w.rk);
  w.inCur = dynamicRuleInside(w.wc, w.wr, w.inRef, DYN_TP(0));
  return w;
}
void storeBack(uint p, uint s, DynWalk w) {
  BSTATE(p, s, D_WCB) = uint(w.wc);
  BSTATE(p, s, D_WRB) = uint(w.wr);
  BSTATE(p, s, D_RKB) = w.rk;
}

// The back end at layer B: each surface's group walked from behind (dynWalkGroupBack), the
// nearest boundary so far (the layer's first S_t fragment where the combined class
// changes), the classes at the clip plane. Returns true when the answer is known: the back
// end reached a near plane (every layer behind it walked) and no violation is looked for.
bool dynBackLayer(uint p, uint B) {
  const uint rule = DYN_TP(0), clipMode = DYN_TP(3), S = DYN_TP(12);
  float zc = uintBitsToFloat(TSTATE(p, D_ZC));
  float depth = uintBitsToFloat(B);
  uint bwalk = TSTATE(p, D_BWALK), flags = TSTATE(p, D_FLAGS);
  bool inBehind = (bwalk & kBackInAll) != 0u, trusted = TSTATE(p, D_TRUSTED) != 0u;
  if (clipMode == 1u && !(depth > zc) && (bwalk & kBackNearCrossed) == 0u) {
    // Every layer behind the near plane is walked: the class at the plane is the one behind B.
    bwalk |= kBackNearCrossed | (inBehind ? kBackNearClass : 0u);
    TSTATE(p, D_BWALK) = bwalk;
    if (rule != kDynRuleHomogeneous) return true;
  }
  DynWalk sw[2];
  for (uint s = 0u; s < 2u; ++s) {
    sw[s] = loadBack(p, s);
    if (s >= S) continue;
    uint has = BSTATE(p, s, D_LHASB);
    dynWalkGroupBack(sw[s], int(BSTATE(p, s, D_LWCB)), int(BSTATE(p, s, D_LWRB)), (has & 1u) != 0u, (has & 2u) != 0u,
                     (has & 4u) != 0u, dynBitsAt(p, s), rule, trusted, flags);
    storeBack(p, s, sw[s]);
  }
  bool inFront = dynCombine(sw[0].inCur, sw[1].inCur);
  uint cur = TSTATE(p, D_LCURB);
  bool candidate = (clipMode != 1u || depth > zc) && (clipMode != 2u || depth < zc);
  if (cur != kNone && candidate && inFront != inBehind) {  // nearer than any found before
    TSTATE(p, D_CAND) = cur;
    TSTATE(p, D_CANDZ) = B;
  }
  if (clipMode == 2u && !(depth < zc)) bwalk = (bwalk & ~kBackFarClass) | (inFront ? kBackFarClass : 0u);
  bwalk = (bwalk & ~kBackInAll) | (inFront ? kBackInAll : 0u);
  TSTATE(p, D_BWALK) = bwalk;
  TSTATE(p, D_FLAGS) = flags;
  TSTATE(p, D_TRUSTED) = trusted ? 1u : 0u;
  return false;
}

// DUAL: the front walk found no answer and every layer is walked (the ends met:
// `met`), or the back end reached the near plane: the answer from both ends, as the front
// walk alone would give it (the cap where the class at the plane is interior, else the
// nearest boundary: the back end's).
void dynFinishFromBack(uint p, bool met) {
  const uint clipMode = DYN_TP(3), S = DYN_TP(12);
  const bool cap = DYN_TP(4) != 0u;
  float zc = uintBitsToFloat(TSTATE(p, D_ZC));
  bool planeOnRay = clipMode != 0u && zc >= 0.0 && zc <= 1.0;
  uint walk = TSTATE(p, D_WALK), bwalk = TSTATE(p, D_BWALK), cand = TSTATE(p, D_CAND);
  bool found = (walk & kWalkFound) != 0u, trusted = TSTATE(p, D_TRUSTED) != 0u;
  uint pick = TSTATE(p, T_PICK), pickZ = TSTATE(p, T_PICKZ);
  if (!found) {
    bool decided = false;
    if (clipMode == 1u && (walk & kWalkNearPassed) == 0u) {
      // The front walk never passed the plane: the class there is the back end's (it reached
      // the plane) or the front walk's (the ends met in front of it).
      bool at = (bwalk & kBackNearCrossed) != 0u ? (bwalk & kBackNearClass) != 0u : (walk & kWalkInAll) != 0u;
      if (cap && planeOnRay && at) {
        pick = kTrimPickCap;
        decided = true;
      }
    }
    if (clipMode == 2u && (walk & kWalkFarPassed) != 0u) decided = true;  // the front walk decided at the plane
    if (!decided && cand != 0u) {
      pick = cand;
      pickZ = TSTATE(p, D_CANDZ);
    } else if (!decided && clipMode == 2u && cap && planeOnRay && (bwalk & kBackFarClass) != 0u) {
      pick = kTrimPickCap;
    }
  }
  // Both ends counted the reference groups in front of where they met: they must agree.
  if (met)
    for (uint s = 0u; s < S; ++s)
      if (loadWalk(p, s).rk != BSTATE(p, s, D_RKB)) trusted = false;
  uint flags = TSTATE(p, D_FLAGS);
  if (!trusted) flags |= kTrimFlagOverflow;
  TSTATE(p, D_TRUSTED) = trusted ? 1u : 0u;
  TSTATE(p, D_FLAGS) = flags;
  trimFinish(p, pick, pick == kTrimPickCap || pick == kTrimPickNone ? 0u : pickZ);
}
#endif
