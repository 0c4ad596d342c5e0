#include "fit_setup.h"

#include "command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "anim/bones.h"
#include "anim/gltf_animation.h"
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

bool parseFitOption(const char* cmd, const std::vector<std::string>& args, std::size_t& i, FitSetup& s) {
  const std::string& a = args[i];
  auto value = [&]() -> const std::string& { return optionValue(cmd, args, i); };
  if (a == "--anim")
    s.dir = value();
  else if (a == "--bones")
    s.bones = parseInt(cmd, a, value(), 1);
  else if (a == "--poses")
    s.poses = parseInt(cmd, a, value(), 1);
  else if (a == "--segments")
    s.segFile = value();
  else if (a == "--open-loop")
    s.fo.closedLoop = false;
  else if (a == "--refine")
    s.fo.refineSweeps = parseInt(cmd, a, value(), 0);
  else if (a == "--drift-bound") {
    const std::string& v = value();
    std::size_t used = 0;
    double x = -1;
    try {
      x = std::stod(v, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != v.size() || !(x >= 0) || !std::isfinite(x))
      throw InputError(cmd, "--drift-bound expects a number >= 0 (0 = off), got '" + v + "'");
    s.fo.driftBound = x;
  } else if (a == "--dqs-iterations")
    s.fo.dqsIterations = parseInt(cmd, a, value(), 0);
  else if (a == "--weights") {
    s.weightsSource = value();
    if (s.weightsSource != "segments" && s.weightsSource != "ground-truth")
      throw InputError(cmd, "--weights expects segments or ground-truth, got '" + s.weightsSource + "'");
  } else if (a == "--method") {
    const std::string& v = value();
    if (v == "rest")
      s.fo.method = FitMethod::RestPose;
    else if (v == "p2p")
      s.fo.method = FitMethod::PoseToPose;
    else
      throw InputError(cmd, "--method expects rest or p2p, got '" + v + "'");
    s.methodSet = true;
  } else if (a == "--model") {
    const std::string& v = value();
    if (v == "lbs")
      s.fo.model = SkinModel::Lbs;
    else if (v == "dqs")
      s.fo.model = SkinModel::Dqs;
    else
      throw InputError(cmd, "--model expects lbs or dqs, got '" + v + "'");
    s.modelSet = true;
  } else {
    return false;
  }
  return true;
}

void checkFitSetup(const char* cmd, const FitSetup& s) {
  if (s.dir.empty()) throw InputError(cmd, "--anim DIR is required");
  if (!s.methodSet || !s.modelSet) throw InputError(cmd, "--method {rest,p2p} and --model {lbs,dqs} are required");
  if (s.weightsSource == "segments" && s.bones == 0 && s.segFile.empty())
    throw InputError(cmd, "--bones N (or --segments FILE) is required");
  if (s.fo.refineSweeps > 0 && (s.fo.method != FitMethod::PoseToPose || s.fo.model != SkinModel::Lbs))
    throw InputError(cmd, "--refine applies to --method p2p --model lbs only");
}

FittedAnimation loadAndFit(const char* cmd, const FitSetup& s, Stopwatch& sw) {
  FittedAnimation r;
  GroundTruthSkin gt;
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

  SkinWeights weights;
  if (s.weightsSource == "ground-truth") {
    weights = gt.weights;
    std::printf("  weights         ground truth (%d bones, DMAT residual %.2e)\n", weights.boneCount, gt.dmatResidual);
  } else {
    std::vector<int> segment;
    if (!s.segFile.empty()) {
      segment = readSegments(cmd, s.segFile);
      std::printf("  segments        %8.3f s  (from %s)\n", sw.lap(), s.segFile.c_str());
    } else {
      ClusterOptions co;
      co.bones = s.bones;
      // Issue 18: every round costs bones x vertices x poses; near the vertex count that is
      // minutes of silence. Say so, and show the rounds.
      if (s.bones > 200 && s.bones * 10 > anim.vertexCount())
        std::fprintf(stderr,
                     "  warning: --bones %d for %d vertices: each clustering round costs %d x %d x %d trajectory "
                     "tests; this can take minutes\n",
                     s.bones, anim.vertexCount(), s.bones, anim.vertexCount(), std::min(anim.poseCount(), 24));
      co.progress = [](int done, int total) {
        std::fprintf(stderr, "\r  bone clustering: round %d/%d", done, total);
        if (done == total) std::fprintf(stderr, "\n");
        std::fflush(stderr);
      };
      segment = clusterByTrajectories(anim, co);
      std::printf("  bones           %8.3f s  (trajectory clustering, %d bones)\n", sw.lap(), s.bones);
    }
    weights = weightsFromSegments(anim, segment);
    std::printf("  weights         %8.3f s\n", sw.lap());
  }

  FitOptions fo = s.fo;
  fo.progress = [](int d, int t) { progressLine("fit", d, t); };
  r.fit = fitSkin(anim, weights, fo);
  std::printf("  fit %-4s %-3s    %8.3f s\n", toString(fo.method), toString(fo.model), sw.lap());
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
