#include "run.h"

#include "cli_options.h"
#include "frame_bench.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>

#include "core/error.h"
#include "report.h"
#include "scene/camera_spec.h"
#include "tables.h"

namespace strata::bench {

using tools::MethodResult;

Scene loadSceneFor(const Options& o, uint32_t w, uint32_t h, const std::string& key, const std::string& value) {
  const float aspect = static_cast<float>(w) / static_cast<float>(h);
  const bool builtin = o.scene.rfind("builtin:", 0) == 0;
  Scene s = !builtin ? loadScene(o.scene)
                     : builtinScene(key.empty() ? o.scene.substr(8) : withParam(o.scene.substr(8), key, value), aspect);
  if (!o.camera.empty() && o.camera[0] == '@') {  // --camera @FILE: the spec is in FILE
    std::ifstream f(o.camera.substr(1));
    std::string spec;
    if (!f || !std::getline(f, spec)) throw InputError(o.camera.substr(1), "cannot read a camera spec");
    s.camera = parseCameraSpec(spec, o.camera.substr(1), s.camera);
  } else if (!o.camera.empty()) {
    s.camera = parseCameraSpec(o.camera, "--camera", s.camera);
  }
  return s;
}

Scene sceneAt(const Options& o, const SweepPoint& p) {
  Scene s = p.density > 0 ? loadSceneFor(o, p.width, p.height, "pd", std::to_string(p.density))
                          : loadSceneFor(o, p.width, p.height, p.sceneKey, p.sceneValue);
  if (p.zoom != 1.0f) {
    s.camera.eye = s.camera.target + (s.camera.eye - s.camera.target) / p.zoom;
    s.camera.nearPlane = std::min(s.camera.nearPlane, 0.05f);
  }
  return s;
}

tools::BenchOptions benchOptionsAt(const Options& o, const SweepPoint& p) {
  tools::BenchOptions bo;
  bo.width = p.width;
  bo.height = p.height;
  bo.frames = o.frames;
  bo.warmup = o.warmup;
  bo.params = paramsAt(o, p);
  return bo;
}

namespace {

nlohmann::json referenceJson(const passes::ReferenceFrame& ref, const passes::Coplanarity& cop) {
  return {{"fragments", ref.total()},
          {"max_per_pixel", ref.maxPerPixel},
          {"coplanarity",
           {{"cp", cop.cp()},
            {"f2b_hit_ratio", cop.f2bHitRatio()},
            {"covered_pixels", cop.coveredPixels},
            {"coplanar_pixels", cop.coplanarPixels},
            {"coplanar_fragments", cop.coplanarFragments},
            {"max_coplanar_per_pixel", cop.maxPerPixel}}}};
}

// One method; a method that cannot fit on this device says so and the others still run
// (the run exits 1). At a sweep point, a method that refuses the point's parameters (f2b_3p
// with a budget of 2 passes) is skipped there too, and the sweep goes on (that is no failure).
MethodResult runOne(gpu::Context& ctx, const Scene& scene, const std::string& m, const tools::BenchOptions& bo,
                    const passes::ReferenceFrame* ref, bool sweepPoint) {
  MethodResult skipped;
  skipped.method = m;
  skipped.supported = false;
  try {
    return tools::runMethod(ctx, scene, m, bo, ref);
  } catch (const DeviceLimitError& e) {
    skipped.skipReason = std::string("does not fit: ") + e.what();
  } catch (const InputError& e) {
    // A parameter refused (a ParameterError naming MethodParams::..., or an option), at a sweep point.
    if (!sweepPoint || tools::cliSource(e).rfind("--", 0) != 0) throw;
    skipped.skipReason = std::string("not at this point: ") + tools::cliMessage(e);
  }
  return skipped;
}

}  // namespace

Configuration runConfiguration(gpu::Context& ctx, const Scene& scene, const Options& o, const tools::BenchOptions& bo,
                               bool quiet) {
  Configuration c;
  std::unique_ptr<passes::ReferenceFrame> ref;
  ImageRGBA8 refImage;
  if (o.accuracy) {
    ref = std::make_unique<passes::ReferenceFrame>(tools::referenceFor(ctx, scene, bo));
    c.coplanarity = passes::coplanarityOf(*ref);
    c.reference = referenceJson(*ref, c.coplanarity);
    if (!quiet) printReference(*ref, c.coplanarity);
    // The reference image of the chosen effect, drawn on the CPU from the exact lists: the
    // composite, the layer view, the heat map or the coplanarity map (issue 18: layer and
    // heat used to be diffed against the composite, so every right pixel showed as wrong).
    refImage = passes::referenceEffectImage(*ref, bo.params.effect, bo.params.layer, scene.background);
    writeReferencePng(o, scene.name, refImage);
  }
  if (!quiet) printPassHeader();
  const AccuracyRequirement req = o.accuracyReq.value_or(scene.frame.accuracy);
  for (const std::string& m : o.methods) {
    MethodResult r;
    nlohmann::json j;
    if (m == "auto") {  // issue 13: measure the scene, choose by the device's cost model, run the choice
      tools::AutoRun ar = tools::runAuto(ctx, scene, bo, req, o.budget.value_or(scene.frame.memoryBudget), ref.get());
      std::printf("%s\n", ar.choice.line.c_str());
      ar.result.method = "auto";
      j = tools::toJson(ar);
      r = std::move(ar.result);
    } else {
      r = runOne(ctx, scene, m, bo, ref.get(), quiet);
      j = tools::toJson(r);
    }
    if (r.supported) writeMethodFiles(o, scene.name, r, ref ? &refImage : nullptr, j);
    if (!quiet || !r.supported) printMethodRows(r, o);  // a skipped method is said under --sweep too
    c.methods.push_back(std::move(j));
    c.results.push_back(std::move(r));
  }
  if (ref && !quiet) {
    printAccuracyTable(c.results, ref->total(), o);
    // --methods auto: its regret against the fixed methods of this run (issue 13).
    nlohmann::json regret;
    const std::string regretLine = tools::autoRegret(c.results, req, *ref, regret);
    if (!regretLine.empty()) {
      std::printf("\n%s\n", regretLine.c_str());
      for (auto& j : c.methods)
        if (j.value("method", "") == "auto" && j.contains("auto")) j["auto"]["regret"] = regret;
    }
    printTimeRatios(c.results);
  }
  return c;
}

}  // namespace strata::bench
