// Output of a segmentation for other programs: JSON (segment id per vertex per resolution,
// colours, timings) and per-vertex-coloured PLY meshes a renderer can draw as they are.
#pragma once

#include <string>

#include <Eigen/Core>

#include "anim/segmentation.h"

namespace strata::anim {

struct SegmentationJsonInfo {
  int clusters = 0;
  std::string method, feature;
  bool withPoses = false;  // also the per-pose partitions and their colours (large)
  double loadSeconds = 0;
};

/// Writes the JSON described in SEGMENTATION.md. Throws InputError when the file cannot be
/// written.
void writeSegmentationJson(const std::string& path, const MeshAnimation& anim, const SegmentationResult& r,
                           const SegmentationJsonInfo& info);

/// ASCII PLY of positions `x` (3 x V) and `faces`, each vertex coloured by its label's colour.
void writeColouredPly(const std::string& path, const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xi& faces,
                      const Partition& labels, const SegmentColours& colours);

}  // namespace strata::anim
