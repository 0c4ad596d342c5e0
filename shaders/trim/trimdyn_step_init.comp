#version 460
// Per-pixel step `trimdyn_step_init` of the dynamic-rule trim variants (passes/peel/
// peel_table.cpp; shaders/include/trimdyn_step_common.glsl says what a pixel computes):
// the walk's start in front of every fragment (Alg. 8.11: pr.class from the kept bit
// vector's first bit, or from the static rule on the first frame), the open flag from the
// whole counts; a pixel without fragments has its answer now.
#extension GL_GOOGLE_include_directive : require
#include "trimdyn_step_common.glsl"

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  const uint rule = DYN_TP(0), kind = DYN_TP(2), clipMode = DYN_TP(3), S = DYN_TP(12);
  TSTATE(p, D_ZC) = floatBitsToUint(dynClipDepth(p % params.width, p / params.width));
  bool trusted = true;
  DynWalk sw[2];
  uint flags = 0u;
  for (uint s = 0u; s < 2u; ++s) {
    uint kept = dynKept(p, s);
    if (s < S && kind != 0u && kept == kDynInvalid) trusted = false;
    sw[s] = dynWalkStart(s < S, kind, trusted, dynBitsAt(p, s), rule);
    storeWalk(p, s, sw[s]);
    if (s < S && (DSTATE(p, s, D_TOTC) != 0u || DSTATE(p, s, D_TOTR) != 0u)) flags |= kTrimFlagOpen;
  }
  TSTATE(p, D_TRUSTED) = trusted ? 1u : 0u;
  TSTATE(p, D_FLAGS) = flags;
  TSTATE(p, D_WALK) = (dynCombine(sw[0].inCur, sw[1].inCur) ? kWalkInAll : 0u) | (clipMode != 1u ? kWalkNearPassed : 0u);
  TSTATE(p, T_PICK) = kTrimPickNone;
  TSTATE(p, T_PICKZ) = 0u;
  dynClearLayer(p);
  bool more = TSTATE(p, T_F) != kNone;
  if (!more) dynFinish(p, true);
  countPeelProgress(false, more, params.iteration, params.maxIterations);
}
