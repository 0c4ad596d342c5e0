#include "trim/dyn_render.h"

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "image/image.h"
#include "reference/reference.h"
#include "trim/trim_reference.h"
#include "trim/trim_setup.h"

namespace strata::passes {

namespace {

std::vector<glm::vec3> positionsOf(const SceneGpu& sg, uint32_t mesh) {
  const auto bytes = sg.vertexBuffer().download();
  std::vector<float> w(bytes.size() / 4);
  std::memcpy(w.data(), bytes.data(), w.size() * 4);
  std::vector<glm::vec3> p(sg.meshVertexCount(mesh));
  const size_t first = sg.meshFirstVertex(mesh);
  for (size_t v = 0; v < p.size(); ++v) p[v] = {w[6 * (first + v)], w[6 * (first + v) + 1], w[6 * (first + v) + 2]};
  return p;
}

std::vector<float> interleaved(const std::vector<glm::vec3>& p, const Mesh& m) {
  Mesh c = m;
  c.positions = p;
  computeNormals(c);
  std::vector<float> out;
  for (size_t v = 0; v < p.size(); ++v)
    out.insert(out.end(), {p[v].x, p[v].y, p[v].z, c.normals[v].x, c.normals[v].y, c.normals[v].z});
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

TrimTimingRow timeStaticVsDynamic(gpu::Context& ctx, const Mesh& reference, const Mesh& current, const Scene& base,
                                  uint32_t width, uint32_t height, const std::string& method,
                                  const MethodParams& params, DynamicRule rule, uint32_t runs) {
  TrimTimingRow row;
  row.method = method;
  row.facets = current.triangleCount();
  auto pn = [](const Mesh& m) {
    std::vector<float> out;
    for (size_t v = 0; v < m.positions.size(); ++v)
      out.insert(out.end(), {m.positions[v].x, m.positions[v].y, m.positions[v].z, m.normals[v].x, m.normals[v].y,
                             m.normals[v].z});
    return out;
  };
  {  // static: S_t alone through the capture's trim effect (Method::buildTrim)
    Scene one = base;
    one.meshes = {current};
    one.rule = TrimRule::Border;
    if (one.objects.empty()) one.objects.push_back({});
    one.objects.resize(1);
    one.objects[0].mesh = 0;
    SceneGpu sg(ctx, one, width, height);
    const ReferenceFrame rf = captureReference(ctx, sg);
    row.fragments = rf.total();
    row.layers = rf.maxPerPixel;
    std::unique_ptr<Method> m = findMethod(method).create(ctx, params);
    m->prepare(sg);
    graph::Graph g;
    const auto h = sg.importInto(g);
    TrimOutputs out;
    if (!m->buildTrim(g, sg, h, trimSetupFor(one, sg, TrimMode::Trim, TrimRule::Border), out))
      throw InputError(method, "no trim variant");
    g.markOutput(out.picks);
    g.markOutput(out.image);
    g.compile();
    gpu::GraphExecutor ex(ctx, g);
    sg.bind(ex, h);
    ex.record();
    std::vector<double> ms;
    for (uint32_t r = 0; r < runs + 1; ++r) {
      double t = 0;
      for (const auto& p : ex.run()) t += p.gpuMs;
      if (r > 0) ms.push_back(t);  // the first run warms up
    }
    row.staticMs = median(ms);
    const auto bytes = ex.transientBuffer(out.picks).download();
    for (size_t p = 0; p + 8 <= bytes.size(); p += 8) {
      uint32_t flags;
      std::memcpy(&flags, bytes.data() + p + 4, 4);
      row.staticFlagged += (flags & kTrimFlagOverflow) ? 1 : 0;
    }
  }
  {  // dynamic: S_r's first frame keeps its bit vectors, then S_t follows
    const Scene scene = dynTrimScene(reference, base);
    SceneGpu sg(ctx, scene, width, height);
    const DynTrimSetup setup = dynTrimSetupFor(scene, sg, rule);
    DynTrimState state(ctx, sg, reference, setup);
    state.setFrame(DynFrameKind::First);
    DynTrimRunner first(ctx, sg, state, method, params);
    first.run();
    sg.updateMeshVertices(0, pn(current));
    state.setFrame(DynFrameKind::Follow);
    row.dynamicFragments = captureReference(ctx, sg).total();
    DynTrimRunner runner(ctx, sg, state, method, params);
    std::vector<double> ms;
    DynFrameResult r;
    for (uint32_t k = 0; k < runs + 1; ++k) {
      r = runner.run();
      if (k > 0) ms.push_back(r.gpuMs);
    }
    row.dynamicMs = median(ms);
    for (const auto& [pick, flags] : r.picks) row.dynamicFlagged += (flags & kTrimFlagOverflow) ? 1 : 0;
  }
  return row;
}

std::vector<DynRenderFrame> renderDynTrim(gpu::Context& ctx, const DynRenderJob& job) {
  const bool csg = job.csg != DynCsg::None;
  if (csg && !job.meshB) throw InputError("--csg", "needs a second surface");
  if (csg && job.coherence) throw InputError("--coherence", "measures a single surface (not with --csg)");
  const Scene scene = csg ? dynTrimCsgScene(job.mesh, *job.meshB, job.base, job.transformB, {0.95f, 0.65f, 0.4f, 1.0f})
                          : dynTrimScene(job.mesh, job.base);
  SceneGpu sg(ctx, scene, job.width, job.height);
  const ClipPlane* clip = job.clip ? &*job.clip : nullptr;
  const DynTrimSetup setup = dynTrimSetupFor(scene, sg, job.rule, {}, clip, job.csg);
  DynTrimState state(ctx, sg, job.mesh, setup, csg ? &*job.meshB : nullptr);
  DynTrimRunner runner(ctx, sg, state, job.method, job.params, job.source);
  if (!job.outDir.empty()) std::filesystem::create_directories(job.outDir);

  // The static rule on S_t alone, for the coherence figure.
  std::optional<SceneGpu> single;
  Scene one;
  if (job.coherence) {
    one = job.base;
    one.meshes = {job.mesh};
    one.rule = job.staticRule;
    if (one.objects.empty()) one.objects.push_back({});
    one.objects.resize(1);
    one.objects[0].mesh = 0;
    one.objects[0].transform = glm::mat4(1.0f);
    single.emplace(ctx, one, job.width, job.height);
  }
  std::vector<DynRenderFrame> out;
  std::vector<glm::vec3> previous;
  std::vector<uint32_t> prevDyn, prevStat;
  for (uint32_t t = 0; t < job.frames; ++t) {
    DynRenderFrame f;
    f.frame = t;
    const bool ref = job.referenceFrames.empty() ||
                     std::find(job.referenceFrames.begin(), job.referenceFrames.end(), t) != job.referenceFrames.end();
    f.kind = t == 0 ? DynFrameKind::First : ref ? DynFrameKind::Reference : DynFrameKind::Follow;
    if (job.setFrame) job.setFrame(t, sg);
    state.setFrame(f.kind);
    if (job.rebuildEachFrame && t > 0) runner.rebuild();
    const DynFrameResult r = runner.run();
    f.gpuMs = r.gpuMs;
    f.lost = r.stats.geometryOverflow;
    for (const auto& [pick, flags] : r.picks) {
      f.shown += pick != kTrimPickNone ? 1 : 0;
      f.flagged += (flags & (kTrimFlagOverflow | kTrimFlagUnresolved)) ? 1 : 0;  // unresolved: peeling's bound
      f.violations += (flags & kTrimFlagViolation) ? 1 : 0;
      f.open += (flags & kTrimFlagOpen) ? 1 : 0;
    }
    if (!job.outDir.empty()) {
      char name[64];
      std::snprintf(name, sizeof name, "%s_%04u.png", job.prefix.c_str(), t);
      writePng((std::filesystem::path(job.outDir) / name).string(), r.image);
    }

    if (job.coherence) {
      const std::vector<glm::vec3> cur = positionsOf(sg, 0);
      single->updateMeshVertices(0, interleaved(cur, job.mesh));
      const ReferenceFrame rf = captureReference(ctx, *single);
      const TrimReference st =
          trimReferenceOf(rf, trimSetupFor(one, *single, TrimMode::Trim, job.staticRule), single->background());
      if (!job.outDir.empty()) {  // the static rule's frame beside the dynamic one
        char name[64];
        std::snprintf(name, sizeof name, "static_%04u.png", t);
        writePng((std::filesystem::path(job.outDir) / name).string(), st.image);
      }
      std::vector<uint32_t> dyn(r.picks.size()), stat(st.pixels.size());
      for (size_t p = 0; p < dyn.size(); ++p) {
        const uint32_t pick = r.picks[p][0];
        dyn[p] = pick == kTrimPickNone || pick == kTrimPickCap ? pick : pick - setup.primitiveBase[0];
        stat[p] = st.pixels[p].pick;  // S_t alone: ids 1..T are the same triangles
        f.differ += dyn[p] != stat[p] ? 1 : 0;
      }
      if (t > 0) {
        const std::vector<bool> moved = movedTriangles(cur, previous, job.mesh.indices);
        auto steady = [&](uint32_t pick) {
          return pick != kTrimPickNone && pick != kTrimPickCap && pick - 1 < moved.size() && !moved[pick - 1];
        };
        for (size_t p = 0; p < dyn.size(); ++p) {
          if (steady(prevDyn[p])) {
            ++f.steadyDynamic;
            f.flipsDynamic += dyn[p] != prevDyn[p] ? 1 : 0;
          }
          if (steady(prevStat[p])) {
            ++f.steadyStatic;
            f.flipsStatic += stat[p] != prevStat[p] ? 1 : 0;
          }
        }
      }
      previous = cur;
      prevDyn = dyn;
      prevStat = stat;
    }
    out.push_back(f);
  }
  return out;
}

}  // namespace strata::passes
