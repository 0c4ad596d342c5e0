// The part of a skinning fit that strata-anim's skin and play commands share: the fit
// options on the command line, loading the animation, bones and weights, and the fit.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "anim/fitting.h"
#include "anim/mesh_animation.h"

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
  anim::FitOptions fo;
  bool methodSet = false, modelSet = false;
};

/// If args[i] is a fit option (--anim --bones --poses --segments --weights --method --model
/// --open-loop --refine --drift-bound --dqs-iterations), consumes it and its value (advancing i) and
/// returns true.
bool parseFitOption(const char* cmd, const std::vector<std::string>& args, std::size_t& i, FitSetup& s);
/// Throws InputError(cmd, ...) when a required fit option is missing or inconsistent.
void checkFitSetup(const char* cmd, const FitSetup& s);

struct FittedAnimation {
  anim::MeshAnimation anim;
  anim::SkinFit fit;
};
/// Loads the animation, finds bones and weights, fits; prints one timed line per step.
FittedAnimation loadAndFit(const char* cmd, const FitSetup& s, Stopwatch& sw);

}  // namespace strata::tools
