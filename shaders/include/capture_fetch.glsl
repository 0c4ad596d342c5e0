// How each capture hands a pixel's fragments to a resolve (the "capture include" of
// ARCHITECTURE.md). fetchNodes(p, stored) names at most kMaxFragments of pixel p's stored
// fragments, fragment i being node nodeOf(i) of the capture's pool, and returns how many it
// named; `stored` is how many the capture holds for p (more than named: the resolve counts
// the rest as overflow). The resolve sorts them by key without copying them first
// (sort.glsl sortNodes). fetchFragments(p, stored) copies the same fragments into list[]
// (kb_mdt64, whose 64-bit keys are not nodes, has only this one). The captures whose pixel
// lists are contiguous (CAPTURE_SPAN) give fetchSpan(p, base, stored): nodes [base, base + n).
#ifndef STRATA_CAPTURE_FETCH_GLSL
#define STRATA_CAPTURE_FETCH_GLSL
#include "capture_storage.glsl"

#if !defined(CAPTURE_KB_MDT64)
#define STRATA_SORT_NODES
#endif
#if defined(CAPTURE_AB_FIXED) || defined(CAPTURE_AB_PREFIX) || defined(CAPTURE_SBUFFER) || defined(CAPTURE_KBUFFER) || defined(CAPTURE_KPLUS_SB)
#define CAPTURE_SPAN
uint gSpanBase;
uint nodeOf(uint i) { return gSpanBase + i; }
#elif defined(STRATA_SORT_NODES)
uint nodeIndex[kMaxFragments];  // the list and slot captures: fragment i is node nodeIndex[i]
uint nodeOf(uint i) { return nodeIndex[i]; }
#endif

// Shared by the list captures: appends the linked list starting at `node` to nodeIndex[]
// (from n on; at most kMaxFragments kept, every node counted in `stored`). The walk is
// bounded (LAVAPIPE.md: loops stop silently after 65,535 iterations): a list longer than
// kMaxWalk counts kMaxWalk, and the resolve counts the excess it saw.
const uint kMaxWalk = 16384u;
#if defined(STRATA_SORT_NODES) && !defined(CAPTURE_SPAN)
void walkList(uint node, inout uint n, inout uint stored) {
  for (uint i = 0u; i < kMaxWalk && node != kNoFragment; ++i) {
    if (n < kMaxFragments) nodeIndex[n++] = node;
    ++stored;
    node = linkWords[node];
  }
}
// Shared by the slot captures: keeps node i if a fragment was stored there (primitive id 0
// marks an empty slot).
void takeIfStored(uint i, inout uint n, inout uint stored) {
  if (fragmentPrimitive(loadNode(i)) == 0u) return;
  ++stored;
  if (n < kMaxFragments) nodeIndex[n++] = i;
}
#endif

#if defined(CAPTURE_AB_FIXED)
uint fetchSpan(uint p, out uint base, out uint stored) {
  stored = min(pixelWords[p], kSlots);
  base = p * kSlots;
  return min(stored, kMaxFragments);
}
#elif defined(CAPTURE_AB_LINKED)
uint fetchNodes(uint p, out uint stored) {
  uint n = 0u;
  stored = 0u;
  walkList(pixelWords[p], n, stored);
  return n;
}
#elif defined(CAPTURE_AB_PREFIX)
uint fetchSpan(uint p, out uint base, out uint stored) {
  uint count = pixelWords[p];
  uint start = linkWords[p] - count;  // the store pass advanced the offset past the bin
  uint end = min(start + count, kCapacity);
  stored = end > start ? end - start : 0u;
  base = start;
  return min(stored, kMaxFragments);
}
#elif defined(CAPTURE_SBUFFER)
#include "sbuffer_hash.glsl"
// f(p) and the pixel's first address A(p) (without Cpr); eq. 5.1: the store pass advanced
// p.address past the bin; tile hash: the local offset, advanced past the bin, that starts
// where the previous pixel of the tile ends.
uint sbufferBin(uint p, out uint first) {
  uvec2 xy = uvec2(p % rp.width, p / rp.width);
  if (kCounterHash == 0u) {
    uint count = pixelWords[p];
    first = linkWords[p] - count;
    return count;
  }
  uint prev = tilePrevious(xy, rp.width);
  uint start = prev == 0xffffffffu ? 0u : pixelWords[prev];
  first = linkWords[tileOf(xy, rp.width)] + start;
  return pixelWords[p] - start;
}
uint fetchSpan(uint p, out uint base, out uint stored) {
  uint first;
  uint count = sbufferBin(p, first);
  uint h = counterOf(uvec2(p % rp.width, p / rp.width), rp.width);
  first += sharedCounters[kCounters + h];  // A(p) of the first fragment
  uint total = sharedCounters[2u * kCounters];
  uint start = h <= kCounters / 2u ? first : total - first - count;  // eq. 5.2, G2 grows downwards
  uint end = min(start + count, kCapacity);
  stored = end > start ? end - start : 0u;
  base = start;
  return min(stored, kMaxFragments);
}
#elif defined(CAPTURE_BUN)
// BUN (thesis 2.4.2): two slots per bucket (min, max), in the node pool at p * 2B; empty
// slots have primitive id 0.
#include "peel_state.glsl"
uint fetchNodes(uint p, out uint stored) {
  uint n = 0u;
  stored = 0u;
  for (uint i = 0u; i < 2u * kBuckets; ++i) takeIfStored(p * 2u * kBuckets + i, n, stored);
  return n;
}
#elif defined(CAPTURE_BUN_LL)
// BUN-LL (thesis 6.2.4): one list per depth bucket, heads at pixelWords[p * kBuckets + b];
// the buckets in depth order (the resolve sorts, so each bucket ends up sorted).
#include "peel_state.glsl"
uint fetchNodes(uint p, out uint stored) {
  uint n = 0u;
  stored = 0u;
  for (uint b = 0u; b < kBuckets; ++b) walkList(pixelWords[p * kBuckets + b], n, stored);
  return n;
}
#elif defined(CAPTURE_KBUFFER)
// kplus_array, kplus_heap and the classic k-buffer: k slots per pixel, fill in pixelWords.
uint fetchSpan(uint p, out uint base, out uint stored) {
  stored = min(pixelWords[p], kK);
  base = p * kK;
  return min(stored, kMaxFragments);
}
#elif defined(CAPTURE_KB_MDT)
// Slots whose key survived pass 1 and whose payload pass 2 wrote (primitive id != 0).
uint fetchNodes(uint p, out uint stored) {
  uint n = 0u;
  stored = 0u;
  for (uint i = 0u; i < kK; ++i) {
    if (linkWords[p * kK + i] == kNoFragment) break;
    takeIfStored(p * kK + i, n, stored);
  }
  return n;
}
#elif defined(CAPTURE_KB_MDT64)
// 64-bit keys (depth : colour); the primitive id is not kept (0).
layout(set = kSetCapture, binding = kBindingKeys64, std430) buffer Keys64 { uint64_t keys64[]; };
uint fetchFragments(uint p, out uint stored) {
  uint n = 0u;
  stored = 0u;
  for (uint i = 0u; i < kK; ++i) {
    uint64_t key = keys64[p * kK + i];
    if (key == 0xffffffffffffffffUL) break;
    ++stored;
    if (n < kMaxFragments) list[n++] = uvec4(uint(key >> 32), uint(key & 0xffffffffUL), 0u, 0u);
  }
  return n;
}
#elif defined(CAPTURE_KPLUS_SB)
uint fetchSpan(uint p, out uint base, out uint stored) {
  uint cap = min(pixelWords[p], kK);
  uint h = p % kCounters;
  uint a = linkWords[p] + sharedCounters[kCounters + h];
  uint total = sharedCounters[2u * kCounters];
  base = h <= kCounters / 2u ? a : total - a - cap;
  stored = base + cap <= kCapacity ? min(fillWords[p], cap) : 0u;
  return min(stored, kMaxFragments);
}
#else
#error "no capture selected"
#endif

