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
// Parameter words tp (passes/trim/dyn_trim.cpp packDynTrimParams):
//   tp[0] dynamic rule (0 constructive OR, 1 AND, 2 AND-NOT, 3 confluent, 4 homogeneous),
//   tp[1] static rule of the first frame, tp[2] frame kind (0: the first frame S_0 (the
//   reference classes by the static rule, kept), 1: a frame of the sequence (the kept bit
//   vector), 2: a new reference frame (the kept bit vector; this frame's classes kept)),
//   tp[3] clip mode, tp[4] cap, tp[5..7] plane depth a, b, c, tp[8..11] cap colour,
//   tp[12] triangles per frame, tp[13] primitive base of object 0, tp[14] of object 1,
//   tp[15] pixels.
// ds: [4 words per pixel: the bit vector PC_r][1 word per pixel: its group count, or
// kDynInvalid][1 word per triangle: frame class 2 / 1].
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

uint dynFrameClass(Fragment f) {
  uint o = fragmentObject(f);
  if (o > 1u) return kDynSkip;
  uint tri = fragmentPrimitive(f) - 1u - tp[13u + o];
  if (tri >= tp[12]) return kDynSkip;
  bool moved = ds[5u * tp[15] + tri] == 1u;
  if (o == 0u) return moved ? 1u : 2u;
  return moved ? 0u : kDynSkip;
}

bool dynBit(uint base, uint k) { return ((ds[base + (k >> 5)] >> (k & 31u)) & 1u) != 0u; }

vec4 applyEffect(uint n, uint stored) {
  const uint rule = tp[0], kind = tp[2], clipMode = tp[3];
  const bool cap = tp[4] != 0u;
  const uint bitsBase = 4u * pixel, countAt = 4u * tp[15] + pixel;
  const uint keptCount = ds[countAt];
  uint flags = 0u;

  precise float ax = uintBitsToFloat(tp[5]) * (float(pixel % rp.width) + 0.5);
  precise float by = uintBitsToFloat(tp[6]) * (float(pixel / rp.width) + 0.5);
  precise float sxy = ax + by;
  precise float zc = sxy + uintBitsToFloat(tp[7]);
  bool planeOnRay = clipMode != 0u && zc >= 0.0 && zc <= 1.0;

  // Without a whole list (or a kept bit vector) no gap can be classified.
  bool trusted = gListComplete && (kind == 0u || keptCount != kDynInvalid);
  int wc = 0, wr = 0;  // pc.index, pr.index (Alg. 8.12: ADD blending of +-1 per fragment)
  uint rk = 0u, nc = 0u;  // reference groups passed (pr.count), current groups passed
  bool inRef = kind == 0u ? staticRuleInside(0, tp[1]) : (trusted && dynBit(bitsBase, 0u));
  bool inCur = dynamicRuleInside(0, 0, inRef, rule);  // pc.class
  uvec4 newBits = uvec4(inCur ? 1u : 0u, 0u, 0u, 0u);
  bool newOverflow = false;
  uint pick = kTrimPickNone;
  int pickIndex = -1;
  bool found = false, pastPlane = false, capChecked = clipMode != 1u;
  int totalC = 0, totalR = 0;

  uint i = 0u;
  while (i < n) {
    // One depth group (coplanar fragments are one crossing).
    uint end = i + 1u;
    while (end < n && list[end].x == list[i].x) ++end;
    float depth = fragmentDepth(list[i]);
    // Near plane: the class at the plane is the one in front of the first group behind it.
    if (!capChecked && depth > zc) {
      capChecked = true;
      if (cap && inCur && planeOnRay && !found) {
        pick = kTrimPickCap;
        found = true;
      }
    }
    if (clipMode == 2u && !pastPlane && !(depth < zc)) {
      pastPlane = true;
      if (cap && inCur && planeOnRay && !found) {
        pick = kTrimPickCap;
        found = true;
      }
    }
    bool hasCur = false, hasRef = false, hasRefOnly = false;
    int firstCur = -1;
    for (uint k = i; k < end; ++k) {
      uint c = dynFrameClass(list[k]);
      if (c == kDynSkip) continue;
      int s = fragmentFrontFacing(list[k]) ? 1 : -1;
      if (c != 1u) {  // in S_r (Alg. 8.13 lines 6-9)
        wr += s;
        totalR += s;
        hasRef = true;
        hasRefOnly = hasRefOnly || c == 0u;
      }
      if (c != 0u) {  // in S_t (lines 10-17)
        wc += s;
        totalC += s;
        hasCur = true;
        if (firstCur < 0) firstCur = int(k);
      }
    }
    i = end;
    if (!hasCur && !hasRef) continue;
    bool before = inCur;
    if (hasRef) {
      bool prevRef = inRef;
      ++rk;  // pr.class := BC_r[++pr.count]
      if (kind == 0u) inRef = staticRuleInside(wr, tp[1]);
      else if (rk > kDynMaxGroups || rk > keptCount) trusted = false;
      else inRef = dynBit(bitsBase, rk);
      // Homogeneous rule: a trimmed-off part (not on the reference border) was moved.
      if (rule == 4u && hasRefOnly && prevRef == inRef) flags |= kTrimFlagViolation;
    }
    inCur = dynamicRuleInside(wc, wr, inRef, rule);  // CL_a
    if (hasCur) {
      ++nc;
      if (nc > kDynMaxGroups) newOverflow = true;
      else if (inCur) newBits[nc >> 5] |= 1u << (nc & 31u);
      bool candidate = (clipMode != 1u || depth > zc) && (clipMode != 2u || depth < zc);
      if (candidate && !found && inCur != before) {  // CL_a != CL_b: the trim
        pick = fragmentPrimitive(list[firstCur]);
        pickIndex = firstCur;
        found = true;
      }
    } else if (rule == 4u && inCur != before) {
      flags |= kTrimFlagViolation;  // the class changes where no current surface passes
    }
  }
  if (!capChecked && cap && inCur && planeOnRay && !found) {
    pick = kTrimPickCap;  // the plane lies behind every fragment
    found = true;
  }
  if (clipMode == 2u && !pastPlane && cap && inCur && planeOnRay && !found) pick = kTrimPickCap;
  if (kind != 0u && keptCount != kDynInvalid && rk != keptCount) trusted = false;  // bookkeeping lost
  if (gListComplete && (totalC != 0 || totalR != 0)) flags |= kTrimFlagOpen;
  if (!trusted) flags |= kTrimFlagOverflow;
  // A new reference frame keeps its classification (Alg. 8.11 lines 2-5), once.
  if (kind != 1u) {
    bool ok = trusted && !newOverflow;
    for (uint k = 0u; k < 4u; ++k) ds[bitsBase + k] = ok ? newBits[k] : 0u;
    ds[countAt] = ok ? nc : kDynInvalid;
  }
  picks[pixel] = uvec2(pick, flags);

  if ((flags & kTrimFlagOverflow) != 0u) return vec4(1.0, 0.0, 1.0, 1.0);
  if ((flags & kTrimFlagViolation) != 0u) return vec4(1.0, 1.0, 0.0, 1.0);
  if (pick == kTrimPickCap) return vec4(uintBitsToFloat(tp[8]), uintBitsToFloat(tp[9]), uintBitsToFloat(tp[10]), 1.0);
  if (pickIndex >= 0) return vec4(fragmentColor(list[pickIndex]).rgb, 1.0);
  return vec4(rp.background.rgb, 1.0);
}

#endif
