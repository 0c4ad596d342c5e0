// strata-anim segment: the multi-resolution segmentation of thesis ch. 3 on an OBJ
// sequence, with the step timings of Table 3.1. Writes the per-vertex segment ids of each
// resolution and their colours as JSON, and optionally per-vertex-coloured PLY frames.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "anim/gltf_animation.h"
#include "anim/mesh_animation.h"
#include "anim/segmentation.h"
#include "anim/segmentation_io.h"
#include "anim/subdivision.h"
#include "command.h"
#include "core/error.h"
#include "core/output_path.h"
#include "segment_render.h"

namespace {
namespace fs = std::filesystem;
using namespace strata::anim;
const char* kCmd = "strata-anim segment";

const char* kUsage =
    "usage: strata-anim segment (--anim DIR | --gltf FILE) [options]\n"
    "  --anim DIR            OBJ sequence folder (rest pose DIR.obj beside it)\n"
    "  --gltf FILE           or a glTF 2.0 file (.gltf/.glb): skins and morph targets baked to poses\n"
    "  --gltf-poses N        poses sampled from the glTF animation (default: 24 per second)\n"
    "  --clusters N          clusters per pose (default 10)\n"
    "  --h H[,H...]          p2p-cleaning parameters in [0,1], one resolution each (default 0.05,0.1,0.2)\n"
    "  --rounds R            p2p-cleaning reduction rounds per pose (default 1; 0: until none applies)\n"
    "  --boundary-rounds N   boundary clean-up: motion-driven border rounds (default 5; 0: connectivity only)\n"
    "  --no-boundary-cleanup leave the segments as the p2p-cleaning gives them (no 'cleaned' in the JSON)\n"
    "  --method M            hierarchical (default) | growing\n"
    "  --feature F           rotation (default) | velocity | acceleration\n"
    "  --reference R         rest (default) | previous: reference pose of the rotation angle\n"
    "  --poses N             use only the first N poses\n"
    "  --subdivide-to V      midpoint-subdivide every pose to about V vertices first\n"
    "  --realtime            also time the streamed (real-time, 3.2.2) replay: join + clean at every pose\n"
    "  --threads N           worker threads (default: all cores)\n"
    "  --out FILE            JSON output (segment id per vertex per resolution, colours, timings)\n"
    "  --with-poses          also write the per-pose partitions and their colours to the JSON\n"
    "  --export-frames DIR   write per-vertex-coloured PLY frames (one per resolution, plus the pose partition)\n"
    "  --png DIR             render the frames (see --frames) of every resolution to PNG through the engine\n"
    "  --frames LIST         frames to export, e.g. 0,10,47 (default: first, middle, last)\n";

int parseInt(const std::string& opt, const std::string& v, int lo, int hi) {
  try {
    std::size_t used = 0;
    const long long x = std::stoll(v, &used);
    if (used != v.size() || x < lo || x > hi) throw std::invalid_argument(v);
    return static_cast<int>(x);
  } catch (const std::exception&) {
    throw strata::InputError(
        opt, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" + v + "'");
  }
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

std::vector<double> parseHList(const std::string& v) {
  std::vector<double> hs;
  for (const std::string& item : splitList(v)) {
    try {
      std::size_t used = 0;
      const double h = std::stod(item, &used);
      if (used != item.size() || !(h >= 0.0 && h <= 1.0)) throw std::invalid_argument(item);
      hs.push_back(h);
    } catch (const std::exception&) {
      throw strata::InputError("--h", "expected numbers in [0, 1] separated by commas, got '" + v + "'");
    }
  }
  if (hs.empty()) throw strata::InputError("--h", "no value given");
  return hs;
}

int runSegment(const std::vector<std::string>& args) {
  std::string dir, gltf, out, exportDir, framesArg, pngDir;
  GltfBakeOptions bake;
  SegmentationOptions o;
  int poseLimit = 0, subdivideTo = 0;
  bool withPoses = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& { return strata::tools::optionValue(kCmd, args, i); };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--anim")
      dir = value();
    else if (a == "--gltf")
      gltf = value();
    else if (a == "--gltf-poses")
      bake.poses = parseInt(a, value(), 1, 10000);
    else if (a == "--clusters")
      o.partition.clusters = parseInt(a, value(), 1, 100000);
    else if (a == "--h")
      o.h = parseHList(value());
    else if (a == "--method")
      o.partition.method = parsePartitionMethod(value());
    else if (a == "--feature")
      o.feature.kind = parseFeatureKind(value());
    else if (a == "--reference") {
      const std::string& r = value();
      if (r == "rest")
        o.feature.reference = ReferencePose::Rest;
      else if (r == "previous")
        o.feature.reference = ReferencePose::Previous;
      else
        throw strata::InputError(a, "expected rest or previous, got '" + r + "'");
    } else if (a == "--poses")
      poseLimit = parseInt(a, value(), 1, 1 << 30);
    else if (a == "--subdivide-to")
      subdivideTo = parseInt(a, value(), 1, 50'000'000);
    else if (a == "--threads") {
      o.partition.threads = parseInt(a, value(), 0, 1024);
      o.feature.threads = o.partition.threads;
    } else if (a == "--out")
      out = value();
    else if (a == "--with-poses")
      withPoses = true;
    else if (a == "--realtime")
      o.realtime = true;
    else if (a == "--rounds")
      o.cleaningRounds = parseInt(a, value(), 0, 1 << 30);
    else if (a == "--boundary-rounds")
      o.boundary.iterations = parseInt(a, value(), 0, 1000);
    else if (a == "--no-boundary-cleanup")
      o.cleanBoundaries = false;
    else if (a == "--export-frames")
      exportDir = value();
    else if (a == "--png")
      pngDir = value();
    else if (a == "--frames")
      framesArg = value();
    else
      throw strata::InputError(kCmd, "unknown option '" + a + "' (see --help)");
  }
  if (dir.empty() == gltf.empty()) throw strata::InputError(kCmd, "give one of --anim DIR or --gltf FILE (see --help)");

  // Outputs first (the one rule, core/output_path.h), then the input (the one input rule:
  // --anim takes an OBJ folder or a glTF file, as in every command; --gltf a glTF file).
  if (!out.empty()) strata::prepareOutputFile(out, {}, "JSON output (--out)");
  if (!exportDir.empty()) strata::prepareOutputDir(exportDir, "PLY folder (--export)");
  if (!pngDir.empty()) strata::prepareOutputDir(pngDir, "PNG folder (--png)");
  const auto t0 = std::chrono::steady_clock::now();
  MeshAnimation anim = dir.empty() ? loadGltfAnimation(gltf, bake) : loadAnimation(dir, bake);
  if (poseLimit > 0 && poseLimit < anim.poseCount()) anim.poses.resize(static_cast<std::size_t>(poseLimit));
  if (subdivideTo > anim.vertexCount()) anim = subdivideToVertexCount(anim, subdivideTo);
  const double loadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::vector<int> frames;
  if (!framesArg.empty())
    for (const std::string& s : splitList(framesArg))
      frames.push_back(parseInt("--frames", s, 0, anim.poseCount() - 1));
  else
    frames = {0, anim.poseCount() / 2, anim.poseCount() - 1};

  const MeshGraph g = buildMeshGraph(anim);
  const bool longRun = static_cast<long long>(anim.poseCount()) * anim.vertexCount() > 300'000;
  if (longRun)
    o.partition.progress = [tty = isatty(fileno(stderr)) != 0](int done, int total) {
      // On a terminal one line rewritten in place; in a log every quarter.
      if (tty)
        std::fprintf(stderr, "\rclustering poses %d/%d", done, total);
      else if (done == total || (4 * done / total) != (4 * (done - 1) / total))
        std::fprintf(stderr, "clustering poses %d/%d\n", done, total);
      if (tty && done == total) std::fputc('\n', stderr);
    };
  const SegmentationResult r = segmentAnimation(anim, g, o);
  const SegmentationTimings& t = r.timings;

  std::printf("%s: %d vertices, %d faces, %d poses, %d clusters/pose (%s, %s), load %.3f s\n", anim.name.c_str(),
              anim.vertexCount(), anim.faceCount(), anim.poseCount(), o.partition.clusters,
              partitionMethodName(o.partition.method), featureName(o.feature.kind), loadSeconds);
  std::printf("Table 3.1 (seconds)\n");
  std::printf("  per-pose clustering: feature %.4f  clustering %.4f  propagate colours %.4f\n", t.feature, t.clustering,
              t.poseColours);
  std::printf("  over-segmentation:   %.4f (%d segments)\n", t.overSegmentation, r.overSegmentation.segmentCount());
  std::printf("  p2p-cleaning:        %.4f for %zu resolutions:", t.cleaning, r.resolutions.size());
  for (const auto& res : r.resolutions) std::printf("  h=%g -> %d", res.h, labelCount(res.segments));
  std::printf("\n  resolution colours:  %.4f\n", t.resolutionColours);
  if (o.cleanBoundaries) {
    std::printf("  boundary clean-up:   %.4f (border length per segment area, before -> after; not in Table 3.1)\n",
                t.boundaryCleanup);
    for (const auto& res : r.resolutions)
      std::printf(
          "    h=%g: %d -> %d segments, border/area %.4f -> %.4f, %d vertices moved, %d pieces absorbed, %d rounds\n",
          res.h, labelCount(res.segments), labelCount(res.cleaned), res.cleanup.before.perArea(),
          res.cleanup.after.perArea(), res.cleanup.moved, res.cleanup.absorbedComponents, res.cleanup.iterations);
  }
  if (o.variable) {
    int maxSegs = 0;
    for (const auto& v : r.variable) maxSegs = std::max(maxSegs, labelCount(v));
    std::printf("  variable:            %.4f (up to %d segments)  propagate colours %.4f\n", t.variable, maxSegs,
                t.variableColours);
  }
  std::printf("  baseline (global):   %.4f (k-means %d, region growing %d segments)\n", t.baseline,
              labelCount(r.baselineKMeans), labelCount(r.baselineGrowing));
  std::printf("  total off-line:      %.4f (feature + clustering + over-segmentation + cleaning)\n", t.totalOffline());
  if (o.realtime)
    std::printf(
        "  real-time replay:    %.4f (join + clean h=%g at each of %d arrivals; %.4f per pose; + feature and "
        "clustering %.4f per pose)\n",
        t.realtime, o.h.front(), anim.poseCount(), t.realtime / anim.poseCount(),
        (t.feature + t.clustering) / anim.poseCount());

  if (!out.empty()) {
    SegmentationJsonInfo info;
    info.clusters = o.partition.clusters;
    info.method = partitionMethodName(o.partition.method);
    info.feature = featureName(o.feature.kind);
    info.withPoses = withPoses;
    info.loadSeconds = loadSeconds;
    writeSegmentationJson(out, anim, r, info);
  }
  if (!exportDir.empty()) {
    std::error_code ec;
    fs::create_directories(exportDir, ec);
    if (ec) throw strata::InputError(exportDir, "cannot create the folder: " + ec.message());
    for (int fr : frames) {
      char name[64];
      const Eigen::Matrix3Xd& x = anim.poses[static_cast<std::size_t>(fr)];
      std::snprintf(name, sizeof name, "frame%04d_pose.ply", fr);
      writeColouredPly((fs::path(exportDir) / name).string(), x, anim.faces,
                       r.posePartitions[static_cast<std::size_t>(fr)], r.poseColours[static_cast<std::size_t>(fr)]);
      for (std::size_t k = 0; k < r.resolutions.size(); ++k) {
        std::snprintf(name, sizeof name, "frame%04d_res%zu.ply", fr, k);
        writeColouredPly((fs::path(exportDir) / name).string(), x, anim.faces, r.resolutions[k].segments,
                         r.resolutions[k].colours);
      }
    }
    std::printf("wrote %zu PLY files to %s\n", frames.size() * (1 + r.resolutions.size()), exportDir.c_str());
  }
  if (!pngDir.empty()) {
    std::error_code ec;
    fs::create_directories(pngDir, ec);
    if (ec) throw strata::InputError(pngDir, "cannot create the folder: " + ec.message());
    std::vector<strata::tools::SegmentFrame> shots;
    for (int fr : frames)
      for (std::size_t k = 0; k < r.resolutions.size(); ++k) {
        char name[64];
        std::snprintf(name, sizeof name, "frame%04d_res%zu.png", fr, k);
        shots.push_back({(fs::path(pngDir) / name).string(), &anim.poses[static_cast<std::size_t>(fr)],
                         &r.resolutions[k].segments, &r.resolutions[k].colours});
      }
    strata::tools::renderSegmentFrames(anim.faces, shots, 640, 480);
    std::printf("rendered %zu PNG frames to %s (Z-buffer pass)\n", shots.size(), pngDir.c_str());
  }
  return 0;
}

const strata::tools::RegisterAnimCommand reg("segment", {"multi-resolution segmentation (thesis ch. 3), JSON + timings",
                                                         runSegment});
}  // namespace
