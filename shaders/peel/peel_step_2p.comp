#version 460
// Per-pixel step `peel_step_2p` of the peeling family (passes/peel/peel_table.cpp lists
// which variants run it; shaders/include/peel_step_common.glsl has what every step shares).
#extension GL_GOOGLE_include_directive : require
#include "peel_step_common.glsl"

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  bool worked = false, more = false;
  // F2B-2P (Alg. 6.3): as F2B-3P, but the next layer comes from the extraction pass.
  if (STATE(p, W_F) != kNone) {
    if (takeFrontPair(p)) STATE(p, W_F) = STATE(p, W_NEXTF);
    STATE(p, W_NEXTF) = kNone;
    worked = true;
    more = STATE(p, W_F) != kNone;
  }
  finishStep(p, worked, more);
}
