// The whole pipeline of thesis ch. 3 on one animation, with the step timings of Table 3.1:
// feature -> per-pose partitioning -> over-segmentation -> p2p-cleaning for each h ->
// colour propagation; plus the variable segmentation and the global baselines.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "anim/boundary_cleanup.h"
#include "anim/clustering.h"
#include "anim/colour_propagation.h"
#include "anim/features.h"
#include "anim/mesh_graph.h"
#include "anim/oversegmentation.h"
#include "anim/p2p_cleaning.h"

namespace strata::anim {

struct MeshAnimation;

struct SegmentationOptions {
  FeatureOptions feature;
  PosePartitionOptions partition;
  std::vector<double> h = {0.05, 0.1, 0.2};  // one cleaned resolution per value
  int cleaningRounds = 1;                    // CleaningOptions::maxRounds
  bool variable = true;                      // also compute the variable segmentation (3.2.3)
  bool baseline = true;                      // also compute the global baselines
  /// Boundary clean-up of every resolution (Resolution::cleaned; boundary_cleanup.h);
  /// iterations 0 with this on still makes the segments connected.
  bool cleanBoundaries = true;
  BoundaryCleanupOptions boundary;
  bool realtime = false;  // also replay the poses as a stream: join + clean (first h) at every arrival (3.2.2)
};

/// Seconds per step, as the columns of Table 3.1.
struct SegmentationTimings {
  double feature = 0;            // per-pose feature compute
  double clustering = 0;         // per-pose partitioning compute
  double poseColours = 0;        // colour propagation over the pose partitionings
  double overSegmentation = 0;   // Alg. 3.1 (all prefix levels)
  double cleaning = 0;           // Alg. 3.2, all h values together
  double variable = 0;           // variable segmentation compute
  double variableColours = 0;    // its colour propagation
  double resolutionColours = 0;  // colours of the cleaned resolutions
  double baseline = 0;           // k-means + region growing on the mean feature
  double boundaryCleanup = 0;    // boundary clean-up, all h values together (not in Table 3.1)
  double realtime = 0;           // the streamed replay: all arrivals' joins and cleanings (not the features)
  double totalOffline() const { return feature + clustering + overSegmentation + cleaning; }
};

struct Resolution {
  double h = 0;
  Partition segments;
  SegmentColours colours;
  CleaningStats stats;
  /// The segments after the boundary clean-up (empty when it is off) and its report
  /// (border length per area before = of `segments`, after = of `cleaned`).
  Partition cleaned;
  BoundaryCleanupReport cleanup;
};

struct SegmentationResult {
  FeatureSequence feature;
  std::vector<Partition> posePartitions;
  std::vector<SegmentColours> poseColours;
  OverSegmentation overSegmentation;
  std::vector<Resolution> resolutions;  // in the order of options.h
  std::vector<Partition> variable;
  std::vector<SegmentColours> variableColours;
  Partition baselineKMeans, baselineGrowing;
  Partition realtimeFinal;  // the streamed result after the last pose (equals resolutions[0])
  SegmentationTimings timings;
};

SegmentationResult segmentAnimation(const MeshAnimation& anim, const MeshGraph& g, const SegmentationOptions& options);

}  // namespace strata::anim
