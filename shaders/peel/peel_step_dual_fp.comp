#version 460
// Per-pixel step `peel_step_dual_fp` of the peeling family (passes/peel/peel_table.cpp lists
// which variants run it; shaders/include/peel_step_common.glsl has what every step shares).
#extension GL_GOOGLE_include_directive : require
#include "peel_step_common.glsl"

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  bool worked = false, more = false;
  // DUAL, DUAL-LL, DUAL-FP: both ends peeled; the next min-max pair replaces them (one layer
  // left: B = F, the back end rests).
  uint F = STATE(p, W_F);
  if (F != kNone) {
    uint B = STATE(p, W_B);
    uint nf = min(STATE(p, W_CNTF), kArrayLength), nb = min(STATE(p, W_CNTB), kArrayLength);
    for (uint i = 0u; i < nf; ++i) keep(p, i, false);
    for (uint i = 0u; i < nb; ++i) keep(p, kArrayLength + i, true);
    STATE(p, W_CNTF) = 0u;
    STATE(p, W_CNTB) = 0u;
    uint nextF = STATE(p, W_NEXTF), nextB = STATE(p, W_NEXTB);
    STATE(p, W_F) = nextF;
    STATE(p, W_B) = nextF == kNone ? 0u : nextB;
    STATE(p, W_NEXTF) = kNone;
    STATE(p, W_NEXTB) = 0u;
    worked = true;
    more = nextF != kNone;
  }
  finishStep(p, worked, more);
}
