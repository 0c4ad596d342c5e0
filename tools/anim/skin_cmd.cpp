// strata-anim skin: fits a skinning representation to an OBJ mesh animation (thesis
// chapter 4) and writes it as glTF 2.0 with a skin and an animation.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <memory>
#include "anim/bones.h"
#include "anim/corrections.h"
#include "anim/fitting.h"
#include "anim/gltf_export.h"
#include "anim/mesh_animation.h"
#include "anim/mesh_graph.h"
#include "anim/segmentation.h"
#include "anim/skin_error.h"
#include "command.h"
#include "core/error.h"
#include "core/output_path.h"
#include "fit_setup.h"

namespace {
using namespace strata::anim;
using strata::InputError;
using namespace strata::tools;
const char* kCmd = "strata-anim skin";

// Thesis Fig. 3.11 (f) / 3.12 (h): a segmentation judged by the skin it yields. One rigid
// LBS bone per segment (no re-initialisation: the bones stay the segments), weights from
// the segments, then the alternating fit; for each segmentation method and for trajectory
// clustering with the same bone count.
int compareBones(const FitSetup& setup) {
  Stopwatch sw;
  std::printf("  loading %s ...\n", setup.dir.c_str());
  std::fflush(stdout);
  MeshAnimation anim = loadObjSequence(setup.dir);
  if (setup.poses > 0 && setup.poses < anim.poseCount()) anim.poses.resize(static_cast<std::size_t>(setup.poses));
  std::printf("%s: %d vertices, %d poses, load %.3f s\n", anim.name.c_str(), anim.vertexCount(), anim.poseCount(),
              sw.lap());
  std::printf("  segmenting (h = %g, %d clusters per pose) ...\n", setup.segH, setup.segClusters);
  std::fflush(stdout);
  const MeshGraph g = buildMeshGraph(anim);
  SegmentationOptions so;
  so.h = {setup.segH};
  so.partition.clusters = setup.segClusters;
  so.partition.threads = setup.ao.threads;
  so.feature.threads = setup.ao.threads;
  so.variable = false;
  so.baseline = true;
  so.cleanBoundaries = true;
  so.boundary.iterations = std::max(setup.segBoundaryRounds, 0);
  const SegmentationResult seg = segmentAnimation(anim, g, so);
  std::printf("  segmentation    %8.3f s\n", sw.lap());
  struct Row {
    std::string name;
    std::vector<int> ids;
  };
  std::vector<Row> rows;
  char name[96];
  std::snprintf(name, sizeof name, "segmentation (p2p-cleaned, h = %g)", setup.segH);
  rows.push_back({name, compactSegments(seg.resolutions.front().segments)});
  {
    const Resolution& res = seg.resolutions.front();
    std::snprintf(name, sizeof name, "same, boundaries cleaned (%d rounds; border/area %.4f -> %.4f)",
                  so.boundary.iterations, res.cleanup.before.perArea(), res.cleanup.after.perArea());
    rows.push_back({name, compactSegments(res.cleaned)});
  }
  rows.push_back({"baseline k-means (mean feature)", compactSegments(seg.baselineKMeans)});
  rows.push_back({"baseline region growing", compactSegments(seg.baselineGrowing)});
  {
    ClusterOptions co;
    co.bones = *std::max_element(rows.front().ids.begin(), rows.front().ids.end()) + 1;
    rows.push_back({"trajectory clustering (same count)", clusterByTrajectories(anim, co)});
    co.bones = *std::max_element(rows[1].ids.begin(), rows[1].ids.end()) + 1;
    rows.push_back({"trajectory clustering (count of the cleaned segments)", clusterByTrajectories(anim, co)});
  }
  std::printf(
      "\n| bones from | bones | E_RMS one pass | E_RMS alternated | iterations | time (s) "
      "|\n|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    sw.lap();
    const int bones = *std::max_element(r.ids.begin(), r.ids.end()) + 1;
    const SkinWeights w = weightsFromSegments(anim, r.ids);
    AlternatingOptions ao = setup.ao;
    ao.model = SkinModel::Lbs;
    ao.transformKind = TransformKind::Rigid;
    ao.maxIterations = setup.maxIterations >= 0 ? setup.maxIterations : 30;
    ao.maxReinitialisations = 0;
    AlternatingReport rep;
    fitAlternating(anim.rest, anim.poses, w, ao, &rep);
    std::printf("| %s | %d | %.4f | %.4f | %d | %.2f |\n", r.name.c_str(), bones, rep.erms.front(), rep.erms.back(),
                rep.iterations, sw.lap());
    std::fflush(stdout);
  }
  return 0;
}

struct SkinOptions {
  std::string out;
  FitSetup setup;
  bool vertexCorr = false, weightCorr = false, compare = false;
  GltfExportOptions go;
};

int runSkin(SkinOptions& o);

std::function<int()> defineSkin(CLI::App& cmd) {
  auto o = std::make_shared<SkinOptions>();
  cmd.footer(
      "Fits a skinning representation (thesis ch. 4) and writes it as glTF 2.0 (skin + animation).\n"
      "usage: strata-anim skin --anim DIR --bones N --method rest|p2p --model lbs|dqs --out FILE [options]");
  addFitOptions(cmd, kCmd, o->setup);
  const char* g = "Skin";
  cmd.add_option("--out", o->out, ".gltf (embedded buffer) or .glb (required)")->type_name("FILE")->group(g);
  cmd.add_option_function<std::string>(
         "--corrections",
         [o](const std::string& v) {
           std::stringstream ss(v);
           std::string item;
           while (std::getline(ss, item, ',')) {
             if (item == "vertex")
               o->vertexCorr = true;
             else if (item == "weights")
               o->weightCorr = true;
             else if (item != "none")
               throw strata::UsageError(kCmd, "--corrections expects a list of vertex,weights, got '" + item + "'");
           }
         },
         "vertex,weights (thesis 4.1.2) after the fit (default none)")
      ->type_name("LIST")
      ->group(g);
  cmd.add_option_function<std::string>(
         "--fps",
         [o](const std::string& v) {
           try {
             o->go.framesPerSecond = std::stod(v);
           } catch (const std::exception&) {
             o->go.framesPerSecond = -1;
           }
           if (!(o->go.framesPerSecond > 0) || !std::isfinite(o->go.framesPerSecond))
             throw strata::UsageError(kCmd, "--fps expects a positive number");
         },
         "animation keys per second (default 30)")
      ->type_name("X")
      ->group(g);
  cmd.add_flag("--compare-bones", o->compare,
               "no fit/export: thesis Fig. 3.11's comparison, E_RMS of rigid LBS with one bone per segment for the "
               "segmentation at --seg-h, its k-means and region-growing baselines and trajectory clustering")
      ->group(g);
  return [o] { return runSkin(*o); };
}

int runSkin(SkinOptions& o) {
  std::string& out = o.out;
  FitSetup& setup = o.setup;
  const bool vertexCorr = o.vertexCorr, weightCorr = o.weightCorr, compare = o.compare;
  GltfExportOptions& go = o.go;
  if (setup.dir.empty()) throw strata::UsageError(kCmd, "--anim DIR is required");
  if (compare) return compareBones(setup);
  if (out.empty()) throw strata::UsageError(kCmd, "--out FILE is required (.gltf or .glb)");
  checkFitSetup(kCmd, setup);

  // Issue 18 (reliab): the output rule of every command, before a long fit: a .gltf or
  // .glb name, its folder created if missing, the file writable.
  strata::prepareOutputFile(out, {".gltf", ".glb"}, "glTF output (--out)");
  Stopwatch sw;
  FittedAnimation fa = loadAndFit(kCmd, setup, sw);
  const MeshAnimation& anim = fa.anim;
  SkinFit& fit = fa.fit;
  const SkinError before = skinError(anim.rest, anim.poses, reproduce(fit));
  std::printf("  E_RMS           %8.4f  distortion %.4f %%  (no corrections)\n", before.erms, before.distortion);
  sw.lap();
  if (weightCorr) {
    const CorrectionReport r = correctWeights(fit, anim.poses);
    char note[64] = "";
    if (!r.accepted)
      std::snprintf(note, sizeof note, "  (raised the error: undone)");
    else if (r.step < 1.0)
      std::snprintf(note, sizeof note, "  (%.2f of the correction kept)", r.step);
    std::printf("  weight corr.    %8.3f s  E_RMS %.4f -> %.4f%s\n", sw.lap(), r.ermsBefore, r.ermsAfter, note);
  }
  if (vertexCorr) {
    const CorrectionReport r = correctRestVertices(fit, anim.poses);
    std::printf("  vertex corr.    %8.3f s  E_RMS %.4f -> %.4f\n", sw.lap(), r.ermsBefore, r.ermsAfter);
  }
  if ((weightCorr || vertexCorr) && !fit.driftBlend.empty())
    std::printf("  drift bound     %d anchors in %d poses after the corrections\n", fit.anchorCount(), fit.poseCount());
  const SkinError e = skinError(anim.rest, anim.poses, reproduce(fit));
  std::printf("  error           %8.3f s\n", sw.lap());
  // Issue 18 (reliab): never report a non-finite figure as a result.
  if (!std::isfinite(e.erms) || !std::isfinite(e.distortion) || !std::isfinite(e.maxVertex))
    throw strata::Error("strata-anim skin: the fit's error is not finite (E_RMS " + std::to_string(e.erms) +
                        "): the input is degenerate or too large to fit");
  const GltfExportReport g = exportGltf(out, fit, anim.faces, anim.rest, anim.poses, go);
  std::printf("  export          %8.3f s  %s (%d bones, %d keys%s%s, glTF-viewer E_RMS %.4f)\n", sw.lap(), out.c_str(),
              g.bones, g.poses, g.projected ? ", p2p projected to rest-pose bones" : "",
              g.skeletal ? ", rigid skeleton" : ", affine bones: NOT a skeleton, rigid approximation in the file",
              g.exportErms);
  std::printf("E_RMS %.4f  distortion %.4f %%  max vertex error %.5f (unit sphere)\n", e.erms, e.distortion,
              e.maxVertex);
  return 0;
}

const strata::tools::RegisterAnimCommand reg(
    "skin",
    {"fit LBS/DQS skinning (rest-pose or pose-to-pose, corrections) and write glTF (see skin --help)", defineSkin});
}  // namespace
