// Counters every capture keeps beside its storage (set 1, binding 7): what did not fit is
// counted, never dropped silently.
#ifndef STRATA_CAPTURE_STATS_GLSL
#define STRATA_CAPTURE_STATS_GLSL
layout(set = 1, binding = 7, std430) buffer CaptureStats {
  uint geometryOverflow;  // fragments the capture pass could not store
  uint resolveOverflow;   // fragments a resolve could not sort (beyond its local array)
  uint nodeCounter;       // linked-list allocation counter
  uint totalStored;       // S-buffer: total fragments; peeling: pixels left at the bound on passes
  uint culledDraws;       // peeling with culling (thesis 6.4): object draws skipped
} stats;
#endif
