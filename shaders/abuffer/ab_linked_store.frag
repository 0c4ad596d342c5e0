#version 460
// ABLL (thesis 2.4.2): one geometry pass; a node from one global atomic counter, linked in
// front of the pixel's list by an atomic exchange on its head. A full pool is counted.
#extension GL_GOOGLE_include_directive : require
#include "capture_frag.glsl"
#include "capture_storage.glsl"

void main() {
  uint node = atomicAdd(stats.nodeCounter, 1u);
  if (node < kCapacity) {
    storeNode(node, makeFragment());
    linkWords[node] = atomicExchange(pixelWords[pixelIndex()], node);
  } else {
    atomicAdd(stats.geometryOverflow, 1u);
  }
}
