// The one sort path of every resolve (and so of every capture): list[0..n) in the reference
// order (depth bits, then primitive id; fragment.glsl). Every loop is bounded by
// n <= kMaxFragments, inside lavapipe's per-invocation loop budget.
//
// On lavapipe (issue 17) an invocation is one lane of an 8-wide SIMD batch of neighbouring
// pixels, local arrays live in scratch memory (every dynamically indexed access is a per-lane
// gather or scatter, one per 32-bit word), a data-dependent loop runs as long as its slowest
// lane and both sides of an if run masked. Measured there on the default scene: the resolve
// without any sort costs 0.35-0.45x its capture's store pass, the sort the rest. Register
// sorting networks (Batcher, 5 / 19 / 63 compare-exchanges for 4 / 8 / 16 fragments) and
// register rank sorts were 3-7x slower than insertion sort there: 16 keys per lane do not
// fit the 16 AVX2 registers, and the straight-line code runs every tier masked.
//
// What is kept (sortNodes): the sort moves one 32-bit key per fragment, not the 16-byte
// fragment. A key is the fragment's depth bits with the low kIndexBits replaced by its
// index i in the fetch order (i < kMaxFragments <= 2^kIndexBits): sorting the keys sorts by
// the truncated depth, and the fragments whose truncated depths are equal (a tie: coplanar
// fragments, or depths within 2^kIndexBits ulps) end up in fetch order, side by side. Those
// groups alone are then re-sorted by the full order (depth bits, primitive id), reading the
// two words from the capture; the lanes of a batch without a tie skip that loop. Then each
// fragment is read once, in order, into list[], or the effect reads from the capture only
// the words it uses (sortedWord: OIT the colour word). Only the fetch reads depth (one word
// per fragment); the insertion moves one word per step instead of four, and takes the keys
// in draw order (a linked list from its end), in which most scenes' fragments arrive nearly
// sorted. The captures give a fragment by its index (capture_fetch.glsl nodeOf); kb_mdt64,
// whose fragments are not nodes, copies them into list[] and keeps the fragment sort
// (sortFragments).
#ifndef STRATA_SORT_GLSL
#define STRATA_SORT_GLSL
#include "fragment.glsl"

// Insertion of f into the sorted list[0..n): the larger fragments move up one slot.
void insertSorted(Fragment f, uint n) {
  uint j = n;
  while (j > 0u && fragmentLess(f, list[j - 1u])) {
    list[j] = list[j - 1u];
    --j;
  }
  list[j] = f;
}

void insertionSort(uint n) {
  for (uint i = 1u; i < n; ++i) insertSorted(list[i], i);
}

void siftDown(uint root, uint n) {
  for (uint guard = 0u; guard < 32u; ++guard) {  // depth of a heap of 2^32 elements
    uint child = 2u * root + 1u;
    if (child >= n) return;
    if (child + 1u < n && fragmentLess(list[child], list[child + 1u])) ++child;
    if (!fragmentLess(list[root], list[child])) return;
    Fragment t = list[root];
    list[root] = list[child];
    list[child] = t;
    root = child;
  }
}

void heapSort(uint n) {
  for (uint i = n / 2u; i > 0u; --i) siftDown(i - 1u, n);
  for (uint end = n; end > 1u; --end) {
    Fragment t = list[0];
    list[0] = list[end - 1u];
    list[end - 1u] = t;
    siftDown(0u, end - 1u);
  }
}

// Sorts list[0..n) in place (the fragments themselves: kb_mdt64).
void sortFragments(uint n) {
  if (n <= 32u) insertionSort(n);
  else heapSort(n);
}

#if defined(STRATA_SORT_NODES)
// Keys: kIndexBits low bits hold the fetch index (kMaxFragments <= 1024, a spec constant,
// so this folds to a constant when the pipeline is compiled).
const uint kIndexBits = kMaxFragments <= 16u ? 4u : kMaxFragments <= 32u ? 5u : kMaxFragments <= 64u ? 6u
                      : kMaxFragments <= 128u ? 7u : kMaxFragments <= 256u ? 8u : kMaxFragments <= 512u ? 9u : 10u;
const uint kIndexMask = (1u << kIndexBits) - 1u;
uint sortKeys[kMaxFragments];

uint keyOf(uint depthBits, uint i) { return (depthBits & ~kIndexMask) | i; }

