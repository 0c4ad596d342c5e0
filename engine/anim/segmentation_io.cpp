#include "anim/segmentation_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "anim/boundary_cleanup.h"
#include "anim/mesh_animation.h"
#include "core/error.h"

namespace strata::anim {

namespace {
nlohmann::json coloursJson(const SegmentColours& c) {
  nlohmann::json a = nlohmann::json::array();
  for (const Rgb& x : c.colour) a.push_back({x.r, x.g, x.b});
  return a;
}
}  // namespace

void writeSegmentationJson(const std::string& path, const MeshAnimation& anim, const SegmentationResult& r,
                           const SegmentationJsonInfo& info) {
  const SegmentationTimings& t = r.timings;
  nlohmann::json j;
  j["animation"] = anim.name;
  j["vertices"] = anim.vertexCount();
  j["faces"] = anim.faceCount();
  j["poses"] = anim.poseCount();
  j["clusters"] = info.clusters;
  j["method"] = info.method;
  j["feature"] = info.feature;
  j["over_segmentation"] = {{"segments", r.overSegmentation.segmentCount()},
                            {"vertex_segment", r.overSegmentation.segments()}};
  nlohmann::json res = nlohmann::json::array();
  for (const auto& x : r.resolutions) {
    nlohmann::json one = {{"h", x.h},
                          {"segments", labelCount(x.segments)},
                          {"reductions", x.stats.reductions},
                          {"vertex_segment", x.segments},
                          {"segment_colour", coloursJson(x.colours)},
                          {"border_length", measureBorders(anim.faces, anim.rest, x.segments).length},
                          {"border_per_area", measureBorders(anim.faces, anim.rest, x.segments).perArea()}};
    if (!x.cleaned.empty())
      one["cleaned"] = {{"segments", labelCount(x.cleaned)},
                        {"vertex_segment", x.cleaned},
                        {"border_length", x.cleanup.after.length},
                        {"border_per_area", x.cleanup.after.perArea()},
                        {"border_per_area_before", x.cleanup.before.perArea()},
                        {"moved_vertices", x.cleanup.moved},
                        {"absorbed_pieces", x.cleanup.absorbedComponents},
                        {"iterations", x.cleanup.iterations}};
    res.push_back(one);
  }
  j["resolutions"] = res;
  j["baseline"] = {{"kmeans", r.baselineKMeans}, {"region_growing", r.baselineGrowing}};
  if (info.withPoses) {
    nlohmann::json poses = nlohmann::json::array();
    for (std::size_t p = 0; p < r.posePartitions.size(); ++p)
      poses.push_back(
          {{"vertex_cluster", r.posePartitions[p]},
           {"cluster_colour", p < r.poseColours.size() ? coloursJson(r.poseColours[p]) : nlohmann::json::array()}});
    j["pose_partitions"] = poses;
  }
  j["timings_s"] = {{"load", info.loadSeconds},
                    {"feature", t.feature},
                    {"clustering", t.clustering},
                    {"pose_colours", t.poseColours},
                    {"over_segmentation", t.overSegmentation},
                    {"cleaning", t.cleaning},
                    {"boundary_cleanup", t.boundaryCleanup},
                    {"resolution_colours", t.resolutionColours},
                    {"variable", t.variable},
                    {"variable_colours", t.variableColours},
                    {"baseline", t.baseline},
                    {"realtime_replay", t.realtime},
                    {"total_offline", t.totalOffline()}};
  j["colour_space"] = "linear RGB in [0,1], per segment; index with vertex_segment";
  {
    std::error_code ec;
    const auto parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  }
  std::ofstream f(path);
  if (!f) throw InputError(path, "cannot write the JSON output");
  f << j.dump() << '\n';
  if (!f) throw InputError(path, "write failed");
}

void writeColouredPly(const std::string& path, const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xi& faces,
                      const Partition& labels, const SegmentColours& colours) {
  if (static_cast<Eigen::Index>(labels.size()) != x.cols()) throw InputError(path, "one label per vertex is needed");
  for (int l : labels)
    if (l < 0 || static_cast<std::size_t>(l) >= colours.colour.size()) throw InputError(path, "a label has no colour");
  std::ofstream f(path);
  if (!f) throw InputError(path, "cannot write");
  f << "ply\nformat ascii 1.0\ncomment strata segmentation colours\nelement vertex " << x.cols()
    << "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty "
       "uchar blue\n"
    << "element face " << faces.cols() << "\nproperty list uchar int vertex_indices\nend_header\n";
  const auto byte = [](float c) { return static_cast<int>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f)); };
  for (Eigen::Index v = 0; v < x.cols(); ++v) {
    const Rgb c = colours.colour[static_cast<std::size_t>(labels[static_cast<std::size_t>(v)])];
    f << static_cast<float>(x(0, v)) << ' ' << static_cast<float>(x(1, v)) << ' ' << static_cast<float>(x(2, v)) << ' '
      << byte(c.r) << ' ' << byte(c.g) << ' ' << byte(c.b) << '\n';
  }
  for (Eigen::Index t = 0; t < faces.cols(); ++t)
    f << "3 " << faces(0, t) << ' ' << faces(1, t) << ' ' << faces(2, t) << '\n';
  if (!f) throw InputError(path, "write failed");
}

}  // namespace strata::anim
