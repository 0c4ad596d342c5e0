// vkbench's reports: output paths checked before the run, the JSON (provenance: command
// line, version, device, every parameter), the CSV rows, the PNG / diff / dot files, and
// the run's exit status. The charts are in charts.h.
#pragma once

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "bench.h"
#include "options.h"
#include "run.h"
#include "sweep.h"

namespace strata::bench {

/// Every output of the options checked (folders created) before any work: --json, --csv,
/// --png, --dot, --charts (and the chart plotter). InputError (exit 1) naming the path.
void prepareOutputs(const Options& o);

/// Every parameter of the run (effect, method parameters, trim options, sweep, camera, ...).
/// Adding an option: add it here too.
nlohmann::json parametersJson(const Options& o);
/// The JSON's head: tool, version, command line, device, driver, scene, size, parameters.
nlohmann::json provenanceJson(const Options& o, gpu::Context& ctx, const Scene& scene);

/// --png: the reference image of the effect (<scene>_reference.png).
void writeReferencePng(const Options& o, const std::string& sceneName, const ImageRGBA8& image);
/// --png, --dot: the method's frame, its diff against `reference` (when given and of the
/// same size) and its compiled graph; their paths recorded in `entry`.
void writeMethodFiles(const Options& o, const std::string& sceneName, const tools::MethodResult& r,
                      const ImageRGBA8* reference, nlohmann::json& entry);

/// --csv: one row per (sweep point, method).
class CsvWriter {
 public:
  explicit CsvWriter(const Options& o);
  void write(const std::string& sweep, const SweepPoint& p, const Configuration& c);
  bool open() const { return file_.is_open(); }

 private:
  const Options& o_;
  std::ofstream file_;
};

/// Writes the JSON file (--json).
void writeJson(const Options& o, const nlohmann::json& out);

/// The exit status of a finished run (README "Exit codes"): 1 when a method did not fit the
/// device (at any sweep point), a trim variant was wrong on unflagged pixels, or validation
/// reported a problem; 0 otherwise. Says why on stderr.
int exitStatus(const Options& o, const nlohmann::json& out, bool trimWrong, unsigned validationProblems);

}  // namespace strata::bench
