// strata-anim segment: the multi-resolution segmentation of thesis ch. 3 on an OBJ
// sequence, with the step timings of Table 3.1. Writes the per-vertex segment ids of each
// resolution and their colours as JSON, and optionally per-vertex-coloured PLY frames.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <memory>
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

struct SegmentOptions {
  std::string dir, gltf, out, exportDir, framesArg, pngDir;
  GltfBakeOptions bake;
  SegmentationOptions o;
  int poseLimit = 0, subdivideTo = 0;
  bool withPoses = false;
};

int runSegment(SegmentOptions& so);

std::function<int()> defineSegment(CLI::App& cmd) {
  auto so = std::make_shared<SegmentOptions>();
  cmd.footer(
      "The multi-resolution segmentation of thesis ch. 3, with the step timings of Table 3.1.\n"
      "usage: strata-anim segment (--anim DIR | --gltf FILE) [options]");
  SegmentationOptions& o = so->o;
  auto text = [&cmd](const char* name, const char* type, const char* help, std::function<void(const std::string&)> f) {
    cmd.add_option_function<std::string>(name, std::move(f), help)->type_name(type);
  };
  auto flag = [&cmd](const char* name, const char* help, std::function<void()> f) {
    cmd.add_flag_callback(name, std::move(f), help);
  };
  cmd.add_option("--anim", so->dir, "OBJ sequence folder (rest pose DIR.obj beside it), or a .gltf/.glb file")
      ->type_name("DIR");
  cmd.add_option("--gltf", so->gltf, "or a glTF 2.0 file (.gltf/.glb): skins and morph targets baked to poses")
      ->type_name("FILE");
  text("--gltf-poses", "N", "poses sampled from the glTF animation (default: 24 per second)",
       [so](const std::string& v) { so->bake.poses = parseInt("--gltf-poses", v, 1, 10000); });
  text("--clusters", "N", "clusters per pose (default 10)",
       [&o](const std::string& v) { o.partition.clusters = parseInt("--clusters", v, 1, 100000); });
  text("--h", "H[,H...]", "p2p-cleaning parameters in [0,1], one resolution each (default 0.05,0.1,0.2)",
       [&o](const std::string& v) { o.h = parseHList(v); });
  text("--rounds", "R", "p2p-cleaning reduction rounds per pose (default 1; 0: until none applies)",
       [&o](const std::string& v) { o.cleaningRounds = parseInt("--rounds", v, 0, 1 << 30); });
  text("--boundary-rounds", "N", "boundary clean-up: motion-driven border rounds (default 5; 0: connectivity only)",
       [&o](const std::string& v) { o.boundary.iterations = parseInt("--boundary-rounds", v, 0, 1000); });
  flag("--no-boundary-cleanup", "leave the segments as the p2p-cleaning gives them (no 'cleaned' in the JSON)",
       [&o] { o.cleanBoundaries = false; });
  text("--method", "M", "hierarchical (default) | growing",
       [&o](const std::string& v) { o.partition.method = parsePartitionMethod(v); });
  text("--feature", "F", "rotation (default) | velocity | acceleration",
       [&o](const std::string& v) { o.feature.kind = parseFeatureKind(v); });
  text("--reference", "R", "rest (default) | previous: reference pose of the rotation angle",
       [&o](const std::string& r) {
         if (r == "rest")
           o.feature.reference = ReferencePose::Rest;
         else if (r == "previous")
           o.feature.reference = ReferencePose::Previous;
         else
           throw strata::UsageError("--reference", "expected rest or previous, got '" + r + "'");
       });
  text("--poses", "N", "use only the first N poses",
       [so](const std::string& v) { so->poseLimit = parseInt("--poses", v, 1, 1 << 30); });
  text("--subdivide-to", "V", "midpoint-subdivide every pose to about V vertices first",
       [so](const std::string& v) { so->subdivideTo = parseInt("--subdivide-to", v, 1, 50'000'000); });
  flag("--realtime", "also time the streamed (real-time, 3.2.2) replay: join + clean at every pose",
       [&o] { o.realtime = true; });
  text("--threads", "N", "worker threads (default: all cores)", [&o](const std::string& v) {
    o.partition.threads = parseInt("--threads", v, 0, 1024);
    o.feature.threads = o.partition.threads;
  });
  cmd.add_option("--out", so->out, "JSON output (segment id per vertex per resolution, colours, timings)")
      ->type_name("FILE");
  cmd.add_flag("--with-poses", so->withPoses, "also write the per-pose partitions and their colours to the JSON");
  cmd.add_option("--export-frames", so->exportDir,
                 "write per-vertex-coloured PLY frames (one per resolution, plus the pose partition)")
      ->type_name("DIR");
  cmd.add_option("--png", so->pngDir, "render the frames (see --frames) of every resolution to PNG through the engine")
      ->type_name("DIR");
  text("--frames", "LIST", "frames to export, e.g. 0,10,47 (default: first, middle, last)", [so](const std::string& v) {
    for (const std::string& f : splitList(v)) parseInt("--frames", f, 0, 1 << 30);  // the syntax; the range later
    so->framesArg = v;
  });
  return [so] { return runSegment(*so); };
}

int runSegment(SegmentOptions& so) {
  const std::string &dir = so.dir, &gltf = so.gltf, &out = so.out, &exportDir = so.exportDir, &framesArg = so.framesArg,
                    &pngDir = so.pngDir;
  const GltfBakeOptions& bake = so.bake;
  SegmentationOptions& o = so.o;
  const int poseLimit = so.poseLimit, subdivideTo = so.subdivideTo;
  const bool withPoses = so.withPoses;
  if (dir.empty() == gltf.empty()) throw strata::UsageError(kCmd, "give one of --anim DIR or --gltf FILE (see --help)");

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
                                                         defineSegment});
}  // namespace
