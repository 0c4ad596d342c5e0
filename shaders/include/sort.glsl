// Per-pixel sort of list[0..n) into the reference order (depth, then primitive id):
// insertion sort for short lists, heapsort (O(n log n), no recursion) above. Every loop is
// bounded by n <= kMaxFragments, inside lavapipe's per-invocation loop budget.
#ifndef STRATA_SORT_GLSL
#define STRATA_SORT_GLSL
#include "fragment.glsl"

void insertionSort(uint n) {
  for (uint i = 1u; i < n; ++i) {
    Fragment f = list[i];
    uint j = i;
    while (j > 0u && fragmentLess(f, list[j - 1u])) {
      list[j] = list[j - 1u];
      --j;
    }
    list[j] = f;
  }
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

void sortFragments(uint n) {
  if (n <= 32u) insertionSort(n);
  else heapSort(n);
}
#endif
