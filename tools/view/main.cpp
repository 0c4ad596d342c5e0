// strata-view: an interactive viewer over the library. A GLFW window, a Vulkan surface and a
// FIFO swapchain; every frame the render graph of the chosen method draws the scene, a blit
// pass copies its colour image into the swapchain image (imported into the graph as an
// external image, released to PRESENT_SRC by the graph's final barrier), and two frames are
// in flight (GraphExecutor frame slots, fences, acquire and present semaphores). Keys pick the
// method (from the registry), its parameters and the effect (from the effect-name table);
// the mouse turns the camera; an animation plays through the GPU skinning pass. The window
// title is the overlay: per-pass GPU times, memory held, fragments and Rh.
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../anim/fit_setup.h"
#include "anim/fitting.h"
#include "anim/mesh_animation.h"
#include "anim/skinning.h"
#include "common/fragment_capture.h"
#include "core/error.h"
#include "gpu/graph_executor.h"
#include "gpu/vk_check.h"
#include "image/image.h"
#include "method.h"
#include "orbit.h"
#include "reference/reference.h"
#include "scene/camera_spec.h"
#include "scene/scene.h"
#include "script.h"
#include "skinning/skinning_pass.h"
#include "swapchain.h"
#include "trim/trim_setup.h"
#ifdef STRATA_VIEW_IMGUI
#include <imgui.h>

#include "../common/cli_options.h"
#include "ui.h"
#endif

namespace strata::view {
namespace {

constexpr uint32_t kFramesInFlight = 2;
constexpr const char* kCmd = "strata-view";

struct Options {
  std::string scene = "builtin:default";
  tools::FitSetup fit;
  bool anim = false;
  uint32_t width = 800, height = 600;
  std::vector<std::string> methods;  // cycled with M; empty: every method the device runs
  passes::MethodParams params;
  std::optional<TrimRule> trimRule;  // --effect trim:RULE (csg:RULE, collide:RULE): all operands
  std::string screenshot, script, cameraOut, camera, device;
  std::vector<ScriptCommand> scriptCommands;
  uint32_t frames = 0;
  bool validation = false, stats = false, accuracy = true;
#ifdef STRATA_VIEW_IMGUI
  bool ui = true;  // the Dear ImGui panel (--no-ui: the frame alone, as vkbench renders it)
#else
  bool ui = false;
#endif
};

void usage() {
  std::printf(
      "usage: strata-view SCENE|MODEL|builtin:NAME|--anim DIR [options]\n"
      "  SCENE                   a scene file (JSON, assets/scenes/README.md) or builtin:NAME\n"
      "  MODEL                   a .gltf, .glb, .obj or .ply file, shown alone (alpha 0.5)\n"
      "  --anim DIR [fit options] a mesh animation, fitted as strata-anim skin does (--bones N,\n"
      "                          --model lbs|dqs, --method rest; default --bones 10 --model lbs\n"
      "                          --method rest) and played by the GPU skinning pass\n"
      "  --methods a,b,...       the methods M cycles through, the first shown (default: all the\n"
      "                          device runs, from the method registry; vkbench --list)\n"
      "  --effect E              oit, layer:N, heat:N, coplanar, trim[:RULE], csg[:RULE],\n"
      "                          collide[:RULE] (the effect-name table; RULE parity, positive,\n"
      "                          border replaces the scene's rules)\n"
      "  --k K --slots N --counters S --pool N --max-passes N --coplanar-slots N --max-resolve N\n"
      "  --size WxH              window size (default 800x600)\n"
      "  --camera SPEC           eye=x,y,z;target=x,y,z;... replaces the scene's camera\n"
      "  --camera-out FILE       write the final camera there (for vkbench --camera)\n"
      "  --script FILE           replay camera and key events (tools/view/script.h)\n"
      "  --screenshot FILE       save the last swapchain image as PNG and exit after --frames N\n"
      "  --frames N              frames to render before exiting (after the script)\n"
      "  --no-accuracy           no exact reference (the overlay then shows no Rh)\n"
      "  --no-ui                 no Dear ImGui panel (the frame alone; the title is the overlay)\n"
      "  --stats                 print the overlay line to stdout whenever it is refreshed\n"
      "  --validation            Khronos validation layer (any message makes the exit code 1)\n"
      "  --device SUBSTRING      pick the Vulkan device by name\n"
      "keys: M / shift+M next / previous method, E / shift+E effect, [ ] layer or heat scale,\n"
      "  K S C O P (shift: halve) k, slots, counters, pool, max passes (doubled), space play /\n"
      "  pause, right / left step the animation, R reset camera, A accuracy on/off, Esc quit;\n"
      "  trim effects: T rule (scene's, parity, positive, border), L clip plane on/off, X cap\n"
      "  on/off, - / = move the clip plane along its normal (0.05 of the scene's size)\n"
      "mouse: left drag orbit, right or middle drag pan, wheel zoom\n");
}

uint32_t parseCount(const std::string& opt, const std::string& v, uint32_t lo, uint32_t hi) {
  char* end = nullptr;
  const unsigned long long x = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || *end || v[0] == '-' || x < lo || x > hi)
    throw InputError(opt,
                     "expected an integer in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got '" + v + "'");
  return static_cast<uint32_t>(x);
}

bool isTrimEffect(const std::string& e) { return e == "trim" || e == "csg" || e == "collide"; }

/// `spec`: oit, layer:N, heat:N, coplanar, or trim / csg / collide with an optional :RULE
/// (parity, positive, border) that replaces every operand's rule, as vkbench --effect reads it.
void setEffect(passes::MethodParams& p, std::optional<TrimRule>& rule, const std::string& spec) {
  const size_t colon = spec.find(':');
  const std::string name = spec.substr(0, colon);
  passes::effectFromName(name);  // unknown effects fail here, naming the known ones
  p.effect = name;
  if (isTrimEffect(name)) {
    p.layer = 0;
    rule.reset();
    if (colon != std::string::npos) rule = trimRuleFromName(spec.substr(colon + 1), "--effect " + name);
  } else if (colon != std::string::npos)
    p.layer = parseCount("--effect " + name, spec.substr(colon + 1), 0, 1u << 20);
  else if (name == "heat")
    p.layer = 8;
  else
    p.layer = 0;
}

Options parseArgs(int argc, char** argv) {
  Options o;
  std::vector<std::string> args(argv + 1, argv + argc);
  bool sceneSet = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw InputError(a, "needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      usage();
      std::exit(0);
    } else if (a == "--anim") {
      o.anim = true;
      o.fit.dir = value();
    } else if (o.anim && a != "--size" && tools::parseFitOption(kCmd, args, i, o.fit)) {
      continue;
    } else if (a == "--methods") {
      std::stringstream ss(value());
      for (std::string m; std::getline(ss, m, ',');)
        if (!m.empty()) o.methods.push_back(passes::findMethod(m).name);
      if (o.methods.empty()) throw InputError("--methods", "no method named");
    } else if (a == "--effect")
      setEffect(o.params, o.trimRule, value());
    else if (a == "--k")
      o.params.k = parseCount(a, value(), 1, 1024);
    else if (a == "--slots")
      o.params.slots = parseCount(a, value(), 1, 4096);
    else if (a == "--counters")
      o.params.counters = parseCount(a, value(), 1, 4096);
    else if (a == "--pool")
      o.params.poolPerPixel = parseCount(a, value(), 1, 4096);
    else if (a == "--max-passes")
      o.params.maxPasses = parseCount(a, value(), 1, 4096);
    else if (a == "--coplanar-slots")
      o.params.coplanarSlots = parseCount(a, value(), 1, 64);
    else if (a == "--max-resolve")
      o.params.maxResolve = parseCount(a, value(), 1, 1u << 16);
    else if (a == "--size") {
      const std::string v = value();
      const size_t x = v.find('x');
      if (x == std::string::npos) throw InputError("--size", "expected WxH, got '" + v + "'");
      o.width = parseCount("--size", v.substr(0, x), 1, 16384);
      o.height = parseCount("--size", v.substr(x + 1), 1, 16384);
    } else if (a == "--camera")
      o.camera = value();
    else if (a == "--camera-out")
      o.cameraOut = value();
    else if (a == "--script")
      o.script = value();
    else if (a == "--screenshot")
      o.screenshot = value();
    else if (a == "--frames")
      o.frames = parseCount(a, value(), 1, 1000000);
    else if (a == "--validation")
      o.validation = true;
    else if (a == "--stats")
      o.stats = true;
    else if (a == "--no-accuracy")
      o.accuracy = false;
    else if (a == "--no-ui")
      o.ui = false;
    else if (a == "--device")
      o.device = value();
    else if (!a.empty() && a[0] == '-')
      throw InputError(a, "unknown option (strata-view --help lists them)");
    else if (sceneSet)
      throw InputError(a, "a second scene (one SCENE, builtin:NAME or --anim DIR)");
    else {
      o.scene = a;
      sceneSet = true;
    }
  }
  if (o.anim && sceneSet) throw InputError("--anim", "give a scene or --anim DIR, not both");
  if (o.anim) {
    if (!o.fit.methodSet) {
      o.fit.fo.method = anim::FitMethod::RestPose;
      o.fit.methodSet = true;
    }
    if (!o.fit.modelSet) {
      o.fit.fo.model = anim::SkinModel::Lbs;
      o.fit.modelSet = true;
    }
    if (o.fit.bones == 0 && o.fit.segFile.empty() && o.fit.weightsSource == "segments") o.fit.bones = 10;
    tools::checkFitSetup(kCmd, o.fit);
    if (o.fit.fo.method == anim::FitMethod::PoseToPose)
      throw InputError("--method p2p",
                       "pose-to-pose fits skin the previous frame in place, which a paused or "
                       "stepped-back view would apply twice; strata-view plays rest-pose fits (--method rest)");
  }
  if (!o.screenshot.empty() && o.frames == 0) o.frames = 1;
  if (!o.script.empty()) o.scriptCommands = loadScript(o.script);  // bad scripts fail before a window opens
  return o;
}

