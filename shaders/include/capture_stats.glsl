// Counters every capture keeps beside its storage (set 1, binding 7): what did not fit is
// counted, never dropped silently.
#ifndef STRATA_CAPTURE_STATS_GLSL
#define STRATA_CAPTURE_STATS_GLSL
layout(set = 1, binding = 7, std430) buffer CaptureStats {
  uint geometryOverflow;  // fragments the capture pass could not store
  uint resolveOverflow;   // fragments a resolve could not sort (beyond its local array)
  uint nodeCounter;       // linked-list allocation counter
  uint totalStored;       // S-buffer: total fragments (sum of the shared counters)
} stats;
#endif