// The longest list fetchNodes can name: the slot captures hold at most their slots (a
// spec constant, so the sort's branch for long lists folds away where it cannot run).
#if defined(CAPTURE_AB_FIXED)
const uint kListBound = kSlots < kMaxFragments ? kSlots : kMaxFragments;
#elif defined(CAPTURE_KBUFFER) || defined(CAPTURE_KPLUS_SB) || defined(CAPTURE_KB_MDT)
const uint kListBound = kK < kMaxFragments ? kK : kMaxFragments;
#else
const uint kListBound = kMaxFragments;
#endif

// Whether fetchNodes names a pixel's fragments newest first (the linked lists prepend), not
// in the order they were drawn: the resolve's insertion sort takes them in draw order.
#if defined(CAPTURE_AB_LINKED)
const bool kFetchNewestFirst = true;
#else
const bool kFetchNewestFirst = false;
#endif

#if defined(CAPTURE_SPAN)
// The contiguous captures: fragment i is node base + i.
uint fetchNodes(uint p, out uint stored) {
  uint base;
  uint n = fetchSpan(p, base, stored);
  gSpanBase = base;
  return n;
}
#endif
#if defined(STRATA_SORT_NODES)
uint fetchFragments(uint p, out uint stored) {
  uint n = fetchNodes(p, stored);
  for (uint i = 0u; i < n; ++i) list[i] = loadNode(nodeOf(i));
  return n;
}
#endif

// For the effects that must know whether a pixel's list is whole (trim, CSG, collide):
// how many fragments pixel p received as far as the capture knows (at least `stored`; a
// k-buffer that is full may have culled more, so it reports one more than it holds), and
// whether what a capture keeps is always the nearest of them (the k-buffers).
#if defined(CAPTURE_AB_FIXED) || defined(CAPTURE_AB_PREFIX) || defined(CAPTURE_KPLUS_SB)
uint fragmentsReceived(uint p, uint stored) { return max(pixelWords[p], stored); }
#elif defined(CAPTURE_SBUFFER)
uint fragmentsReceived(uint p, uint stored) {
  uint first;
  return max(sbufferBin(p, first), stored);
}
#elif defined(CAPTURE_KBUFFER) || defined(CAPTURE_KB_MDT) || defined(CAPTURE_KB_MDT64)
uint fragmentsReceived(uint p, uint stored) { return stored < kK ? stored : stored + 1u; }
#else
// ab_linked (a full pool is counted globally as geometry overflow), bun, bun_ll.
uint fragmentsReceived(uint p, uint stored) { return stored; }
#endif
#if defined(CAPTURE_KBUFFER) || defined(CAPTURE_KB_MDT) || defined(CAPTURE_KB_MDT64) || defined(CAPTURE_KPLUS_SB)
const bool kCaptureKeepsNearest = true;
#else
const bool kCaptureKeepsNearest = false;
#endif

#endif
