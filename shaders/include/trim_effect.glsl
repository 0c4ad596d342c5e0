// Trim rendering, CSG and collision of closed (possibly self-crossing) surfaces on a pixel's
// sorted list (thesis 8.1.2, 5.1.3, 7.2, 8.3): EFFECT_TRIM, EFFECT_CSG and EFFECT_COLLIDE
// share this walk; what differs is in the parameter words (passes/trim/trim_setup.h):
//   tp[0] mode (0 trim, 1 CSG, 2 collide), tp[1] operands, tp[2] code length,
//   tp[3] clip mode (0 none, 1 near part cut, 2 far part cut), tp[4] cap,
//   tp[5..7] window-space plane depth zc = a x' + b y' + c, tp[8..11] cap colour,
//   tp[12] ghost alpha, tp[13] objects; tp[16 + o] rule of operand o; tp[32 + k] postfix
//   code; tp[96 + object] the operand the object's fragments count into.
// Per pixel: w per operand (front-facing fragments +1, back-facing -1, sect. 2.1), the
// in/out state of each gap (static rule, 8.1.1, then the CSG expression), and the pick:
// the nearest fragment whose two sides classify differently. With clipping (Alg. 8.9 with
// p.depth = C.z) w is first summed over the fragments in front of the plane; with capping
// the cap is shown where the plane's point is interior (Fig. 8.14). The pick goes to
// picks[pixel] (engine/scene/trim.h); the CPU reference (passes/trim/trim_reference.cpp)
// computes the same without this code. Fragments at one exact depth are one crossing (a
// coplanar group is classified behind its last fragment; the pick is its first).
#ifndef STRATA_TRIM_EFFECT_GLSL
#define STRATA_TRIM_EFFECT_GLSL
#include "trim_rules.glsl"

const uint kTrimMaxOps = 16u;
const uint kTpRules = 16u, kTpCode = 32u, kTpObjects = 96u;
const uint kNoOperand = 0xffffffffu;

uint trimOperand(Fragment f) {
  uint o = fragmentObject(f);
  return o < tp[13] ? tp[kTpObjects + o] : kNoOperand;
}

// The CSG expression on the operands' in/out states: a bit stack (depth <= 32).
bool trimClassify(int w[kTrimMaxOps]) {
  uint stack = 0u, sp = 0u;
  for (uint k = 0u; k < tp[2]; ++k) {
    uint ins = tp[kTpCode + k];
    uint op = ins >> 24, arity = (ins >> 16) & 0xffu, o = ins & 0xffffu;
    if (op == 0u) {
      if (staticRuleInside(w[o], tp[kTpRules + o])) stack |= 1u << sp;
      ++sp;
      continue;
    }
    uint first = sp - arity;
    bool v = ((stack >> first) & 1u) != 0u;
    uint rest = ((1u << (arity - 1u)) - 1u) << (first + 1u);
    bool anyRest = (stack & rest) != 0u, allRest = (stack & rest) == rest;
    if (op == 1u) v = v || anyRest;       // union
    else if (op == 2u) v = v && allRest;  // intersection
    else v = v && !anyRest;               // difference: the first minus the others
    stack &= (1u << first) - 1u;
    if (v) stack |= 1u << first;
    sp = first + 1u;
  }
  return sp > 0u && ((stack >> (sp - 1u)) & 1u) != 0u;
}

uint trimInsideMask(int w[kTrimMaxOps]) {
  uint m = 0u;
  for (uint o = 0u; o < tp[1]; ++o)
    if (staticRuleInside(w[o], tp[kTpRules + o])) m |= 1u << o;
  return m;
}

// Collide: bit b (b - 1) / 2 + a of the 64 pair bits for every pair a < b inside at once.
uvec2 trimPairsOf(uint mask) {
  uvec2 bits = uvec2(0u);
  for (uint b = 1u; b < tp[1]; ++b)
    for (uint a = 0u; a < b; ++a)
      if (((mask >> a) & 1u) != 0u && ((mask >> b) & 1u) != 0u) {
        uint i = b * (b - 1u) / 2u + a;
        if (i < 32u) bits.x |= 1u << i;
        else bits.y |= 1u << (i - 32u);
      }
  return bits;
}

