#include "core/error.h"
#include "segment_render.h"

namespace strata::tools {

void renderSegmentFrames(const Eigen::Matrix3Xi&, const std::vector<SegmentFrame>&, uint32_t, uint32_t) {
  throw InputError("--png", "rendering needs the GPU build (configure with -DSTRATA_BUILD_GPU=ON)");
}

}  // namespace strata::tools
