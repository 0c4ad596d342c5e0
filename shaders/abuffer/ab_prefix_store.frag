#version 460
// PreCalc store pass (thesis 2.4.2, [110]): the prefix sum left each pixel's first node in
// linkWords[p]; every fragment takes the next one with an atomic add.
#extension GL_GOOGLE_include_directive : require
#include "capture_frag.glsl"
#include "capture_storage.glsl"

void main() {
  uint node = atomicAdd(linkWords[pixelIndex()], 1u);
  if (node < kCapacity) storeNode(node, makeFragment());
  else atomicAdd(stats.geometryOverflow, 1u);
}
