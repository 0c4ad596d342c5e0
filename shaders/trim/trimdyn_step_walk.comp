#version 460
// Per-pixel step `trimdyn_step_walk` of the dynamic-rule trim variants (passes/peel/
// peel_table.cpp; shaders/include/trimdyn_step_common.glsl says what a pixel computes):
// after the layer pass, layer F is one depth group of Alg. 8.13's walk: the clip plane's
// cap decisions in front of it, each surface's group update (dynWalkGroup: pr.count,
// pr.class from the kept bit vector, pc.class by the dynamic rule, the new reference
// classes, the homogeneous rule's violations), the combined class (Alg. 8.14), and the
// trim: the layer's first S_t fragment where the combined class changes (CL_a != CL_b).
#extension GL_GOOGLE_include_directive : require
#include "trimdyn_step_common.glsl"

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  bool worked = false, more = false;
  uint F = TSTATE(p, T_F);
  if (F != kNone) {
    worked = true;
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
    uint next = TSTATE(p, T_NEXTF);
    if (next == kNone) dynFinish(p, true);
    else if (settled) dynFinish(p, false);
    else {
      TSTATE(p, T_F) = next;
      more = true;
    }
    dynClearLayer(p);
  }
  countPeelProgress(worked, more, params.iteration, params.maxIterations);
}