/// The image effects of the effect-name table (passes/common/fragment_capture.h): every
/// Effect whose name effectFromName accepts, so an effect added there appears here.
std::vector<std::string> imageEffects() {
  std::vector<std::string> out;
  for (int e = 0; e < 64; ++e) {
    const std::string name = passes::effectName(static_cast<passes::Effect>(e));
    if (name == "?") continue;
    try {
      passes::effectFromName(name);
      out.push_back(name);
    } catch (const InputError&) {
    }
  }
  return out;
}

/// The scene format's mesh kind of a model file (gltf, obj, ply), empty for a scene file.
std::string meshKind(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".gltf" || ext == ".glb") return "gltf";
  if (ext == ".obj") return "obj";
  if (ext == ".ply") return "ply";
  return "";
}

std::vector<float> flatten(const Eigen::Matrix3Xd& v) {
  std::vector<float> out;
  out.reserve(3 * static_cast<size_t>(v.cols()));
  for (Eigen::Index i = 0; i < v.cols(); ++i)
    for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(v(k, i)));
  return out;
}

std::string mib(uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return buf;
}

std::string liveText(const gpu::LiveResources& l) {
  return std::to_string(l.buffers) + " buffers, " + std::to_string(l.images) + " images, " + std::to_string(l.bytes) +
         " B";
}

class Viewer {
 public:
  explicit Viewer(const Options& o);
  ~Viewer();
  int run();

  // Input handlers: GLFW callbacks and the script both land here.
  void onDrag(int button, double dx, double dy);
  void onScroll(double steps);
  void onKey(int key, bool shift);
  void onFramebufferSize(int w, int h);
  void onIconify(bool iconified);

 private:
  struct Renderer {
    std::unique_ptr<passes::Method> method;
    std::unique_ptr<graph::Graph> graph;
    std::unique_ptr<gpu::GraphExecutor> ex;
    graph::ImageHandle swap;
    graph::BufferHandle readbackHandle;
    std::unique_ptr<gpu::Buffer> readback;
    passes::FragmentCapture* capture = nullptr;
    graph::BufferHandle digests;              // per pixel: sorted and stored counts (the overlay's fragments)
    std::unique_ptr<passes::TrimSetup> trim;  // trim / csg / collide: what buildTrim was given
  };
  void setupScene();  // CPU only: before the window, so bad input fails without a display
  void createSkinning();
  void createSwapchain();
  void destroyRenderer();
  bool buildRenderer();
  void rebuild();
  void recreateSwapchain();
  bool renderFrame();
  bool stepScript();
  void applyScript(const ScriptCommand& c);
  void refreshOverlay(bool force);
  void setMethod(const std::string& name);
  void setAnimFrame(uint32_t t);
  void saveScreenshot();
  void drawPanel();
  bool supported(const std::string& method) const;
  // Trim / CSG / collide (thesis ch. 8).
  bool trimEffect() const { return isTrimEffect(params_.effect); }
  /// Why `method` cannot show the current effect ("" when it can or is untried): the methods
  /// whose Method::buildTrim declined this trim effect.
  std::string unavailableReason(const std::string& method) const;
  /// The clip plane given to trimSetupFor: the scene's (or one through the centre of its
  /// bounds facing +z) moved by the offset along its normal, with the cap switch; a zero
  /// normal (clipping off) when the plane is switched off.
  ClipPlane trimClip() const;
  void setTrimRule(std::optional<TrimRule> r);
  void viewMoved();  // the window-space clip plane follows the camera: rebuilt when clipping
  /// Waits for the frames in flight, oldest first, keeping the pass times of the newest.
  void drain();

  Options opt_;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<gpu::Context> ctx_;
  Scene scene_;
  std::unique_ptr<Orbit> orbit_;
  // Animation (--anim): the fitted rest pose skinned on the GPU every frame.
  std::unique_ptr<passes::SkinningInput> skinInput_;
  std::unique_ptr<passes::SkinningPass> skin_;
  uint32_t animFrame_ = 0, animFrames_ = 0;
  bool playing_ = true;
  std::unique_ptr<Swapchain> swapchain_;
  std::unique_ptr<passes::SceneGpu> sceneGpu_;
  std::unique_ptr<Renderer> renderer_;
#ifdef STRATA_VIEW_IMGUI
  std::unique_ptr<Ui> ui_;
  bool wantsMouse() const { return ui_ && ui_->wantsMouse(); }
  bool wantsKeyboard() const { return ui_ && ui_->wantsKeyboard(); }
#else
  bool wantsMouse() const { return false; }
  bool wantsKeyboard() const { return false; }
#endif
  VkSemaphore acquire_[kFramesInFlight] = {};
  std::vector<std::string> methods_;  // the cycle
  std::vector<std::string> effects_;
  size_t methodIndex_ = 0;
  passes::MethodParams params_;
  std::optional<TrimRule> trimRule_;  // replaces every operand's rule; empty: the scene's
  bool clipOn_ = false, capOn_ = false;
  float clipOffset_ = 0.0f;                       // world units along the plane's normal
  std::map<std::string, std::string> noVariant_;  // "effect/method" -> reason
  bool lastBuildNoVariant_ = false;               // the last buildRenderer failed for that
  int cycleDir_ = 0;  // +1 / -1: the rebuild comes from M / E (skip methods without the variant)
  std::string builtMethod_;
  passes::MethodParams builtParams_;
  uint64_t frameIndex_ = 0, rendered_ = 0;
  bool needRebuild_ = false, needRecreate_ = false, minimised_ = false;
  int fbWidth_ = 0, fbHeight_ = 0;
  // Script.
  std::vector<ScriptCommand> script_;
  size_t scriptPos_ = 0;
  uint64_t waitFrames_ = 0, waitTicks_ = 0;
  // Overlay.
  std::vector<gpu::PassTiming> timings_;
  std::chrono::steady_clock::time_point lastOverlay_{};
  bool viewChanged_ = true;
  std::string overlay_;
  struct Stats {
    double totalMs = 0;
    std::vector<gpu::PassTiming> passes;
    uint64_t held = 0, delivered = 0, lostCapture = 0, lostResolve = 0, generated = 0;
    bool fragments = false;
    double rh = -1;  // < 0: not measured
  } stats_;
  uint64_t generated_ = 0;
  bool haveReference_ = false;
  // Leak check: live resources before each renderer was built, compared after it is freed.
  gpu::LiveResources beforeBuild_;
  int leaks_ = 0;
  double lastX_ = 0, lastY_ = 0;
};

Viewer* viewerOf(GLFWwindow* w) { return static_cast<Viewer*>(glfwGetWindowUserPointer(w)); }

