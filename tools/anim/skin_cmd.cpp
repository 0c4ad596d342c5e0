// strata-anim skin: fits a skinning representation to an OBJ mesh animation (thesis
// chapter 4) and writes it as glTF 2.0 with a skin and an animation.
#include <chrono>
#include <cmath>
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
#include "core/output_path.h"
#include "fit_setup.h"

namespace {
using namespace strata::anim;
using strata::InputError;
using namespace strata::tools;
const char* kCmd = "strata-anim skin";

int runSkin(const std::vector<std::string>& args) {
  std::string out;
  FitSetup setup;
  bool vertexCorr = false, weightCorr = false;
  GltfExportOptions go;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& { return optionValue(kCmd, args, i); };
    if (parseFitOption(kCmd, args, i, setup)) continue;
    if (a == "--out")
      out = value();
    else if (a == "--corrections") {
      std::stringstream ss(value());
      std::string item;
      while (std::getline(ss, item, ',')) {
        if (item == "vertex")
          vertexCorr = true;
        else if (item == "weights")
          weightCorr = true;
        else if (item != "none")
          throw InputError(kCmd, "--corrections expects a list of vertex,weights, got '" + item + "'");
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
  if (setup.dir.empty()) throw InputError(kCmd, "--anim DIR is required");
  if (out.empty()) throw InputError(kCmd, "--out FILE is required (.gltf or .glb)");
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
  std::printf("  export          %8.3f s  %s (%d bones, %d keys%s, glTF-viewer E_RMS %.4f)\n", sw.lap(), out.c_str(),
              g.bones, g.poses, g.projected ? ", p2p projected to rest-pose bones" : "", g.exportErms);
  std::printf("E_RMS %.4f  distortion %.4f %%  max vertex error %.5f (unit sphere)\n", e.erms, e.distortion,
              e.maxVertex);
  return 0;
}

const strata::tools::RegisterAnimCommand reg(
    "skin", {"fit LBS/DQS skinning (rest-pose or pose-to-pose, corrections) and write glTF: --anim DIR --bones N "
             "--method {rest,p2p} --model {lbs,dqs} [--corrections vertex,weights] [--poses K] [--segments FILE] "
             "[--weights segments|ground-truth] [--open-loop] [--refine SWEEPS] [--drift-bound BETA] [--dqs-iterations "
             "N] --out FILE",
             runSkin});
}  // namespace
