// The one sort path of every resolve (and so of every capture): list[0..n) into the
// reference order (depth bits, then primitive id; fragment.glsl): insertion sort up to 32
// fragments, heapsort (O(n log n), no recursion) above. Every loop is bounded by
// n <= kMaxFragments, inside lavapipe's per-invocation loop budget.
//
// On lavapipe (issue 17) an invocation is one lane of an 8-wide SIMD batch of neighbouring
// pixels, list[] lives in scratch memory (every dynamically indexed access is a per-lane
// gather or scatter of four words), a data-dependent loop runs as long as its slowest lane
// and both sides of an if run masked. Measured there on the default scene: the resolve
// without any sort costs 0.35-0.45x its capture's store pass, the sort the rest. Register
// sorting networks (Batcher, 5 / 19 / 63 compare-exchanges for 4 / 8 / 16 fragments) and
// register rank sorts (keys only, each fragment written once at its rank) were 3-7x slower
// than insertion sort there: 16 uvec4 or uvec2 keys per lane do not fit the 16 AVX2
// registers, and the straight-line code runs every tier masked. What is kept: the
// contiguous captures (CAPTURE_SPAN) insert each node into list[] as it is read
// (sortSpan), so no fragment is written unsorted and read back.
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

// Sorts list[0..n) in place.
void sortFragments(uint n) {
  if (n <= 32u) insertionSort(n);
  else heapSort(n);
}

#if defined(STRATA_SORT_SPAN)
// The contiguous captures: nodes [base, base + n) are inserted into list[] as they are
// read (short lists), so no fragment is written unsorted and read back.
void sortSpan(uint base, uint n) {
  if (n <= 32u) {
    for (uint i = 0u; i < n; ++i) insertSorted(loadNode(base + i), i);
  } else {
    for (uint i = 0u; i < n; ++i) list[i] = loadNode(base + i);
    heapSort(n);
  }
}
#endif
#endif
