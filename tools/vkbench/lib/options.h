// vkbench's command line (CLI11): every option, its help text and its checks in one place.
//
// Adding an option: a field in Options, one add_option / add_flag line in options.cpp
// (name, help text, group), its checks in finishOptions() (throw UsageError: exit 2), and
// its entry in parametersJson() (report.cpp) so the JSON records it. Nothing else parses
// argv.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "method.h"
#include "scene/scene.h"
#include "scene/trim.h"

namespace strata::bench {

struct Options {
  std::string scene = "builtin:default";
  std::string camera;  // --camera SPEC|@FILE (scene/camera_spec.h): overrides the scene's camera
  std::vector<std::string> methods{"zbuffer"};
  uint32_t width = 1024, height = 768;
  uint32_t frames = 5, warmup = 1;
  std::string json, pngDir, dotDir, device, csv, chartsDir, sweep;
  bool validation = false, list = false, accuracy = true;
  passes::MethodParams params;
  // Trim / CSG / collide (thesis ch. 8): the rule of --effect trim:RULE, --clip, --cap, --ghost.
  std::string effectSpec = "oit";  // --effect as given (params.effect / layer / trimRule from it)
  std::optional<TrimRule> trimRule;
  std::optional<ClipPlane> clip;
  bool cap = false;
  float ghost = 0.0f;
  // Issue 13: --methods auto's requirement and budget (default: the scene's "frame"), and
  // --scene-frame (the scene-driven frame of passes/frame against a fixed-method frame).
  std::optional<AccuracyRequirement> accuracyReq;
  std::optional<uint64_t> budget;
  bool sceneFrame = false;
  // Issue 12: --trim-dynamic table|MESH@STROKES[;...]: the static-vs-dynamic trim table
  // (passes/trim/dyn_table.h) instead of a scene run.
  std::string trimDynamic;
  /// --regret N: auto against every candidate that meets the requirement, timed interleaved
  /// over N rounds (tools/vkbench/lib/frame_bench.h runRegret); 0: off.
  uint32_t regret = 0;
  /// The command line as given (argv[0] first), recorded in the JSON.
  std::vector<std::string> commandLine;
};

/// What parsing decided: run with `options`, or exit now with `exitCode` (--help, --version:
/// 0, after printing to stdout).
struct ParsedCommandLine {
  Options options;
  bool exitNow = false;
  int exitCode = 0;
};

/// Parses argv. A command line that does not parse (unknown option, missing or malformed
/// value, unknown method or effect) throws UsageError (exit 2) with one message.
ParsedCommandLine parseCommandLine(int argc, const char* const* argv);

/// The version string: `git describe` at configure time, or the project version when the
/// source was not a git checkout.
const char* version();

bool isTrimEffect(const std::string& effect);

/// Parses an integer in lo..hi for option `opt`; UsageError otherwise.
uint32_t parseCount(const std::string& opt, const std::string& v, uint32_t lo, uint32_t hi);

}  // namespace strata::bench
