#version 460
// The application's own shader (compiled by strata_add_shaders): reads the per-pixel
// fragment counts of a strata capture (ab_fixed's pixel words: fragments that arrived at each
// pixel) and builds the depth-complexity histogram; word 0 is the total.
#extension GL_GOOGLE_include_directive : require
#include "trim_rules.glsl"  // strata's GLSL includes are on the path (kTrimPickNone unused here)
layout(local_size_x = 64) in;
layout(set = 0, binding = 0, std430) readonly buffer Counts { uint counts[]; };
layout(set = 0, binding = 1, std430) buffer Histogram { uint total; uint bins[]; };
layout(push_constant) uniform Push { uint pixels; uint binCount; } pc;

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= pc.pixels) return;
  uint c = counts[p];
  atomicAdd(total, c);
  atomicAdd(bins[min(c, pc.binCount - 1u)], 1u);
}
