// Set-1 storage of the A-buffer captures. Each capture uses the bindings it needs:
//   0 counts (ab_fixed, ab_prefix, sbuffer) or heads (ab_linked), one uint per pixel
//   1, 4, 5, 6 nodes: the stored fragments, in up to four ranges of kNodesPerRange nodes
//     (lavapipe binds at most 128 MiB per storage buffer: LAVAPIPE.md)
//   2 next (ab_linked), offsets (ab_prefix) or addresses (sbuffer), one uint per node/pixel
//   3 sbuffer shared counters: C[0..S-1], Cpr[S..2S-1], total at [2S]
//   7 stats (capture_stats.glsl)
#ifndef STRATA_CAPTURE_STORAGE_GLSL
#define STRATA_CAPTURE_STORAGE_GLSL
#include "fragment.glsl"
#include "capture_stats.glsl"
layout(set = 1, binding = 0, std430) buffer PixelWords { uint pixelWords[]; };
layout(set = 1, binding = 1, std430) buffer Nodes0 { Fragment nodes0[]; };
layout(set = 1, binding = 4, std430) buffer Nodes1 { Fragment nodes1[]; };
layout(set = 1, binding = 5, std430) buffer Nodes2 { Fragment nodes2[]; };
layout(set = 1, binding = 6, std430) buffer Nodes3 { Fragment nodes3[]; };
layout(set = 1, binding = 2, std430) buffer LinkWords { uint linkWords[]; };
layout(set = 1, binding = 3, std430) buffer SharedCounters { uint sharedCounters[]; };

layout(constant_id = 1) const uint kSlots = 16;        // ab_fixed: slots per pixel
layout(constant_id = 2) const uint kCapacity = 1u;     // node pool size (ab_linked, ab_prefix, sbuffer)
layout(constant_id = 3) const uint kCounters = 30u;    // sbuffer: S
layout(constant_id = 4) const uint kNodesPerRange = 0x7fffffffu;  // nodes per binding range

Fragment loadNode(uint i) {
  uint r = i / kNodesPerRange, j = i - r * kNodesPerRange;
  if (r == 0u) return nodes0[j];
  if (r == 1u) return nodes1[j];
  if (r == 2u) return nodes2[j];
  return nodes3[j];
}

void storeNode(uint i, Fragment f) {
  uint r = i / kNodesPerRange, j = i - r * kNodesPerRange;
  if (r == 0u) nodes0[j] = f;
  else if (r == 1u) nodes1[j] = f;
  else if (r == 2u) nodes2[j] = f;
  else nodes3[j] = f;
}
#endif
