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

void coherenceFlips(const std::vector<uint32_t>& previous, const std::vector<uint32_t>& current,
                    const std::vector<bool>& moved, uint64_t& steady, uint64_t& flips,
                    const std::vector<std::array<uint32_t, 2>>& capPrevious,
                    const std::vector<std::array<uint32_t, 2>>& capCurrent) {
  auto movedTriangle = [&](uint32_t id) { return id != 0 && (id - 1 >= moved.size() || moved[id - 1]); };
  auto movedPick = [&](uint32_t pick, const std::vector<std::array<uint32_t, 2>>& cap, size_t p) {
    if (pick == kTrimPickNone) return false;
    if (pick == kTrimPickCap) return p < cap.size() && (movedTriangle(cap[p][0]) || movedTriangle(cap[p][1]));
    return movedTriangle(pick);
  };
  for (size_t p = 0; p < previous.size() && p < current.size(); ++p) {
    if (previous[p] == kTrimPickNone || movedPick(previous[p], capPrevious, p)) continue;  // not unmoved geometry
    ++steady;
    flips += current[p] != previous[p] && !movedPick(current[p], capCurrent, p) ? 1 : 0;
  }
}

namespace {
// Per pixel, the triangles (+ 1) of the nearest fragments in front of and behind the clip
// plane in S_t's sorted lists: the surfaces the cap is the cross-section of.
std::vector<std::array<uint32_t, 2>> capBrackets(const ReferenceFrame& rf, const ClipDepth& clip) {
  std::vector<std::array<uint32_t, 2>> out;
  if (clip.mode == ClipDepth::Mode::None) return out;
  out.assign(size_t(rf.width) * rf.height, {0u, 0u});
  for (uint32_t p = 0; p < out.size(); ++p) {
    const float zc = clip.a * (float(p % rf.width) + 0.5f) + clip.b * (float(p / rf.width) + 0.5f) + clip.c;
    for (uint32_t i = rf.begin[p]; i < rf.begin[p + 1]; ++i) {
      float d;
      std::memcpy(&d, &rf.fragments[i][0], 4);
      if (d < zc)
        out[p][0] = rf.fragments[i][2];
      else if (out[p][1] == 0)
        out[p][1] = rf.fragments[i][2];
    }
  }
  return out;
}
}  // namespace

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
  std::vector<uint32_t> prevDyn, prevStat[3];
  std::vector<std::array<uint32_t, 2>> prevCap;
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
      std::vector<uint32_t> dyn(r.picks.size());
      for (size_t p = 0; p < dyn.size(); ++p) {
        const uint32_t pick = r.picks[p][0];
        dyn[p] = pick == kTrimPickNone || pick == kTrimPickCap ? pick : pick - setup.primitiveBase[0];
      }
      // Each static rule on S_t alone (CPU trim reference; ids 1..T are the same triangles).
      std::vector<uint32_t> stat[3];
      for (uint32_t k = 0; k < 3; ++k) {
        const TrimRule rule = static_cast<TrimRule>(k);
        one.rule = rule;
        const TrimReference st =
            trimReferenceOf(rf, trimSetupFor(one, *single, TrimMode::Trim, rule, job.clip), single->background());
        stat[k].resize(st.pixels.size());
        for (size_t p = 0; p < st.pixels.size(); ++p) stat[k][p] = st.pixels[p].pick;
        if (rule == job.staticRule && !job.outDir.empty()) {  // the static rule's frame beside the dynamic one
          char name[64];
          std::snprintf(name, sizeof name, "static_%04u.png", t);
          writePng((std::filesystem::path(job.outDir) / name).string(), st.image);
        }
      }
      const std::vector<std::array<uint32_t, 2>> cap = capBrackets(rf, setup.clip);
      const std::vector<uint32_t>& chosen = stat[static_cast<uint32_t>(job.staticRule)];
      for (size_t p = 0; p < dyn.size(); ++p) f.differ += dyn[p] != chosen[p] ? 1 : 0;
      if (t > 0) {
        const std::vector<bool> moved = movedTriangles(cur, previous, job.mesh.indices);
        coherenceFlips(prevDyn, dyn, moved, f.steadyDynamic, f.flipsDynamic, prevCap, cap);
        for (uint32_t k = 0; k < 3; ++k)
          coherenceFlips(prevStat[k], stat[k], moved, f.steadyStaticRule[k], f.flipsStaticRule[k], prevCap, cap);
        f.steadyStatic = f.steadyStaticRule[static_cast<uint32_t>(job.staticRule)];
        f.flipsStatic = f.flipsStaticRule[static_cast<uint32_t>(job.staticRule)];
      }
      previous = cur;
      prevDyn = dyn;
      prevCap = cap;
      for (uint32_t k = 0; k < 3; ++k) prevStat[k] = stat[k];
    }
    out.push_back(f);
  }
  return out;
}

}  // namespace strata::passes
