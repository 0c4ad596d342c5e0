#include "app.h"

#include <fstream>

#include <cstdio>

#include "charts.h"
#include "cli_support.h"
#include "frame_bench.h"
#include "report.h"
#include "run.h"
#include "sweep.h"
#include "tables.h"
#include "trim/dyn_table.h"
#include "trim/dyn_table_models.h"

namespace strata::bench {

using nlohmann::json;

// vkbench --trim-dynamic: the table of passes/trim/dyn_table.h (the one strata-anim render
// --table prints); exit 1 where a variant is wrong on unflagged pixels.
int runTrimDynamicTable(gpu::Context& ctx, const Options& o) {
  passes::DynTableOptions to;
  to.width = o.width;
  to.height = o.height;
  to.params = o.params;
  to.runs = o.frames;
  if (!(o.methods.size() == 1 && o.methods[0] == "zbuffer")) to.methods = o.methods;  // the default: the table's
  const auto models = passes::dynTableModels(o.trimDynamic, STRATA_ASSETS_DIR "/strokes",
                                             STRATA_ASSETS_DIR "/../../shared/data/anim/horse-gallop.obj");
  const auto rows = passes::runDynTable(ctx, models, to);
  passes::printDynTable(stdout, rows, to);
  if (!o.csv.empty()) passes::writeDynTableCsv(o.csv, rows);
  int rc = 0;
  for (const auto& r : rows) rc = r.staticWrong || r.dynamicWrong ? 1 : rc;
  if (o.validation) std::printf("validation: %u warnings/errors\n", ctx.problemCount());
  return ctx.problemCount() ? 1 : rc;
}

int runVkbench(Options o) {
  prepareOutputs(o);
#ifndef NDEBUG
  o.validation = true;  // debug builds run with the validation layer
#endif
  gpu::ContextOptions co;
  co.validation = o.validation;
  co.deviceSubstring = o.device;
  gpu::Context ctx(co);
  if (o.list) return listMethods(ctx);
  if (!o.trimDynamic.empty()) return runTrimDynamicTable(ctx, o);  // issue 12: passes/trim/dyn_table.h

  // The plan: one configuration, or one per sweep point (the scene decides which sweeps apply).
  const Scene scene = loadSceneFor(o, o.width, o.height, "", "");
  const bool builtin = o.scene.rfind("builtin:", 0) == 0;
  const std::vector<SweepPoint> plan =
      o.sweep.empty() ? std::vector<SweepPoint>{singlePoint(o)}
                      : sweepPoints(o, builtin && scene.name == "synthetic", builtin && scene.name == "peelstack");
  printRunHeader(scene, o, ctx);
  if (o.sceneFrame) {  // issue 13: the scene-driven frame against a fixed-method frame
    const std::string fm = o.methods[0] == "zbuffer" ? "auto" : o.methods[0];
    json fj = tools::runFrameBench(ctx, scene, benchOptionsAt(o, plan.front()), fm, o.accuracyReq, o.budget, o.pngDir,
                                   o.dotDir);
    if (!o.json.empty()) {
      json fout = provenanceJson(o, ctx, scene);
      fout["frame"] = std::move(fj);
      std::ofstream(o.json) << fout.dump(2) << "\n";
    }
    return ctx.problemCount() ? 1 : 0;
  }

  if (o.regret) {  // issue 13: auto's regret, its candidates timed interleaved
    bool met = false;
    json rj =
        tools::runRegret(ctx, scene, benchOptionsAt(o, plan.front()), o.accuracyReq.value_or(scene.frame.accuracy),
                         o.budget.value_or(scene.frame.memoryBudget), o.regret, met);
    if (!o.json.empty()) {
      json rout = provenanceJson(o, ctx, scene);
      rout["regret"] = std::move(rj);
      std::ofstream(o.json) << rout.dump(2) << "\n";
    }
    return ctx.problemCount() || !met ? 1 : 0;
  }

  json out = provenanceJson(o, ctx, scene);
  CsvWriter csv(o);
  std::vector<ChartPoint> chartPoints;
  bool trimWrong = false;
  if (isTrimEffect(o.params.effect)) {
    Configuration c = runTrimConfiguration(ctx, scene, o, benchOptionsAt(o, plan.front()));
    out["methods"] = c.methods;
    if (!c.reference.is_null()) out["reference"] = c.reference;
    trimWrong = c.trimWrong;
  } else if (o.sweep.empty()) {
    Configuration c = runConfiguration(ctx, scene, o, benchOptionsAt(o, plan.front()), false);
    out["methods"] = c.methods;
    if (!c.reference.is_null()) out["reference"] = c.reference;
    csv.write("none", plan.front(), c);
    chartPoints.push_back({plan.front(), std::move(c.results)});
  } else {
    json sweep = json::array();
    for (size_t i = 0; i < plan.size(); ++i) {
      const SweepPoint& p = plan[i];
      std::fprintf(stderr, "[%zu/%zu] %s ...\n", i + 1, plan.size(), p.label.c_str());
      Configuration c = runConfiguration(ctx, sceneAt(o, p), o, benchOptionsAt(o, p), true);
      printSweepLine(p, c.results, c.coplanarity, o.accuracy);
      const passes::MethodParams mp = paramsAt(o, p);
      sweep.push_back({{"point", p.label},
                       {"width", p.width},
                       {"height", p.height},
                       {"counters", p.counters},
                       {"k", mp.k},
                       {"slots", mp.slots},
                       {"max_passes", mp.maxPasses},
                       {"culling", mp.culling},
                       {"density", p.density > 0 ? json(p.density) : json(nullptr)},
                       {"reference", c.reference},
                       {"methods", c.methods}});
      csv.write(sweepKind(o), p, c);
      chartPoints.push_back({p, std::move(c.results)});
    }
    out["sweep"] = sweep;
  }

  if (!o.chartsDir.empty()) {
    if (isTrimEffect(o.params.effect))
      std::printf("charts: none for the trim effects (their table is the result); nothing written to %s\n",
                  o.chartsDir.c_str());
    else
      out["charts_data"] = writeCharts(o, scene.name, chartPoints);
    std::printf("charts -> %s\n", o.chartsDir.c_str());
  }
  if (csv.open()) std::printf("rows -> %s\n", o.csv.c_str());
  if (o.validation) {
    out["validation_messages"] = ctx.problemCount();
    std::printf("\nvalidation: %u warnings/errors\n", ctx.problemCount());
  }
  writeJson(o, out);
  return exitStatus(o, out, trimWrong, ctx.problemCount());
}

int vkbenchMain(int argc, const char* const* argv) {
  return cli::guardedMain("vkbench", [&] {
    ParsedCommandLine p = parseCommandLine(argc, argv);
    return p.exitNow ? 0 : runVkbench(std::move(p.options));
  });
}

}  // namespace strata::bench
