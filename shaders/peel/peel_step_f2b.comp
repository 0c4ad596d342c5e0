#version 460
// Per-pixel step `peel_step_f2b` of the peeling family (passes/peel/peel_table.cpp lists
// which variants run it; shaders/include/peel_step_common.glsl has what every step shares).
#extension GL_GOOGLE_include_directive : require
#include "strata_abi.glsl"
layout(set = kSetFrame, binding = kBindingPeeledImage, rgba32ui) uniform readonly uimage2D peeled;
#include "peel_step_common.glsl"

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  bool worked = false, more = false;
  uvec4 f = imageLoad(peeled, ivec2(p % params.width, p / params.width));
  if (f.z != 0u) {  // a fragment behind the last layer
    keepFragment(p, f, false);
    STATE(p, W_LAST) = f.x;
    STATE(p, W_STARTED) = 1u;
    worked = more = true;
  }
  finishStep(p, worked, more);
}
