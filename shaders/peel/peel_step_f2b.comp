#version 460
// Per-pixel step `peel_step_f2b` of the peeling family (passes/peel/peel_table.cpp lists
// which variants run it; shaders/include/peel_step_common.glsl has what every step shares).
#extension GL_GOOGLE_include_directive : require
#include "strata_abi.glsl"
layout(set = kSetFrame, binding = kBindingPeeledImage, rgba32ui) uniform readonly uimage2D peeled;
// What the next geometry pass tests against (peel_f2b.frag): the layer's depth bits, or 1.0's
// where nothing was behind the last layer (every later fragment is then at or in front of it).
layout(set = kSetFrame, binding = kBindingPeelLastImage, r32ui) uniform writeonly uimage2D lastLayer;
#include "peel_step_common.glsl"

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  bool worked = false, more = false;
  ivec2 xy = ivec2(p % params.width, p / params.width);
  uvec4 f = imageLoad(peeled, xy);
  if (f.z != 0u) {  // a fragment behind the last layer
    keepFragment(p, f, false);
    worked = more = true;
  }
  imageStore(lastLayer, xy, uvec4(f.z != 0u ? f.x : floatBitsToUint(1.0)));
  finishStep(p, worked, more);
}
