#version 460
// Per-pixel step `trim_step_walk` of the trim variants (passes/peel/peel_table.cpp lists
// which variants run it; shaders/include/trim_step_common.glsl says what a pixel computes).
#extension GL_GOOGLE_include_directive : require
#include "trim_step_common.glsl"

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  bool worked = false, more = false;
  // trim_f2b (B = kNone: one layer per iteration, front to back) and trim_dual (8.1.2: a
  // front and a back layer per iteration) after each layer pass.
  uint F = TSTATE(p, T_F);
  if (F != kNone) {
    worked = true;
    uint B = TSTATE(p, T_B);
    bool back = B != kNone && B > F;
    uint r = frontLayer(p, F);
    if (r != kDone && back && backLayer(p, B)) {
      // The back end passed the near plane: every layer of the walk is counted, and w
      // behind B is w(zc).
      finishFromBack(p, tInt(p, T_WB), 0);
    } else if (r == kAdvance) {
      uint nextF = TSTATE(p, T_NEXTF);
      if (B == kNone) {
        if (nextF == kNone) finishWalk(p, tInt(p, T_WF));
        else {
          TSTATE(p, T_F) = nextF;
          more = true;
        }
      } else if (nextF == kNone) {  // the two ends met
        int wf = tInt(p, T_WF);
        finishFromBack(p, wf, TSTATE(p, T_WFARSET) != 0u ? tInt(p, T_WFAR) : wf);
      } else {
        TSTATE(p, T_F) = nextF;
        TSTATE(p, T_B) = TSTATE(p, T_NEXTB);  // = nextF: one layer left, the back end rests
        more = true;
      }
    }
    clearLayerWords(p);
  }
  countPeelProgress(worked, more, params.iteration, params.maxIterations);
}
