// The part of a skinning fit that strata-anim's skin and play commands share: the fit
// options on the command line, loading the animation, bones and weights, and the fit.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "anim/alternating.h"
#include "anim/fitting.h"
#include "anim/mesh_animation.h"

namespace CLI {
class App;
}

namespace strata::tools {

/// Parses an integer >= lo; InputError(cmd, ...) naming `opt` otherwise.
int parseInt(const char* cmd, const std::string& opt, const std::string& v, int lo);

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

/// A progress line on stderr for long fits (20 or more poses).
void progressLine(const char* what, int done, int total);

struct FitSetup {
  std::string dir, segFile, weightsSource = "segments";
  int bones = 0, poses = 0;
  anim::FitOptions fo = [] {
    anim::FitOptions o;
    o.transformKind = anim::TransformKind::Rigid;  // strata-anim's default: a skeleton
    return o;
  }();
  /// Alternating optimisation (weights <-> transforms, sound bones); maxIterations -1 =
  /// the default per model (30 LBS, 8 DQS), 0 = off (the one-pass fit of before).
  anim::AlternatingOptions ao;
  int maxIterations = -1;
  /// Where the bones come from: "clustering" (trajectory clustering, --bones N) or
  /// "segments" (the segmentation module of thesis ch. 3 at --seg-h, one bone a segment).
  std::string bonesFrom = "clustering";
  double segH = 0.2;
  int segClusters = 10;
  /// Boundary clean-up rounds of the segments (-1 = none: the p2p-cleaned segments as they are).
  int segBoundaryRounds = 5;
  bool methodSet = false, modelSet = false, transformsSet = false;
};

/// Declares the fit options (--anim --bones --poses --segments --weights --method --model
/// --transforms --open-loop --refine --drift-bound --dqs-iterations --max-iterations --tolerance
/// --threads --bones-from --seg-h --seg-boundary --seg-clusters) on a command, storing into `s`
/// (which must outlive the parse); a bad value is a UsageError naming `cmd`.
void addFitOptions(CLI::App& app, const char* cmd, FitSetup& s);
/// For a hand-written parser (strata-view): if args[i] is a fit option, consumes it and its
/// value (advancing i), stores it through addFitOptions' checks and returns true.
bool parseFitOption(const char* cmd, const std::vector<std::string>& args, std::size_t& i, FitSetup& s);
/// Throws UsageError(cmd, ...) when a required fit option is missing or inconsistent.
void checkFitSetup(const char* cmd, const FitSetup& s);

struct FittedAnimation {
  anim::MeshAnimation anim;
  anim::SkinFit fit;
  anim::AlternatingReport alternating;  // empty when the alternation is off
  double fitSeconds = 0;                // bones + weights + alternation + fit (load excluded)
};
/// Segment ids relabelled 0..S-1 in order of first appearance.
std::vector<int> compactSegments(const std::vector<int>& ids);
/// One bone per segment of the segmentation module (thesis ch. 3) at one h: ids 0..S-1.
std::vector<int> segmentBones(const anim::MeshAnimation& anim, double h, int clusters, int threads,
                              int boundaryRounds = 5);

/// Loads the animation, finds bones and weights, fits; prints one timed line per step.
FittedAnimation loadAndFit(const char* cmd, const FitSetup& s, Stopwatch& sw);

}  // namespace strata::tools
