#include "options.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "cli_support.h"
#include "common/fragment_capture.h"
#include "core/error.h"
#include "sweep.h"

namespace strata::bench {

const char* version() { return cli::version(); }

bool isTrimEffect(const std::string& e) { return e == "trim" || e == "csg" || e == "collide"; }

uint32_t parseCount(const std::string& opt, const std::string& v, uint32_t lo, uint32_t hi) {
  char* end = nullptr;
  const unsigned long long n = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || v[0] == '-' || n < lo || n > hi)
    throw UsageError(opt,
                     "expected an integer in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got '" + v + "'");
  return static_cast<uint32_t>(n);
}

namespace {

// The options CLI11 reads as text; finishOptions() turns them into Options (and checks them).
struct Raw {
  std::string methods, size, frames, warmup, k, slots, counters, counterTile, accuracy, budget, pool, maxResolve,
      maxPasses, coplanarSlots, buckets, regret;
  std::string clip, ghost;
};

void parseEffect(const std::string& v, Options& o) {
  const size_t colon = v.find(':');
  o.effectSpec = v;
  o.params.effect = v.substr(0, colon);
  if (o.params.effect == "trim" && colon != std::string::npos)
    o.trimRule = trimRuleFromName(v.substr(colon + 1), "--effect");
  else if (colon != std::string::npos && isTrimEffect(o.params.effect))
    throw UsageError("--effect", o.params.effect + " takes no ':' parameter (the rules are the scene's)");
  else if (colon != std::string::npos)
    o.params.layer = parseCount("--effect", v.substr(colon + 1), 0, 1u << 20);
  else if (o.params.effect == "heat")
    o.params.layer = 16;
  passes::effectFromName(o.params.effect);  // unknown names fail early
}

ClipPlane parseClip(const std::string& v) {
  std::stringstream ss(v);
  std::vector<float> f;
  for (std::string x; std::getline(ss, x, ',');) {
    char* end = nullptr;
    const float y = std::strtof(x.c_str(), &end);
    if (x.empty() || *end || !std::isfinite(y)) throw UsageError("--clip", "expected six numbers, got '" + v + "'");
    f.push_back(y);
  }
  if (f.size() != 6) throw UsageError("--clip", "expected PX,PY,PZ,NX,NY,NZ (six numbers), got '" + v + "'");
  const ClipPlane c{{f[0], f[1], f[2]}, {f[3], f[4], f[5]}, false};
  if (c.normal == glm::vec3(0.0f)) throw UsageError("--clip", "the clip plane's normal is zero");
  return c;
}

// Every value check of the command line; InputError from a parser it calls (a trim rule, an
// effect, a method name) is a usage error here.
void finishOptions(const Raw& r, Options& o) {
  auto count = [](const std::string& opt, const std::string& v, uint32_t lo, uint32_t hi, uint32_t& out) {
    if (!v.empty()) out = parseCount(opt, v, lo, hi);
  };
  if (!r.methods.empty()) {
    o.methods.clear();
    std::stringstream ss(r.methods);
    for (std::string m; std::getline(ss, m, ',');)
      if (!m.empty()) o.methods.push_back(m);
    if (o.methods.empty()) throw UsageError("--methods", "no method named");
    for (const auto& m : o.methods)
      if (m != "auto") passes::findMethod(m);  // unknown names fail early
  }
  if (!r.size.empty()) {
    const size_t x = r.size.find('x');
    if (x == std::string::npos) throw UsageError("--size", "expected WxH, got '" + r.size + "'");
    o.width = parseCount("--size", r.size.substr(0, x), 1, 65536);
    o.height = parseCount("--size", r.size.substr(x + 1), 1, 65536);
  }
  count("--frames", r.frames, 1, 100000, o.frames);
  count("--warmup", r.warmup, 0, 100000, o.warmup);
  count("--k", r.k, 1, 1024, o.params.k);
  count("--slots", r.slots, 1, 4096, o.params.slots);
  count("--counters", r.counters, 1, 4096, o.params.counters);
  if (!r.accuracy.empty()) o.accuracyReq = parseAccuracy(r.accuracy, "--accuracy", "requirement");
  if (!r.budget.empty()) {
    char* end = nullptr;
    const double mib = std::strtod(r.budget.c_str(), &end);
    if (*end || !(mib > 0 && mib <= 1048576))
      throw UsageError("--budget", "expected MiB in (0, 1048576], got '" + r.budget + "'");
    o.budget = static_cast<uint64_t>(mib * 1048576.0);
  }
  if (o.sceneFrame && o.methods.size() > 1)
    throw UsageError("--scene-frame", "takes one capture method or auto, not a list");
  if (!r.regret.empty()) {
    o.regret = parseCount("--regret", r.regret, 3, 1000);
    if (o.sceneFrame) throw UsageError("--regret", "times auto's candidates; it does not combine with --scene-frame");
  }
  if (!r.counterTile.empty())  // sbuffer's tile hash: the tile side; 0 = eq. 5.1 (p mod S)
    o.params.tileHash = (o.params.counterTile = parseCount("--counter-tile", r.counterTile, 0, 64)) != 0;
  count("--pool", r.pool, 1, 4096, o.params.poolPerPixel);
  count("--max-resolve", r.maxResolve, 1, 1024, o.params.maxResolve);
  count("--max-passes", r.maxPasses, 1, 1024, o.params.maxPasses);
  count("--coplanar-slots", r.coplanarSlots, 1, 64, o.params.coplanarSlots);
  count("--buckets", r.buckets, 1, 64, o.params.buckets);
  parseEffect(o.effectSpec, o);
  if (!r.clip.empty()) o.clip = parseClip(r.clip);
  if (!r.ghost.empty()) {
    char* end = nullptr;
    o.ghost = std::strtof(r.ghost.c_str(), &end);
    if (*end || !(o.ghost >= 0.0f && o.ghost <= 1.0f))
      throw UsageError("--ghost", "expected an opacity in [0, 1], got '" + r.ghost + "'");
  }
  if ((o.clip || o.cap || o.ghost > 0.0f) && !isTrimEffect(o.params.effect))
    throw UsageError(o.clip ? "--clip" : o.cap ? "--cap" : "--ghost", "needs --effect trim, csg or collide");
  if (!o.sweep.empty()) {
    if (isTrimEffect(o.params.effect))
      throw UsageError("--sweep", "not with the trim effects (one configuration per run)");
    checkSweepSyntax(o);  // kind and values (whether the scene fits the sweep is checked with the scene)
  }
}

}  // namespace

