#include "trim/dyn_table.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include <glm/glm.hpp>

#include "core/error.h"
#include "gpu/graph_executor.h"
#include "reference/reference.h"
#include "scene/generators.h"
#include "scene/obj.h"
#include "scene/ply.h"
#include "trim/dyn_reference.h"
#include "trim/dyn_run.h"
#include "trim/trim_reference.h"
#include "trim/trim_setup.h"

namespace strata::passes {

namespace {

uint32_t specNumber(const std::string& spec, const std::string& key, uint32_t fallback, uint32_t lo, uint32_t hi) {
  const size_t q = spec.find("?" + key + "=");
  if (q == std::string::npos) return fallback;
  const std::string v = spec.substr(q + key.size() + 2);
  char* end = nullptr;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end || n < long(lo) || n > long(hi))
    throw InputError(spec, key + " must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi));
  return static_cast<uint32_t>(n);
}

std::vector<float> positionNormal(const Mesh& m) {
  std::vector<float> out;
  for (size_t v = 0; v < m.positions.size(); ++v)
    out.insert(out.end(),
               {m.positions[v].x, m.positions[v].y, m.positions[v].z, m.normals[v].x, m.normals[v].y, m.normals[v].z});
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

double runMs(gpu::GraphExecutor& ex) {
  double t = 0;
  for (const auto& p : ex.run()) t += p.gpuMs;
  return t;
}

// The dynamic part of a row: the method itself for the captures that keep lists; for the
// static trim peeling rows (trim_f2b, trim_dual) their dynamic-rule peeling counterpart
// (trimdyn_f2b, trimdyn_dual), so a row compares static and dynamic trimming of one family.
std::string dynamicVariantOf(const std::string& method) {
  if (method.rfind("trim_", 0) != 0) return method;
  const std::string dyn = "trimdyn_" + method.substr(5);
  for (const MethodInfo& m : methodRegistry())
    if (m.name == dyn) return dyn;
  return method;
}

// The static part: S_t alone through the method's trim variant (Method::buildTrim).
struct StaticRun {
  Scene scene;
  std::unique_ptr<SceneGpu> sg;
  std::unique_ptr<Method> m;
  std::unique_ptr<graph::Graph> g;
  std::unique_ptr<gpu::GraphExecutor> ex;
  TrimOutputs out;
};

// The dynamic part: S_t + S_r, S_r's first frame run (its bit vectors kept), then S_t.
struct DynamicRun {
  std::unique_ptr<SceneGpu> sg;
  std::unique_ptr<DynTrimState> state;
  std::unique_ptr<DynTrimRunner> runner;
};

std::unique_ptr<DynamicRun> makeDynamic(gpu::Context& ctx, const Scene& scene, const DynTableModel& model,
                                        const DynTableOptions& o, const MethodParams& params, const std::string& method,
                                        bool cull) {
  auto d = std::make_unique<DynamicRun>();
  d->sg = std::make_unique<SceneGpu>(ctx, scene, o.width, o.height);
  DynTrimSetup setup = dynTrimSetupFor(scene, *d->sg, o.rule);
  setup.cullUnmoved = cull;
  d->state = std::make_unique<DynTrimState>(ctx, *d->sg, model.reference, setup);
  d->state->setFrame(DynFrameKind::First);
  d->runner = std::make_unique<DynTrimRunner>(ctx, *d->sg, *d->state, method, params);  // throws: no variant
  d->runner->run();  // S_0 = S_r: the reference frame's classes kept
  d->sg->updateMeshVertices(0, positionNormal(model.current));
  d->state->setFrame(DynFrameKind::Follow);
  d->runner->rebuild();  // the exact A-buffers size their storage for this frame
  return d;
}

}  // namespace

Mesh loadDynMesh(const std::string& spec) {
  Mesh m;
  if (spec.rfind("builtin:torus", 0) == 0) {  // the subdivided B-spline torus of builtin:nurbs
    m = makeBSplineTorus(specNumber(spec, "level", 2, 0, 6));
  } else if (spec.rfind("builtin:sphere", 0) == 0) {
    const uint32_t seg = specNumber(spec, "segments", 48, 4, 4096);
    m = makeDeformedSphere(seg, seg / 2, [](const glm::vec3& p) { return p; });
  } else if (spec.rfind("builtin:", 0) == 0) {
    throw InputError(spec, "unknown built-in surface (builtin:sphere[?segments=N], builtin:torus[?level=L])");
  } else {
    const std::string ext = std::filesystem::path(spec).extension().string();
    m = ext == ".ply" ? loadPly(spec) : loadObj(spec);
    validateMesh(m, spec);
  }
  if (m.normals.size() != m.positions.size()) computeNormals(m);
  return m;
}

Camera dynFrameCamera(const std::vector<std::vector<glm::vec3>>& frames, float aspect) {
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const auto& f : frames)
    for (const glm::vec3& p : f) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
  const glm::vec3 ext = hi - lo, centre = 0.5f * (lo + hi);
  const glm::vec3 right = ext.x >= ext.z ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, -1);
  const glm::vec3 back = glm::cross(right, glm::vec3(0, 1, 0));
  Camera c;
  c.fovyDegrees = 35.0f;
  const float r = 0.5f * glm::length(ext);
  const float tanY = std::tan(glm::radians(c.fovyDegrees) * 0.5f);
  const float dist = r / std::min(tanY, tanY * aspect) * 1.05f;
  c.target = centre;
  c.eye = centre + glm::normalize(back + glm::vec3(0.35f, 0.3f, 0.0f)) * dist;
  c.nearPlane = std::max(dist - 2.0f * r, dist * 0.01f);
  c.farPlane = dist + 2.0f * r;
  return c;
}

