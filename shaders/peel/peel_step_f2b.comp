#version 460
// Per-pixel step `peel_step_f2b` of the peeling family (passes/peel/peel_table.cpp lists
// which variants run it; shaders/include/peel_step_common.glsl has what every step shares).
#extension GL_GOOGLE_include_directive : require
#include "strata_abi.glsl"
layout(set = kSetFrame, binding = kBindingPeeledImage, rgba32ui) uniform readonly uimage2D peeled;
// What the next geometry pass tests against (peel_f2b.frag): the layer's depth bits, or 1.0's
// where nothing was behind the last layer (every later fragment is then at or in front of it).
layout(set = kSetFrame, binding = kBindingPeelLastImage, r32ui) uniform uimage2D lastLayer;
#include "peel_step_common.glsl"

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  bool worked = false, more = false;
  ivec2 xy = ivec2(p % params.width, p / params.width);
  uvec4 f = imageLoad(peeled, xy);
  // The layer target is cleared by the first iteration only (peel_loop.cpp): after it, a pixel
  // where nothing landed still holds an earlier layer, at or in front of the last one, while
  // a fragment that landed lies behind it (peel_f2b.frag's test).
  bool landed = params.iteration == 0u ? f.z != 0u : f.x > imageLoad(lastLayer, xy).x;
  if (landed) {  // a fragment behind the last layer
    keepFragment(p, f, false);
    worked = more = true;
  }
  imageStore(lastLayer, xy, uvec4(landed ? f.x : floatBitsToUint(1.0)));
  finishStep(p, worked, more);
}
