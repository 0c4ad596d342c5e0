// strata-anim play: fits a skinning (as `strata-anim skin` does) and renders it through
// the render graph: the GPU skinning pass (passes/skinning, eq. 2.3 / 2.5) writes the fitted
// mesh into the scene's vertex buffer, the z-buffer pass draws it, and a readback writes
// one PNG per frame with the original animation on the left and the fitted one on the right.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <CLI/CLI.hpp>
#include <memory>
#include "anim/fitting.h"
#include "anim/skin_error.h"
#include "anim/skinning.h"
#include "command.h"
#include "common/readback.h"
#include "common/scene_gpu.h"
#include "core/error.h"
#include "core/output_path.h"
#include "fit_setup.h"
#include "gpu/context.h"
#include "gpu/graph_executor.h"
#include "image/image.h"
#include "scene/mesh.h"
#include "scene/scene.h"
#include "skinning/skinning_pass.h"
#include "skinning_input.h"
#include "zbuffer/zbuffer_pass.h"

namespace {
using namespace strata;
using namespace strata::anim;
using namespace strata::tools;
const char* kCmd = "strata-anim play";

std::vector<float> interleave(const Mesh& m) {
  std::vector<float> out;
  out.reserve(6 * m.positions.size());
  for (size_t i = 0; i < m.positions.size(); ++i)
    out.insert(out.end(),
               {m.positions[i].x, m.positions[i].y, m.positions[i].z, m.normals[i].x, m.normals[i].y, m.normals[i].z});
  return out;
}

struct FrameRange {
  int first = 0, last = -1;  // [first, last); last -1: all poses
};

FrameRange parseFrames(const std::string& v) {
  const size_t c = v.find(':');
  if (c == std::string::npos) throw InputError(kCmd, "--frames expects A:B (poses A to B-1), got '" + v + "'");
  FrameRange r;
  r.first = parseInt(kCmd, "--frames", v.substr(0, c), 0);
  r.last = parseInt(kCmd, "--frames", v.substr(c + 1), 1);
  if (r.last <= r.first) throw InputError(kCmd, "--frames A:B needs A < B, got '" + v + "'");
  return r;
}

void parseSize(const std::string& v, uint32_t& w, uint32_t& h) {
  const size_t x = v.find('x');
  if (x == std::string::npos) throw InputError(kCmd, "--size expects WxH, got '" + v + "'");
  w = static_cast<uint32_t>(parseInt(kCmd, "--size", v.substr(0, x), 1));
  h = static_cast<uint32_t>(parseInt(kCmd, "--size", v.substr(x + 1), 1));
  if (w > 65536 || h > 65536) throw InputError(kCmd, "--size: expected integers in 1..65536, got '" + v + "'");
}

struct PlayOptions {
  FitSetup setup;
  std::string outDir;
  FrameRange frames;
  uint32_t width = 960, height = 480;
  bool validation = false;
};

int runPlay(PlayOptions& o);

std::function<int()> definePlay(CLI::App& cmd) {
  auto o = std::make_shared<PlayOptions>();
  cmd.footer(
      "Fits as `skin` does, then renders the original (left) and the GPU-skinned fit (right) to PNG frames.\n"
      "usage: strata-anim play --anim DIR --bones N --method rest|p2p --model lbs|dqs --out DIR [options]");
  addFitOptions(cmd, kCmd, o->setup);
  const char* g = "Play";
  cmd.add_option("--out", o->outDir, "folder for frame_NNNN.png (required; created if missing)")
      ->type_name("DIR")
      ->group(g);
  cmd.add_option_function<std::string>(
         "--frames", [o](const std::string& v) { o->frames = parseFrames(v); }, "poses A..B-1 (default: all)")
      ->type_name("A:B")
      ->group(g);
  cmd.add_option_function<std::string>(
         "--size", [o](const std::string& v) { parseSize(v, o->width, o->height); }, "image size (default 960x480)")
      ->type_name("WxH")
      ->group(g);
  cmd.add_flag("--validation", o->validation, "Vulkan validation layers on; any message fails")->group(g);
  return [o] { return runPlay(*o); };
}

int runPlay(PlayOptions& o) {
  FitSetup& setup = o.setup;
  const std::string& outDir = o.outDir;
  FrameRange& frames = o.frames;
  const uint32_t width = o.width, height = o.height;
  const bool validation = o.validation;
  checkFitSetup(kCmd, setup);
  if (outDir.empty()) throw UsageError(kCmd, "--out DIR is required (the PNG frames go there)");
  strata::prepareOutputDir(outDir, "output folder (--out)");

  Stopwatch sw;
  const FittedAnimation fa = loadAndFit(kCmd, setup, sw);
  const MeshAnimation& anim = fa.anim;
  const SkinFit& fit = fa.fit;
  if (frames.last < 0) frames.last = anim.poseCount();
  if (frames.last > anim.poseCount())
    throw InputError(kCmd, "--frames " + std::to_string(frames.first) + ":" + std::to_string(frames.last) +
                               ": the animation has " + std::to_string(anim.poseCount()) + " poses (0.." +
                               std::to_string(anim.poseCount() - 1) + ")");
  const std::vector<Eigen::Matrix3Xd> cpu = reproduce(fit);  // the CPU reference of every frame
  const SkinError err = skinError(anim.rest, anim.poses, cpu);
  std::printf("  E_RMS           %8.4f  distortion %.4f %%\n", err.erms, err.distortion);

  // Scene: mesh 0 the original (re-uploaded each frame), mesh 1 the fitted rest pose (the
  // skinning pass overwrites its vertices each frame). Side by side across the screen.
  Scene scene;
  scene.name = anim.name;
  scene.source = setup.dir;
  scene.meshes.push_back(strata::anim::toMesh(anim.rest, anim.faces, "original"));
  scene.meshes.push_back(strata::anim::toMesh(fit.rest, anim.faces, "fitted"));
  Eigen::Vector3d lo = anim.poses[static_cast<size_t>(frames.first)].rowwise().minCoeff();
  Eigen::Vector3d hi = anim.poses[static_cast<size_t>(frames.first)].rowwise().maxCoeff();
  for (int t = frames.first; t < frames.last; ++t) {
    lo = lo.cwiseMin(anim.poses[static_cast<size_t>(t)].rowwise().minCoeff());
    hi = hi.cwiseMax(anim.poses[static_cast<size_t>(t)].rowwise().maxCoeff());
  }
  const glm::vec3 glo(lo.x(), lo.y(), lo.z()), ghi(hi.x(), hi.y(), hi.z()), ext = ghi - glo,
                                                                            centre = 0.5f * (glo + ghi);
  // y is up; look along the narrower horizontal axis so the wider one runs across the screen.
  const bool acrossX = ext.x >= ext.z;
  const glm::vec3 right = acrossX ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, -1);
  const glm::vec3 back = glm::cross(right, glm::vec3(0, 1, 0));  // from the target towards the eye
  const float across = acrossX ? ext.x : ext.z, depth = acrossX ? ext.z : ext.x;
  const float shift = 0.5f * across * 1.15f + 1e-3f;
  scene.objects.push_back({"original", 0, glm::translate(glm::mat4(1.0f), -shift * right), {0.55f, 0.7f, 0.9f, 1.0f}});
  scene.objects.push_back({"fitted", 1, glm::translate(glm::mat4(1.0f), shift * right), {0.95f, 0.65f, 0.35f, 1.0f}});
  Camera& cam = scene.camera;
  cam.fovyDegrees = 35.0f;
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  const float tanY = std::tan(glm::radians(cam.fovyDegrees) * 0.5f), tanX = tanY * aspect;
  const float halfW = 0.5f * (2.0f * shift + across), halfH = 0.5f * ext.y;
  const float dist = std::max(halfW / tanX, halfH / tanY) * 1.08f + 0.5f * depth;
  const glm::vec3 view = glm::normalize(back + glm::vec3(0, 0.25f, 0));
  cam.target = centre;
  cam.eye = centre + view * dist;
  const float radius = 0.5f * glm::length(ext) + shift;
  cam.nearPlane = std::max(dist - 2.0f * radius, dist * 0.01f);
  cam.farPlane = dist + 2.0f * radius;
  scene.background = {0.08f, 0.08f, 0.1f, 1.0f};

