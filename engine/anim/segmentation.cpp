#include "anim/segmentation.h"

#include <chrono>

#include "anim/mesh_animation.h"
#include "anim/parallel.h"
#include "core/error.h"
#include "core/parameter_error.h"

namespace strata::anim {

namespace {
class Stopwatch {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - start_).count();
    start_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};
}  // namespace

SegmentationResult segmentAnimation(const MeshAnimation& anim, const MeshGraph& g, const SegmentationOptions& o) {
  validateAnimation(anim, anim.name.empty() ? "animation" : anim.name);
  if (g.vertexCount != anim.vertexCount())
    throw InputError("segmentation", "graph and animation differ in vertex count");
  if (o.partition.clusters < 1) throw ParameterError("clusters", "must be at least 1");
  for (double h : o.h)
    if (!(h >= 0.0 && h <= 1.0)) throw ParameterError("h", "every h must be in [0, 1]");
  SegmentationResult r;
  Stopwatch sw;
  r.feature = computeFeature(anim, o.feature);
  r.timings.feature = sw.lap();
  r.posePartitions = partitionPoses(g, r.feature, o.partition);
  r.timings.clustering = sw.lap();
  r.overSegmentation = overSegmentLevels(g, r.posePartitions);
  r.timings.overSegmentation = sw.lap();
  // The per-pose tables and the resolutions are independent (3.2.4): workers
  // (o.partition.threads, 0 = all cores) when the work pays for them. A resolution costs about
  // 175 instructions per OS(A) segment and pose (measured on horse-gallop and samba, issue 17);
  // below kParallelSegmentPoses (horse-gallop: 738 x 48, about 0.6 ms a resolution) starting a
  // thread and waiting for a core under load costs more than the split saves (SEGMENTATION.md).
  constexpr long long kParallelSegmentPoses = 100'000;
  const long long segmentPoses =
      static_cast<long long>(r.overSegmentation.segmentCount()) * static_cast<long long>(r.posePartitions.size());
  const int cleaningThreads = segmentPoses < kParallelSegmentPoses ? 1 : o.partition.threads;
  const CleaningContext ctx = prepareCleaning(g, r.posePartitions, r.overSegmentation, cleaningThreads);
  r.resolutions.resize(o.h.size());
  parallelFor(static_cast<int>(o.h.size()), cleaningThreads, [&](int i) {
    Resolution& res = r.resolutions[static_cast<std::size_t>(i)];
    res.h = o.h[static_cast<std::size_t>(i)];
    res.segments = p2pClean(ctx, {res.h, 0, o.cleaningRounds}, &res.stats);
  });
  r.timings.cleaning = sw.lap();
  if (o.cleanBoundaries) {
    for (Resolution& res : r.resolutions)
      res.cleaned = cleanSegmentBoundaries(anim, g, res.segments, o.boundary, &res.cleanup);
    r.timings.boundaryCleanup = sw.lap();
  }
  r.poseColours = colourSequence(g, r.posePartitions);
  r.timings.poseColours = sw.lap();
  for (std::size_t i = 0; i < r.resolutions.size(); ++i)
    r.resolutions[i].colours = i == 0 ? colourFirst(g, r.resolutions[0].segments)
                                      : propagateColours(g, r.resolutions[i - 1].segments, r.resolutions[i - 1].colours,
                                                         r.resolutions[i].segments);
  r.timings.resolutionColours = sw.lap();
  if (o.variable) {
    r.variable = variableSegmentation(g, r.posePartitions);
    r.timings.variable = sw.lap();
    r.variableColours = colourSequence(g, r.variable);
    r.timings.variableColours = sw.lap();
  }
  if (o.baseline) {
    const Eigen::VectorXd mean = meanFeature(r.feature);
    r.baselineKMeans = kMeans1D(mean, o.partition.clusters);
    r.baselineGrowing = regionGrowing(g, mean, o.partition.clusters, o.partition.iterations);
    r.timings.baseline = sw.lap();
  }
  if (o.realtime && !o.h.empty()) {
    // 3.2.2: every arriving pose partition is joined with the running over-segmentation and
    // the result is cleaned again, as a viewer of a streamed animation would do.
    RealtimeSegmenter rt(g);
    for (const Partition& p : r.posePartitions) {
      rt.addPose(p);
      const CleaningContext c = prepareCleaning(g, rt.posePartitions(), rt.overSegmentation());
      r.realtimeFinal = p2pClean(c, {o.h.front(), 0, o.cleaningRounds});
    }
    r.timings.realtime = sw.lap();
  }
  return r;
}

}  // namespace strata::anim