Viewer::Viewer(const Options& o) : opt_(o), params_(o.params), trimRule_(o.trimRule) {
  setupScene();
  clipOn_ = scene_.clip.has_value();
  capOn_ = scene_.clip && scene_.clip->cap;
  // Until the window is open GLFW's errors become part of the one message we print.
  static std::string glfwFailure;
  glfwSetErrorCallback([](int, const char* text) {
    glfwFailure = text ? text : "?";
    while (!glfwFailure.empty() && glfwFailure.back() == ' ') glfwFailure.pop_back();
  });
  if (!glfwInit())
    throw Error("cannot initialise GLFW (" + glfwFailure + "; no display? set DISPLAY or run under xvfb-run -a)");
  if (!glfwVulkanSupported()) throw Error("GLFW finds no Vulkan loader");
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  window_ = glfwCreateWindow(static_cast<int>(o.width), static_cast<int>(o.height), kCmd, nullptr, nullptr);
  if (!window_)
    throw Error("cannot open a " + std::to_string(o.width) + "x" + std::to_string(o.height) + " window (" +
                glfwFailure + ")");
  glfwSetErrorCallback([](int code, const char* text) { std::fprintf(stderr, "glfw error %d: %s\n", code, text); });
  glfwSetWindowUserPointer(window_, this);

  uint32_t n = 0;
  const char** exts = glfwGetRequiredInstanceExtensions(&n);
  gpu::ContextOptions co;
  co.validation = o.validation;
  co.deviceSubstring = o.device;
  for (uint32_t i = 0; i < n; ++i) co.instanceExtensions.push_back(exts[i]);
  co.createSurface = [this](VkInstance instance) {
    VkSurfaceKHR s = VK_NULL_HANDLE;
    const VkResult r = glfwCreateWindowSurface(instance, window_, nullptr, &s);
    if (r != VK_SUCCESS) throw Error("glfwCreateWindowSurface failed (" + std::to_string(static_cast<int>(r)) + ")");
    return s;
  };
  ctx_ = std::make_unique<gpu::Context>(co);

  for (const passes::MethodInfo& m : passes::methodRegistry())
    if (opt_.methods.empty() && supported(m.name)) methods_.push_back(m.name);
  for (const std::string& m : opt_.methods) {
    const std::string why = passes::unsupportedReason(passes::findMethod(m), ctx_->features(), params_);
    if (!why.empty()) throw InputError("--methods", m + ": " + why + " on " + ctx_->deviceName());
    methods_.push_back(m);
  }
  effects_ = imageEffects();
  script_ = opt_.scriptCommands;

  createSkinning();
  std::printf("strata-view: scene '%s' (%zu objects, %zu triangles)%s on %s\n", scene_.name.c_str(),
              scene_.objects.size(), scene_.triangleCount(),
              opt_.anim ? (", " + std::to_string(animFrames_) + " poses").c_str() : "", ctx_->deviceName().c_str());
  glfwGetFramebufferSize(window_, &fbWidth_, &fbHeight_);
  VkSemaphoreCreateInfo sci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  for (VkSemaphore& s : acquire_) VK_CHECK(vkCreateSemaphore(ctx_->device(), &sci, nullptr, &s));

  glfwSetFramebufferSizeCallback(window_, [](GLFWwindow* w, int x, int y) { viewerOf(w)->onFramebufferSize(x, y); });
  glfwSetWindowIconifyCallback(window_, [](GLFWwindow* w, int i) { viewerOf(w)->onIconify(i == GLFW_TRUE); });
  glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double y) {
    if (!viewerOf(w)->wantsMouse()) viewerOf(w)->onScroll(y);
  });
  glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int mods) {
    if ((action == GLFW_PRESS || action == GLFW_REPEAT) && !viewerOf(w)->wantsKeyboard())
      viewerOf(w)->onKey(key, (mods & GLFW_MOD_SHIFT) != 0);
  });
  glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double x, double y) {
    Viewer* v = viewerOf(w);
    const double dx = x - v->lastX_, dy = y - v->lastY_;
    v->lastX_ = x;
    v->lastY_ = y;
    if (v->wantsMouse()) return;
    for (int b : {GLFW_MOUSE_BUTTON_LEFT, GLFW_MOUSE_BUTTON_RIGHT, GLFW_MOUSE_BUTTON_MIDDLE})
      if (glfwGetMouseButton(w, b) == GLFW_PRESS) {
        v->onDrag(b, dx, dy);
        break;
      }
  });
}

