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
#include "trim_rules.glsl"

const uint kDynSkip = 3u;  // the reference copy of an unmoved triangle
const uint kDynMaxGroups = 127u;
const uint kDynInvalid = 0xffffffffu;
const uint kTrimFlagViolation = 16u;

// Alg. 8.11 line 1: the dynamic rule on (pc.index, pr.index, pr.class).
bool dynamicRuleInside(int wc, int wr, bool inRef, uint rule) {
  bool changed = wc != wr;
  if (rule == 0u) return inRef || changed;
  if (rule == 1u) return inRef && changed;
  if (rule == 2u) return inRef && !changed;
  return changed ? wc > wr : inRef;  // confluent, homogeneous
}

// frame.class of a fragment and its surface (kDynSkip: not drawn in effect).
uint dynFrameClass(Fragment f, out uint surface) {
  uint o = fragmentObject(f);
  surface = o >> 1;
  if (surface >= tp[12]) return kDynSkip;
  uint tri = fragmentPrimitive(f) - 1u - tp[17u + 4u * surface + (o & 1u)];
  if (tri >= tp[16u + 4u * surface]) return kDynSkip;
  bool moved = ds[tp[19u + 4u * surface] + tri] == 1u;
  if ((o & 1u) == 0u) return moved ? 1u : 2u;
  return moved ? 0u : kDynSkip;
}

bool dynBit(uint base, uint k) { return ((ds[base + (k >> 5)] >> (k & 31u)) & 1u) != 0u; }

// The pixel's class from the surfaces' (Alg. 8.14 LOGIC_OP).
bool dynCombine(bool a, bool b) {
  if (tp[12] < 2u) return a;
  if (tp[13] == 1u) return a || b;
  if (tp[13] == 2u) return a && b;
  return a && !b;
}

vec4 applyEffect(uint n, uint stored) {
  const uint rule = tp[0], kind = tp[2], clipMode = tp[3], S = tp[12], P = tp[15];
  const bool cap = tp[4] != 0u;
  uint flags = 0u;

  precise float ax = uintBitsToFloat(tp[5]) * (float(pixel % rp.width) + 0.5);
  precise float by = uintBitsToFloat(tp[6]) * (float(pixel / rp.width) + 0.5);
  precise float sxy = ax + by;
  precise float zc = sxy + uintBitsToFloat(tp[7]);
  bool planeOnRay = clipMode != 0u && zc >= 0.0 && zc <= 1.0;

  // Per surface: pc.index, pr.index (Alg. 8.12: ADD blending of +-1 per fragment), the
  // reference groups passed (pr.count), the current groups passed, pr.class, pc.class.
  int wc[2] = int[2](0, 0), wr[2] = int[2](0, 0), totalC[2] = int[2](0, 0), totalR[2] = int[2](0, 0);
  uint rk[2] = uint[2](0u, 0u), nc[2] = uint[2](0u, 0u), kept[2], bitsAt[2];
  bool inRef[2], inCur[2], newOverflow[2] = bool[2](false, false);
  uvec4 newBits[2];
  // Without a whole list (or a kept bit vector) no gap can be classified.
  bool trusted = gListComplete;
  for (uint s = 0u; s < 2u; ++s) {
    bitsAt[s] = 4u * (s * P + pixel);
    kept[s] = s < S ? ds[4u * S * P + s * P + pixel] : 0u;
    if (s < S && kind != 0u && kept[s] == kDynInvalid) trusted = false;
    inRef[s] = kind == 0u ? staticRuleInside(0, tp[1]) : (s < S && trusted && dynBit(bitsAt[s], 0u));
    inCur[s] = dynamicRuleInside(0, 0, inRef[s], rule);
    newBits[s] = uvec4(inCur[s] ? 1u : 0u, 0u, 0u, 0u);
  }
  bool inAll = dynCombine(inCur[0], inCur[1]);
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
    int firstCur = -1;
    for (uint k = i; k < end; ++k) {
      uint s;
      uint c = dynFrameClass(list[k], s);
      if (c == kDynSkip) continue;
      int w = fragmentFrontFacing(list[k]) ? 1 : -1;
      if (c != 1u) {  // in S_r (Alg. 8.13 lines 6-9)
        wr[s] += w;
        totalR[s] += w;
        hasRef[s] = true;
        hasRefOnly[s] = hasRefOnly[s] || c == 0u;
      }
      if (c != 0u) {  // in S_t (lines 10-17)
        wc[s] += w;
        totalC[s] += w;
        hasCur[s] = true;
        if (firstCur < 0) firstCur = int(k);
      }
    }
    i = end;
    bool before = inAll;
    for (uint s = 0u; s < S; ++s) {
      if (!hasCur[s] && !hasRef[s]) continue;
      bool classBefore = inCur[s];
      if (hasRef[s]) {
        bool prevRef = inRef[s];
        ++rk[s];  // pr.class := BC_r[++pr.count]
        if (kind == 0u) inRef[s] = staticRuleInside(wr[s], tp[1]);
        else if (rk[s] > kDynMaxGroups || rk[s] > kept[s]) trusted = false;
        else inRef[s] = dynBit(bitsAt[s], rk[s]);
        // Homogeneous rule: a trimmed-off part (not on the reference border) was moved.
        if (rule == 4u && hasRefOnly[s] && prevRef == inRef[s]) flags |= kTrimFlagViolation;
      }
      inCur[s] = dynamicRuleInside(wc[s], wr[s], inRef[s], rule);  // CL_a
      if (hasCur[s]) {
        ++nc[s];
        if (nc[s] > kDynMaxGroups) newOverflow[s] = true;
        else if (inCur[s]) newBits[s][nc[s] >> 5] |= 1u << (nc[s] & 31u);
      } else if (rule == 4u && inCur[s] != classBefore) {
        flags |= kTrimFlagViolation;  // the class changes where no current surface passes
      }
    }
    inAll = dynCombine(inCur[0], inCur[1]);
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
    if (kind != 0u && kept[s] != kDynInvalid && rk[s] != kept[s]) trusted = false;  // bookkeeping lost
    if (gListComplete && (totalC[s] != 0 || totalR[s] != 0)) flags |= kTrimFlagOpen;
  }
  if (!trusted) flags |= kTrimFlagOverflow;
  // A new reference frame keeps its classification (Alg. 8.11 lines 2-5), once.
  if (kind != 1u)
    for (uint s = 0u; s < S; ++s) {
      bool ok = trusted && !newOverflow[s];
      for (uint k = 0u; k < 4u; ++k) ds[bitsAt[s] + k] = ok ? newBits[s][k] : 0u;
      ds[4u * S * P + s * P + pixel] = ok ? nc[s] : kDynInvalid;
    }
  picks[pixel] = uvec2(pick, flags);

  if ((flags & kTrimFlagOverflow) != 0u) return vec4(1.0, 0.0, 1.0, 1.0);
  if ((flags & kTrimFlagViolation) != 0u) return vec4(1.0, 1.0, 0.0, 1.0);
  if (pick == kTrimPickCap) return vec4(uintBitsToFloat(tp[8]), uintBitsToFloat(tp[9]), uintBitsToFloat(tp[10]), 1.0);
  if (pickIndex >= 0) return vec4(fragmentColor(list[pickIndex]).rgb, 1.0);
  return vec4(rp.background.rgb, 1.0);
}

#endif
