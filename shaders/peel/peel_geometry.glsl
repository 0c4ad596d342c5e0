#version 460
// The geometry passes of the peeling methods (passes/peel), one PASS_* define per pass.
// Thesis 2.4.2 (F2B, DUAL, BUN) and chapter 6 (Alg. 6.3-6.5). Fragments that share a depth
// are told apart by primitive id (unique in the frame, never 0: scene_draw.glsl).
#extension GL_GOOGLE_include_directive : require
// These passes pick their own fragment tests (a discard before a depth write must stay late).
#define STRATA_LATE_FRAGMENT_TESTS
#include "capture_frag.glsl"
#include "peel_state.glsl"

#if defined(PASS_EQUAL_LL) || defined(PASS_EQUAL_FP) || defined(PASS_EQUAL_KB) || defined(PASS_EQUAL_COUNT) || \
    defined(PASS_EQUAL_EXTRACT)
// EQUAL-test passes write storage: the depth test must run before the shader (early-z), or
// fragments that fail it would still have their side effects.
layout(early_fragment_tests) in;
#endif
#if defined(PASS_F2B)
layout(location = 0) out uvec4 outFragment;
#endif

// The bucket of depth z in [lo, hi] (BUN, BUN-LL): uniform subintervals; both passes of BUN
// compute it from the same words, so a fragment always lands in the same bucket.
uint bucketOf(uint p, uint z) {
  float lo = uintBitsToFloat(STATE(p, W_F)), hi = uintBitsToFloat(STATE(p, W_B));
  if (hi <= lo) return 0u;
  float t = (uintBitsToFloat(z) - lo) / (hi - lo);
  return min(uint(t * float(kBuckets)), kBuckets - 1u);
}