// Inserts key k into the sorted sortKeys[0..n); returns whether a key with the same
// truncated depth is already there. It is then k's neighbour: the keys are inserted in
// draw order (kFetchNewestFirst: capture_fetch.glsl), so k's index is the largest so far
// (equal truncated depths sort just below k) or, for the linked lists, the smallest (just
// above k).
bool insertKey(uint k, uint n) {
  uint j = n;
  uint above = 0xffffffffu, below = 0u;  // the keys k ends up between (compared already)
  while (j > 0u) {
    uint s = sortKeys[j - 1u];
    if (k >= s) {
      below = s;
      break;
    }
    above = s;
    sortKeys[j] = s;
    --j;
  }
  sortKeys[j] = k;
  if (kFetchNewestFirst) return j < n && (above & ~kIndexMask) == (k & ~kIndexMask);
  return j > 0u && (below & ~kIndexMask) == (k & ~kIndexMask);
}

void siftDownKeys(uint root, uint n) {
  for (uint guard = 0u; guard < 32u; ++guard) {
    uint child = 2u * root + 1u;
    if (child >= n) return;
    if (child + 1u < n && sortKeys[child] < sortKeys[child + 1u]) ++child;
    if (sortKeys[root] >= sortKeys[child]) return;
    uint t = sortKeys[root];
    sortKeys[root] = sortKeys[child];
    sortKeys[child] = t;
    root = child;
  }
}

// (depth bits, primitive id) of the fragment whose key is k.
uvec2 fullOrder(uint k) {
  Fragment f = loadNode(nodeOf(k & kIndexMask));
  return f.xz;
}
bool orderLess(uvec2 a, uvec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }

// The groups of equal truncated depth re-sorted by the full order (insertion within a
// group; the groups are contiguous and in order already).
void sortTies(uint n) {
  for (uint i = 1u; i < n; ++i) {
    uint k = sortKeys[i];
    uvec2 o = fullOrder(k);
    uint j = i;
    while (j > 0u && (sortKeys[j - 1u] & ~kIndexMask) == (k & ~kIndexMask) && orderLess(o, fullOrder(sortKeys[j - 1u]))) {
      sortKeys[j] = sortKeys[j - 1u];
      --j;
    }
    sortKeys[j] = k;
  }
}

// The i-th fragment of the sorted order, read from the capture (after sortNodes).
Fragment sortedFragment(uint i) { return loadNode(nodeOf(sortKeys[i] & kIndexMask)); }
// Its word w alone (loadNodeWord): the effects that use one or two words of a fragment read
// only those (each word is a per-lane loop on lavapipe).
uint sortedWord(uint i, uint w) { return loadNodeWord(nodeOf(sortKeys[i] & kIndexMask), w); }

// The capture's fragments 0..n (nodeOf) in sorted order: sortKeys[0..n) (with
// `materialise` also copied into list[0..n); without it, the effect reads each fragment once
// from the capture: sortedFragment).
void sortNodes(uint n, bool materialise) {
  bool tie = false;
  if (kListBound <= 32u || n <= 32u) {
#if defined(STRATA_FLOOR_RESOLVE_KEYS)
    // Measurement floor (bench_floors.sh): the keys fetched, left in fetch order (no
    // insertion, no tie re-sort); the effect then reads the fragments in that order.
    for (uint i = 0u; i < n; ++i) sortKeys[i] = keyOf(loadNodeDepth(nodeOf(i)), i);
#else
    // In draw order (issue 17): the fragments of most scenes arrive nearly sorted in it, so
    // the insertion moves few keys; a linked list is fetched newest first, so from its end.
    for (uint r = 0u; r < n; ++r) {
      uint i = kFetchNewestFirst ? n - 1u - r : r;
      tie = insertKey(keyOf(loadNodeDepth(nodeOf(i)), i), r) || tie;
    }
#endif
  } else {
    for (uint i = 0u; i < n; ++i) sortKeys[i] = keyOf(loadNodeDepth(nodeOf(i)), i);
    for (uint i = n / 2u; i > 0u; --i) siftDownKeys(i - 1u, n);
    for (uint end = n; end > 1u; --end) {
      uint t = sortKeys[0];
      sortKeys[0] = sortKeys[end - 1u];
      sortKeys[end - 1u] = t;
      siftDownKeys(0u, end - 1u);
    }
    for (uint i = 1u; i < n; ++i) tie = tie || (sortKeys[i - 1u] & ~kIndexMask) == (sortKeys[i] & ~kIndexMask);
  }
  if (tie) sortTies(n);
  if (materialise)
    for (uint i = 0u; i < n; ++i) list[i] = sortedFragment(i);
}
#endif
#endif