Viewer::~Viewer() {
  if (ctx_) vkDeviceWaitIdle(ctx_->device());
  destroyRenderer();
#ifdef STRATA_VIEW_IMGUI
  ui_.reset();
#endif
  sceneGpu_.reset();
  skin_.reset();
  swapchain_.reset();
  if (ctx_)
    for (VkSemaphore s : acquire_)
      if (s) vkDestroySemaphore(ctx_->device(), s, nullptr);
  ctx_.reset();
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

void Viewer::drain() {
  if (!renderer_) return;
  for (uint64_t f = frameIndex_; f < frameIndex_ + kFramesInFlight; ++f) {
    std::vector<gpu::PassTiming> t = renderer_->ex->waitSlot(static_cast<uint32_t>(f % kFramesInFlight));
    if (!t.empty()) timings_ = std::move(t);
  }
}

bool Viewer::supported(const std::string& method) const {
  return passes::unsupportedReason(passes::findMethod(method), ctx_->features(), params_).empty();
}

std::string Viewer::unavailableReason(const std::string& method) const {
  if (!trimEffect()) return "";
  const auto it = noVariant_.find(params_.effect + "/" + method);
  return it == noVariant_.end() ? "" : it->second;
}

ClipPlane Viewer::trimClip() const {
  if (!clipOn_) return ClipPlane{glm::vec3(0.0f), glm::vec3(0.0f), false};
  ClipPlane c;
  if (scene_.clip) {
    c = *scene_.clip;
  } else {
    glm::vec3 lo, hi;
    scene_.bounds(lo, hi);
    c.point = 0.5f * (lo + hi);
    c.normal = {0.0f, 0.0f, 1.0f};
  }
  c.point += glm::normalize(c.normal) * clipOffset_;
  c.cap = capOn_;
  return c;
}

void Viewer::setTrimRule(std::optional<TrimRule> r) {
  trimRule_ = r;
  if (trimEffect()) needRebuild_ = true;
}

void Viewer::viewMoved() {
  viewChanged_ = true;
  // clipDepthOf turns the plane into window-space depth for the camera at build time.
  if (trimEffect() && clipOn_) needRebuild_ = true;
}

void Viewer::createSkinning() {
  if (!skinInput_) return;
  skin_ = std::make_unique<passes::SkinningPass>(*ctx_, *skinInput_);
  animFrames_ = skin_->frameCount();
  skin_->setFrame(0, true);
}

void Viewer::setupScene() {
  const float aspect = static_cast<float>(opt_.width) / static_cast<float>(opt_.height);
  if (opt_.anim) {
    tools::Stopwatch sw;
    const tools::FittedAnimation fa = tools::loadAndFit(kCmd, opt_.fit, sw);
    const anim::SkinFit& fit = fa.fit;
    scene_.name = fa.anim.name;
    scene_.source = opt_.fit.dir;
    scene_.meshes.push_back(anim::toMesh(fit.rest, fa.anim.faces, "fitted"));
    scene_.objects.push_back({"fitted", 0, glm::mat4(1.0f), {0.95f, 0.65f, 0.35f, 0.6f}});
    // Frame the bounds of every pose, seen from the front and a little above.
    Eigen::Vector3d lo = fa.anim.poses[0].rowwise().minCoeff(), hi = fa.anim.poses[0].rowwise().maxCoeff();
    for (const auto& p : fa.anim.poses) {
      lo = lo.cwiseMin(p.rowwise().minCoeff());
      hi = hi.cwiseMax(p.rowwise().maxCoeff());
    }
    scene_.camera =
        frameBounds(glm::vec3(lo.x(), lo.y(), lo.z()), glm::vec3(hi.x(), hi.y(), hi.z()), {0.6f, 0.4f, 1.0f}, 45.0f);
    auto in = std::make_unique<passes::SkinningInput>();
    in->model = fit.model == anim::SkinModel::Lbs ? passes::SkinningModel::Lbs : passes::SkinningModel::Dqs;
    in->restPositions = flatten(fit.rest);
    in->restNormals.clear();
    for (const glm::vec3& nrm : scene_.meshes[0].normals)
      in->restNormals.insert(in->restNormals.end(), {nrm.x, nrm.y, nrm.z});
    const anim::GpuInfluences inf = anim::packInfluences(fit.weights);
    in->bones = inf.bone;
    in->weights = inf.weight;
    in->boneCount = static_cast<uint32_t>(fit.boneCount());
    for (const anim::BonePose& pose : fit.transforms) {
      const std::vector<float> f = fit.model == anim::SkinModel::Lbs ? anim::packBoneMatrices(pose)
                                                                     : anim::packDualQuats(anim::toDualQuats(pose));
      in->frames.insert(in->frames.end(), f.begin(), f.end());
    }
    in->sequential = false;
    skinInput_ = std::move(in);  // uploaded by createSkinning() once the device exists
  } else if (opt_.scene.rfind("builtin:", 0) == 0) {
    scene_ = builtinScene(opt_.scene.substr(8), aspect);
  } else if (const std::string kind = meshKind(opt_.scene); !kind.empty()) {
    // A model file alone: one half-transparent object, the camera framing it (the scene
    // format's "auto" camera).
    nlohmann::json j;
    const std::filesystem::path path = std::filesystem::absolute(opt_.scene);
    j["name"] = path.stem().string();
    j["meshes"]["model"][kind] = path.string();
    j["objects"] = nlohmann::json::array({{{"name", path.stem().string()}, {"mesh", "model"}, {"alpha", 0.5}}});
    scene_ = parseScene(j.dump(), opt_.scene, path.parent_path().string());
  } else {
    scene_ = loadScene(opt_.scene);
  }
  if (!opt_.camera.empty()) scene_.camera = parseCameraSpec(opt_.camera, "--camera", scene_.camera);
  orbit_ = std::make_unique<Orbit>(scene_.camera);
}

void Viewer::destroyRenderer() {
  if (!renderer_) return;
  const gpu::LiveResources before = gpu::liveResources();
  drain();  // nothing of it may be freed while a frame uses it
  renderer_->ex.reset();
  renderer_.reset();
  const gpu::LiveResources after = gpu::liveResources();
  std::printf("released %s: %lld buffers, %lld images, %llu B freed\n", builtMethod_.c_str(),
              static_cast<long long>(before.buffers - after.buffers),
              static_cast<long long>(before.images - after.images),
              static_cast<unsigned long long>(before.bytes - after.bytes));
  if (!(after == beforeBuild_)) {
    ++leaks_;
    std::fprintf(stderr, "strata-view: leak: %s left %s alive (before it was built: %s)\n", builtMethod_.c_str(),
                 liveText(after).c_str(), liveText(beforeBuild_).c_str());
  }
}

bool Viewer::buildRenderer() {
  const std::string name = methods_.at(methodIndex_);
  const passes::MethodInfo& info = passes::findMethod(name);
  const VkExtent2D ext = swapchain_->extent();
  beforeBuild_ = gpu::liveResources();
  lastBuildNoVariant_ = false;
  auto r = std::make_unique<Renderer>();
  try {
    // The frame uniforms hold the current camera before any pass that sizes from it (the
    // exact A-buffers count the fragments of this view in prepare()).
    sceneGpu_->setCamera(orbit_->camera());
    r->method = info.create(*ctx_, params_);
    r->capture = dynamic_cast<passes::FragmentCapture*>(r->method.get());
    r->graph = std::make_unique<graph::Graph>();
    graph::Graph& g = *r->graph;
    const passes::SceneGpu& sg = *sceneGpu_;
    const auto h = sg.importInto(g);
    struct CameraData {};
    g.addPass<CameraData>(
        "camera", [&](graph::PassBuilder& b, CameraData&) { b.write(h.frame, graph::Access::TransferDst); },
        [this, &sg](const CameraData&, graph::PassContext& pc) { sg.recordCameraUpdate(pc.cmd(), orbit_->camera()); });
    passes::SkinningPass::Handles sh;
    if (skin_) {
      sh = skin_->importInto(g);
      skin_->build(g, sh, h.vertices, sg.meshFirstVertex(0));
    }
    r->method->prepare(sg);
    graph::ImageHandle color;
    if (trimEffect()) {
      // The setup vkbench --effect trim|csg|collide builds (passes/trim/trim_setup.h), for this
      // camera: the scene's program with the rule override, the viewer's clip plane.
      const TrimMode mode = params_.effect == "trim"  ? TrimMode::Trim
                            : params_.effect == "csg" ? TrimMode::Csg
                                                      : TrimMode::Collide;
      r->trim = std::make_unique<passes::TrimSetup>(passes::trimSetupFor(scene_, sg, mode, trimRule_, trimClip()));
      passes::TrimOutputs out;
      if (!r->method->buildTrim(g, sg, h, *r->trim, out)) {
        lastBuildNoVariant_ = true;
        throw Error("no " + params_.effect + " variant");
      }
      color = out.image;
      g.markOutput(out.picks);
      if (out.pairs.valid()) g.markOutput(out.pairs);
      const ClipPlane c = trimClip();
      std::string rules;
      for (TrimRule t : r->trim->program.operandRule) rules += std::string(rules.empty() ? "" : ",") + trimRuleName(t);
      std::printf("%s: rules %s, clip %s%.9g,%.9g,%.9g,%.9g,%.9g,%.9g%s\n", params_.effect.c_str(), rules.c_str(),
                  clipOn_ ? "" : "off ", c.point.x, c.point.y, c.point.z, c.normal.x, c.normal.y, c.normal.z,
                  clipOn_ && capOn_ ? " cap" : "");
    } else {
      color = r->method->build(g, sg, h);
    }
    if (r->capture) g.markOutput(r->capture->statsBuffer);
    if (r->capture && r->capture->keepsFragments() && opt_.accuracy) {
      // The fragments each pixel delivers, as vkbench counts them (an analysis pass, kept
      // out of the overlay's total).
      r->digests = r->capture->resolve(g, sg, passes::Effect::Digest).digests;
      g.markOutput(r->digests);
    }
    // The swapchain image: contents discarded, behind the acquire semaphore (waited at all
    // stages), released to the presentation engine after the last pass.
    r->swap = g.importImage("swapchain", {ext.width, ext.height, swapchain_->format()},
                            graph::ImportState{graph::Access::TransferDst, true, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT});
    g.releaseAs(r->swap, graph::Access::Present);
    struct Blit {
      graph::ImageHandle src, dst;
    };
    const uint32_t w = ext.width, ht = ext.height;
    g.addPass<Blit>(
        "present.blit",
        [&](graph::PassBuilder& b, Blit& d) {
          d.src = b.read(color, graph::Access::TransferSrc);
          d.dst = b.write(r->swap, graph::Access::TransferDst);
        },
        [w, ht](const Blit& d, graph::PassContext& pc) {
          // Same size, NEAREST: an exact copy that also converts RGBA8 to the swapchain's BGRA8.
          VkImageBlit2 region{VK_STRUCTURE_TYPE_IMAGE_BLIT_2};
          region.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
          region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
          region.srcOffsets[1] = {static_cast<int32_t>(w), static_cast<int32_t>(ht), 1};
          region.dstOffsets[1] = region.srcOffsets[1];
          VkBlitImageInfo2 bi{VK_STRUCTURE_TYPE_BLIT_IMAGE_INFO_2};
          bi.srcImage = pc.image(d.src);
          bi.srcImageLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
          bi.dstImage = pc.image(d.dst);
          bi.dstImageLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
          bi.regionCount = 1;
          bi.pRegions = &region;
          bi.filter = VK_FILTER_NEAREST;
          vkCmdBlitImage2(pc.cmd(), &bi);
        });
#ifdef STRATA_VIEW_IMGUI
    if (ui_) {
      struct UiPass {
        graph::ImageHandle target;
      };
      g.addPass<UiPass>(
          "ui",
          [&](graph::PassBuilder& b, UiPass& d) {
            d.target = b.write(r->swap, graph::Access::ColorAttachmentReadWrite);
          },
          [this, ext](const UiPass& d, graph::PassContext& pc) { ui_->record(pc.cmd(), pc.view(d.target), ext); });
    }
#endif
    if (!opt_.screenshot.empty()) {
      // The swapchain image as presented, copied to the host every frame (the last one stays).
      r->readback = std::make_unique<gpu::Buffer>(
          *ctx_, gpu::BufferInfo{"screenshot", uint64_t(w) * ht * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                 gpu::MemoryKind::HostVisible});
      r->readbackHandle = g.importBuffer("screenshot", {r->readback->size()});
      struct Copy {
        graph::ImageHandle src;
        graph::BufferHandle dst;
      };
      g.addPass<Copy>(
          "screenshot",
          [&](graph::PassBuilder& b, Copy& d) {
            d.src = b.read(r->swap, graph::Access::TransferSrc);
            d.dst = b.write(r->readbackHandle, graph::Access::TransferDst);
          },
          [w, ht](const Copy& d, graph::PassContext& pc) {
            VkBufferImageCopy region{};
            region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
            region.imageExtent = {w, ht, 1};
            vkCmdCopyImageToBuffer(pc.cmd(), pc.image(d.src), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, pc.buffer(d.dst), 1,
                                   &region);
          });
    }
    g.compile();
    r->ex = std::make_unique<gpu::GraphExecutor>(*ctx_, g);
    sg.bind(*r->ex, h);
    if (skin_) skin_->bind(*r->ex, sh);
    if (r->readback) r->ex->bind(r->readbackHandle, *r->readback);
    r->ex->createFrameSlots(kFramesInFlight);
    r->ex->allocate();
  } catch (const Error& e) {
    std::fprintf(stderr, "strata-view: %s: %s\n", name.c_str(), e.what());
    if (lastBuildNoVariant_) noVariant_[params_.effect + "/" + name] = e.what();
    r.reset();
    if (!(gpu::liveResources() == beforeBuild_)) {
      ++leaks_;
      std::fprintf(stderr, "strata-view: leak: the failed build of %s left %s alive (before: %s)\n", name.c_str(),
                   liveText(gpu::liveResources()).c_str(), liveText(beforeBuild_).c_str());
    }
    return false;
  }
  renderer_ = std::move(r);
  builtMethod_ = name;
  builtParams_ = params_;
  timings_.clear();
  stats_ = Stats{};   // nothing of the previous method is shown for this one
  lastOverlay_ = {};  // refreshed after this method's first frame
  viewChanged_ = true;
  haveReference_ = false;
  const gpu::LiveResources now = gpu::liveResources();
  std::printf("built %s (%s, effect %s) at %ux%u: %lld buffers, %lld images, %llu B\n", name.c_str(),
              info.family.c_str(), params_.effect.c_str(), ext.width, ext.height,
              static_cast<long long>(now.buffers - beforeBuild_.buffers),
              static_cast<long long>(now.images - beforeBuild_.images),
              static_cast<unsigned long long>(now.bytes - beforeBuild_.bytes));
  std::fflush(stdout);
  return true;
}

void Viewer::rebuild() {
  needRebuild_ = false;
  const std::string previous = builtMethod_;
  const passes::MethodParams previousParams = builtParams_;
  destroyRenderer();
  const int dir = cycleDir_;
  cycleDir_ = 0;
  if (buildRenderer()) return;
  // M / E onto a method without the trim variant: on to the next one that has it.
  for (size_t n = 1; dir != 0 && lastBuildNoVariant_ && n < methods_.size(); ++n) {
    methodIndex_ = (methodIndex_ + (dir < 0 ? methods_.size() - 1 : 1)) % methods_.size();
    if (!unavailableReason(methods_[methodIndex_]).empty()) continue;
    if (buildRenderer()) return;
  }
  // Fall back to what ran before (a method that does not fit this size, for example).
  for (size_t i = 0; i < methods_.size(); ++i)
    if (methods_[i] == previous) methodIndex_ = i;
  params_ = previousParams;
  if (previous.empty() || !buildRenderer()) throw Error("no method could be built");
}

void Viewer::createSwapchain() {
  swapchain_ = std::make_unique<Swapchain>(*ctx_, static_cast<uint32_t>(fbWidth_), static_cast<uint32_t>(fbHeight_));
#ifdef STRATA_VIEW_IMGUI
  if (opt_.ui && !ui_) ui_ = std::make_unique<Ui>(*ctx_, window_, swapchain_->format(), swapchain_->imageCount());
  if (ui_) ui_->setSwapchain(*swapchain_);
#endif
  const VkExtent2D e = swapchain_->extent();
  if (!sceneGpu_ || sceneGpu_->width() != e.width || sceneGpu_->height() != e.height)
    sceneGpu_ = std::make_unique<passes::SceneGpu>(*ctx_, scene_, e.width, e.height);
}

void Viewer::recreateSwapchain() {
  needRecreate_ = false;
  glfwGetFramebufferSize(window_, &fbWidth_, &fbHeight_);
  if (fbWidth_ == 0 || fbHeight_ == 0) return;  // minimised: wait for a size
  vkDeviceWaitIdle(ctx_->device());
  destroyRenderer();
  swapchain_.reset();
  createSwapchain();
  // The acquire semaphores of frames that never ran (an out-of-date acquire) are replaced.
  VkSemaphoreCreateInfo sci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  for (VkSemaphore& s : acquire_) {
    vkDestroySemaphore(ctx_->device(), s, nullptr);
    VK_CHECK(vkCreateSemaphore(ctx_->device(), &sci, nullptr, &s));
  }
  std::printf("swapchain %ux%u\n", swapchain_->extent().width, swapchain_->extent().height);
  needRebuild_ = true;
}

void Viewer::setMethod(const std::string& name) {
  for (size_t i = 0; i < methods_.size(); ++i)
    if (methods_[i] == name) {
      if (i == methodIndex_ && renderer_ && builtMethod_ == name) return;  // already shown
      methodIndex_ = i;
      needRebuild_ = true;
      return;
    }
  const std::string why = passes::unsupportedReason(passes::findMethod(name), ctx_->features(), params_);
  if (!why.empty()) throw InputError(name, why);
  methods_.push_back(name);
  methodIndex_ = methods_.size() - 1;
  needRebuild_ = true;
}

void Viewer::setAnimFrame(uint32_t t) {
  if (!skin_ || animFrames_ == 0) return;
  // The bone index is a host-visible word the pending frames may still read: wait for them.
  drain();
  animFrame_ = t % animFrames_;
  skin_->setFrame(animFrame_, true);
  viewChanged_ = true;
}

void Viewer::onDrag(int button, double dx, double dy) {
  if (button == GLFW_MOUSE_BUTTON_LEFT)
    orbit_->orbit(dx, dy);
  else
    orbit_->pan(dx, dy, fbHeight_ > 0 ? fbHeight_ : 1);
  viewMoved();
}

void Viewer::onScroll(double steps) {
  orbit_->zoom(steps);
  viewMoved();
}

void Viewer::onFramebufferSize(int w, int h) {
  fbWidth_ = w;
  fbHeight_ = h;
  needRecreate_ = true;
}

void Viewer::onIconify(bool iconified) {
  minimised_ = iconified;
  if (!iconified) needRecreate_ = true;
}

void Viewer::onKey(int key, bool shift) {
  auto scale = [&](uint32_t& v, uint32_t lo, uint32_t hi) {
    v = shift ? std::max(lo, v / 2) : std::min(hi, v * 2);
    needRebuild_ = true;
  };
  switch (key) {
    case GLFW_KEY_ESCAPE:
      glfwSetWindowShouldClose(window_, GLFW_TRUE);
      break;
    case GLFW_KEY_M:
      // Methods known to lack the current trim effect's variant are skipped.
      for (size_t n = 0; n < methods_.size(); ++n) {
        methodIndex_ = (methodIndex_ + (shift ? methods_.size() - 1 : 1)) % methods_.size();
        if (unavailableReason(methods_[methodIndex_]).empty()) break;
      }
      cycleDir_ = shift ? -1 : 1;
      needRebuild_ = true;
      break;
    case GLFW_KEY_E: {
      size_t i = 0;
      while (i < effects_.size() && effects_[i] != params_.effect) ++i;
      i = (i + (shift ? effects_.size() - 1 : 1)) % effects_.size();
      setEffect(params_, trimRule_, effects_[i]);
      cycleDir_ = 1;
      needRebuild_ = true;
      break;
    }
    case GLFW_KEY_T:  // trim rule: the scene's, parity, positive, border
      if (!trimRule_)
        setTrimRule(TrimRule::Parity);
      else if (*trimRule_ == TrimRule::Parity)
        setTrimRule(TrimRule::Positive);
      else if (*trimRule_ == TrimRule::Positive)
        setTrimRule(TrimRule::Border);
      else
        setTrimRule(std::nullopt);
      break;
    case GLFW_KEY_L:
      clipOn_ = !clipOn_;
      if (!clipOn_) capOn_ = false;
      needRebuild_ = trimEffect();
      break;
    case GLFW_KEY_X:
      capOn_ = !capOn_;
      if (capOn_) clipOn_ = true;  // a cap needs the plane
      needRebuild_ = trimEffect();
      break;
    case GLFW_KEY_MINUS:
    case GLFW_KEY_EQUAL: {
      glm::vec3 lo, hi;
      scene_.bounds(lo, hi);
      clipOffset_ += (key == GLFW_KEY_MINUS ? -0.05f : 0.05f) * glm::length(hi - lo);
      needRebuild_ = trimEffect() && clipOn_;
      break;
    }
    case GLFW_KEY_LEFT_BRACKET:
      if (params_.layer > 0) --params_.layer;
      needRebuild_ = true;
      break;
    case GLFW_KEY_RIGHT_BRACKET:
      ++params_.layer;
      needRebuild_ = true;
      break;
    case GLFW_KEY_K:
      scale(params_.k, 1, 64);
      break;
    case GLFW_KEY_S:
      scale(params_.slots, 1, 256);
      break;
    case GLFW_KEY_C:
      scale(params_.counters, 1, 1024);
      break;
    case GLFW_KEY_O:
      scale(params_.poolPerPixel, 1, 256);
      break;
    case GLFW_KEY_P:
      scale(params_.maxPasses, 1, 256);
      break;
    case GLFW_KEY_SPACE:
      playing_ = !playing_;
      break;
    case GLFW_KEY_RIGHT:
      setAnimFrame(animFrame_ + 1);
      break;
    case GLFW_KEY_LEFT:
      setAnimFrame(animFrame_ + animFrames_ - 1);
      break;
    case GLFW_KEY_R:
      orbit_->reset(scene_.camera);
      viewMoved();
      break;
    case GLFW_KEY_A:
      opt_.accuracy = !opt_.accuracy;
      haveReference_ = false;
      needRebuild_ = true;  // the digest pass comes and goes with it
      break;
    case GLFW_KEY_F1:
    case GLFW_KEY_H:
      usage();
      break;
    default:
      break;
  }
}

int keyByName(const std::string& where, std::string name, bool& shift) {
  shift = name.rfind("shift+", 0) == 0;
  if (shift) name = name.substr(6);
  if (name.size() == 1 && std::isalpha(static_cast<unsigned char>(name[0])))
    return GLFW_KEY_A + (std::toupper(static_cast<unsigned char>(name[0])) - 'A');
  if (name.size() == 1 && std::isdigit(static_cast<unsigned char>(name[0]))) return GLFW_KEY_0 + (name[0] - '0');
  if (name == "[") return GLFW_KEY_LEFT_BRACKET;
  if (name == "]") return GLFW_KEY_RIGHT_BRACKET;
  if (name == "space") return GLFW_KEY_SPACE;
  if (name == "right") return GLFW_KEY_RIGHT;
  if (name == "left") return GLFW_KEY_LEFT;
  if (name == "escape") return GLFW_KEY_ESCAPE;
  if (name == "f1") return GLFW_KEY_F1;
  if (name == "-") return GLFW_KEY_MINUS;
  if (name == "=") return GLFW_KEY_EQUAL;
  throw InputError(where, "unknown key '" + name + "'");
}

void Viewer::applyScript(const ScriptCommand& c) {
  auto num = [&](size_t i) { return std::strtod(c.args.at(i).c_str(), nullptr); };
  if (c.op == "frames")
    waitFrames_ = static_cast<uint64_t>(num(0));
  else if (c.op == "ticks")
    waitTicks_ = static_cast<uint64_t>(num(0));
  else if (c.op == "orbit")
    onDrag(GLFW_MOUSE_BUTTON_LEFT, num(0), num(1));
  else if (c.op == "pan")
    onDrag(GLFW_MOUSE_BUTTON_RIGHT, num(0), num(1));
  else if (c.op == "zoom")
    onScroll(num(0));
  else if (c.op == "key") {
    bool shift = false;
    const int key = keyByName(c.where, c.args[0], shift);
    onKey(key, shift);
  } else if (c.op == "method") {
    try {
      setMethod(passes::findMethod(c.args[0]).name);
    } catch (const InputError& e) {
      throw InputError(c.where, e.problem());
    }
  } else if (c.op == "effect") {
    try {
      setEffect(params_, trimRule_, c.args[0]);
    } catch (const InputError& e) {
      throw InputError(c.where, e.what());
    }
    cycleDir_ = 1;
    needRebuild_ = true;
  } else if (c.op == "param") {
    const std::string& p = c.args[0];
    const std::string opt = c.where + ": param " + p;
    if (p == "k")
      params_.k = parseCount(opt, c.args[1], 1, 1024);
    else if (p == "slots")
      params_.slots = parseCount(opt, c.args[1], 1, 4096);
    else if (p == "counters")
      params_.counters = parseCount(opt, c.args[1], 1, 4096);
    else if (p == "pool")
      params_.poolPerPixel = parseCount(opt, c.args[1], 1, 4096);
    else if (p == "passes")
      params_.maxPasses = parseCount(opt, c.args[1], 1, 4096);
    else if (p == "coplanar-slots")
      params_.coplanarSlots = parseCount(opt, c.args[1], 1, 64);
    else if (p == "max-resolve")
      params_.maxResolve = parseCount(opt, c.args[1], 1, 1u << 16);
    else if (p == "rule")  // trim effects: parity, positive, border, or scene
      trimRule_ = c.args[1] == "scene" ? std::nullopt : std::optional(trimRuleFromName(c.args[1], opt));
    else if (p == "clip") {
      clipOn_ = parseCount(opt, c.args[1], 0, 1) == 1;
      if (!clipOn_) capOn_ = false;
    } else if (p == "cap") {
      capOn_ = parseCount(opt, c.args[1], 0, 1) == 1;
      if (capOn_) clipOn_ = true;
    } else if (p == "clip-offset") {
      char* end = nullptr;
      const float v = std::strtof(c.args[1].c_str(), &end);
      if (c.args[1].empty() || *end || !std::isfinite(v))
        throw InputError(opt, "expected a number, got '" + c.args[1] + "'");
      clipOffset_ = v;
    } else
      throw InputError(c.where, "unknown parameter '" + p +
                                    "' (k, slots, counters, pool, passes, coplanar-slots, "
                                    "max-resolve, rule, clip, cap, clip-offset)");
    needRebuild_ = true;
  } else if (c.op == "resize") {
    glfwSetWindowSize(window_, static_cast<int>(num(0)), static_cast<int>(num(1)));
  } else if (c.op == "minimise") {
    // Without a window manager (Xvfb) iconifying changes nothing the server reports; the
    // event a desktop sends (iconified, a 0x0 framebuffer) is delivered here as well.
    glfwIconifyWindow(window_);
    onIconify(true);
    onFramebufferSize(0, 0);
  } else if (c.op == "restore") {
    glfwRestoreWindow(window_);
    onIconify(false);
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    onFramebufferSize(w, h);
  } else if (c.op == "close") {
    glfwSetWindowShouldClose(window_, GLFW_TRUE);
  }
}

// Applies script commands until one asks to wait; false once the script has ended.
bool Viewer::stepScript() {
  if (waitTicks_ > 0) --waitTicks_;
  while (waitFrames_ == 0 && waitTicks_ == 0 && scriptPos_ < script_.size()) applyScript(script_[scriptPos_++]);
  return scriptPos_ < script_.size() || waitFrames_ > 0 || waitTicks_ > 0;
}

bool Viewer::renderFrame() {
  gpu::GraphExecutor& ex = *renderer_->ex;
  const uint32_t slot = static_cast<uint32_t>(frameIndex_ % kFramesInFlight);
  std::vector<gpu::PassTiming> t = ex.waitSlot(slot);  // also frees the slot's acquire semaphore
  if (!t.empty()) timings_ = std::move(t);
  uint32_t image = 0;
  VkResult r =
      vkAcquireNextImageKHR(ctx_->device(), swapchain_->handle(), UINT64_MAX, acquire_[slot], VK_NULL_HANDLE, &image);
  if (r == VK_ERROR_OUT_OF_DATE_KHR) {
    needRecreate_ = true;
    return false;
  }
  if (r != VK_SUBOPTIMAL_KHR) VK_CHECK(r);
  ex.bindExternal(renderer_->swap, swapchain_->image(image), swapchain_->view(image));
  ex.recordSlot(slot);
  ex.submitSlot(slot, {acquire_[slot], VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, swapchain_->renderFinished(image)});
  VkSemaphore done = swapchain_->renderFinished(image);
  VkSwapchainKHR sc = swapchain_->handle();
  VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  pi.waitSemaphoreCount = 1;
  pi.pWaitSemaphores = &done;
  pi.swapchainCount = 1;
  pi.pSwapchains = &sc;
  pi.pImageIndices = &image;
  r = vkQueuePresentKHR(ctx_->queue(), &pi);
  if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR)
    needRecreate_ = true;
  else
    VK_CHECK(r);
  ++frameIndex_;
  ++rendered_;
  return true;
}

