#version 460
// Per-pixel step `trim_step_init_dual` of the trim variants (passes/peel/peel_table.cpp lists
// which variants run it; shaders/include/trim_step_common.glsl says what a pixel computes).
#extension GL_GOOGLE_include_directive : require
#include "trim_step_common.glsl"

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  bool worked = false, more = false;
  // After the initial pass: pixels with a fragment start. DUAL's back end starts behind the
  // last layer with the pixel's whole signed count; F2B has none (B = kNone).
  TSTATE(p, T_WB) = uint(int(TSTATE(p, T_TF)) - int(TSTATE(p, T_TB)));
  more = TSTATE(p, T_F) != kNone;
  countPeelProgress(worked, more, params.iteration, params.maxIterations);
}
