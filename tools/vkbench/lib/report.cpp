#include "report.h"

#include <cstdio>
#include <filesystem>

#include "charts.h"
#include "core/error.h"
#include "core/output_path.h"
#include "image/image.h"

namespace strata::bench {

using nlohmann::json;
using tools::MethodResult;

void prepareOutputs(const Options& o) {
  // Outputs are checked (and their folders created) before any work: an unwritable --json
  // must not cost the results of every method (issue 18).
  if (!o.json.empty()) prepareOutputFile(o.json, {}, "JSON file (--json)");
  if (!o.csv.empty()) prepareOutputFile(o.csv, {}, "CSV file (--csv)");
  if (!o.pngDir.empty()) prepareOutputDir(o.pngDir, "PNG folder (--png)");
  if (!o.dotDir.empty()) prepareOutputDir(o.dotDir, "graph folder (--dot)");
  if (!o.chartsDir.empty()) {
    prepareOutputDir(o.chartsDir, "chart folder (--charts)");
    checkChartPlotter();  // python3 + matplotlib, before the run rather than after it
  }
}

json parametersJson(const Options& o) {
  const passes::MethodParams& p = o.params;
  json clip = nullptr;
  if (o.clip)
    clip = {{"point", {o.clip->point.x, o.clip->point.y, o.clip->point.z}},
            {"normal", {o.clip->normal.x, o.clip->normal.y, o.clip->normal.z}}};
  return {{"methods", o.methods},
          {"effect", p.effect},
          {"effect_spec", o.effectSpec},
          {"layer", p.layer},
          {"k", p.k},
          {"slots", p.slots},
          {"counters", p.counters},
          {"counter_hash", p.tileHash ? "tile" : "eq. 5.1"},
          {"counter_tile", p.counterTile},
          {"accuracy_requirement", o.accuracyReq ? json(o.accuracyReq->text()) : json("scene")},
          {"budget_bytes", o.budget ? json(*o.budget) : json("scene")},
          {"scene_frame", o.sceneFrame},
          {"trim_dynamic", o.trimDynamic},
          {"regret_rounds", o.regret},
          {"pool_per_pixel", p.poolPerPixel},
          {"max_resolve", p.maxResolve},
          {"max_passes", p.maxPasses},
          {"culling", p.culling},
          {"peel_composite", p.peelComposite},
          {"coplanar_slots", p.coplanarSlots},
          {"buckets", p.buckets ? json(p.buckets) : json("method default")},
          {"trim_rule", o.trimRule ? json(trimRuleName(*o.trimRule)) : json("scene")},
          {"clip", clip},
          {"cap", o.cap},
          {"ghost", o.ghost},
          {"trim_classify", p.trimClassifyOnly},
          {"sweep", o.sweep.empty() ? json(nullptr) : json(o.sweep)},
          {"camera", o.camera.empty() ? json("scene") : json(o.camera)},
          {"accuracy", o.accuracy},
          {"device_request", o.device}};
}

json provenanceJson(const Options& o, gpu::Context& ctx, const Scene& scene) {
  std::string line;
  for (const auto& a : o.commandLine) line += (line.empty() ? "" : " ") + a;
  const char* threads = std::getenv("LP_NUM_THREADS");
  return {{"tool", "vkbench"},
          {"version", version()},
          {"command_line", line},
          {"argv", o.commandLine},
          {"device", ctx.deviceName()},
          {"driver", ctx.driverInfo()},
          {"LP_NUM_THREADS", threads ? json(threads) : json(nullptr)},
          {"validation", o.validation},
          {"scene",
           {{"name", scene.name},
            {"source", scene.source},
            {"spec", o.scene},
            {"objects", scene.objects.size()},
            {"triangles", scene.triangleCount()}}},
          {"width", o.width},
          {"height", o.height},
          {"frames", o.frames},
          {"warmup", o.warmup},
          {"params", parametersJson(o)}};
}

void writeReferencePng(const Options& o, const std::string& sceneName, const ImageRGBA8& image) {
  if (o.pngDir.empty()) return;
  writePng((std::filesystem::path(o.pngDir) / (sceneName + "_reference.png")).string(), image);
}

void writeMethodFiles(const Options& o, const std::string& sceneName, const MethodResult& r,
                      const ImageRGBA8* reference, json& entry) {
  const std::string& m = r.method;
  if (!o.pngDir.empty()) {
    const std::string file = (std::filesystem::path(o.pngDir) / (sceneName + "_" + m + ".png")).string();
    writePng(file, r.frame);
    entry["png"] = file;
    if (reference && r.frame.width == reference->width && r.frame.height == reference->height) {
      const std::string diff = (std::filesystem::path(o.pngDir) / (sceneName + "_" + m + "_diff.png")).string();
      writePng(diff, diffImage(r.frame, *reference));
      entry["diff_png"] = diff;
    }
  }
  if (!o.dotDir.empty()) {
    const std::string file = (std::filesystem::path(o.dotDir) / (m + ".dot")).string();
    std::ofstream(file) << r.dot;
    entry["dot"] = file;
  }
}

CsvWriter::CsvWriter(const Options& o) : o_(o) {
  if (o.csv.empty()) return;
  file_.open(o.csv);
  if (!file_) throw InputError(o.csv, "cannot write the CSV file");
  // New columns go at the end: scripts read the old ones by position.
  file_ << "sweep,value,width,height,counters,k,method,supported,total_gpu_ms,min_gpu_ms,max_gpu_ms,bytes_held,"
           "bytes_needed,hit_ratio,exact_pixel_share,geometry_overflow,resolve_overflow,oit_rmse,ms_per_mib,"
           "generated_fragments,geometry_passes_run,pixels_left_at_bound,culling,culled_object_draws,scene_cp,"
           "scene_coplanar_fragments,scene_f2b_hit_ratio,right_ratio,slots,max_passes,family,own_bytes,"
           "kept_layer_bytes,full_exact_pixel_share,full_oit_rmse\n";
}

void CsvWriter::write(const std::string& sweep, const SweepPoint& p, const Configuration& c) {
  if (!file_.is_open()) return;
  const passes::MethodParams mp = paramsAt(o_, p);
  for (const auto& r : c.results) {
    const auto& acc = r.accuracy;
    const double px = acc.pixels ? double(acc.pixels) : 1.0;
    file_ << sweep << "," << p.label << "," << p.width << "," << p.height << "," << mp.counters << "," << mp.k << ","
          << r.method << "," << (r.supported ? 1 : 0) << "," << r.totalGpuMs.median << "," << r.totalGpuMs.min << ","
          << r.totalGpuMs.max << "," << r.bytesHeld << "," << acc.bytesNeeded << "," << acc.hitRatio << ","
          << (acc.pixels ? double(acc.exactPixels) / px : 0.0) << "," << acc.geometryOverflow << ","
          << acc.resolveOverflow << "," << acc.transparencyError.rmse << ","
          << (r.bytesHeld ? r.totalGpuMs.median / (double(r.bytesHeld) / (1024.0 * 1024.0)) : 0.0) << ","
          << acc.generated << "," << r.geometryPassesRun << "," << r.pixelsLeftAtBound << "," << (mp.culling ? 1 : 0)
          << "," << r.culledObjectIterations << "," << c.coplanarity.cp() << "," << c.coplanarity.coplanarFragments
          << "," << c.coplanarity.f2bHitRatio() << "," << (acc.listsCompared ? acc.rightRatio : -1.0) << "," << mp.slots
          << "," << mp.maxPasses << "," << passes::findMethod(r.method).family << ","
          << r.storageBytes() << "," << r.keptLayerBytes << ","
          << (acc.computed && acc.listsCompared ? double(acc.fullExactPixels) / px : -1.0) << ","
          << acc.fullTransparencyError.rmse << "\n";
  }
}

void writeJson(const Options& o, const json& out) {
  if (o.json.empty()) return;
  std::ofstream f(o.json);
  if (!f) throw InputError(o.json, "cannot write the JSON file");
  f << out.dump(2) << "\n";
  if (!f) throw InputError(o.json, "writing the JSON file failed");
  std::printf("results -> %s\n", o.json.c_str());
}

int exitStatus(const Options& o, const json& out, bool trimWrong, unsigned validationProblems) {
  // A method that did not fit is a failed request: the others ran and were reported, but the
  // run as a whole says so and exits 1. Under --sweep the methods are per sweep point: a
  // method that did not fit at any point fails the run too (issue 18: it used to exit 0).
  std::string unfit;
  const auto collectUnfit = [&](const json& methods, const std::string& at) {
    for (const auto& m : methods)
      if (m.contains("skip_reason") && m["skip_reason"].get<std::string>().rfind("does not fit", 0) == 0)
        unfit += (unfit.empty() ? "" : "; ") + m["method"].get<std::string>() + at + " " +
                 m["skip_reason"].get<std::string>();
  };
  if (out.contains("methods")) collectUnfit(out["methods"], "");
  if (out.contains("sweep"))
    for (const auto& p : out["sweep"])
      collectUnfit(p["methods"], " (sweep point " + p["point"].get<std::string>() + ")");
  if (!unfit.empty()) {
    std::fprintf(stderr, "vkbench: error: %s\n", unfit.c_str());
    return 1;
  }
  if (trimWrong) {
    std::fprintf(stderr, "vkbench: error: a trim variant differs from the CPU trim reference on unflagged pixels\n");
    return 1;
  }
  if (o.validation && validationProblems) {
    std::fprintf(stderr, "vkbench: error: %u validation messages\n", validationProblems);
    return 1;
  }
  return 0;
}

}  // namespace strata::bench