void Viewer::refreshOverlay(bool force) {
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - lastOverlay_ < std::chrono::milliseconds(500)) return;
  lastOverlay_ = now;
  if (!renderer_) return;
  gpu::GraphExecutor& ex = *renderer_->ex;
  drain();
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(2);
  o << builtMethod_;
  const passes::MethodInfo& info = passes::findMethod(builtMethod_);
  if (info.family.find("k") == 0) o << " k=" << params_.k;
  if (builtMethod_ == "ab_fixed") o << " slots=" << params_.slots;
  if (builtMethod_ == "sbuffer" || builtMethod_ == "kplus_sb") o << " S=" << params_.counters;
  if (info.family == "depth peeling") o << " max passes=" << params_.maxPasses;
  o << " | " << params_.effect;
  if (params_.effect == "layer" || params_.effect == "heat") o << ":" << params_.layer;
  if (trimEffect()) {
    o << " rule " << (trimRule_ ? trimRuleName(*trimRule_) : "scene");
    if (clipOn_) o << " clip " << std::showpos << clipOffset_ << std::noshowpos << (capOn_ ? " cap" : "");
  }
  if (skin_) o << " | pose " << animFrame_ << "/" << animFrames_ << (playing_ ? " >" : " ||");
  stats_ = Stats{};
  double total = 0;
  std::ostringstream passes;
  passes.setf(std::ios::fixed);
  passes.precision(2);
  for (const gpu::PassTiming& t : timings_) {
    const bool analysis = t.pass.size() > 15 && t.pass.compare(t.pass.size() - 15, 15, ".resolve_digest") == 0;
    // The viewer's own passes and the analysis pass are not the method's cost.
    if (t.pass == "screenshot" || t.pass == "present.blit" || t.pass == "camera" || t.pass == "ui" || analysis)
      continue;
    total += t.gpuMs;
    passes << " " << t.pass << " " << t.gpuMs;
    stats_.passes.push_back(t);
  }
  stats_.totalMs = total;
  o << " | " << total << " ms GPU |" << passes.str() << " |";
  const uint64_t held = ex.transientBytes() + renderer_->method->ownBytes() -
                        (renderer_->digests.valid() ? ex.transientBuffer(renderer_->digests).allocatedBytes() : 0);
  o << " " << mib(held) << " held (+" << mib(sceneGpu_->bytesHeld()) << " scene)";
  stats_.held = held;
  if (renderer_->capture) {
    const passes::CaptureStats st = renderer_->capture->stats(ex);
    uint64_t delivered = st.composited, resolveLost = 0;
    if (renderer_->digests.valid()) {
      delivered = 0;
      const std::vector<uint8_t> bytes = ex.transientBuffer(renderer_->digests).download();
      std::vector<uint32_t> d(bytes.size() / 4);
      std::memcpy(d.data(), bytes.data(), d.size() * 4);
      for (size_t p = 0; p + 3 < d.size(); p += 4) {  // digest x, y, sorted n, stored
        delivered += d[p + 2];
        resolveLost += d[p + 3] - d[p + 2];
      }
    }
    o << " | " << delivered << " fragments";
    stats_.fragments = true;
    stats_.delivered = delivered;
    stats_.lostCapture = st.geometryOverflow;
    stats_.lostResolve = resolveLost;
    if (st.geometryOverflow || resolveLost)
      o << " (lost " << st.geometryOverflow << " at capture, " << resolveLost << " at resolve)";
    if (opt_.accuracy && (viewChanged_ || !haveReference_)) {
      // The exact reference of this view (every fragment, counted by an occlusion query).
      sceneGpu_->setCamera(orbit_->camera());
      generated_ = passes::captureReference(*ctx_, *sceneGpu_).generated;
      haveReference_ = true;
      viewChanged_ = false;
    }
    // The exact A-buffers size their storage from one view's fragment count (prepare()):
    // a view with more fragments overflows it, so they are sized again for this view.
    static const char* kSizedPerView[] = {"ab_prefix", "sbuffer", "kplus_sb", "kb_ab_sbuffer"};
    for (const char* m : kSizedPerView)
      if (builtMethod_ == m && st.geometryOverflow > 0) {
        std::printf("%s: %u fragments over the storage sized for an earlier view; sizing it for this one\n", m,
                    st.geometryOverflow);
        needRebuild_ = true;
      }
    if (opt_.accuracy && generated_ && (renderer_->digests.valid() || !renderer_->capture->keepsFragments())) {
      o.precision(4);
      stats_.generated = generated_;
      stats_.rh = static_cast<double>(std::min<uint64_t>(delivered, generated_)) / generated_;
      o << " | Rh " << static_cast<double>(std::min<uint64_t>(delivered, generated_)) / generated_ << " of "
        << generated_;
    }
  }
  overlay_ = o.str();
  glfwSetWindowTitle(window_, ("strata-view | " + overlay_).c_str());
  if (opt_.stats) {
    std::printf("overlay: %s\n", overlay_.c_str());
    std::fflush(stdout);
  }
}

