// The dynamic trim rules and their walk over one depth group (thesis 8.1.1 "Dynamic Rules",
// 8.1.2, Alg. 8.11-8.13, CSG Alg. 8.14): the one GLSL definition that both the trimdyn
// resolve of every capture (shaders/include/trim_dynamic.glsl, a whole sorted list per
// pixel) and the peeling variants (shaders/trim/trimdyn_*, one depth layer per iteration,
// passes/peel/variants/trimdyn.cpp) run. The CPU reference is passes/trim/dyn_reference.cpp
// (separate code).
//
// The includer defines where the words live before including this file:
//   DYN_TP(i): the parameter words of passes/trim/dyn_trim.cpp packDynTrimParams (the
//     resolve: its binding; the peeling passes: the copy at the start of fillWords);
//   DYN_DS(i): the dynamic trim state (bit vectors PC_r, group counts, frame.class per
//     triangle; layout in trim_dynamic.glsl's header).
#ifndef STRATA_TRIM_DYNAMIC_RULES_GLSL
#define STRATA_TRIM_DYNAMIC_RULES_GLSL
#include "fragment.glsl"
#include "trim_rules.glsl"

#if !defined(DYN_TP) || !defined(DYN_DS)
#error "define DYN_TP(i) and DYN_DS(i) before including trim_dynamic_rules.glsl"
#endif

const uint kDynSkip = 3u;  // the reference copy of an unmoved triangle
const uint kDynMaxGroups = 127u;
const uint kDynInvalid = 0xffffffffu;
const uint kTrimFlagViolation = 16u;
const uint kDynRuleHomogeneous = 4u;

// Alg. 8.11 line 1: the dynamic rule on (pc.index, pr.index, pr.class).
bool dynamicRuleInside(int wc, int wr, bool inRef, uint rule) {
  bool changed = wc != wr;
  if (rule == 0u) return inRef || changed;   // constructive OR (additive)
  if (rule == 1u) return inRef && changed;   // constructive AND (intersection)
  if (rule == 2u) return inRef && !changed;  // constructive AND NOT (subtractive)
  return changed ? wc > wr : inRef;          // confluent, homogeneous
}

// frame.class of a fragment and its surface (kDynSkip: not drawn in effect).
uint dynFrameClass(Fragment f, out uint surface) {
  uint o = fragmentObject(f);
  surface = o >> 1;
  if (surface >= DYN_TP(12)) return kDynSkip;
  uint tri = fragmentPrimitive(f) - 1u - DYN_TP(17u + 4u * surface + (o & 1u));
  if (tri >= DYN_TP(16u + 4u * surface)) return kDynSkip;
  bool moved = DYN_DS(DYN_TP(19u + 4u * surface) + tri) == 1u;
  if ((o & 1u) == 0u) return moved ? 1u : 2u;
  return moved ? 0u : kDynSkip;
}

bool dynBit(uint base, uint k) { return ((DYN_DS(base + (k >> 5)) >> (k & 31u)) & 1u) != 0u; }

// The pixel's class from the surfaces' (Alg. 8.14 LOGIC_OP).
bool dynCombine(bool a, bool b) {
  if (DYN_TP(12) < 2u) return a;
  if (DYN_TP(13) == 1u) return a || b;
  if (DYN_TP(13) == 2u) return a && b;
  return a && !b;
}

// The clip plane's window depth at pixel (x, y): the same float operations, in the same
// order, as engine/scene/trim.h clipDepthAt (`precise`: no fused multiply-add).
float dynClipDepth(uint x, uint y) {
  precise float ax = uintBitsToFloat(DYN_TP(5)) * (float(x) + 0.5);
  precise float by = uintBitsToFloat(DYN_TP(6)) * (float(y) + 0.5);
  precise float sxy = ax + by;
  precise float zc = sxy + uintBitsToFloat(DYN_TP(7));
  return zc;
}

// One surface's walk along the ray (Alg. 8.12-8.13): pc.index, pr.index, pr.count (the
// reference groups passed), the current groups passed, pr.class, pc.class, and the new
// reference classes (Alg. 8.11 lines 2-5: kept on frames that start a sequence).
struct DynWalk {
  int wc, wr;
  uint rk, nc;
  bool inRef, inCur, newOverflow;
  uvec4 newBits;
};