std::vector<DynTableRow> runDynTable(gpu::Context& ctx, const std::vector<DynTableModel>& models,
                                     const DynTableOptions& o) {
  std::vector<DynTableRow> rows;
  for (const DynTableModel& model : models) {
    Scene base;
    base.source = model.name;
    base.camera =
        dynFrameCamera({model.reference.positions, model.current.positions}, float(o.width) / float(o.height));
    base.objects.push_back({});
    base.objects[0].color = {0.75f, 0.8f, 0.9f, 1.0f};
    const auto r = runDynTable(ctx, {model}, base, o);
    rows.insert(rows.end(), r.begin(), r.end());
  }
  return rows;
}

std::vector<DynTableRow> runDynTable(gpu::Context& ctx, const std::vector<DynTableModel>& models, const Scene& base,
                                     const DynTableOptions& o) {
  std::vector<DynTableRow> rows;
  for (const DynTableModel& model : models) {
    if (model.reference.indices != model.current.indices ||
        model.reference.positions.size() != model.current.positions.size())
      throw InputError(model.name, "the reference frame's connectivity differs from the frame's");
    // S_t alone: fragments, layers and the static CPU trim reference.
    Scene one = base;
    one.meshes = {model.current};
    one.rule = o.staticRule;
    if (one.objects.empty()) one.objects.push_back({});
    one.objects.resize(1);
    one.objects[0].mesh = 0;
    one.objects[0].transform = glm::mat4(1.0f);
    SceneGpu single(ctx, one, o.width, o.height);
    const ReferenceFrame rf = captureReference(ctx, single);
    const TrimSetup staticSetup = trimSetupFor(one, single, TrimMode::Trim, o.staticRule);
    const TrimReference staticCpu = trimReferenceOf(rf, staticSetup, single.background());
    // S_t + S_r: fragments with and without the reference copies of unmoved triangles, and
    // the dynamic CPU reference (the first frame's classes kept, then S_t).
    const Scene dynScene = dynTrimScene(model.reference, base);
    uint64_t both = 0, unmovedCopies = 0;
    uint32_t dynLayers = 0;
    std::vector<TrimPixel> dynCpu;
    {
      SceneGpu sg(ctx, dynScene, o.width, o.height);
      const DynTrimSetup setup = dynTrimSetupFor(dynScene, sg, o.rule);
      DynTrimReference cpu(o.width, o.height, setup);
      const std::vector<bool> none(model.current.triangleCount(), false);
      cpu.frame(captureReference(ctx, sg), none, DynFrameKind::First);
      sg.updateMeshVertices(0, positionNormal(model.current));
      const ReferenceFrame dr = captureReference(ctx, sg);
      const std::vector<bool> moved =
          movedTriangles(model.current.positions, model.reference.positions, model.current.indices);
      dynCpu = cpu.frame(dr, moved, DynFrameKind::Follow);
      both = dr.total();
      for (uint32_t p = 0; p < o.width * o.height; ++p) {
        uint32_t n = 0;
        for (uint32_t i = dr.begin[p]; i < dr.begin[p + 1]; ++i) {
          const FragmentWords& f = dr.fragments[i];
          const uint32_t tri = f[2] - 1 - setup.primitiveBase[1];
          const bool copy = (f[3] >> 8) == 1 && tri < moved.size() && !moved[tri];
          unmovedCopies += copy ? 1 : 0;
          n += copy ? 0 : 1;
        }
        dynLayers = std::max(dynLayers, n);
      }
    }
    for (const std::string& method : o.methods) {
      DynTableRow row;
      row.model = model.name;
      row.method = method;
      row.facets = model.current.triangleCount();
      row.fragments = rf.total();
      row.layers = rf.maxPerPixel;
      row.dynFragments = both - unmovedCopies;
      row.dynFragmentsBoth = both;
      row.dynLayers = dynLayers;
      const MethodInfo& info = findMethod(method);
      const std::string why = unsupportedReason(info, ctx.features(), o.params);
      // The trim variants (trim_f2b, trim_dual) take the trim rule as their effect.
      MethodParams params = o.params;
      params.effect = std::string("trim:") + trimRuleName(o.staticRule);
      StaticRun st;
      std::unique_ptr<DynamicRun> culled, uncull;
      if (!why.empty()) {
        row.staticWhy = row.dynamicWhy = why;
      } else {
        st.m = info.create(ctx, params);
        st.m->prepare(single);
        st.g = std::make_unique<graph::Graph>();
        const auto h = single.importInto(*st.g);
        if (st.m->buildTrim(*st.g, single, h, staticSetup, st.out)) {
          st.g->markOutput(st.out.picks);
          st.g->markOutput(st.out.image);
          st.g->compile();
          st.ex = std::make_unique<gpu::GraphExecutor>(ctx, *st.g);
          single.bind(*st.ex, h);
          st.ex->record();
          row.hasStatic = true;
        } else {
          row.staticWhy = "no trim variant";
        }
        try {
          culled = makeDynamic(ctx, dynScene, model, o, params, dynamicVariantOf(method), true);
          uncull = makeDynamic(ctx, dynScene, model, o, params, dynamicVariantOf(method), false);
          row.hasDynamic = true;
        } catch (const InputError& e) {  // DynTrimRunner: the method has no dynamic trim variant
          row.dynamicWhy = e.what();
        }
      }
      // Interleaved: one run of each variant per round, the first round a warm-up.
      std::vector<double> sMs, dMs, bMs;
      DynFrameResult last;
      for (uint32_t k = 0; k < o.runs + 1; ++k) {
        if (row.hasStatic) {
          const double t = runMs(*st.ex);
          if (k > 0) sMs.push_back(t);
        }
        if (row.hasDynamic) {
          last = culled->runner->run();
          if (k > 0) dMs.push_back(last.gpuMs);
          const DynFrameResult b = uncull->runner->run();
          if (k > 0) bMs.push_back(b.gpuMs);
        }
      }
      if (row.hasStatic) {
        row.staticMs = median(sMs);
        const auto bytes = st.ex->transientBuffer(st.out.picks).download();
        for (size_t p = 0; p < staticCpu.pixels.size() && 8 * p + 8 <= bytes.size(); ++p) {
          uint32_t pick, flags;
          std::memcpy(&pick, bytes.data() + 8 * p, 4);
          std::memcpy(&flags, bytes.data() + 8 * p + 4, 4);
          const bool flagged = (flags & (kTrimFlagOverflow | kTrimFlagUnresolved)) != 0;
          row.staticFlagged += flagged ? 1 : 0;
          row.staticWrong += !flagged && pick != staticCpu.pixels[p].pick ? 1 : 0;
        }
        CaptureStats cs;
        if (const auto* fc = dynamic_cast<const FragmentCapture*>(st.m.get()); fc && st.m->captureStats(*st.ex, cs))
          row.staticPasses = fc->geometryPassesRun(cs);
      }
      if (row.hasDynamic) {
        row.dynamicMs = median(dMs);
        row.dynamicBothMs = median(bMs);
        const DynCompare c = compareDynTrim(last.picks, dynCpu);
        row.dynamicFlagged = c.flagged;
        row.dynamicWrong = c.wrong;
        row.dynamicPasses = last.geometryPasses;
      }
      rows.push_back(row);
    }
  }
  return rows;
}