  gpu::ContextOptions co;
  co.validation = validation;
  gpu::Context ctx(co);
  passes::SceneGpu sg(ctx, scene, width, height);
  passes::SkinningPass skin(ctx, skinningInputOf(fit, scene.meshes[1]));
  passes::ZBufferMethod zbuffer(ctx);
  graph::Graph g;
  const auto h = sg.importInto(g);
  const auto sh = skin.importInto(g);
  skin.build(g, sh, h.vertices, sg.meshFirstVertex(1));  // StorageWriteCompute on the vertex buffer
  const auto color = zbuffer.build(g, sg, h);            // reads it as VertexBuffer: barrier derived
  passes::Readback rb(ctx, g, color);
  gpu::GraphExecutor ex(ctx, g);
  sg.bind(ex, h);
  skin.bind(ex, sh);
  rb.bind(ex);
  std::printf("  gpu setup       %8.3f s  (%s, %ux%u, %s skinning%s)\n", sw.lap(), ctx.properties().deviceName, width,
              height, toString(fit.model), skin.sequential() ? ", pose-to-pose in place" : "");

  const uint32_t first = sg.meshFirstVertex(1), count = sg.meshVertexCount(1);
  double gpuTime = 0, worst = 0;
  int written = 0;
  // Pose-to-pose frames depend on the previous one: play from pose 0, write from `first`.
  const int start = skin.sequential() ? 0 : frames.first;
  for (int t = start; t < frames.last; ++t) {
    sg.updateMeshVertices(0,
                          interleave(strata::anim::toMesh(anim.poses[static_cast<size_t>(t)], anim.faces, "original")));
    skin.setFrame(static_cast<uint32_t>(t), fit.fromRest(t));  // pose 0 and p2p anchors
    for (const gpu::PassTiming& pt : ex.run())
      if (pt.pass == "skin") gpuTime += pt.gpuMs;
    if (t < frames.first) continue;
    // The GPU result against the CPU reproduction of this frame.
    const std::vector<uint8_t> bytes = sg.vertexBuffer().download();
    const float* vf = reinterpret_cast<const float*>(bytes.data()) + 6 * static_cast<size_t>(first);
    double e = 0;
    for (uint32_t v = 0; v < count; ++v)
      for (int k = 0; k < 3; ++k)
        e = std::max(e, std::abs(vf[6 * v + static_cast<uint32_t>(k)] - cpu[static_cast<size_t>(t)](k, v)));
    worst = std::max(worst, e);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.png", t);
    writePng((std::filesystem::path(outDir) / name).string(), rb.image());
    ++written;
  }
  std::printf("  render          %8.3f s  %d frames (skin pass %.3f ms GPU in all), GPU vs CPU max |dv| %.2e\n",
              sw.lap(), written, gpuTime, worst);
  std::printf("frames %d..%d -> %s/frame_NNNN.png (left: original, right: fitted)\n", frames.first, frames.last - 1,
              outDir.c_str());
  if (validation) {
    const uint32_t n = ctx.problemCount();
    std::printf("validation: %u warnings/errors\n", n);
    if (n != 0) return 1;
  }
  return 0;
}

const strata::tools::RegisterAnimCommand reg(
    "play", {"fit as `skin` does, render original | fit through the render graph to PNG frames", definePlay});
}  // namespace
