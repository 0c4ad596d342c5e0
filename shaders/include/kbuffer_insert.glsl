// Insertion into a k-buffer region [base, base + cap) of the node pool whose fill count is
// `n` (thesis 7.1.2). Both keep the current maximum (in the reference order: depth, then
// primitive id) at slot 0, so a fragment at or behind it can be culled before the lock.
//   max-array: insert while not full (the maximum swapped to slot 0); when full, replace the
//              maximum and rescan the k slots for the new one;
//   max-heap (Alg. 7.7): sift up while not full; when full, replace the root and sift down,
//              O(log k).
// Returns the new fill count. Every loop is bounded by cap.
#ifndef STRATA_KBUFFER_INSERT_GLSL
#define STRATA_KBUFFER_INSERT_GLSL
#include "capture_storage.glsl"

uint arrayInsert(uint base, uint cap, uint n, Fragment f) {
  if (n < cap) {
    if (n == 0u) {
      storeNode(base, f);
    } else {
      Fragment m = loadNode(base);
      if (fragmentLess(m, f)) {
        storeNode(base + n, m);
        storeNode(base, f);
      } else {
        storeNode(base + n, f);
      }
    }
    return n + 1u;
  }
  if (!fragmentLess(f, loadNode(base))) return n;
  // Replace the maximum, then bring the new maximum to slot 0.
  uint best = 0u;
  Fragment bestF = f;
  for (uint i = 1u; i < cap; ++i) {
    Fragment g = loadNode(base + i);
    if (fragmentLess(bestF, g)) {
      best = i;
      bestF = g;
    }
  }
  if (best != 0u) storeNode(base + best, f);
  storeNode(base, bestF);
  return n;
}

// Max-heap sift-down in [base, base + cap): f goes to slot i, whose children are heaps, and
// moves down past every larger child (32 levels bound any cap a pixel can have).
void heapSiftDown(uint base, uint cap, uint i, Fragment f) {
    for (uint guard = 0u; guard < 32u; ++guard) {
      uint child = 2u * i + 1u;
      if (child >= cap) break;
      Fragment c = loadNode(base + child);
      if (child + 1u < cap) {
        Fragment c2 = loadNode(base + child + 1u);
        if (fragmentLess(c, c2)) {
          child += 1u;
          c = c2;
        }
      }
      if (!fragmentLess(f, c)) break;
      storeNode(base + i, c);
      i = child;
    }
    storeNode(base + i, f);
}

uint heapInsert(uint base, uint cap, uint n, Fragment f) {
  if (n < cap) {
    uint i = n;
    for (uint guard = 0u; guard < 32u && i > 0u; ++guard) {
      uint parent = (i - 1u) / 2u;
      Fragment pf = loadNode(base + parent);
      if (!fragmentLess(pf, f)) break;
      storeNode(base + i, pf);
      i = parent;
    }
    storeNode(base + i, f);
    return n + 1u;
  }
  if (!fragmentLess(f, loadNode(base))) return n;
  heapSiftDown(base, cap, 0u, f);  // f replaces the maximum at the root
  return n;
}

// Arranges a full region [base, base + cap) filled in any order for the full-phase insertion:
// the max-array's maximum to slot 0, or the max-heap built bottom-up (Floyd, O(cap)).
void readyFullRegion(bool heap, uint base, uint cap) {
  if (!heap) {
    uint best = 0u;
    Fragment bestF = loadNode(base);
    for (uint i = 1u; i < cap; ++i) {
      Fragment g = loadNode(base + i);
      if (fragmentLess(bestF, g)) {
        best = i;
        bestF = g;
      }
    }
    if (best != 0u) {
      storeNode(base + best, loadNode(base));
      storeNode(base, bestF);
    }
    return;
  }
  for (uint r = cap / 2u; r > 0u; --r) heapSiftDown(base, cap, r - 1u, loadNode(base + r - 1u));
}

uint kInsert(bool heap, uint base, uint cap, uint n, Fragment f) {
  return heap ? heapInsert(base, cap, n, f) : arrayInsert(base, cap, n, f);
}
#endif