void printDynTable(std::FILE* out, const std::vector<DynTableRow>& rows, const DynTableOptions& o) {
  std::fprintf(out,
               "trim time, static (%s, S_t alone) vs dynamic (%s, S_t + S_r; 'both': every reference copy drawn), "
               "%ux%u, GPU ms of the whole graph, median of %u interleaved runs\n",
               trimRuleName(o.staticRule), dynamicRuleName(o.rule), o.width, o.height, o.runs);
  std::fprintf(out, "%-24s %-10s %7s %9s %4s %9s %9s %4s %9s %9s %9s %6s %6s %7s %s\n", "model", "method", "facets",
               "frags", "lay", "dyn frags", "both", "lay", "static", "dynamic", "dyn both", "d/s", "s/s0", "passes",
               "check");
  std::string model;
  double s0 = 0;
  for (const DynTableRow& r : rows) {
    if (r.model != model) {
      model = r.model;
      s0 = r.hasStatic ? r.staticMs : 0;
    }
    char st[16] = "-", dy[16] = "-", db[16] = "-", ds[16] = "-", s0r[16] = "-", pa[24] = "-";
    if (r.hasStatic) std::snprintf(st, sizeof st, "%.2f", r.staticMs);
    if (r.hasDynamic) std::snprintf(dy, sizeof dy, "%.2f", r.dynamicMs);
    if (r.hasDynamic) std::snprintf(db, sizeof db, "%.2f", r.dynamicBothMs);
    if (r.hasStatic && r.hasDynamic && r.staticMs > 0) std::snprintf(ds, sizeof ds, "%.2f", r.dynamicMs / r.staticMs);
    if (r.hasStatic && s0 > 0) std::snprintf(s0r, sizeof s0r, "%.2f", r.staticMs / s0);
    if (r.staticPasses || r.dynamicPasses) std::snprintf(pa, sizeof pa, "%u/%u", r.staticPasses, r.dynamicPasses);
    std::string check;
    if (r.hasStatic)
      check += "static " + std::to_string(r.staticWrong) + " wrong " + std::to_string(r.staticFlagged) + " flagged";
    else
      check += "static: " + r.staticWhy;
    if (r.hasDynamic)
      check +=
          "; dynamic " + std::to_string(r.dynamicWrong) + " wrong " + std::to_string(r.dynamicFlagged) + " flagged";
    else
      check += "; dynamic: " + r.dynamicWhy;
    std::fprintf(out, "%-24s %-10s %7llu %9llu %4u %9llu %9llu %4u %9s %9s %9s %6s %6s %7s %s\n", r.model.c_str(),
                 r.method.c_str(), (unsigned long long)r.facets, (unsigned long long)r.fragments, r.layers,
                 (unsigned long long)r.dynFragments, (unsigned long long)r.dynFragmentsBoth, r.dynLayers, st, dy, db,
                 ds, s0r, pa, check.c_str());
  }
}

