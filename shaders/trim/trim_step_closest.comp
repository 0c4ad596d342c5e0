#version 460
// Per-pixel step `trim_step_closest` of the trim variants (passes/peel/peel_table.cpp lists
// which variants run it; shaders/include/trim_step_common.glsl says what a pixel computes).
#extension GL_GOOGLE_include_directive : require
#include "trim_step_common.glsl"

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  bool worked = false, more = false;
  // trim_2pass, after Alg. 8.10: the closest fragment behind the plane is shown.
  uint F = TSTATE(p, T_F);
  if (TSTATE(p, T_DONE) == 0u && F != kNone) {
    worked = true;
    trimFinish(p, TSTATE(p, T_FKEY) >> 1, F);
  }
  countPeelProgress(worked, more, params.iteration, params.maxIterations);
}
