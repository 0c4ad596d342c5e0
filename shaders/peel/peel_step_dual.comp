#version 460
// Per-pixel step `peel_step_dual` of the peeling family (passes/peel/peel_table.cpp lists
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
    if (STATE(p, W_CLAIMF) != 0u) keep(p, 0u, false);
    if (B > F && STATE(p, W_CLAIMB) != 0u) keep(p, 1u, true);
    clearSlot(p, 0u);
    clearSlot(p, 1u);
    STATE(p, W_CLAIMF) = 0u;
    STATE(p, W_CLAIMB) = 0u;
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
