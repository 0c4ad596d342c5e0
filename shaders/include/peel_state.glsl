// Per-pixel state of the peeling methods (passes/peel): kStateWords uints per pixel in
// lockWords (set 1 binding 8), the fragments a pass extracts in fillWords (binding 9,
// kSlotFragments uvec4 per pixel), and the layers kept for the effects and the accuracy
// check in one linked list per pixel (pixelWords heads, linkWords next, the node pool).
// Front-to-back layers take nodes from the start of the pool, back-to-front layers (DUAL
// variants) from its end (thesis 6.2.3, "inverse memory mapping"); a total counter keeps
// the two ends apart, and a full pool is counted as geometry overflow.
//
// Where the thesis blends into floating-point textures (MAX/ADD blending of depths,
// identifiers and counters, Alg. 6.3), these passes use 32-bit integer atomics on storage
// buffers: depth bits of non-negative floats order as unsigned integers, so atomicMin /
// atomicMax on them are the min/max depth buffer of DUAL.
#ifndef STRATA_PEEL_STATE_GLSL
#define STRATA_PEEL_STATE_GLSL
#include "capture_storage.glsl"

layout(constant_id = kSpecBuckets) const uint kBuckets = 8u;        // BUN / BUN-LL: depth buckets per pixel
layout(constant_id = kSpecStateWords) const uint kStateWords = 16u;    // state words per pixel
layout(constant_id = kSpecSlotFragments) const uint kSlotFragments = 2u;  // extracted fragments per pixel
layout(constant_id = kSpecArrayLength) const uint kArrayLength = 8u;    // FP / KB: coplanar fragments per layer
// Composite mode (--peel-composite): the peeled layers are composited pass by pass into the
// last 8 state words instead of being kept (front: premultiplied colour sum and
// transmittance, "under"; back: the same, "over", for the DUAL variants).
layout(constant_id = kSpecComposite) const uint kComposite = 0u;
uint accumWord(uint p, uint w) { return p * kStateWords + kStateWords - 8u + w; }

const uint kNone = 0xffffffffu;
// State words. Storage variants: F, B = the front / back depth being peeled (F = kNone:
// pixel finished; the back end is active only while B > F).
const uint W_F = 0u, W_B = 1u;
// Z-buffer (hardware depth) variants: the last finished layer's depth and whether any is.
const uint W_LAST = 0u, W_STARTED = 1u;
// Identifier windows (F2B-2P / DUAL-2P): the fragments at F not peeled yet have ids in
// (FLO, FHI); at B in (BLO, BHI).
const uint W_FLO = 2u, W_FHI = 3u, W_BLO = 4u, W_BHI = 5u;
// The next front / back depth (atomicMin / atomicMax); Z-buffer variants: the layer's depth.
const uint W_NEXTF = 6u, W_NEXTB = 7u;
// Counters: coplanar fragments at F / B (2P), array fill (FP, KB), activity (LL).
const uint W_CNTF = 8u, W_CNTB = 9u;
// The identifier range found in this iteration (atomicMin / atomicMax).
const uint W_NFLO = 10u, W_NFHI = 11u, W_NBLO = 12u, W_NBHI = 13u;
// DUAL: which fragment at F / B won the single slot (its primitive id, 0: none).
const uint W_CLAIMF = 14u, W_CLAIMB = 15u;
// BUN's own layout (kBunLayout): F, B (the pixel's depth range), then three words per bucket
// b: min depth, max depth, count; its slots 2b, 2b+1 are claimed by compare-and-swap on
// their primitive-id word. 2 + 3 x buckets words in all (+8 in composite mode).
layout(constant_id = kSpecBunLayout) const uint kBunLayout = 0u;
uint bucketWord(uint p, uint b, uint w) { return p * kStateWords + 2u + 3u * b + w; }

// BUN keeps its 2 x buckets fragments per pixel in the node pool itself, node p * 2B + slot
// (the pool's binding ranges hold what one storage binding cannot); a slot is claimed by a
// compare-and-swap on its primitive-id word.
bool claimNode(uint i, uint id) {
  uint r = i / kNodesPerRange, j = i - r * kNodesPerRange;
  if (r == 0u) return atomicCompSwap(nodes0[j].z, 0u, id) == 0u;
  if (r == 1u) return atomicCompSwap(nodes1[j].z, 0u, id) == 0u;
  if (r == 2u) return atomicCompSwap(nodes2[j].z, 0u, id) == 0u;
  return atomicCompSwap(nodes3[j].z, 0u, id) == 0u;
}

uint stateIndex(uint p, uint w) { return p * kStateWords + w; }
#define STATE(p, w) lockWords[stateIndex(p, w)]

Fragment loadSlot(uint p, uint i) {
  uint b = (p * kSlotFragments + i) * 4u;
  return uvec4(fillWords[b], fillWords[b + 1u], fillWords[b + 2u], fillWords[b + 3u]);
}
void storeSlot(uint p, uint i, Fragment f) {
  uint b = (p * kSlotFragments + i) * 4u;
  fillWords[b] = f.x;
  fillWords[b + 1u] = f.y;
  fillWords[b + 2u] = f.z;
  fillWords[b + 3u] = f.w;
}
uint slotPrimitiveWord(uint p, uint i) { return (p * kSlotFragments + i) * 4u + 2u; }

// sharedCounters: [0] front nodes, [1] back nodes, [2] all nodes, [3] object draws culled,
// [4 + i] the predicate of iteration i (pixels still to peel).
const uint kPredicateBase = 4u;

// Appends f to pixel p's kept list: from the pool's start (front) or end (back).
void appendLayer(uint p, Fragment f, bool back) {
  if (atomicAdd(sharedCounters[2], 1u) >= kCapacity) {
    atomicAdd(stats.geometryOverflow, 1u);
    return;
  }
  uint node = back ? kCapacity - 1u - atomicAdd(sharedCounters[1], 1u) : atomicAdd(sharedCounters[0], 1u);
  storeNode(node, f);
  linkWords[node] = atomicExchange(pixelWords[p], node);
}

// The end of every per-pixel step: `worked` = the pixel took part in this iteration, `more` =
// it has layers left to peel. Counts the iterations that peeled (stats.iterationsPeeled), the
// pixels left for the next iteration (its predicate word: conditional rendering skips the
// iterations after the last one on the GPU, without a CPU round trip) and, at the bound on
// iterations, the pixels still peeling (stats.pixelsLeftAtBound): reported, never silent.
void countPeelProgress(bool worked, bool more, uint iteration, uint maxIterations) {
  if (worked) atomicMax(stats.iterationsPeeled, iteration + 1u);
  if (more) {
    atomicAdd(sharedCounters[kPredicateBase + iteration + 1u], 1u);
    if (iteration + 1u == maxIterations) atomicAdd(stats.pixelsLeftAtBound, 1u);
  }
}
#endif
