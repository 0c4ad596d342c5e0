// Counters every capture keeps beside its storage (set 1, kBindingStats): what did not fit is
// counted, never dropped silently. The members, in order, and what each counts are declared
// once in shaders/abi/storage_abi.json ("stats"): C++ reads the same words as
// strata::abi::CaptureStats. One meaning per word: ab_linked's node counter, the S-buffer's
// total, peeling's iterations and pixels left at the bound each have their own.
#ifndef STRATA_CAPTURE_STATS_GLSL
#define STRATA_CAPTURE_STATS_GLSL
#include "strata_abi.glsl"
layout(set = kSetCapture, binding = kBindingStats, std430) buffer CaptureStats { STRATA_CAPTURE_STATS_MEMBERS } stats;
#endif
