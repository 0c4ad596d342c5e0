#version 460
// Per-pixel step `peel_step_init` of the peeling family (passes/peel/peel_table.cpp lists
// which variants run it; shaders/include/peel_step_common.glsl has what every step shares).
#extension GL_GOOGLE_include_directive : require
#include "peel_step_common.glsl"

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  bool worked = false, more = false;
  // After the initial pass: pixels with a fragment start peeling.
  more = STATE(p, W_F) != kNone;
  finishStep(p, worked, more);
}
