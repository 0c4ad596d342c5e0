#version 460
// Per-pixel step `trimdyn_step_init_dual` of trimdyn_dual (as trimdyn_step_init.comp, and
// on a frame of a sequence the back end's start behind the farthest layer: the whole
// counts and pr.count = the kept group count; other frames walk front to back only, B =
// kNone). Of the dynamic-rule trim variants (passes/peel/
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
  // DUAL: the back end starts behind the farthest layer on a frame of a sequence.
  TSTATE(p, D_CAND) = 0u;
  if (kind == 1u && trusted && TSTATE(p, T_F) != kNone) {
    DynWalk bw[2];
    for (uint s = 0u; s < 2u; ++s) {
      BSTATE(p, s, D_WCB) = DSTATE(p, s, D_TOTC);
      BSTATE(p, s, D_WRB) = DSTATE(p, s, D_TOTR);
      BSTATE(p, s, D_RKB) = dynKept(p, s);
      bw[s] = loadBack(p, s);
    }
    bool far = dynCombine(bw[0].inCur, bw[1].inCur);
    TSTATE(p, D_BWALK) = (far ? kBackInAll : 0u) | (far ? kBackFarClass : 0u);
  } else {
    TSTATE(p, T_B) = kNone;
  }
  TSTATE(p, T_PICK) = kTrimPickNone;
  TSTATE(p, T_PICKZ) = 0u;
  dynClearLayer(p);
  bool more = TSTATE(p, T_F) != kNone;
  if (!more) dynFinish(p, true);
  countPeelProgress(false, more, params.iteration, params.maxIterations);
}