void main() {
  uint p = pixelIndex();
  Fragment f = makeFragment();
  uint z = f.x, id = f.z;
#if defined(PASS_INIT_MIN)
  // The closest depth layer (initial pass of F2B-2P).
  atomicMin(STATE(p, W_F), z);
#elif defined(PASS_INIT_MINMAX)
  // DUAL's initial min-max depth; BUN's bounding pass (the depth range of the pixel).
  atomicMin(STATE(p, W_F), z);
  atomicMax(STATE(p, W_B), z);
#elif defined(PASS_F2B)
  // F2B (2.4.2): the depth test (LESS) keeps the nearest fragment behind the last layer.
  if (STATE(p, W_STARTED) != 0u && z <= STATE(p, W_LAST)) discard;
  outFragment = f;
#elif defined(PASS_DEPTH)
  // Alg. 6.4 pass 1 (F2B-LL, -FP, -KB, -3P): a depth-only pass, LESS test, finds the next
  // layer behind the last finished one.
  if (STATE(p, W_STARTED) != 0u && z <= STATE(p, W_LAST)) discard;
#elif defined(PASS_EQUAL_LL)
  // Alg. 6.4 pass 2 (F2B-LL): EQUAL test, no depth writes; every fragment at the layer's
  // depth joins the pixel's list (all coplanar ones, in one iteration).
  appendLayer(p, f, false);
  STATE(p, W_NEXTF) = z;  // the layer's depth (every writer stores the same value)
  atomicAdd(STATE(p, W_CNTF), 1u);
#elif defined(PASS_EQUAL_FP)
  // Alg. 6.5, F2B-FP: a per-pixel counter gives the array position; a full array is counted.
  uint i = atomicAdd(STATE(p, W_CNTF), 1u);
  if (i < kArrayLength) storeSlot(p, i, f);
  else atomicAdd(stats.geometryOverflow, 1u);
  STATE(p, W_NEXTF) = z;
#elif defined(PASS_EQUAL_KB)
  // Alg. 6.5, F2B-KB: the first empty array entry takes the fragment (the KB loop, made
  // race-free by claiming the entry with a compare-and-swap on its primitive-id word).
  bool stored = false;
  for (uint i = 0u; i < kArrayLength && !stored; ++i) {
    if (atomicCompSwap(fillWords[slotPrimitiveWord(p, i)], 0u, id) == 0u) {
      uint b = (p * kSlotFragments + i) * 4u;
      fillWords[b] = f.x;
      fillWords[b + 1u] = f.y;
      fillWords[b + 3u] = f.w;
      stored = true;
    }
  }
  if (!stored) atomicAdd(stats.geometryOverflow, 1u);
  atomicAdd(STATE(p, W_CNTF), 1u);
  STATE(p, W_NEXTF) = z;
#elif defined(PASS_EQUAL_COUNT)
  // F2B-3P counting pass (6.2.1): EQUAL test (early-z) on the layer of the depth pass; the
  // fragments not peeled yet (ids inside the window) give the next min / max id and count.
  if (id > STATE(p, W_FLO) && id < STATE(p, W_FHI)) {
    atomicMin(STATE(p, W_NFLO), id);
    atomicMax(STATE(p, W_NFHI), id);
    atomicAdd(STATE(p, W_CNTF), 1u);
  }
  STATE(p, W_NEXTF) = z;
#elif defined(PASS_EQUAL_EXTRACT)
  // F2B-3P shading pass: the fragments of the two identifiers found.
  if (id == STATE(p, W_NFLO)) storeSlot(p, 0u, f);
  if (id == STATE(p, W_NFHI)) storeSlot(p, 1u, f);
#elif defined(PASS_COUNT_2P)
  // Alg. 6.3, counting pass (F2B-2P; DUAL-2P does both ends): at the layer's depth, the
  // fragments whose id lies in (id_min^{i-1}, id_max^{i-1}) give id_min^i, id_max^i and the
  // counter.
  if (z == STATE(p, W_F) && id > STATE(p, W_FLO) && id < STATE(p, W_FHI)) {
    atomicMin(STATE(p, W_NFLO), id);
    atomicMax(STATE(p, W_NFHI), id);
    atomicAdd(STATE(p, W_CNTF), 1u);
  }
#if defined(DUAL)
  uint F = STATE(p, W_F), B = STATE(p, W_B);
  if (B > F && z == B && id > STATE(p, W_BLO) && id < STATE(p, W_BHI)) {
    atomicMin(STATE(p, W_NBLO), id);
    atomicMax(STATE(p, W_NBHI), id);
    atomicAdd(STATE(p, W_CNTB), 1u);
  }
#endif
#elif defined(PASS_EXTRACT_2P)
  // Alg. 6.3, extraction pass: the colours of id_min and id_max at the layer, and the next
  // layer (the min depth behind it) once the counter says this one is done (<= 2 left).
  uint F = STATE(p, W_F);
  if (z == F) {
    if (id == STATE(p, W_NFLO)) storeSlot(p, 0u, f);
    if (id == STATE(p, W_NFHI)) storeSlot(p, 1u, f);
  }
#if defined(DUAL)
  // DUAL-2P (6.2.2): the same at the back end; the depths strictly between F and B give the
  // next min-max pair.
  uint B = STATE(p, W_B);
  if (B > F) {
    if (z == B) {
      if (id == STATE(p, W_NBLO)) storeSlot(p, 2u, f);
      if (id == STATE(p, W_NBHI)) storeSlot(p, 3u, f);
    } else if (z > F && z < B) {
      atomicMin(STATE(p, W_NEXTF), z);
      atomicMax(STATE(p, W_NEXTB), z);
    }
  }
#else
  if (z > F && STATE(p, W_CNTF) <= 2u) atomicMin(STATE(p, W_NEXTF), z);
#endif
#elif defined(PASS_DUAL) || defined(PASS_DUAL_LL) || defined(PASS_DUAL_FP)
  // DUAL (2.4.2), one pass per iteration: the fragments at the current min and max depth
  // are peeled, the ones strictly between give the next min-max pair.
  uint F = STATE(p, W_F), B = STATE(p, W_B);
  bool back = B > F && z == B;
  if (z == F || back) {
#if defined(PASS_DUAL)
    // One fragment per end: the first to claim it (ties are lost, as in classic DUAL).
    if (atomicCompSwap(STATE(p, back ? W_CLAIMB : W_CLAIMF), 0u, id) == 0u) storeSlot(p, back ? 1u : 0u, f);
#elif defined(PASS_DUAL_LL)
    // DUAL-LL (6.2.3): every fragment at either end into the list; back layers from the end.
    appendLayer(p, f, back);
#else
    // DUAL-FP (6.3.1): two fixed arrays, front and back, with their own counters.
    uint i = atomicAdd(STATE(p, back ? W_CNTB : W_CNTF), 1u);
    if (i < kArrayLength) storeSlot(p, (back ? kArrayLength : 0u) + i, f);
    else atomicAdd(stats.geometryOverflow, 1u);
#endif
  } else if (z > F && z < B) {
    atomicMin(STATE(p, W_NEXTF), z);
    atomicMax(STATE(p, W_NEXTB), z);
  }
#elif defined(PASS_BUN_KEYS)
  // BUN (2.4.2): per bucket, the min and max depth (and how many fragments fell in it).
  uint b = bucketOf(p, z);
  atomicMin(lockWords[bucketWord(p, b, 0u)], z);
  atomicMax(lockWords[bucketWord(p, b, 1u)], z);
  atomicAdd(lockWords[bucketWord(p, b, 2u)], 1u);
#elif defined(PASS_BUN_PAYLOAD)
  // BUN: the fragments at a bucket's min / max depth store their payload (one per end; the
  // rest of the bucket is lost and counted by the gather step).
  uint b = bucketOf(p, z);
  uint lo = lockWords[bucketWord(p, b, 0u)], hi = lockWords[bucketWord(p, b, 1u)];
  uint slot = z == lo ? 2u * b : (z == hi ? 2u * b + 1u : kNone);
  if (slot != kNone && claimNode(p * 2u * kBuckets + slot, id)) storeNode(p * 2u * kBuckets + slot, f);
#elif defined(PASS_BUN_LL)
  // BUN-LL (6.2.4): the fragment joins its bucket's list; the pool is split evenly between
  // the buckets (the non-adaptive scheme), each with its own address counter.
  uint b = bucketOf(p, z);
  uint region = kCapacity / kBuckets;
  uint i = atomicAdd(sharedCounters[b], 1u);
  if (i < region) {
    uint node = b * region + i;
    storeNode(node, f);
    linkWords[node] = atomicExchange(pixelWords[p * kBuckets + b], node);
  } else {
    atomicAdd(stats.geometryOverflow, 1u);
  }
#else
#error "no PASS_ selected"
#endif
}
