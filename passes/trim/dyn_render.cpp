#include "trim/dyn_render.h"

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "image/image.h"
#include "reference/reference.h"
#include "trim/trim_reference.h"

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

}  // namespace

std::vector<DynRenderFrame> renderDynTrim(gpu::Context& ctx, const DynRenderJob& job) {
  const Scene scene = dynTrimScene(job.mesh, job.base);
  SceneGpu sg(ctx, scene, job.width, job.height);
  const ClipPlane* clip = job.clip ? &*job.clip : nullptr;
  const DynTrimSetup setup = dynTrimSetupFor(scene, sg, job.rule, {}, clip);
  DynTrimState state(ctx, sg, job.mesh, setup);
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
      f.flagged += (flags & kTrimFlagOverflow) ? 1 : 0;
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
      std::vector<uint32_t> dyn(r.picks.size()), stat(st.pixels.size());
      for (size_t p = 0; p < dyn.size(); ++p) {
        const uint32_t pick = r.picks[p][0];
        dyn[p] = pick == kTrimPickNone || pick == kTrimPickCap ? pick : pick - setup.primitiveBase[0];
        stat[p] = st.pixels[p].pick;  // S_t alone: ids 1..T are the same triangles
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