vec4 applyEffect(uint n, uint stored) {
  const uint mode = tp[0], clipMode = tp[3];
  const bool cap = tp[4] != 0u, collide = mode == 2u;
  int w[kTrimMaxOps];
  int total[kTrimMaxOps];
  for (uint o = 0u; o < kTrimMaxOps; ++o) {
    w[o] = 0;
    total[o] = 0;
  }
  uint flags = 0u;
  // Open surface: some operand's w does not return to 0 at the far end (only a whole list says).
  for (uint i = 0u; i < n; ++i) {
    uint o = trimOperand(list[i]);
    if (o != kNoOperand) total[o] += fragmentFrontFacing(list[i]) ? 1 : -1;
  }
  if (gListComplete)
    for (uint o = 0u; o < tp[1]; ++o)
      if (total[o] != 0) flags |= kTrimFlagOpen;

  // The plane's depth at this pixel's centre, as the CPU computes it (no contraction).
  uvec2 xy = uvec2(pixel % rp.width, pixel / rp.width);
  precise float ax = uintBitsToFloat(tp[5]) * (float(xy.x) + 0.5);
  precise float by = uintBitsToFloat(tp[6]) * (float(xy.y) + 0.5);
  precise float sxy = ax + by;
  precise float zc = sxy + uintBitsToFloat(tp[7]);
  bool planeOnRay = clipMode != 0u && zc >= 0.0 && zc <= 1.0;

  uint i = 0u;
  if (clipMode == 1u) {
    // Alg. 8.9 with p.depth = C.z: w at the plane.
    for (; i < n && fragmentDepth(list[i]) <= zc; ++i) {
      uint o = trimOperand(list[i]);
      if (o != kNoOperand) w[o] += fragmentFrontFacing(list[i]) ? 1 : -1;
    }
  }
  const uint start = i;
  bool inside = collide ? false : trimClassify(w);
  uint mask = collide ? trimInsideMask(w) : 0u;
  uvec2 pairBits = uvec2(0u);
  uint pick = kTrimPickNone;
  int pickIndex = -1;
  bool found = false, atPlane = false;
  if (collide && bitCount(mask) >= 2) {
    pick = kTrimPickCap;
    pairBits |= trimPairsOf(mask);
    found = true;
  } else if (!collide && clipMode == 1u && cap && inside && planeOnRay) {
    pick = kTrimPickCap;
    found = true;
  }
  // A coplanar group (one depth) is one crossing: classified behind its last fragment, the
  // pick its first operand fragment (lowest primitive id).
  int groupFirst = -1;
  for (; i < n && (collide || !found); ++i) {
    if (clipMode == 2u && !(fragmentDepth(list[i]) < zc)) {
      atPlane = true;
      break;
    }
    uint o = trimOperand(list[i]);
    if (o != kNoOperand) {
      w[o] += fragmentFrontFacing(list[i]) ? 1 : -1;
      if (groupFirst < 0) groupFirst = int(i);
    }
    if (i + 1u < n && list[i + 1u].x == list[i].x) continue;
    // The last group of a list that is not whole may go on past it: not decided here.
    if (i + 1u == n && !gListComplete) break;
    int first = groupFirst;
    groupFirst = -1;
    if (first < 0) continue;
    if (collide) {
      mask = trimInsideMask(w);
      if (bitCount(mask) >= 2) {
        pairBits |= trimPairsOf(mask);
        if (!found) {
          pick = fragmentPrimitive(list[first]);
          pickIndex = first;
          found = true;
        }
      }
    } else {
      bool now = trimClassify(w);
      if (now != inside) {
        pick = fragmentPrimitive(list[first]);
        pickIndex = first;
        found = true;
      }
      inside = now;
    }
  }
  if (!collide && !found && clipMode == 2u && cap && inside && planeOnRay) pick = kTrimPickCap;
  if (pairBits != uvec2(0u)) flags |= kTrimFlagCollide;
  // A list that is not whole is trusted only where the answer lies inside what it holds
  // (the nearest fragments): a pick found, or the far plane reached; collide needs the ray.
  bool decided = collide ? atPlane : (found || atPlane);
  if (!gListComplete && !(gListNearest && decided)) flags |= kTrimFlagOverflow;
  picks[pixel] = uvec2(pick, flags);
  if (collide) pairs[pixel] = pairBits;

  if ((flags & kTrimFlagOverflow) != 0u) return vec4(1.0, 0.0, 1.0, 1.0);  // flagged, counted by the caller
  if (collide) {
    vec3 c = rp.background.rgb;
    for (uint k = start; k < n; ++k) {
      if (trimOperand(list[k]) == kNoOperand) continue;
      if (clipMode == 2u && !(fragmentDepth(list[k]) < zc)) break;
      c = fragmentColor(list[k]).rgb;
      break;
    }
    if ((flags & kTrimFlagCollide) != 0u) c = 0.5 * c + vec3(0.5, 0.0, 0.0);
    return vec4(c, 1.0);
  }
  vec3 base = rp.background.rgb;
  if (pick == kTrimPickCap) base = vec3(uintBitsToFloat(tp[8]), uintBitsToFloat(tp[9]), uintBitsToFloat(tp[10]));
  else if (pickIndex >= 0) base = fragmentColor(list[pickIndex]).rgb;
  float ghost = uintBitsToFloat(tp[12]);
  if (ghost <= 0.0) return vec4(base, 1.0);
  // The trimmed-away surface in front of the one shown, as a veil.
  vec3 c = vec3(0.0);
  float t = 1.0;
  uint end = pickIndex >= 0 ? uint(pickIndex) : n;
  if (pick != kTrimPickCap || clipMode == 2u)
    for (uint k = start; k < end; ++k) {
      if (trimOperand(list[k]) == kNoOperand) continue;
      if (clipMode == 2u && !(fragmentDepth(list[k]) < zc)) break;
      c += t * ghost * fragmentColor(list[k]).rgb;
      t *= 1.0 - ghost;
    }
  return vec4(c + t * base, 1.0);
}

#endif
