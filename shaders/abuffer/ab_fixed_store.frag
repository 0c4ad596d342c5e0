#version 460
// ABFP / FreePipe (thesis 2.4.2): one geometry pass, a fixed array of kSlots per pixel
// indexed by a per-pixel atomic counter. The counter keeps the true count f(p); what does
// not fit is counted as overflow.
#extension GL_GOOGLE_include_directive : require
#include "capture_frag.glsl"
#include "capture_storage.glsl"

void main() {
  uint p = pixelIndex();
#if defined(STRATA_FLOOR_STORE_ATOMIC)
  atomicAdd(pixelWords[p], 1u);  // measurement floor: one atomic per fragment, nothing stored
  return;
#endif
  uint i = atomicAdd(pixelWords[p], 1u);
  if (i < kSlots) storeNode(p * kSlots + i, makeFragment());
  else atomicAdd(stats.geometryOverflow, 1u);
}
