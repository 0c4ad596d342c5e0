// Trim rendering with dynamic rules (thesis 8.1.1 "Dynamic Rules", 8.1.2 "Rendering using
// Dynamic Rules", Alg. 8.11-8.13) on a pixel's sorted list, for every capture (EFFECT_TRIMDYN,
// resolve_<capture>_trimdyn.comp). GLSL side of engine/scene/trim_dynamic.h; the CPU
// reference is passes/trim/dyn_reference.cpp (separate code).
//
// The captured scene holds the current frame S_t (object 0) and the reference frame S_r
// (object 1, the same triangles at their reference positions), drawn from one viewport.
// frame.class of a fragment comes from its triangle's word in ds (written by
// shaders/trimdyn/dyn_classify.comp: 2 = its vertices are bit for bit equal in both frames,
// 1 = moved): object 0 gives 2 or 1 (current), object 1 gives 0 (reference only) or nothing
// (the reference copy of an unmoved triangle: that primitive is drawn once, as S_t's).
//
// CSG of self-trimmed surfaces (Alg. 8.14): with two surfaces A and B (objects 0, 1 = A's
// S_t, S_r; 2, 3 = B's), each keeps its own reference bit vector and dynamic classification,
// and the pixel's class is A op B (OR: union, AND: intersection, AND NOT: difference), the
// LOGIC_OP of the thesis on the two characterisations.
//
// Parameter words tp (passes/trim/dyn_trim.cpp packDynTrimParams):
//   tp[0] dynamic rule (0 constructive OR, 1 AND, 2 AND-NOT, 3 confluent, 4 homogeneous),
//   tp[1] static rule of the first frame, tp[2] frame kind (0: the first frame S_0 (the
//   reference classes by the static rule, kept), 1: a frame of the sequence (the kept bit
//   vector), 2: a new reference frame (the kept bit vector; this frame's classes kept)),
//   tp[3] clip mode, tp[4] cap, tp[5..7] plane depth a, b, c, tp[8..11] cap colour,
//   tp[12] surfaces (1, 2), tp[13] CSG op (1 union, 2 intersection, 3 difference),
//   tp[15] pixels; surface s: tp[16 + 4s] triangles, tp[17 + 4s] / tp[18 + 4s] primitive
//   base of its S_t / S_r object, tp[19 + 4s] its first frame-class word in ds.
// ds: [surface s: 4 words per pixel, the bit vector PC_r][surface s: 1 word per pixel, its
// group count or kDynInvalid][1 word per triangle: frame class 2 / 1].
#ifndef STRATA_TRIM_DYNAMIC_GLSL
#define STRATA_TRIM_DYNAMIC_GLSL
// The rules and the per-group walk are shared with the peeling variants (trim_dynamic_rules.glsl).
#define DYN_TP(i) tp[i]
#define DYN_DS(i) ds[i]
#include "trim_dynamic_rules.glsl"

