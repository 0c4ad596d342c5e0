// strata-anim skin: fits a skinning representation to an OBJ mesh animation (thesis
// chapter 4) and writes it as glTF 2.0 with a skin and an animation.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "anim/bones.h"
#include "anim/corrections.h"
#include "anim/fitting.h"
#include "anim/gltf_export.h"
#include "anim/mesh_animation.h"
#include "anim/skin_error.h"
#include "command.h"
#include "core/error.h"

namespace {
using namespace strata::anim;
using strata::InputError;
const char* kCmd = "strata-anim skin";

int parseInt(const std::string& opt, const std::string& v, int lo) {
  std::size_t used = 0;
  int x = 0;
  try {
    x = std::stoi(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || x < lo) throw InputError(kCmd, opt + " expects an integer >= " + std::to_string(lo) + ", got '" + v + "'");
  return x;
}

std::vector<int> readSegments(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the segment id file");
  std::vector<int> ids;
  std::string tok;
  while (in >> tok) ids.push_back(parseInt(path, tok, 0));
  return ids;
}

class Stopwatch {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

void progressLine(const char* what, int done, int total) {
  if (total < 20) return;
  if (done == total || done % std::max(1, total / 20) == 0) {
    std::fprintf(stderr, "\r  %s: %d/%d poses", what, done, total);
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }
}

int runSkin(const std::vector<std::string>& args) {
  std::string dir, out, segFile, weightsSource = "segments";
  int bones = 0, poses = 0;
  FitOptions fo;
  bool methodSet = false, modelSet = false, vertexCorr = false, weightCorr = false;
  GltfExportOptions go;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw InputError(kCmd, "option " + a + " needs a value");
      return args[++i];
    };
    if (a == "--anim") dir = value();
    else if (a == "--out") out = value();
    else if (a == "--bones") bones = parseInt(a, value(), 1);
    else if (a == "--poses") poses = parseInt(a, value(), 1);
    else if (a == "--segments") segFile = value();
    else if (a == "--open-loop") fo.closedLoop = false;
    else if (a == "--refine") fo.refineSweeps = parseInt(a, value(), 0);
    else if (a == "--dqs-iterations") fo.dqsIterations = parseInt(a, value(), 0);
    else if (a == "--weights") {
      weightsSource = value();
      if (weightsSource != "segments" && weightsSource != "ground-truth")
        throw InputError(kCmd, "--weights expects segments or ground-truth, got '" + weightsSource + "'");
    } else if (a == "--method") {
      const std::string& v = value();
      if (v == "rest") fo.method = FitMethod::RestPose;
      else if (v == "p2p") fo.method = FitMethod::PoseToPose;
      else throw InputError(kCmd, "--method expects rest or p2p, got '" + v + "'");
      methodSet = true;
    } else if (a == "--model") {
      const std::string& v = value();
      if (v == "lbs") fo.model = SkinModel::Lbs;
      else if (v == "dqs") fo.model = SkinModel::Dqs;
      else throw InputError(kCmd, "--model expects lbs or dqs, got '" + v + "'");
      modelSet = true;
    } else if (a == "--corrections") {
      std::stringstream ss(value());
      std::string item;
      while (std::getline(ss, item, ',')) {
        if (item == "vertex") vertexCorr = true;
        else if (item == "weights") weightCorr = true;
        else if (item != "none") throw InputError(kCmd, "--corrections expects a list of vertex,weights, got '" + item + "'");
      }
    } else if (a == "--fps") {
      try {
        go.framesPerSecond = std::stod(value());
      } catch (const std::exception&) {
        go.framesPerSecond = -1;
      }
      if (!(go.framesPerSecond > 0)) throw InputError(kCmd, "--fps expects a positive number");
    } else {
      throw InputError(kCmd, "unknown option '" + a + "'");
    }
  }
  if (dir.empty()) throw InputError(kCmd, "--anim DIR is required");
  if (out.empty()) throw InputError(kCmd, "--out FILE is required (.gltf or .glb)");
  if (!methodSet || !modelSet) throw InputError(kCmd, "--method {rest,p2p} and --model {lbs,dqs} are required");
  if (weightsSource == "segments" && bones == 0 && segFile.empty())
    throw InputError(kCmd, "--bones N (or --segments FILE) is required");

  {  // fail before a long fit, not after it
    const std::filesystem::path parent = std::filesystem::absolute(out).parent_path();
    std::error_code ec;
    if (!std::filesystem::is_directory(parent, ec)) throw InputError(out, "output folder does not exist");
  }
  Stopwatch sw;
  GroundTruthSkin gt;
  MeshAnimation anim;
  if (weightsSource == "ground-truth") {
    gt = loadGroundTruthSkin(dir);
    anim = gt.anim;
  } else {
    anim = loadObjSequence(dir);
  }
  if (poses > 0 && poses < anim.poseCount()) anim.poses.resize(static_cast<std::size_t>(poses));
  std::printf("%s: %d vertices, %d faces, %d poses\n", anim.name.c_str(), anim.vertexCount(), anim.faceCount(),
              anim.poseCount());
  std::printf("  load            %8.3f s\n", sw.lap());

  SkinWeights weights;
  if (weightsSource == "ground-truth") {
    weights = gt.weights;
    std::printf("  weights         ground truth (%d bones, DMAT residual %.2e)\n", weights.boneCount, gt.dmatResidual);
  } else {
    std::vector<int> segment;
    if (!segFile.empty()) {
      segment = readSegments(segFile);
      std::printf("  segments        %8.3f s  (from %s)\n", sw.lap(), segFile.c_str());
    } else {
      ClusterOptions co;
      co.bones = bones;
      segment = clusterByTrajectories(anim, co);
      std::printf("  bones           %8.3f s  (trajectory clustering, %d bones)\n", sw.lap(), bones);
    }
    weights = weightsFromSegments(anim, segment);
    std::printf("  weights         %8.3f s\n", sw.lap());
  }

  if (fo.refineSweeps > 0 && (fo.method != FitMethod::PoseToPose || fo.model != SkinModel::Lbs))
    throw InputError(kCmd, "--refine applies to --method p2p --model lbs only");
  fo.progress = [](int d, int t) { progressLine("fit", d, t); };
  SkinFit fit = fitSkin(anim, weights, fo);
  std::printf("  fit %-4s %-3s    %8.3f s\n", toString(fo.method), toString(fo.model), sw.lap());
  const SkinError before = skinError(anim.rest, anim.poses, reproduce(fit));
  std::printf("  E_RMS           %8.4f  distortion %.4f %%  (no corrections)\n", before.erms, before.distortion);
  sw.lap();
  if (weightCorr) {
    const CorrectionReport r = correctWeights(fit, anim.poses);
    char note[64] = "";
    if (!r.accepted) std::snprintf(note, sizeof note, "  (raised the error: undone)");
    else if (r.step < 1.0) std::snprintf(note, sizeof note, "  (%.2f of the correction kept)", r.step);
    std::printf("  weight corr.    %8.3f s  E_RMS %.4f -> %.4f%s\n", sw.lap(), r.ermsBefore, r.ermsAfter, note);
  }
  if (vertexCorr) {
    const CorrectionReport r = correctRestVertices(fit, anim.poses);
    std::printf("  vertex corr.    %8.3f s  E_RMS %.4f -> %.4f\n", sw.lap(), r.ermsBefore, r.ermsAfter);
  }
  const SkinError e = skinError(anim.rest, anim.poses, reproduce(fit));
  std::printf("  error           %8.3f s\n", sw.lap());
  const GltfExportReport g = exportGltf(out, fit, anim.faces, anim.rest, anim.poses, go);
  std::printf("  export          %8.3f s  %s (%d bones, %d keys%s, glTF-viewer E_RMS %.4f)\n", sw.lap(), out.c_str(),
              g.bones, g.poses, g.projected ? ", p2p projected to rest-pose bones" : "", g.exportErms);
  std::printf("E_RMS %.4f  distortion %.4f %%  max vertex error %.5f (unit sphere)\n", e.erms, e.distortion, e.maxVertex);
  return 0;
}

const strata::tools::RegisterAnimCommand reg(
    "skin", {"fit LBS/DQS skinning (rest-pose or pose-to-pose, corrections) and write glTF: --anim DIR --bones N "
             "--method {rest,p2p} --model {lbs,dqs} [--corrections vertex,weights] [--poses K] [--segments FILE] "
             "[--weights segments|ground-truth] [--open-loop] [--refine SWEEPS] [--dqs-iterations N] --out FILE",
             runSkin});
}  // namespace
