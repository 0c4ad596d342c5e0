#version 460
// KB-MDT pass 1 (thesis 1.3.3, [multi-depth test]): the k smallest keys per pixel, kept
// sorted by a cascade of 32-bit atomicMin. A key is the depth quantized to 24 bits with the
// low 8 bits of the primitive id below it: close depths collapse, which is the precision
// this method gives up (and vkbench measures).
#extension GL_GOOGLE_include_directive : require
#include "capture_frag.glsl"
#include "capture_storage.glsl"
#include "kb_mdt_key.glsl"

void main() {
  uint p = pixelIndex();
  uint key = mdtKey(makeFragment());
  for (uint i = 0u; i < kK; ++i) {
    uint old = atomicMin(linkWords[p * kK + i], key);
    if (old == kNoFragment) break;
    key = max(old, key);
  }
}
