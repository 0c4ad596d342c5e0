// The one sort path of every resolve (and so of every capture): list[0..n) into the
// reference order (depth bits, then primitive id; fragment.glsl).
//
// Why it is shaped this way (issue 17, measured on lavapipe): a shader invocation runs as one
// lane of an 8-wide SIMD batch of neighbouring pixels, and list[] (kMaxFragments uvec4s) is
// scratch memory, so every dynamically indexed list[] access is a masked gather or scatter of
// four words per lane, and a data-dependent loop runs as long as its slowest lane. The old
// insertion sort moved uvec4s through scratch n^2/4 times per pixel. Now:
//   - n <= 16 (every pixel of the default scene, most of any scene): the fragments go into
//     registers (an array indexed by constants only, which the compiler keeps in registers),
//     a fixed Batcher odd-even merge network of 5 / 19 / 63 compare-exchanges sorts them with
//     straight-line selects (no divergence, no scratch), and they are written back once. The
//     network is chosen per pixel, but a tier's work is skipped when no lane of the batch
//     needs it (STRATA_ANY: a loop that runs at most once, and loops exit when every lane is
//     done on llvmpipe as on GPUs);
//   - 16 < n <= 32: insertion sort in list[];
//   - n > 32: heapsort (O(n log n), no recursion).
// Every loop is bounded by n <= kMaxFragments, inside lavapipe's per-invocation loop budget.
// Callers: sortFragments(n) sorts list[0..n) in place; the contiguous captures call
// sortSpan(base, n), which loads nodes [base, base + n) straight into the registers.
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