void Viewer::saveScreenshot() {
  if (!renderer_ || !renderer_->readback) throw Error("--screenshot: no frame was rendered");
  drain();
  const VkExtent2D e = swapchain_->extent();
  ImageRGBA8 img;
  img.width = e.width;
  img.height = e.height;
  img.pixels.resize(size_t(e.width) * e.height * 4);
  std::memcpy(img.pixels.data(), renderer_->readback->mapped(), img.pixels.size());
  if (swapchain_->format() == VK_FORMAT_B8G8R8A8_UNORM)
    for (size_t p = 0; p < img.pixels.size(); p += 4) std::swap(img.pixels[p], img.pixels[p + 2]);
  writePng(opt_.screenshot, img);
  std::printf("screenshot %s (%ux%u, frame %llu)\n", opt_.screenshot.c_str(), e.width, e.height,
              static_cast<unsigned long long>(rendered_));
}

void Viewer::drawPanel() {
#ifdef STRATA_VIEW_IMGUI
  if (!ui_) return;
  ui_->beginFrame();
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowBgAlpha(0.85f);
  ImGui::Begin("strata-view", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::PushItemWidth(150);
  // Method: every entry of the registry; those the device cannot run are shown disabled.
  if (ImGui::BeginCombo("method", methods_[methodIndex_].c_str())) {
    for (const passes::MethodInfo& m : passes::methodRegistry()) {
      std::string why = passes::unsupportedReason(m, ctx_->features(), params_);
      if (why.empty()) why = unavailableReason(m.name);
      if (!why.empty()) {
        ImGui::TextDisabled("%s (%s)", m.name.c_str(), why.c_str());
        continue;
      }
      if (ImGui::Selectable((m.name + "  [" + m.family + ", " + m.thesis + "]").c_str(),
                            m.name == methods_[methodIndex_]))
        setMethod(m.name);
    }
    ImGui::EndCombo();
  }
  const passes::MethodInfo& info = passes::findMethod(methods_[methodIndex_]);
  ImGui::TextWrapped("%s, thesis %s; passes: %s; memory: %s", info.family.c_str(), info.thesis.c_str(),
                     info.passes.c_str(), info.memory.c_str());
  auto param = [&](const char* label, uint32_t& v, int lo, int hi) {
    int x = static_cast<int>(v);
    if (ImGui::InputInt(label, &x)) {
      v = static_cast<uint32_t>(std::clamp(x, lo, hi));
      needRebuild_ = true;
    }
  };
  // The parameters this method reads (passes/method.h, MethodParams).
  const std::string& n = info.name;
  const bool peel = info.family == "depth peeling";
  if (info.family == "k-buffer" || info.family == "k+-buffer") param("k", params_.k, 1, 64);
  if (n == "ab_fixed" || n == "kb_ab_fixed") param("slots", params_.slots, 1, 256);
  if (n == "sbuffer" || n == "kplus_sb" || n == "kb_ab_sbuffer") param("counters S", params_.counters, 1, 1024);
  if (n == "ab_linked" || n == "kb_ab_linked" || peel) param("pool / pixel", params_.poolPerPixel, 1, 256);
  if (peel) param("max passes", params_.maxPasses, 1, 256);
  if (n == "f2b_fp" || n == "dual_fp" || n == "f2b_kb") param("coplanar slots", params_.coplanarSlots, 1, 64);
  // Effect: the effect-name table (imageEffects()).
  if (ImGui::BeginCombo("effect", params_.effect.c_str())) {
    for (const std::string& e : effects_)
      if (ImGui::Selectable(e.c_str(), e == params_.effect)) {
        setEffect(params_, trimRule_, e);
        cycleDir_ = 1;
        needRebuild_ = true;
      }
    ImGui::EndCombo();
  }
  if (params_.effect == "layer") param("layer", params_.layer, 0, 1 << 20);
  if (params_.effect == "heat") param("heat full scale", params_.layer, 1, 1 << 20);
  if (trimEffect()) {
    // Trim rule override, clip plane and cap (thesis 8.1, Fig. 8.14).
    const char* rules[] = {"scene's rules", "parity", "positive", "border"};
    int ri = trimRule_ ? 1 + static_cast<int>(*trimRule_ == TrimRule::Positive) +
                             2 * static_cast<int>(*trimRule_ == TrimRule::Border)
                       : 0;
    if (ImGui::Combo("rule", &ri, rules, 4))
      setTrimRule(ri == 0   ? std::nullopt
                  : ri == 1 ? std::optional(TrimRule::Parity)
                  : ri == 2 ? std::optional(TrimRule::Positive)
                            : std::optional(TrimRule::Border));
    if (ImGui::Checkbox("clip plane", &clipOn_)) {
      if (!clipOn_) capOn_ = false;
      needRebuild_ = true;
    }
    ImGui::SameLine();
    if (ImGui::Checkbox("cap", &capOn_)) {
      if (capOn_) clipOn_ = true;
      needRebuild_ = true;
    }
    glm::vec3 lo, hi;
    scene_.bounds(lo, hi);
    const float size = glm::length(hi - lo);
    if (clipOn_ && ImGui::SliderFloat("plane offset", &clipOffset_, -size, size, "%.3f")) needRebuild_ = true;
  }
  if (skin_) {
    ImGui::Separator();
    if (ImGui::Button(playing_ ? "pause" : "play")) playing_ = !playing_;
    ImGui::SameLine();
    if (ImGui::Button("<")) setAnimFrame(animFrame_ + animFrames_ - 1);
    ImGui::SameLine();
    if (ImGui::Button(">")) setAnimFrame(animFrame_ + 1);
    ImGui::SameLine();
    int f = static_cast<int>(animFrame_);
    if (ImGui::SliderInt("pose", &f, 0, static_cast<int>(animFrames_) - 1)) setAnimFrame(static_cast<uint32_t>(f));
  }
  ImGui::Separator();
  bool accuracy = opt_.accuracy;
  if (ImGui::Checkbox("fragments and Rh (digest pass, exact reference)", &accuracy)) onKey(GLFW_KEY_A, false);
  ImGui::Text("GPU %.2f ms (%s)", stats_.totalMs, builtMethod_.c_str());
  if (ImGui::TreeNode("passes")) {
    for (const gpu::PassTiming& t : stats_.passes) ImGui::Text("%-28s %7.3f ms", t.pass.c_str(), t.gpuMs);
    ImGui::TreePop();
  }
  ImGui::Text("memory held %s (+ scene %s)", mib(stats_.held).c_str(),
              sceneGpu_ ? mib(sceneGpu_->bytesHeld()).c_str() : "-");
  if (stats_.fragments) {
    ImGui::Text("fragments %llu (lost %llu at capture, %llu at resolve)",
                static_cast<unsigned long long>(stats_.delivered), static_cast<unsigned long long>(stats_.lostCapture),
                static_cast<unsigned long long>(stats_.lostResolve));
    if (stats_.rh >= 0)
      ImGui::Text("Rh %.4f of %llu generated", stats_.rh, static_cast<unsigned long long>(stats_.generated));
  }
  ImGui::TextDisabled("drag: orbit (left), pan (right); wheel: zoom; R: reset");
  ImGui::PopItemWidth();
  ImGui::End();
  ui_->endFrame();
#endif
}

int Viewer::run() {
  if (methods_.empty()) throw Error("the device runs none of the methods");
  if (fbWidth_ > 0 && fbHeight_ > 0) {
    createSwapchain();
    if (!buildRenderer()) return 1;
  }
  bool scripting = !script_.empty();
  uint64_t ticks = 0;
  while (!glfwWindowShouldClose(window_)) {
    glfwPollEvents();
    ++ticks;
    if (scripting) scripting = stepScript();
    if (glfwWindowShouldClose(window_)) break;
    if (!scripting && opt_.frames && rendered_ >= opt_.frames) break;
    if (minimised_ || fbWidth_ == 0 || fbHeight_ == 0) {
      if (!scripting) glfwWaitEventsTimeout(0.1);
      continue;
    }
    if (needRecreate_ || !swapchain_) {
      recreateSwapchain();
      if (!swapchain_) continue;
    }
    if (needRebuild_ || !renderer_) rebuild();
    if (skin_ && playing_ && rendered_ > 0) setAnimFrame(animFrame_ + 1);
    drawPanel();
    if (needRebuild_) rebuild();  // a choice made in the panel
    if (renderFrame() && waitFrames_ > 0) --waitFrames_;
    refreshOverlay(false);
  }
  const bool closedEarly = glfwWindowShouldClose(window_);
  if (renderer_) {
    refreshOverlay(true);
    std::printf("overlay: %s\n", overlay_.c_str());
  }
  if (!opt_.screenshot.empty()) saveScreenshot();
  if (!opt_.cameraOut.empty()) {
    std::ofstream f(opt_.cameraOut);
    f << cameraToSpec(orbit_->camera()) << "\n";
    if (!f) throw InputError(opt_.cameraOut, "cannot write the camera");
  }
  std::printf("%llu frames rendered in %llu loop iterations%s\n", static_cast<unsigned long long>(rendered_),
              static_cast<unsigned long long>(ticks), closedEarly ? " (window closed)" : "");
  destroyRenderer();
#ifdef STRATA_VIEW_IMGUI
  ui_.reset();
#endif
  sceneGpu_.reset();
  skin_.reset();
  swapchain_.reset();
  const uint32_t problems = ctx_->problemCount();
  if (problems) std::fprintf(stderr, "strata-view: %u validation messages\n", problems);
  if (leaks_) std::fprintf(stderr, "strata-view: %d leak(s) of engine resources\n", leaks_);
  return problems || leaks_ ? 1 : 0;
}

}  // namespace
}  // namespace strata::view

int main(int argc, char** argv) {
  try {
    const strata::view::Options o = strata::view::parseArgs(argc, argv);
    int rc = 0;
    {
      strata::view::Viewer v(o);
      rc = v.run();
    }
    // Every engine buffer and image is gone once the viewer is.
    const strata::gpu::LiveResources left = strata::gpu::liveResources();
    if (left.buffers || left.images) {
      std::fprintf(stderr, "strata-view: %lld buffers and %lld images still alive at exit\n",
                   static_cast<long long>(left.buffers), static_cast<long long>(left.images));
      return 1;
    }
    return rc;
  } catch (const strata::Error& e) {
    std::fprintf(stderr, "strata-view: %s\n", strata::tools::cliMessage(e).c_str());
    return 1;
  }
}
