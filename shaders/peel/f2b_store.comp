#version 460
// F2B: after an iteration, every pixel whose target holds a fragment appends it as its next
// layer and remembers its depth; the count of pixels peeled drives the next iteration's
// conditional rendering (GPU-side termination, no CPU round trip).
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;
#include "capture_storage.glsl"
layout(set = 0, binding = 0, rgba32ui) uniform readonly uimage2D peeled;
layout(push_constant) uniform Params { uint width, height, iteration, maxLayers; } params;

void main() {
  uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= params.width || xy.y >= params.height) return;
  uvec4 f = imageLoad(peeled, ivec2(xy));
  if (f.z == 0u) return;  // no fragment behind the last layer
  uint p = xy.y * params.width + xy.x;
  uint n = pixelWords[p];
  if (n < params.maxLayers) storeNode(p * params.maxLayers + n, f);
  else atomicAdd(stats.geometryOverflow, 1u);
  pixelWords[p] = n + 1u;
  linkWords[p] = f.x;
  atomicAdd(sharedCounters[params.iteration + 1u], 1u);  // predicate of the next iteration
  atomicMax(stats.nodeCounter, params.iteration + 1u);   // geometry passes that peeled something
}