ParsedCommandLine parseCommandLine(int argc, const char* const* argv) {
  ParsedCommandLine out;
  Options& o = out.options;
  for (int i = 0; i < argc; ++i) o.commandLine.push_back(argv[i]);
  Raw r;
  CLI::App app{"vkbench: compares multi-fragment methods side by side on one scene, in one process.", "vkbench"};
  cli::configure(app);
  app.footer(
      "Exit codes: 0 ok, 1 input or capacity problem (a file, a scene, an output path, a method\n"
      "that does not fit, also under --sweep), 2 usage, 3 internal error. README.md: usage and sweeps.");
  const CLI::Option* versionFlag = app.add_flag("--version")->description("print the version and exit");

  const char* run = "Run";
  app.add_option("--scene", o.scene, "scene file (JSON) or a built-in scene (default builtin:default)")
      ->type_name("FILE|builtin:NAME")
      ->group(run);
  app.add_option("--camera", o.camera,
                 "eye=x,y,z;target=x,y,z;up=x,y,z;fovy=D;near=N;far=F replaces the scene's camera (fields left "
                 "out keep it); @FILE reads it from FILE (strata-view --camera-out)")
      ->type_name("SPEC|@FILE")
      ->group(run);
  app.add_option("--methods", r.methods,
                 "methods to compare (default zbuffer; --list shows all); auto: chosen from GPU-measured scene "
                 "statistics and this device's cost model")
      ->type_name("a,b,...")
      ->group(run);
  app.add_option("--size", r.size, "viewport (default 1024x768)")->type_name("WxH")->group(run);
  app.add_option("--frames", r.frames, "measured frames, median reported (default 5)")->type_name("N")->group(run);
  app.add_option("--warmup", r.warmup, "unmeasured frames first (default 1)")->type_name("N")->group(run);
  app.add_option("--device", o.device, "pick the Vulkan device by name (also $STRATA_DEVICE)")
      ->type_name("SUBSTRING")
      ->group(run);
  app.add_flag("--validation", o.validation, "enable the Khronos validation layer (always on in Debug builds)")
      ->group(run);
  app.add_flag("--list", o.list, "list the methods, their capabilities and device support")->group(run);
  app.add_flag_callback(
         "--no-accuracy", [&o] { o.accuracy = false; }, "skip the exact reference and the accuracy columns")
      ->group(run);
  app.add_option("--sweep", o.sweep,
                 "repeat over resolution (WxH values), counters (S), density (pd, synthetic scene), zoom (camera "
                 "distance divided by the value), k, budget (k = slots = max-passes = V: each method's accuracy "
                 "against its budget), the synthetic scene's n, tess, order, coplanarity (cp); culling "
                 "(builtin:peelstack: front=N, culling off and on); default values when none are given")
      ->type_name("KIND[:v1,v2,..]")
      ->group(run);

  app.add_option("--accuracy", r.accuracy,
                 "auto's requirement: exact, k-nearest:K, approximate:E (default: the scene's frame.accuracy, "
                 "else exact)")
      ->type_name("REQ")
      ->group(run);
  app.add_option("--budget", r.budget, "auto's memory budget in MiB (default: the scene's, else none)")
      ->type_name("MIB")
      ->group(run);
  app.add_option("--regret", r.regret,
                 "time auto against every candidate that meets the requirement, interleaved over N rounds "
                 "(after --warmup rounds); prints the regret with a 95% interval (--methods is not used)")
      ->type_name("N")
      ->group(run);
  app.add_flag("--scene-frame", o.sceneFrame,
               "build the scene-driven frame (passes/frame) and a fixed-method frame; the capture is auto or "
               "the one method of --methods")
      ->group(run);
  app.add_option("--trim-dynamic", o.trimDynamic,
                 "static vs dynamic trimming, Table 8.3 style (passes/trim/dyn_table.h): 'table' (sphere, torus "
                 "levels 1-3, horse) or MESH@STROKES[;MESH@STROKES...]; --methods (default its list), --size, "
                 "--frames (runs), --pool, --slots, --csv")
      ->type_name("SPEC")
      ->group(run);
  const char* params = "Method parameters";
  app.add_option("--k", r.k, "k-buffer depth (default 8)")->type_name("K")->group(params);
  app.add_option("--slots", r.slots, "ab_fixed: slots per pixel (default 16)")->type_name("N")->group(params);
  app.add_option("--counters", r.counters, "sbuffer, kplus_sb: shared counters S (default 30)")
      ->type_name("S")
      ->group(params);
  app.add_option("--counter-tile", r.counterTile,
                 "sbuffer: counter hash by TxT screen tile (default 8); 0: eq. 5.1, p mod S")
      ->type_name("T")
      ->group(params);
  app.add_option("--pool", r.pool, "ab_linked, peeling's kept layers: node pool for N fragments per pixel (default 8)")
      ->type_name("N")
      ->group(params);
  app.add_option("--max-resolve", r.maxResolve, "longest per-pixel list a resolve sorts (default 256)")
      ->type_name("N")
      ->group(params);
  app.add_option("--max-passes", r.maxPasses, "depth peeling: the bound on geometry passes (default 64)")
      ->type_name("N")
      ->group(params);
  app.add_flag("--culling", o.params.culling, "depth peeling: skip completely peeled objects (thesis 6.4)")
      ->group(params);
  app.add_flag("--peel-composite", o.params.peelComposite,
               "depth peeling: composite transparency pass by pass, keep no layers")
      ->group(params);
  app.add_option("--coplanar-slots", r.coplanarSlots,
                 "f2b_fp, dual_fp, f2b_kb: coplanar fragments per layer (default 4)")
      ->type_name("N")
      ->group(params);
  app.add_option("--buckets", r.buckets, "bun, bun_ll: depth buckets per pixel (default 8 / 5)")
      ->type_name("N")
      ->group(params);

  const char* effect = "Effect";
  app.add_option("--effect", o.effectSpec,
                 "what the fragment methods resolve to: oit (default), layer:N (the N-th nearest layer), heat:N "
                 "(depth complexity, red at N), coplanar (coplanar fragment count, thesis Fig. 6.9), "
                 "trim[:parity|positive|border] (self-trimming, 8.1.2), csg (the scene's CSG expression), collide "
                 "(interference of the objects' interiors)")
      ->type_name("E")
      ->group(effect);
  app.add_option("--clip", r.clip,
                 "trim effects: clip by the plane through P with normal N (the side N points into is cut), "
                 "replacing the scene's \"clip\"")
      ->type_name("PX,PY,PZ,NX,NY,NZ")
      ->group(effect);
  app.add_flag("--cap", o.cap, "trim effects: cap the clipped solid (with --clip or the scene's plane)")->group(effect);
  app.add_option("--ghost", r.ghost, "trim, csg: draw the trimmed surface in front with opacity A")
      ->type_name("A")
      ->group(effect);
  app.add_flag("--trim-classify", o.params.trimClassifyOnly,
               "trim_f2b, trim_dual: classification only (thesis Table 8.2: no walk to the boundary fragment)")
      ->group(effect);

  const char* outputs = "Outputs (checked, and their folders created, before any work)";
  app.add_option("--json", o.json, "write all results, the command line, the version and every parameter")
      ->type_name("FILE")
      ->group(outputs);
  app.add_option("--csv", o.csv, "write one row per (sweep point, method)")->type_name("FILE")->group(outputs);
  app.add_option("--png", o.pngDir, "write each method's frame as DIR/<scene>_<method>.png (and _diff.png)")
      ->type_name("DIR")
      ->group(outputs);
  app.add_option("--dot", o.dotDir, "write each method's compiled graph as DIR/<method>.dot")
      ->type_name("DIR")
      ->group(outputs);
  app.add_option("--charts", o.chartsDir,
                 "chart data (CSV) and charts (SVG, matplotlib: tools/vkbench/plot_charts.py): accuracy against "
                 "time, memory per method; with --sweep also time and memory over the sweep points")
      ->type_name("DIR")
      ->group(outputs);

  if (!cli::parse(app, argc, argv, versionFlag)) {
    out.exitNow = true;
    return out;
  }
  try {
    finishOptions(r, o);
  } catch (const UsageError&) {
    throw;
  } catch (const InputError& e) {
    throw UsageError(tools::cliSource(e), e.problem());  // the command line itself: exit 2
  }
  return out;
}

}  // namespace strata::bench
