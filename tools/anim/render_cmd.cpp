// strata-anim render: a deforming, self-crossing animation rendered trimmed with a dynamic
// rule (thesis 8.1.1, 8.1.2), frame by frame through one graph: [GPU skinning of a fit of
// --anim] -> [the deformation tool's passes of --strokes] -> frame.class -> capture ->
// trimdyn resolve -> reference-frame bookkeeping -> PNG. Option parsing only; the work is
// passes/trim/dyn_render.h (renderDynTrim) and engine/anim/deform_tool.h.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <CLI/CLI.hpp>

#include "anim/deform_tool.h"
#include "anim/fitting.h"
#include "anim/skinning.h"
#include "command.h"
#include "core/error.h"
#include "core/output_path.h"
#include "deform/deform_input.h"
#include "deform/deform_pass.h"
#include "fit_setup.h"
#include "gpu/context.h"
#include "scene/generators.h"
#include "scene/obj.h"
#include "scene/ply.h"
#include "skinning/skinning_pass.h"
#include "skinning_input.h"
#include "trim/dyn_render.h"
#include "trim/dyn_table.h"

namespace {
using namespace strata;
using namespace strata::anim;
using namespace strata::tools;
const char* kCmd = "strata-anim render";

std::vector<float> numbers(const std::string& opt, const std::string& v, size_t n) {
  std::vector<float> f;
  std::stringstream ss(v);
  std::string x;
  while (std::getline(ss, x, ',')) {
    char* end = nullptr;
    const float y = std::strtof(x.c_str(), &end);
    if (x.empty() || *end || !std::isfinite(y))
      throw InputError(opt, "expected " + std::to_string(n) + " numbers, got '" + v + "'");
    f.push_back(y);
  }
  if (f.size() != n)
    throw InputError(opt, "expected " + std::to_string(n) + " comma-separated numbers, got '" + v + "'");
  return f;
}

struct RenderOptions {
  FitSetup fitSetup;
  std::string meshSpec, strokesPath, outDir, writeAnim, referenceSpec = "every", mesh2Spec, strokes2Path, coherenceCsv;
  glm::vec3 offset2{0.8f, 0.1f, 0.0f};
  passes::DynRenderJob job;
  int first = 0, last = -1;
  bool validation = false, cap = false, table = false;
  std::optional<ClipPlane> clip;
  RenderOptions() {
    job.params.poolPerPixel = 24;
    job.params.slots = 32;
    job.params.k = 32;
  }
};

int runRender(RenderOptions& o);

// The options (CLI11, tools/anim/command.h); a value an option refuses is a usage error.
std::function<int()> defineRender(CLI::App& cmd) {
  auto o = std::make_shared<RenderOptions>();
  cmd.footer(
      "Renders S_t trimmed with a dynamic rule (one graph per frame: skinning -> deformation tool ->\n"
      "frame.class -> capture -> trimdyn resolve -> reference bookkeeping).\n"
      "usage: strata-anim render (--anim DIR --bones N --method rest|p2p --model lbs|dqs | --mesh "
      "FILE|builtin:sphere)\n"
      "                          [--strokes FILE] --out DIR [options]");
  addFitOptions(cmd, kCmd, o->fitSetup);
  const char* g = "Render";
  cmd.add_option("--mesh", o->meshSpec,
                 "the surface the strokes deform: OBJ, PLY, builtin:sphere[?segments=N], builtin:torus[?level=L]")
      ->type_name("FILE")
      ->group(g);
  cmd.add_option("--strokes", o->strokesPath, "deformation tool script (passes/README.md \"Dynamic trim\")")
      ->type_name("FILE")
      ->group(g);
  cmd.add_option("--out", o->outDir, "folder for frame_NNNN.png (required; created if missing)")
      ->type_name("DIR")
      ->group(g);
  cmd.add_option("--write-anim", o->writeAnim, "write the tool's animation (CPU evaluation) as an OBJ sequence")
      ->type_name("DIR")
      ->group(g);
  cmd.add_option("--capture", o->job.method,
                 "the capture (ab_linked default; any method that keeps lists, or trimdyn_f2b / trimdyn_dual: peeling)")
      ->type_name("M")
      ->group(g);
  cmd.add_option_function<std::string>(
         "--rule", [o](const std::string& v) { o->job.rule = dynamicRuleFromName(v, "--rule"); },
         "constructive-or|constructive-and|constructive-andnot|confluent|homogeneous")
      ->type_name("R")
      ->group(g);
  cmd.add_option("--reference", o->referenceSpec, "frames that start a sequence: every (default), first, strokes")
      ->type_name("every|first|strokes")
      ->group(g);
  cmd.add_flag("--coherence", o->job.coherence,
               "also measure pick flips away from moving geometry, dynamic vs each static rule")
      ->group(g);
  cmd.add_option("--coherence-csv", o->coherenceCsv,
                 "--coherence: per-frame flips as CSV (tools/anim/plot_coherence.py draws the figure)")
      ->type_name("FILE")
      ->group(g);
  cmd.add_flag("--table", o->table, "time static vs dynamic trimming (ab_fixed, ab_linked), first vs last frame")
      ->group(g);
  cmd.add_option_function<std::string>(
         "--csg", [o](const std::string& v) { o->job.csg = passes::dynCsgFromName(v, "--csg"); },
         "combine with a second self-trimmed surface: union|intersection|difference (Alg. 8.14)")
      ->type_name("OP")
      ->group(g);
  cmd.add_option("--mesh2", o->mesh2Spec, "--csg: the second surface (default: --mesh again)")
      ->type_name("FILE")
      ->group(g);
  cmd.add_option("--strokes2", o->strokes2Path, "--csg: the second surface's strokes")->type_name("FILE")->group(g);
  cmd.add_option_function<std::string>(
         "--offset2",
         [o](const std::string& v) {
           const std::vector<float> f = numbers("--offset2", v, 3);
           o->offset2 = {f[0], f[1], f[2]};
         },
         "--csg: where the second surface sits (default 0.8,0.1,0)")
      ->type_name("X,Y,Z")
      ->group(g);
  cmd.add_option_function<std::string>(
         "--clip",
         [o](const std::string& v) {
           const std::vector<float> f = numbers("--clip", v, 6);
           o->clip = ClipPlane{{f[0], f[1], f[2]}, {f[3], f[4], f[5]}, false};
         },
         "clipping plane (point, normal)")
      ->type_name("PX,PY,PZ,NX,NY,NZ")
      ->group(g);
  cmd.add_flag("--cap", o->cap, "cap the clipping plane where the solid is interior")->group(g);
  cmd.add_option_function<std::string>(
         "--pool",
         [o](const std::string& v) {
           o->job.params.poolPerPixel = static_cast<uint32_t>(parseInt(kCmd, "--pool", v, 1));
         },
         "node pool for N fragments per pixel (default 24)")
      ->type_name("N")
      ->group(g);
  cmd.add_option_function<std::string>(
         "--max-passes",
         [o](const std::string& v) {
           o->job.params.maxPasses = static_cast<uint32_t>(parseInt(kCmd, "--max-passes", v, 1));
         },
         "peeling captures (trimdyn_*): the bound on geometry passes (default 64; pixels left are flagged)")
      ->type_name("N")
      ->group(g);
  cmd.add_option_function<std::string>(
         "--size",
         [o](const std::string& v) {
           const size_t x = v.find('x');
           if (x == std::string::npos) throw InputError(kCmd, "--size expects WxH, got '" + v + "'");
           o->job.width = static_cast<uint32_t>(parseInt(kCmd, "--size", v.substr(0, x), 1));
           o->job.height = static_cast<uint32_t>(parseInt(kCmd, "--size", v.substr(x + 1), 1));
         },
         "image size")
      ->type_name("WxH")
      ->group(g);
  cmd.add_option_function<std::string>(
         "--frames",
         [o](const std::string& v) {
           const size_t c = v.find(':');
           if (c == std::string::npos) throw InputError(kCmd, "--frames expects A:B, got '" + v + "'");
           o->first = parseInt(kCmd, "--frames", v.substr(0, c), 0);
           o->last = parseInt(kCmd, "--frames", v.substr(c + 1), 1);
           if (o->last <= o->first) throw InputError(kCmd, "--frames A:B needs A < B, got '" + v + "'");
         },
         "poses A..B-1 (skinned) / the first B frames (strokes)")
      ->type_name("A:B")
      ->group(g);
  cmd.add_flag("--validation", o->validation, "Vulkan validation layers on; any message fails")->group(g);
  return [o] { return runRender(*o); };
}

int runRender(RenderOptions& o) {
  FitSetup& fitSetup = o.fitSetup;
  const std::string &meshSpec = o.meshSpec, &strokesPath = o.strokesPath, &outDir = o.outDir, &writeAnim = o.writeAnim,
                    &referenceSpec = o.referenceSpec, &mesh2Spec = o.mesh2Spec, &strokes2Path = o.strokes2Path;
  const glm::vec3 offset2 = o.offset2;
  passes::DynRenderJob& job = o.job;
  const int first = o.first;
  int last = o.last;
  const bool validation = o.validation, cap = o.cap, table = o.table;
  std::optional<ClipPlane>& clip = o.clip;
  if (cap) {
    if (!clip) throw UsageError(kCmd, "--cap needs --clip");
    clip->cap = true;
  }
  job.clip = clip;
  const bool skinned = !fitSetup.dir.empty();
  if (skinned == !meshSpec.empty())
    throw UsageError(kCmd, "give either --anim DIR (skinned) or --mesh FILE|builtin:sphere");
  if (!skinned && strokesPath.empty()) throw UsageError(kCmd, "--mesh needs --strokes FILE (what deforms it)");
  if (outDir.empty()) throw UsageError(kCmd, "--out DIR is required (the PNG frames go there)");
  if (!o.coherenceCsv.empty() && !job.coherence) throw UsageError(kCmd, "--coherence-csv needs --coherence");
  if (!o.coherenceCsv.empty()) prepareOutputFile(o.coherenceCsv, {".csv"}, "coherence CSV (--coherence-csv)");
  if (skinned) checkFitSetup(kCmd, fitSetup);
  prepareOutputDir(outDir, "output folder (--out)");
  job.outDir = outDir;

  Stopwatch sw;
  std::optional<FittedAnimation> fa;
  Mesh mesh;
  if (skinned) {
    fa = loadAndFit(kCmd, fitSetup, sw);
    mesh = toMesh(fa->fit.rest, fa->anim.faces, fa->anim.name);
    if (last < 0) last = fa->anim.poseCount();
    if (last > fa->anim.poseCount())
      throw InputError(kCmd, "--frames: the animation has " + std::to_string(fa->anim.poseCount()) + " poses");
    if (fa->fit.method == FitMethod::PoseToPose && first != 0)
      throw InputError(kCmd, "--frames: a pose-to-pose fit plays from pose 0 (use --method rest for A > 0)");
  } else {
    mesh = passes::loadDynMesh(meshSpec);
  }
  if (mesh.normals.size() != mesh.positions.size()) computeNormals(mesh);
  const bool csg = job.csg != passes::DynCsg::None;
  if (!csg && (!mesh2Spec.empty() || !strokes2Path.empty()))
    throw UsageError(kCmd, "--mesh2 / --strokes2 need --csg union|intersection|difference");
  std::optional<StrokeScript> script2;
  std::vector<StrokeField> fields2;
  if (csg) {
    if (skinned) throw InputError("--csg", "combines two meshes (--mesh), not a skinned animation");
    Mesh b = mesh2Spec.empty() ? mesh : passes::loadDynMesh(mesh2Spec);
    if (b.normals.size() != b.positions.size()) computeNormals(b);
    job.meshB = b;
    job.transformB = glm::translate(glm::mat4(1.0f), offset2);
    if (!strokes2Path.empty()) {
      script2 = loadStrokeScript(strokes2Path, b);
      fields2 = strokeFields(b, *script2);
    }
  }

  // The deformation tool's strokes (the fields from S_t's first frame).
  std::optional<StrokeScript> script;
  std::vector<StrokeField> fields;
  if (!strokesPath.empty()) {
    Mesh start = mesh;
    if (skinned) {
      const Eigen::Matrix3Xd& p = fa->anim.poses[static_cast<size_t>(first)];
      for (size_t v = 0; v < start.positions.size(); ++v)
        start.positions[v] = {float(p(0, long(v))), float(p(1, long(v))), float(p(2, long(v)))};
      computeNormals(start);
    }
    script = loadStrokeScript(strokesPath, start);
    fields = strokeFields(start, *script);
  }
  job.frames = skinned ? static_cast<uint32_t>(last - first) : static_cast<uint32_t>(script->frames);
  if (script2) job.frames = std::max<uint32_t>(job.frames, static_cast<uint32_t>(script2->frames));
  if (!skinned && last > 0) job.frames = std::min<uint32_t>(job.frames, static_cast<uint32_t>(last));
  if (referenceSpec == "first")
    job.referenceFrames = {0};
  else if (referenceSpec == "strokes" && script)
    job.referenceFrames.assign(script->referenceFrames.begin(), script->referenceFrames.end());
  else if (referenceSpec != "every")
    throw UsageError("--reference", "expected every, first or strokes, got '" + referenceSpec + "'");

  // The frames the camera must see: the CPU evaluation (tool) or the poses (skinned).
  std::vector<std::vector<glm::vec3>> view;
  if (script) {
    const auto frames = evaluateStrokes(mesh, *script, fields);
    if (!writeAnim.empty()) {
      writeObjSequence(strokeAnimation(mesh, frames, "strokes"), writeAnim);
      std::printf("  wrote the tool's animation (CPU evaluation) -> %s.obj + %s/N.obj\n", writeAnim.c_str(),
                  writeAnim.c_str());
    }
    for (const auto& f : frames) {
      std::vector<glm::vec3> v(f.size() / 3);
      for (size_t i = 0; i < v.size(); ++i) v[i] = {f[3 * i], f[3 * i + 1], f[3 * i + 2]};
      view.push_back(v);
    }
  }
  if (skinned)
    for (int t = first; t < last; ++t) {
      const Eigen::Matrix3Xd& p = fa->anim.poses[static_cast<size_t>(t)];
      std::vector<glm::vec3> v(static_cast<size_t>(p.cols()));
      for (size_t i = 0; i < v.size(); ++i) v[i] = {float(p(0, long(i))), float(p(1, long(i))), float(p(2, long(i)))};
      view.push_back(v);
    }
  job.base.source = skinned ? fitSetup.dir : meshSpec;
  job.base.camera = passes::dynFrameCamera(view, float(job.width) / float(job.height));
  job.base.objects.push_back({});
  job.base.objects[0].color = {0.75f, 0.8f, 0.9f, 1.0f};
  job.mesh = mesh;

  gpu::ContextOptions co;
  co.validation = validation;
  gpu::Context ctx(co);
  std::optional<passes::SkinningPass> skin;
  std::optional<passes::DeformPass> deform;
  std::optional<passes::SkinningPass::Handles> skinHandles;
  std::optional<passes::DeformPass::Handles> deformHandles;
  if (skinned) skin.emplace(ctx, skinningInputOf(fa->fit, mesh));
  if (script) deform.emplace(ctx, passes::deformInputOf(mesh, *script, fields));
  std::optional<passes::DeformPass> deform2;
  std::optional<passes::DeformPass::Handles> deform2Handles;
  if (script2) deform2.emplace(ctx, passes::deformInputOf(*job.meshB, *script2, fields2), "deform_b");
  job.source.build = [&](graph::Graph& g, const passes::SceneGpu& sg, const passes::SceneGpu::Handles& h) {
    if (skin) {
      skinHandles = skin->importInto(g);
      skin->build(g, *skinHandles, h.vertices, 0);  // S_t is mesh 0 of the dynamic trim scene
    }
    if (deform) {
      deformHandles = deform->importInto(g);
      deform->build(g, *deformHandles, h.vertices, 0);
    }
    if (deform2) {
      deform2Handles = deform2->importInto(g);
      deform2->build(g, *deform2Handles, h.vertices, sg.meshFirstVertex(2));  // B's S_t
    }
  };
  job.source.bind = [&](gpu::GraphExecutor& ex) {
    if (skin) skin->bind(ex, *skinHandles);
    if (deform) deform->bind(ex, *deformHandles);
    if (deform2) deform2->bind(ex, *deform2Handles);
  };
  job.setFrame = [&](uint32_t t, passes::SceneGpu&) {
    if (skin) skin->setFrame(static_cast<uint32_t>(first) + t, fa->fit.fromRest(first + static_cast<int>(t)));
    if (deform) deform->setFrame(t, skinned);  // on top of skinning: the whole displacement so far
    if (deform2) deform2->setFrame(t);
  };
  job.rebuildEachFrame =
      job.method == "ab_prefix" || job.method == "sbuffer" || job.method == "kplus_sb" || job.method == "kb_ab_sbuffer";
  std::printf("  setup           %8.3f s  (%s, %ux%u, %s, rule %s, %u frames%s)\n", sw.lap(),
              ctx.properties().deviceName, job.width, job.height, job.method.c_str(), dynamicRuleName(job.rule),
              job.frames, skinned ? ", GPU skinning" : "");
  const std::vector<passes::DynRenderFrame> frames = passes::renderDynTrim(ctx, job);
  double ms = 0;
  uint64_t flagged = 0, violations = 0, lost = 0, sd = 0, fd = 0, ss = 0, fs = 0, differ = 0, pixels = 0;
  for (const auto& f : frames) {
    ms += f.gpuMs;
    flagged += f.flagged;
    violations += f.violations;
    lost += f.lost;
    sd += f.steadyDynamic;
    fd += f.flipsDynamic;
    ss += f.steadyStatic;
    fs += f.flipsStatic;
    differ += f.differ;
    pixels += uint64_t(job.width) * job.height;
    std::printf("  frame %4u  %-9s  %8.2f ms  shown %7llu  flagged %5llu  violations %5llu\n", f.frame,
                f.kind == passes::DynFrameKind::First       ? "first"
                : f.kind == passes::DynFrameKind::Reference ? "reference"
                                                            : "follow",
                f.gpuMs, (unsigned long long)f.shown, (unsigned long long)f.flagged, (unsigned long long)f.violations);
  }
  std::printf("  render          %8.3f s  %zu frames, %.2f ms GPU per frame (whole graph), lost fragments %llu\n",
              sw.lap(), frames.size(), frames.empty() ? 0.0 : ms / double(frames.size()), (unsigned long long)lost);
  if (job.coherence) {
    std::printf(
        "  coherence: pick flips away from moving geometry: dynamic %llu of %llu (%.3f %%), static %s %llu of %llu "
        "(%.3f %%)\n",
        (unsigned long long)fd, (unsigned long long)sd, sd ? 100.0 * double(fd) / double(sd) : 0.0,
        trimRuleName(job.staticRule), (unsigned long long)fs, (unsigned long long)ss,
        ss ? 100.0 * double(fs) / double(ss) : 0.0);
    uint64_t rs[3] = {0, 0, 0}, rf[3] = {0, 0, 0};
    for (const auto& f : frames)
      for (int k = 0; k < 3; ++k) {
        rs[k] += f.steadyStaticRule[k];
        rf[k] += f.flipsStaticRule[k];
      }
    std::printf("  coherence, static rules: parity %llu of %llu, positive %llu of %llu, border %llu of %llu\n",
                (unsigned long long)rf[0], (unsigned long long)rs[0], (unsigned long long)rf[1],
                (unsigned long long)rs[1], (unsigned long long)rf[2], (unsigned long long)rs[2]);
  }
  if (!o.coherenceCsv.empty()) {
    std::FILE* csvFile = std::fopen(o.coherenceCsv.c_str(), "w");
    if (!csvFile) throw InputError(o.coherenceCsv, "cannot write the coherence CSV");
    std::fprintf(csvFile,
                 "frame,rule,steady_dynamic,flips_dynamic,steady_parity,flips_parity,steady_positive,flips_positive,"
                 "steady_border,flips_border\n");
    for (const auto& f : frames)
      std::fprintf(csvFile, "%u,%s,%llu,%llu,%llu,%llu,%llu,%llu,%llu,%llu\n", f.frame, dynamicRuleName(job.rule),
                   (unsigned long long)f.steadyDynamic, (unsigned long long)f.flipsDynamic,
                   (unsigned long long)f.steadyStaticRule[0], (unsigned long long)f.flipsStaticRule[0],
                   (unsigned long long)f.steadyStaticRule[1], (unsigned long long)f.flipsStaticRule[1],
                   (unsigned long long)f.steadyStaticRule[2], (unsigned long long)f.flipsStaticRule[2]);
    std::fclose(csvFile);
    std::printf("coherence -> %s\n", o.coherenceCsv.c_str());
  }
  if (job.coherence)
    std::printf("  dynamic vs static border: %llu of %llu pixel-frames show a different surface (%.3f %%)\n",
                (unsigned long long)differ, (unsigned long long)pixels,
                pixels ? 100.0 * double(differ) / double(pixels) : 0.0);
  if (violations)
    std::printf("  homogeneous rule: %llu pixel-frames show a deformation that breaks component homogeneity (yellow)\n",
                (unsigned long long)violations);
  std::printf("frames -> %s/frame_NNNN.png\n", outDir.c_str());
  if (table && csg) std::printf("  --table: not with --csg (skipped)\n");
  bool tableWrong = false;
  if (table && !csg && view.size() >= 2) {
    // Table 8.3 style (passes/trim/dyn_table.h, the one vkbench --trim-dynamic runs): the
    // first frame as S_r, the last as S_t.
    auto meshOf = [&](const std::vector<glm::vec3>& p) {
      Mesh m = mesh;
      m.positions = p;
      computeNormals(m);
      return m;
    };
    passes::DynTableOptions to;
    to.width = job.width;
    to.height = job.height;
    to.params = job.params;
    to.rule = job.rule;
    const passes::DynTableModel model{job.base.source, meshOf(view.front()), meshOf(view.back())};
    const std::vector<passes::DynTableRow> rows = passes::runDynTable(ctx, {model}, job.base, to);
    std::printf("\n");
    passes::printDynTable(stdout, rows, to);
    for (const passes::DynTableRow& r : rows)
      if (r.staticWrong || r.dynamicWrong) {
        std::printf("error: %s: pixels unlike the CPU reference\n", r.method.c_str());
        tableWrong = true;
      }
    if (skinned && !frames.empty()) {
      std::vector<double> per;
      for (const auto& f : frames) per.push_back(f.gpuMs);
      std::sort(per.begin(), per.end());
      std::printf(
          "  skinned graph (skinning -> deformation -> frame.class -> %s capture -> trimdyn -> S_r update): "
          "median %.2f ms per frame (%.2f..%.2f) over %zu frames\n",
          job.method.c_str(), per[per.size() / 2], per.front(), per.back(), per.size());
    }
  }
  int rc = tableWrong ? 1 : 0;
  if (validation) {
    const uint32_t n = ctx.problemCount();
    std::printf("validation: %u warnings/errors\n", n);
    if (n) rc = 1;
  }
  if (flagged) {
    std::printf(
        "error: %llu pixel-frames flagged (capture too small, reference bookkeeping lost or peeling bound reached); "
        "raise --pool or --max-passes\n",
        (unsigned long long)flagged);
    rc = 1;
  }
  return rc;
}

const strata::tools::RegisterAnimCommand reg(
    "render", {"render a deforming self-crossing animation trimmed with a dynamic rule (thesis 8.1.1-8.1.2) to PNG "
               "frames",
               defineRender});
}  // namespace
