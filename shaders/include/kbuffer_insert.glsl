// Insertion into a k-buffer region [base, base + cap) of the node pool whose fill count is
// `n` (thesis 7.1.2). Both keep the current maximum (in the reference order: depth, then
// primitive id) at slot 0, so a fragment at or behind it can be culled before the lock.
//   max-array: insert while not full (the maximum swapped to slot 0); when full, replace the
//              maximum and rescan the k slots for the new one;
//   max-heap (Alg. 7.7): sift up while not full; when full, replace the root and sift down,
//              O(log k).
// The full-region insertion (kFullInsert) is one routine for every variant, and it also
// brings a region filled in any order (the lock-free fill phase of kplus_store.glsl) into
// order first. On lavapipe every statement of a shader runs for every 8-lane batch with the
// lanes masked, whatever path the lanes take (docs/PERFORMANCE.md), so the full phase is
// written with one copy of its sift-down / max-scan and as few storage accesses as it needs
// (issue 17). Every loop is bounded by cap.
#ifndef STRATA_KBUFFER_INSERT_GLSL
#define STRATA_KBUFFER_INSERT_GLSL
#include "capture_storage.glsl"

// Max-heap sift-down in [base, base + cap): g goes to slot i, whose children are heaps, and
// moves down past every larger child. Each level stores once: the larger child moved up, or
// g where it stops. A heap of cap < 2^32 nodes has at most 32 levels, so the guard never cuts
// a sift short.
void heapSiftDown(uint base, uint cap, uint i, Fragment g) {
  for (uint guard = 0u; guard < 32u; ++guard) {
    uint child = 2u * i + 1u;
    Fragment c = g;  // no child: g stops here
    if (child < cap) {
      c = loadNode(base + child);
      if (child + 1u < cap) {
        Fragment c2 = loadNode(base + child + 1u);
        if (fragmentLess(c, c2)) {
          child += 1u;
          c = c2;
        }
      }
    }
    bool up = fragmentLess(g, c);
    storeNode(base + i, up ? c : g);
    if (!up) break;
    i = child;
  }
}

// Max-array: slot 0's fragment is replaced by g; brings the maximum of the region back to
// slot 0 (g goes to the slot the maximum leaves).
// The scan runs over node indices (base + 1 .. base + cap - 1), not 1 .. cap - 1: with a
// constant trip count (cap is the spec constant k in kplus_store.glsl) the shader compiler
// unrolls the loop, and llvmpipe then runs all k - 1 masked loads for every batch.
void arrayPlaceMax(uint base, uint cap, Fragment g) {
  uint best = base;
  Fragment bestF = g;
  for (uint i = base + 1u; i < base + cap; ++i) {
    Fragment c = loadNode(i);
    if (fragmentLess(bestF, c)) {
      best = i;
      bestF = c;
    }
  }
  if (best != base) storeNode(best, g);
  storeNode(base, bestF);
}

// Insertion of f into a full region (Alg. 7.7's full branch: f replaces the maximum if it is
// in front of it, then the order is restored). `ordered` false: the region was filled in any
// order, so it is first brought into order: the max-heap built bottom-up (Floyd: sift-downs at
// cap/2 - 1 .. 0, O(cap)), the max-array's maximum moved to slot 0 (one scan). The ordering
// steps and the insertion are jobs of one loop, so the sift-down (or the scan) is compiled
// once. Returns whether f was kept.
bool kFullInsert(bool heap, uint base, uint cap, bool ordered, Fragment f) {
  uint jobs = ordered ? 0u : (heap ? cap / 2u : 1u);
  bool kept = false;
  for (uint j = 0u; j <= jobs; ++j) {
    bool insert = j == jobs;
    uint i = (heap && !insert) ? jobs - 1u - j : 0u;
    Fragment s = loadNode(base + i);  // the sift's start (build) or the maximum (insertion)
    kept = insert && fragmentLess(f, s);
    if (insert && !kept) break;  // f at or behind the maximum: not kept
    Fragment g = insert ? f : s;
    if (heap) heapSiftDown(base, cap, i, g);
    else arrayPlaceMax(base, cap, g);
  }
  return kept;
}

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
  kFullInsert(false, base, cap, true, f);
  return n;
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
  kFullInsert(true, base, cap, true, f);
  return n;
}

uint kInsert(bool heap, uint base, uint cap, uint n, Fragment f) {
  return heap ? heapInsert(base, cap, n, f) : arrayInsert(base, cap, n, f);
}
#endif
