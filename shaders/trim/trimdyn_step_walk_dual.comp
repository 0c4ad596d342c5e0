#version 460
// Per-pixel step `trimdyn_step_walk_dual` of trimdyn_dual (passes/peel/peel_table.cpp;
// shaders/include/trimdyn_step_common.glsl): the front walk at layer F as trimdyn_f2b's,
// and on a frame of a sequence (B != kNone) the back end at layer B, walked from behind
// (DUAL, 2.4.2: two layers per iteration). The pixel ends when the front walk has its
// answer, when the back end reaches a near plane (every layer behind it walked), or when
// the ends meet (the back end's nearest boundary is the answer).
#extension GL_GOOGLE_include_directive : require
#include "trimdyn_step_common.glsl"

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  bool worked = false, more = false;
  uint F = TSTATE(p, T_F);
  if (F != kNone) {
    worked = true;
    uint B = TSTATE(p, T_B);
    bool dual = B != kNone, back = dual && B > F;
    bool settled = dynFrontLayer(p, F);
    uint nextF = TSTATE(p, T_NEXTF);
    if (settled) dynFinish(p, false);
    else if (back && dynBackLayer(p, B)) dynFinishFromBack(p, false);
    else if (!dual) {
      if (nextF == kNone) dynFinish(p, true);
      else {
        TSTATE(p, T_F) = nextF;
        more = true;
      }
    } else if (nextF == kNone) {
      dynFinishFromBack(p, true);  // the ends met
    } else {
      TSTATE(p, T_F) = nextF;
      TSTATE(p, T_B) = TSTATE(p, T_NEXTB);  // = nextF: one layer left, the back end rests
      more = true;
    }
    dynClearLayer(p);
  }
  countPeelProgress(worked, more, params.iteration, params.maxIterations);
}
