// Set-1 storage of the A-buffer captures (binding and constant ids: strata_abi.glsl,
// generated from shaders/abi/storage_abi.json). Each capture uses the bindings it needs:
//   0 counts (ab_fixed, ab_prefix, sbuffer) or heads (ab_linked), one uint per pixel
//   1, 4, 5, 6 nodes: the stored fragments, in up to four ranges of kNodesPerRange nodes
//     (lavapipe binds at most 128 MiB per storage buffer: LAVAPIPE.md)
//   2 next (ab_linked), offsets (ab_prefix) or addresses (sbuffer), one uint per node/pixel
//   3 sbuffer shared counters: C[0..S-1], Cpr[S..2S-1], total at [2S]
//   7 stats (capture_stats.glsl)
//   8 per-pixel semaphores (k+-buffer spin locks), 9 per-pixel fill counters (kplus_sb)
// Buffers are coherent: the k+-buffer reads and writes them inside a critical section that
// other invocations enter after it (Alg. 7.6).
#ifndef STRATA_CAPTURE_STORAGE_GLSL
#define STRATA_CAPTURE_STORAGE_GLSL
#include "strata_abi.glsl"
#include "fragment.glsl"
#include "capture_stats.glsl"
layout(set = kSetCapture, binding = kBindingPixelWords, std430) coherent buffer PixelWords { uint pixelWords[]; };
layout(set = kSetCapture, binding = kBindingNodes0, std430) coherent buffer Nodes0 { Fragment nodes0[]; };
layout(set = kSetCapture, binding = kBindingNodes1, std430) coherent buffer Nodes1 { Fragment nodes1[]; };
layout(set = kSetCapture, binding = kBindingNodes2, std430) coherent buffer Nodes2 { Fragment nodes2[]; };
layout(set = kSetCapture, binding = kBindingNodes3, std430) coherent buffer Nodes3 { Fragment nodes3[]; };
layout(set = kSetCapture, binding = kBindingLinkWords, std430) coherent buffer LinkWords { uint linkWords[]; };
layout(set = kSetCapture, binding = kBindingSharedCounters, std430) coherent buffer SharedCounters { uint sharedCounters[]; };
layout(set = kSetCapture, binding = kBindingLockWords, std430) coherent buffer LockWords { uint lockWords[]; };
layout(set = kSetCapture, binding = kBindingFillWords, std430) coherent buffer FillWords { uint fillWords[]; };

layout(constant_id = kSpecSlots) const uint kSlots = 16;        // ab_fixed: slots per pixel
layout(constant_id = kSpecCapacity) const uint kCapacity = 1u;     // node pool size (ab_linked, ab_prefix, sbuffer)
layout(constant_id = kSpecCounters) const uint kCounters = 30u;    // sbuffer: S
layout(constant_id = kSpecNodesPerRange) const uint kNodesPerRange = 0x7fffffffu;  // nodes per binding range
layout(constant_id = kSpecK) const uint kK = 8u;             // k-buffer depth
layout(constant_id = kSpecSpinLimit) const uint kSpinLimit = 4096u;  // bounded spinning (LAVAPIPE.md loop cap)
layout(constant_id = kSpecUseHeap) const uint kUseHeap = 0u;       // k+-buffer: 0 max-array, 1 max-heap, 2 per pixel (K+B-SB)

// How many of the four node ranges the pool uses (set with kNodesPerRange by
// FragmentCapture::createNodes). A spec constant, so that a one-range pool (every pool up to
// 128 MiB) compiles to one plain access: llvmpipe executes every branch of an if with the
// lanes masked, so the three unused ranges used to cost three more masked loads per node
// (issue 17).
layout(constant_id = kSpecNodeRanges) const uint kNodeRanges = 4u;

Fragment loadNode(uint i) {
  if (kNodeRanges == 1u) return nodes0[i];
  uint r = i / kNodesPerRange, j = i - r * kNodesPerRange;
  if (r == 0u) return nodes0[j];
  if (r == 1u) return nodes1[j];
  if (r == 2u) return nodes2[j];
  return nodes3[j];
}

// Word w (a constant: 0 depth, 1 colour, 2 primitive id, 3 meta) of node i: one aligned
// 32-bit load. The k+ store's unlocked cull reads the depth word while a lock holder may
// rewrite the node (one word is never torn); the resolves read the sort keys (depth) and,
// in sorted order, only the words their effect uses (issue 17: each word of a per-lane
// storage load is its own per-lane loop on lavapipe).
uint loadNodeWord(uint i, uint w) {
  if (kNodeRanges == 1u) return nodes0[i][w];
  uint r = i / kNodesPerRange, j = i - r * kNodesPerRange;
  if (r == 0u) return nodes0[j][w];
  if (r == 1u) return nodes1[j][w];
  if (r == 2u) return nodes2[j][w];
  return nodes3[j][w];
}
uint loadNodeDepth(uint i) { return loadNodeWord(i, 0u); }

void storeNode(uint i, Fragment f) {
  if (kNodeRanges == 1u) {
    nodes0[i] = f;
    return;
  }
  uint r = i / kNodesPerRange, j = i - r * kNodesPerRange;
  if (r == 0u) nodes0[j] = f;
  else if (r == 1u) nodes1[j] = f;
  else if (r == 2u) nodes2[j] = f;
  else nodes3[j] = f;
}
#endif
