#version 460
// Per-pixel step `peel_step_ll` of the peeling family (passes/peel/peel_table.cpp lists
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
  // F2B-LL / -FP / -KB: the layer of this iteration is finished in one go.
  uint n = STATE(p, W_CNTF);
  if (n > 0u) {
    if (kComposite != 0u) takeList(p, 0u, false);
    STATE(p, W_LAST) = STATE(p, W_NEXTF);
    STATE(p, W_STARTED) = 1u;
    STATE(p, W_CNTF) = 0u;
    worked = more = true;
  }
  finishStep(p, worked, more);
}
