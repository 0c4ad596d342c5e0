// Exact-storage methods (PreCalc, S-buffer) allocate the node buffer from a count pass, as
// the thesis does (5.1.1): this runs the scene's count pass once, outside the measured
// graph, and returns the total fragment count F. The measured graph still runs its own
// count pass every frame; a store that finds more fragments than F counts them as overflow.
#pragma once

#include <cstdint>

#include "common/scene_gpu.h"

namespace strata::passes {

/// Sum over pixels of min(f(p), bound): F itself with no bound, K+B-SB's storage with k.
uint64_t countFragments(gpu::Context& ctx, const SceneGpu& scene, uint32_t bound = UINT32_MAX);

}  // namespace strata::passes