// In front of every fragment. `present`: the surface exists (s < surfaces); `trusted`: the
// kept bit vector can be read; `bitsAt`: its first word in DYN_DS.
DynWalk dynWalkStart(bool present, uint kind, bool trusted, uint bitsAt, uint rule) {
  DynWalk w;
  w.wc = 0;
  w.wr = 0;
  w.rk = 0u;
  w.nc = 0u;
  w.newOverflow = false;
  w.inRef = kind == 0u ? staticRuleInside(0, DYN_TP(1)) : (present && trusted && dynBit(bitsAt, 0u));
  w.inCur = dynamicRuleInside(0, 0, w.inRef, rule);
  w.newBits = uvec4(w.inCur ? 1u : 0u, 0u, 0u, 0u);
  return w;
}

// One depth group of the merged list (coplanar fragments are one crossing) for one
// surface: dwc / dwr the sums of +-1 over its S_t / S_r fragments in the group (Alg. 8.12,
// ADD blending), hasCur / hasRef whether it holds any, hasRefOnly whether it holds a
// reference-only (frame.class 0) fragment. `kept`: the reference groups the kept bit vector
// holds. Clears `trusted` when the bookkeeping is lost; raises the homogeneous rule's
// violation flag.
void dynWalkGroup(inout DynWalk w, int dwc, int dwr, bool hasCur, bool hasRef, bool hasRefOnly, uint kind,
                  uint kept, uint bitsAt, uint rule, inout bool trusted, inout uint flags) {
  if (!hasCur && !hasRef) return;
  w.wc += dwc;
  w.wr += dwr;
  bool classBefore = w.inCur;
  if (hasRef) {  // Alg. 8.13 lines 6-9
    bool prevRef = w.inRef;
    ++w.rk;  // pr.class := BC_r[++pr.count]
    if (kind == 0u) w.inRef = staticRuleInside(w.wr, DYN_TP(1));
    else if (w.rk > kDynMaxGroups || w.rk > kept) trusted = false;
    else w.inRef = dynBit(bitsAt, w.rk);
    // Homogeneous rule: a trimmed-off part (not on the reference border) was moved.
    if (rule == kDynRuleHomogeneous && hasRefOnly && prevRef == w.inRef) flags |= kTrimFlagViolation;
  }
  w.inCur = dynamicRuleInside(w.wc, w.wr, w.inRef, rule);  // CL_a (lines 10-17)
  if (hasCur) {
    ++w.nc;
    if (w.nc > kDynMaxGroups) w.newOverflow = true;
    else if (w.inCur) w.newBits[w.nc >> 5] |= 1u << (w.nc & 31u);
  } else if (rule == kDynRuleHomogeneous && w.inCur != classBefore) {
    flags |= kTrimFlagViolation;  // the class changes where no current surface passes
  }
}

// The same group walked from behind (DUAL's back end, frames of a sequence only: kind 1):
// `w` holds the surface's state behind the group (at the far end: the whole counts and
// pr.count = the kept group count) and becomes the state in front of it. The classes on
// both sides are the rule's on (wc, wr, pr.class), so they equal the front walk's; the new
// reference classes are not kept (a frame of a sequence keeps none). w.inCur is then the
// class in front of the group; the homogeneous rule's violations are raised as dynWalkGroup's.
void dynWalkGroupBack(inout DynWalk w, int dwc, int dwr, bool hasCur, bool hasRef, bool hasRefOnly, uint bitsAt,
                      uint rule, inout bool trusted, inout uint flags) {
  if (!hasCur && !hasRef) return;
  bool classBehind = w.inCur, refBehind = w.inRef;
  w.wc -= dwc;
  w.wr -= dwr;
  if (hasRef) {
    if (w.rk == 0u) trusted = false;  // more reference groups than were kept
    else {
      --w.rk;
      w.inRef = dynBit(bitsAt, w.rk);
    }
    if (rule == kDynRuleHomogeneous && hasRefOnly && refBehind == w.inRef) flags |= kTrimFlagViolation;
  }
  w.inCur = dynamicRuleInside(w.wc, w.wr, w.inRef, rule);
  if (!hasCur && rule == kDynRuleHomogeneous && w.inCur != classBehind) flags |= kTrimFlagViolation;
}

// After the last group: every kept reference group must have been passed.
bool dynWalkConsistent(DynWalk w, uint kind, uint kept) { return kind == 0u || kept == kDynInvalid || w.rk == kept; }

#endif
