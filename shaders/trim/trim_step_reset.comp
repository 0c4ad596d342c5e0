#version 460
// Per-pixel step `trim_step_reset` of the trim variants (passes/peel/peel_table.cpp lists
// which variants run it; shaders/include/trim_step_common.glsl says what a pixel computes).
#extension GL_GOOGLE_include_directive : require
#include "trim_step_common.glsl"

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  bool worked = false, more = false;
  for (uint w = 0u; w < kStateWords; ++w) TSTATE(p, w) = 0u;
  TSTATE(p, T_F) = kNone;
  clearLayerWords(p);
  TSTATE(p, T_CLIP) = floatBitsToUint(clipDepthAt(p % params.width, p / params.width));
  return;
  countPeelProgress(worked, more, params.iteration, params.maxIterations);
}
