#version 460
// Per-pixel step `peel_step_dual_ll` of the peeling family (passes/peel/peel_table.cpp lists
// which variants run it; shaders/include/peel_step_common.glsl has what every step shares).
#extension GL_GOOGLE_include_directive : require
#include "peel_step_common.glsl"

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  // Composite mode: the pool holds one iteration's layer at a time (takeList empties the
  // lists); the next iteration appends from the start again. No invocation of this step
  // appends (composite mode gathers, it does not append), so resetting here is race-free.
  if (kComposite != 0u && p == 0u) {
    sharedCounters[0] = 0u;
    sharedCounters[1] = 0u;
    sharedCounters[2] = 0u;
  }
  bool worked = false, more = false;
  // DUAL, DUAL-LL, DUAL-FP: both ends peeled; the next min-max pair replaces them (one layer
  // left: B = F, the back end rests).
  uint F = STATE(p, W_F);
  if (F != kNone) {
    uint B = STATE(p, W_B);
    if (kComposite != 0u) takeList(p, B > F ? B : kNone, true);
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
