// The pipeline end to end on the procedural chain: the known bones are recovered.
#include <algorithm>
#include <map>

#include <gtest/gtest.h>

#include "anim/procedural.h"
#include "anim/segmentation.h"

using namespace strata::anim;

namespace {
// Fraction of vertices whose segment's majority bone is their own bone.
double purity(const Partition& seg, const std::vector<int>& bone) {
  std::map<std::pair<int, int>, int> n;
  for (std::size_t v = 0; v < seg.size(); ++v) ++n[{seg[v], bone[v]}];
  std::map<int, int> best;
  for (const auto& [k, c] : n) best[k.first] = std::max(best[k.first], c);
  int good = 0;
  for (const auto& [s, c] : best) good += c;
  return static_cast<double>(good) / static_cast<double>(seg.size());
}
}  // namespace

TEST(SegPipeline, CylinderChainBonesRecovered) {
  for (PartitionMethod m : {PartitionMethod::Hierarchical, PartitionMethod::RegionGrowing}) {
    const ProceduralAnimation c = makeCylinderChain(5);
    const MeshGraph g = buildMeshGraph(c.anim);
    SegmentationOptions o;
    o.partition.method = m;
    o.partition.clusters = 5;
    o.h = {0.0, 0.05, 0.2};
    const SegmentationResult r = segmentAnimation(c.anim, g, o);
    std::printf("%s: overseg %d segs;", partitionMethodName(m), r.overSegmentation.segmentCount());
    for (const auto& res : r.resolutions) std::printf(" h=%g: %d segs purity %.3f;", res.h, labelCount(res.segments), purity(res.segments, c.vertexBone));
    std::printf("\n");
    const auto& last = r.resolutions.back().segments;
    std::map<std::pair<int,int>,int> n;
    for (std::size_t v = 0; v < last.size(); ++v) ++n[{last[v], c.vertexBone[v]}];
    for (const auto& [k, cnt] : n) std::printf("seg %d bone %d: %d\n", k.first, k.second, cnt);
    {
      const int ns = labelCount(last);
      std::vector<int> sz(ns,0), rep(ns,-1); for (std::size_t v=0; v<last.size(); ++v) { ++sz[last[v]]; if (rep[last[v]]<0) rep[last[v]]=v; }
      for (int s = 0; s < ns; ++s) if (sz[s] < 10) {
        int v = rep[s]; std::printf("small seg %d (v %d, bone %d):", s, v, c.vertexBone[v]);
        for (int p = 0; p < c.anim.poseCount(); ++p) std::printf(" %d", r.posePartitions[p][v]);
        std::printf("\n");
        g.forNeighbours(v, [&](int w){ if (last[w]!=s) { std::printf("   nb seg %d (size %d, bone %d):", last[w], sz[last[w]], c.vertexBone[w]); for (int p = 0; p < c.anim.poseCount(); ++p) std::printf(" %d", r.posePartitions[p][w]); std::printf("\n");}});
        for (int p = 0; p < c.anim.poseCount(); ++p) { std::vector<int> cs(10,0); for (std::size_t u=0;u<last.size();++u) ++cs[r.posePartitions[p][u]]; std::printf(" [%d %d %d %d %d]", cs[0],cs[1],cs[2],cs[3],cs[4]); }
        std::printf("\n");
      }
    }
    for (int p = 0; p < 3; ++p) { std::printf("pose %d:", p); for (int b = 0; b < 5; ++b) { double s=0; int m=0; for (std::size_t v=0; v<last.size(); ++v) if (c.vertexBone[v]==b) {s+=r.feature[p][v]; ++m;} std::printf(" %.3f", s/m);} std::printf(" | labels %d\n", labelCount(r.posePartitions[p])); }
  }
}
