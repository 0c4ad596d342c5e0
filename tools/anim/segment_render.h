// Renders segmented frames to PNG through the engine (render graph + Z-buffer pass): each
// segment becomes an object of its colour, faces assigned by their first vertex's label.
// Built only with STRATA_BUILD_GPU (segment_render_gpu.cpp); without it the call says so.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "anim/colour_propagation.h"
#include "anim/mesh_graph.h"

namespace strata::tools {

struct SegmentFrame {
  std::string file;  // PNG path
  const Eigen::Matrix3Xd* positions;
  const anim::Partition* labels;  // per vertex
  const anim::SegmentColours* colours;
};

/// Renders every frame at width x height with one camera framing all of them.
void renderSegmentFrames(const Eigen::Matrix3Xi& faces, const std::vector<SegmentFrame>& frames, uint32_t width,
                         uint32_t height);

}  // namespace strata::tools
