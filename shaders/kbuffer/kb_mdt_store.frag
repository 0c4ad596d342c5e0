#version 460
// KB-MDT pass 2: a fragment whose key survived pass 1 writes its payload into that slot.
// Fragments that share a key write the first matching slot; the duplicate slots pass 1
// made for them stay empty (primitive id 0) and the resolve skips them.
#extension GL_GOOGLE_include_directive : require
#include "capture_frag.glsl"
#include "capture_storage.glsl"
#include "kb_mdt_key.glsl"

void main() {
  uint p = pixelIndex();
  Fragment f = makeFragment();
  uint key = mdtKey(f);
  for (uint i = 0u; i < kK; ++i) {
    uint k = linkWords[p * kK + i];
    if (k == key) {
      storeNode(p * kK + i, f);
      return;
    }
    if (k > key || k == kNoFragment) return;  // sorted: not kept
  }
}