void writeDynTableCsv(const std::string& path, const std::vector<DynTableRow>& rows) {
  std::ofstream f(path);
  if (!f) throw InputError(path, "cannot write the table (CSV)");
  f << "model,method,facets,fragments,layers,dyn_fragments,dyn_fragments_both,dyn_layers,static_ms,dynamic_ms,"
       "dynamic_both_ms,static_passes,dynamic_passes,static_wrong,static_flagged,dynamic_wrong,dynamic_flagged\n";
  for (const DynTableRow& r : rows) {
    auto ms = [](bool has, double v) { return has ? std::to_string(v) : std::string(); };
    f << r.model << ',' << r.method << ',' << r.facets << ',' << r.fragments << ',' << r.layers << ',' << r.dynFragments
      << ',' << r.dynFragmentsBoth << ',' << r.dynLayers << ',' << ms(r.hasStatic, r.staticMs) << ','
      << ms(r.hasDynamic, r.dynamicMs) << ',' << ms(r.hasDynamic, r.dynamicBothMs) << ',' << r.staticPasses << ','
      << r.dynamicPasses << ',' << (r.hasStatic ? std::to_string(r.staticWrong) : "") << ','
      << (r.hasStatic ? std::to_string(r.staticFlagged) : "") << ','
      << (r.hasDynamic ? std::to_string(r.dynamicWrong) : "") << ','
      << (r.hasDynamic ? std::to_string(r.dynamicFlagged) : "") << '\n';
  }
}

}  // namespace strata::passes
