#include "fit_setup.h"

#include "command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include "anim/bones.h"
#include "anim/gltf_animation.h"
#include "anim/mesh_graph.h"
#include "anim/segmentation.h"
#include "cli_support.h"
#include "core/error.h"

namespace strata::tools {
using namespace strata::anim;

int parseInt(const char* cmd, const std::string& opt, const std::string& v, int lo) {
  std::size_t used = 0;
  int x = 0;
  try {
    x = std::stoi(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || x < lo)
    throw InputError(cmd, opt + " expects an integer >= " + std::to_string(lo) + ", got '" + v + "'");
  return x;
}

namespace {
double parseDouble(const char* cmd, const std::string& opt, const std::string& v, double lo) {
  std::size_t used = 0;
  double x = lo - 1;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || !(x >= lo) || !std::isfinite(x))
    throw UsageError(cmd, opt + " expects a number >= " + std::to_string(lo) + ", got '" + v + "'");
  return x;
}

std::vector<int> readSegments(const char* cmd, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the segment id file");
  std::vector<int> ids;
  std::string tok;
  while (in >> tok) ids.push_back(parseInt(cmd, path, tok, 0));
  return ids;
}
}  // namespace

void progressLine(const char* what, int done, int total) {
  if (total < 20) return;
  if (done == total || done % std::max(1, total / 20) == 0) {
    std::fprintf(stderr, "\r  %s: %d/%d poses", what, done, total);
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }
}

void addFitOptions(CLI::App& app, const char* cmd, FitSetup& s) {
  // Each value is checked as it is stored (an InputError here is a usage error: exit 2).
  const char* g = "Fit";
  auto text = [&](const char* name, const char* type, const char* help, std::function<void(const std::string&)> f) {
    app.add_option_function<std::string>(name, std::move(f), help)->type_name(type)->group(g);
  };
  text("--anim", "DIR|FILE", "OBJ sequence folder (rest pose DIR.obj beside it) or a .gltf/.glb file",
       [&s](const std::string& v) { s.dir = v; });
  text("--bones", "N", "bone count (trajectory clustering)",
       [&s, cmd](const std::string& v) { s.bones = parseInt(cmd, "--bones", v, 1); });
  text("--poses", "K", "use the first K poses only",
       [&s, cmd](const std::string& v) { s.poses = parseInt(cmd, "--poses", v, 1); });
  text("--segments", "FILE", "bones from a segment id file (one id per vertex)",
       [&s](const std::string& v) { s.segFile = v; });
  app.add_flag_callback(
         "--open-loop", [&s] { s.fo.closedLoop = false; },
         "p2p: fit from the original previous pose (eq. 4.7 literally)")
      ->group(g);
  text("--refine", "SWEEPS", "p2p affine LBS: sequence refinement sweeps",
       [&s, cmd](const std::string& v) { s.fo.refineSweeps = parseInt(cmd, "--refine", v, 0); });
  text("--drift-bound", "BETA", "p2p: per-pose error <= BETA x the rest-pose fit's (default 1; 0 = greedy chain)",
       [&s, cmd](const std::string& v) {
         std::size_t used = 0;
         double x = -1;
         try {
           x = std::stod(v, &used);
         } catch (const std::exception&) {
           used = 0;
         }
         if (used != v.size() || !(x >= 0) || !std::isfinite(x))
           throw UsageError(cmd, "--drift-bound expects a number >= 0 (0 = off), got '" + v + "'");
         s.fo.driftBound = x;
       });
  text("--dqs-iterations", "N", "DQS: LM iterations per pose after Kabsch",
       [&s, cmd](const std::string& v) { s.fo.dqsIterations = parseInt(cmd, "--dqs-iterations", v, 0); });
  text("--max-iterations", "N", "alternating weights/transforms iterations (default 30 LBS, 8 DQS; 0 = one pass)",
       [&s, cmd](const std::string& v) { s.maxIterations = parseInt(cmd, "--max-iterations", v, 0); });
  text("--tolerance", "X", "stop when an iteration lowers the squared error by less than X (relative; default 1e-2)",
       [&s, cmd](const std::string& v) { s.ao.tolerance = parseDouble(cmd, "--tolerance", v, 0.0); });
  text("--threads", "N", "worker threads (default 0 = all cores)", [&s, cmd](const std::string& v) {
    s.ao.threads = parseInt(cmd, "--threads", v, 0);
    s.fo.threads = s.ao.threads;
  });
  text("--seg-h", "H", "--bones-from segments: the segmentation's h in [0, 1] (default 0.2)",
       [&s, cmd](const std::string& v) {
         s.segH = parseDouble(cmd, "--seg-h", v, 0.0);
         if (s.segH > 1) throw UsageError(cmd, "--seg-h expects a number in [0, 1]");
       });
  text("--seg-boundary", "R",
       "--bones-from segments: boundary clean-up rounds (default 5; 0 = connectivity only; -1 = raw segments)",
       [&s, cmd](const std::string& v) { s.segBoundaryRounds = parseInt(cmd, "--seg-boundary", v, -1); });
  text("--seg-clusters", "N", "--bones-from segments: clusters per pose (default 10)",
       [&s, cmd](const std::string& v) { s.segClusters = parseInt(cmd, "--seg-clusters", v, 1); });
  text("--bones-from", "clustering|segments",
       "bones from trajectory clustering (default) or one per segment of the segmentation module (thesis ch. 3)",
       [&s, cmd](const std::string& v) {
         s.bonesFrom = v;
         if (v != "clustering" && v != "segments")
           throw UsageError(cmd, "--bones-from expects clustering or segments, got '" + v + "'");
       });
  text("--transforms", "rigid|affine", "LBS bones: rigid (default, a skeleton) or free affine 3x4 (not a skeleton)",
       [&s, cmd](const std::string& v) {
         if (v == "rigid")
           s.fo.transformKind = TransformKind::Rigid;
         else if (v == "affine")
           s.fo.transformKind = TransformKind::Affine;
         else
           throw UsageError(cmd, "--transforms expects rigid or affine, got '" + v + "'");
         s.transformsSet = true;
       });
  text("--weights", "segments|ground-truth", "weights from the bones' segments, or the CraGL cylinder/cube skins",
       [&s, cmd](const std::string& v) {
         s.weightsSource = v;
         if (v != "segments" && v != "ground-truth")
           throw UsageError(cmd, "--weights expects segments or ground-truth, got '" + v + "'");
       });
  text("--method", "rest|p2p", "rest-pose or pose-to-pose fitting (required)", [&s, cmd](const std::string& v) {
    if (v == "rest")
      s.fo.method = FitMethod::RestPose;
    else if (v == "p2p")
      s.fo.method = FitMethod::PoseToPose;
    else
      throw UsageError(cmd, "--method expects rest or p2p, got '" + v + "'");
    s.methodSet = true;
  });
  text("--model", "lbs|dqs", "linear blend or dual quaternion skinning (required)", [&s, cmd](const std::string& v) {
    if (v == "lbs")
      s.fo.model = SkinModel::Lbs;
    else if (v == "dqs")
      s.fo.model = SkinModel::Dqs;
    else
      throw UsageError(cmd, "--model expects lbs or dqs, got '" + v + "'");
    s.modelSet = true;
  });
}

bool parseFitOption(const char* cmd, const std::vector<std::string>& args, std::size_t& i, FitSetup& s) {
  CLI::App app;  // the fit options alone, parsed one at a time
  addFitOptions(app, cmd, s);
  const CLI::Option* opt = app.get_option_no_throw(args[i]);
  if (!opt) return false;
  std::vector<std::string> one{args[i]};
  if (opt->get_expected_min() > 0) {
    if (i + 1 >= args.size()) throw UsageError(cmd, "option " + args[i] + " needs a value");
    one.push_back(args[++i]);
  }
  std::reverse(one.begin(), one.end());  // CLI11 parses a vector from its back
  try {
    app.parse(one);  // the option's callback checks and stores the value
  } catch (const CLI::ParseError& e) {
    throw UsageError(cmd, e.what());
  }
  return true;
}

void checkFitSetup(const char* cmd, const FitSetup& s) {
  if (s.dir.empty()) throw UsageError(cmd, "--anim DIR is required");
  if (!s.methodSet || !s.modelSet) throw UsageError(cmd, "--method {rest,p2p} and --model {lbs,dqs} are required");
  if (s.weightsSource == "segments" && s.bones == 0 && s.segFile.empty() && s.bonesFrom != "segments")
    throw UsageError(cmd, "--bones N (or --segments FILE, or --bones-from segments) is required");
  if (s.bonesFrom == "segments" && (!s.segFile.empty() || s.weightsSource != "segments"))
    throw UsageError(cmd, "--bones-from segments cannot be combined with --segments FILE or --weights ground-truth");
  if (s.transformsSet && s.fo.model == SkinModel::Dqs && s.fo.transformKind == TransformKind::Affine)
    throw UsageError(cmd, "--transforms affine applies to --model lbs only (DQS bones are rigid)");
  if (s.fo.refineSweeps > 0 && (s.fo.method != FitMethod::PoseToPose || s.fo.model != SkinModel::Lbs ||
                                s.fo.transformKind != TransformKind::Affine))
    throw UsageError(cmd, "--refine applies to --method p2p --model lbs --transforms affine only");
}

// Segment ids relabelled 0..S-1 in order of first appearance.
std::vector<int> compactSegments(const std::vector<int>& p) {
  std::map<int, int> id;
  std::vector<int> out(p.size());
  for (std::size_t j = 0; j < p.size(); ++j) {
    auto it = id.find(p[j]);
    if (it == id.end()) it = id.emplace(p[j], static_cast<int>(id.size())).first;
    out[j] = it->second;
  }
  return out;
}

std::vector<int> segmentBones(const MeshAnimation& anim, double h, int clusters, int threads, int boundaryRounds) {
  const MeshGraph g = buildMeshGraph(anim);
  SegmentationOptions o;
  o.h = {h};
  o.partition.clusters = clusters;
  o.partition.threads = threads;
  o.feature.threads = threads;
  o.variable = false;
  o.baseline = false;
  o.cleanBoundaries = boundaryRounds >= 0;
  o.boundary.iterations = std::max(boundaryRounds, 0);
  const SegmentationResult r = segmentAnimation(anim, g, o);
  const Resolution& res = r.resolutions.front();
  if (o.cleanBoundaries)
    std::printf("  boundary clean-up: %d -> %d segments, border/area %.4f -> %.4f\n", labelCount(res.segments),
                labelCount(res.cleaned), res.cleanup.before.perArea(), res.cleanup.after.perArea());
  return compactSegments(o.cleanBoundaries ? res.cleaned : res.segments);
}

FittedAnimation loadAndFit(const char* cmd, const FitSetup& s, Stopwatch& sw) {
  FittedAnimation r;
  GroundTruthSkin gt;
  std::printf("  loading %s ...\n", s.dir.c_str());
  std::fflush(stdout);
  if (s.weightsSource == "ground-truth") {
    gt = loadGroundTruthSkin(s.dir);
    r.anim = gt.anim;
  } else {
    r.anim = loadAnimation(s.dir);  // issue 18: an OBJ folder or a glTF file, as in segment
  }
  MeshAnimation& anim = r.anim;
  if (s.poses > 0 && s.poses < anim.poseCount()) anim.poses.resize(static_cast<std::size_t>(s.poses));
  std::printf("%s: %d vertices, %d faces, %d poses\n", anim.name.c_str(), anim.vertexCount(), anim.faceCount(),
              anim.poseCount());
  std::printf("  load            %8.3f s\n", sw.lap());
  std::fflush(stdout);
  Stopwatch total;

  SkinWeights weights;
  const bool groundTruth = s.weightsSource == "ground-truth";
  if (groundTruth) {
    weights = gt.weights;
    std::printf("  weights         ground truth (%d bones, DMAT residual %.2e)\n", weights.boneCount, gt.dmatResidual);
  } else {
    std::vector<int> segment;
    if (!s.segFile.empty()) {
      segment = readSegments(cmd, s.segFile);
      std::printf("  segments        %8.3f s  (from %s)\n", sw.lap(), s.segFile.c_str());
    } else if (s.bonesFrom == "segments") {
      std::printf("  segmenting (h = %g, %d clusters per pose) ...\n", s.segH, s.segClusters);
      std::fflush(stdout);
      segment = segmentBones(anim, s.segH, s.segClusters, s.ao.threads, s.segBoundaryRounds);
      std::printf("  bones           %8.3f s  (segmentation at h = %g: %d segments = bones)\n", sw.lap(), s.segH,
                  *std::max_element(segment.begin(), segment.end()) + 1);
    } else {
      std::printf("  clustering trajectories into %d bones ...\n", s.bones);
      std::fflush(stdout);
      ClusterOptions co;
      co.bones = s.bones;
      // Issue 18: every round costs bones x vertices x poses; near the vertex count that is
      // minutes of silence. Say so, and show the rounds.
      if (s.bones > 200 && s.bones * 10 > anim.vertexCount())
        std::fprintf(stderr,
                     "  warning: --bones %d for %d vertices: each clustering round costs %d x %d x %d trajectory "
                     "tests; this can take minutes\n",
                     s.bones, anim.vertexCount(), s.bones, anim.vertexCount(), std::min(anim.poseCount(), 24));
      co.progress = [](int done, int rounds) {
        std::fprintf(stderr, "\r  bone clustering: round %d/%d", done, rounds);
        if (done == rounds) std::fprintf(stderr, "\n");
        std::fflush(stderr);
      };
      segment = clusterByTrajectories(anim, co);
      std::printf("  bones           %8.3f s  (trajectory clustering, %d bones)\n", sw.lap(), s.bones);
    }
    weights = weightsFromSegments(anim, segment);
    std::printf("  weights         %8.3f s\n", sw.lap());
  }
  std::fflush(stdout);

  FitOptions fo = s.fo;
  if (fo.model == SkinModel::Dqs) fo.transformKind = TransformKind::Rigid;
  const int iterations = s.maxIterations >= 0 ? s.maxIterations : (fo.model == SkinModel::Dqs ? 8 : 30);
  // The ground-truth weights are the answer: not re-optimised.
  if (iterations > 0 && !groundTruth) {
    AlternatingOptions ao = s.ao;
    ao.model = fo.model;
    ao.transformKind = fo.transformKind;
    ao.maxIterations = iterations;
    ao.progress = [](int it, double erms, double sec, const std::string& note) {
      std::printf("  iteration %3d   E_RMS %9.4f  %7.2f s%s%s\n", it, erms, sec, note.empty() ? "" : "  ",
                  note.c_str());
      std::fflush(stdout);
    };
    SkinFit alt = fitAlternating(anim.rest, anim.poses, weights, ao, &r.alternating);
    const AlternatingReport& ar = r.alternating;
    std::printf("  alternation     %8.3f s  (%d iterations, %s, E_RMS %.4f -> %.4f, %d bones re-initialised%s%s)\n",
                sw.lap(), ar.iterations, ar.converged ? "converged" : "iteration cap reached", ar.erms.front(),
                ar.erms.back(), ar.reinitialised, ar.rolledBack ? ", some undone" : "",
                ar.degenerateLeft ? (", " + std::to_string(ar.degenerateLeft) + " unsound bones left").c_str() : "");
    if (ar.finishSteps > 0)
      std::printf("  sound bones     E_RMS %.4f before the finishing phase, %.4f after; %d bones (%d removed)\n",
                  ar.errBeforeFinish, ar.erms.back(), ar.bones, ar.removed);
    weights = alt.weights;
    fo.directTransforms = alt.transforms;  // p2p: bound by and anchored to the alternated rest-pose fit
    if (fo.method == FitMethod::RestPose) {
      r.fit = std::move(alt);
      r.fit.regularization = fo.regularization;
    }
  }
  if (r.fit.transforms.empty()) {
    fo.progress = [](int d, int t) { progressLine("fit", d, t); };
    r.fit = fitSkin(anim, weights, fo);
  }
  std::printf("  fit %-4s %-3s %-6s %8.3f s%s\n", toString(fo.method), toString(fo.model),
              fo.model == SkinModel::Lbs ? toString(fo.transformKind) : "", sw.lap(),
              r.fit.rigidBones() ? "" : "  (affine bones: not a skeleton; exported with rigid approximations)");
  r.fitSeconds = total.lap();
  if (!r.fit.driftBlend.empty()) {
    double mean = 0;  // blend s over the p2p steps (anchors are -1)
    int steps = 0;
    for (double b : r.fit.driftBlend)
      if (b >= 0) {
        mean += b;
        ++steps;
      }
    if (steps > 0) mean /= steps;
    std::printf("  drift bound     %.3g x rest-pose error per pose: %d anchors in %d poses, mean blend s %.3f\n",
                r.fit.driftBound, r.fit.anchorCount(), r.fit.poseCount(), mean);
  }
  return r;
}

}  // namespace strata::tools