vec4 applyEffect(uint n, uint stored) {
  const uint rule = tp[0], kind = tp[2], clipMode = tp[3], S = tp[12], P = tp[15];
  const bool cap = tp[4] != 0u;
  uint flags = 0u;

  float zc = dynClipDepth(pixel % rp.width, pixel / rp.width);
  bool planeOnRay = clipMode != 0u && zc >= 0.0 && zc <= 1.0;

  // Per surface: the walk (Alg. 8.12-8.13, trim_dynamic_rules.glsl) and the whole counts.
  int totalC[2] = int[2](0, 0), totalR[2] = int[2](0, 0);
  uint kept[2], bitsAt[2];
  DynWalk sw[2];
  // Without a whole list (or a kept bit vector) no gap can be classified.
  bool trusted = gListComplete;
  for (uint s = 0u; s < 2u; ++s) {
    bitsAt[s] = 4u * (s * P + pixel);
    kept[s] = s < S ? ds[4u * S * P + s * P + pixel] : 0u;
    if (s < S && kind != 0u && kept[s] == kDynInvalid) trusted = false;
    sw[s] = dynWalkStart(s < S, kind, trusted, bitsAt[s], rule);
  }
  bool inAll = dynCombine(sw[0].inCur, sw[1].inCur);
  uint pick = kTrimPickNone;
  int pickIndex = -1;
  bool found = false, pastPlane = false, capChecked = clipMode != 1u;

  uint i = 0u;
  while (i < n) {
    // One depth group (coplanar fragments are one crossing).
    uint end = i + 1u;
    while (end < n && list[end].x == list[i].x) ++end;
    float depth = fragmentDepth(list[i]);
    // Near plane: the class at the plane is the one in front of the first group behind it.
    if (!capChecked && depth > zc) {
      capChecked = true;
      if (cap && inAll && planeOnRay && !found) {
        pick = kTrimPickCap;
        found = true;
      }
    }
    if (clipMode == 2u && !pastPlane && !(depth < zc)) {
      pastPlane = true;
      if (cap && inAll && planeOnRay && !found) {
        pick = kTrimPickCap;
        found = true;
      }
    }
    bool hasCur[2] = bool[2](false, false), hasRef[2] = bool[2](false, false), hasRefOnly[2] = bool[2](false, false);
    int dwc[2] = int[2](0, 0), dwr[2] = int[2](0, 0);
    int firstCur = -1;
    for (uint k = i; k < end; ++k) {
      uint s;
      uint c = dynFrameClass(list[k], s);
      if (c == kDynSkip) continue;
      int w = fragmentFrontFacing(list[k]) ? 1 : -1;
      if (c != 1u) {  // in S_r (Alg. 8.13 lines 6-9)
        dwr[s] += w;
        totalR[s] += w;
        hasRef[s] = true;
        hasRefOnly[s] = hasRefOnly[s] || c == 0u;
      }
      if (c != 0u) {  // in S_t (lines 10-17)
        dwc[s] += w;
        totalC[s] += w;
        hasCur[s] = true;
        if (firstCur < 0) firstCur = int(k);
      }
    }
    i = end;
    bool before = inAll;
    for (uint s = 0u; s < S; ++s)
      dynWalkGroup(sw[s], dwc[s], dwr[s], hasCur[s], hasRef[s], hasRefOnly[s], kind, kept[s], bitsAt[s], rule, trusted,
                   flags);
    inAll = dynCombine(sw[0].inCur, sw[1].inCur);
    bool candidate = (clipMode != 1u || depth > zc) && (clipMode != 2u || depth < zc);
    if (firstCur >= 0 && candidate && !found && inAll != before) {  // CL_a != CL_b: the trim
      pick = fragmentPrimitive(list[firstCur]);
      pickIndex = firstCur;
      found = true;
    }
  }
  if (!capChecked && cap && inAll && planeOnRay && !found) {
    pick = kTrimPickCap;  // the plane lies behind every fragment
    found = true;
  }
  if (clipMode == 2u && !pastPlane && cap && inAll && planeOnRay && !found) pick = kTrimPickCap;
  for (uint s = 0u; s < S; ++s) {
    if (!dynWalkConsistent(sw[s], kind, kept[s])) trusted = false;  // bookkeeping lost
    if (gListComplete && (totalC[s] != 0 || totalR[s] != 0)) flags |= kTrimFlagOpen;
  }
  if (!trusted) flags |= kTrimFlagOverflow;
  // A new reference frame keeps its classification (Alg. 8.11 lines 2-5), once.
  if (kind != 1u)
    for (uint s = 0u; s < S; ++s) {
      bool ok = trusted && !sw[s].newOverflow;
      for (uint k = 0u; k < 4u; ++k) ds[bitsAt[s] + k] = ok ? sw[s].newBits[k] : 0u;
      ds[4u * S * P + s * P + pixel] = ok ? sw[s].nc : kDynInvalid;
    }
  picks[pixel] = uvec2(pick, flags);

  if ((flags & kTrimFlagOverflow) != 0u) return vec4(1.0, 0.0, 1.0, 1.0);
  if ((flags & kTrimFlagViolation) != 0u) return vec4(1.0, 1.0, 0.0, 1.0);
  if (pick == kTrimPickCap) return vec4(uintBitsToFloat(tp[8]), uintBitsToFloat(tp[9]), uintBitsToFloat(tp[10]), 1.0);
  if (pickIndex >= 0) return vec4(fragmentColor(list[pickIndex]).rgb, 1.0);
  return vec4(rp.background.rgb, 1.0);
}

#endif
