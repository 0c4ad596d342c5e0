#include "frame/frame.h"

#include "abi/storage_abi.h"

#include <algorithm>
#include <cstring>
#include <numeric>

#include "common/fragment_capture.h"
#include "common/readback.h"
#include "common/scene_gpu.h"
#include "core/error.h"
#include "gpu/shader_names.h"
#include "trim/trim_setup.h"
#include "zbuffer/zbuffer_pass.h"

namespace strata::passes {
namespace {

void csgObjects(const CsgExpr& e, std::vector<uint32_t>& out) {
  if (e.op == CsgExpr::Op::Object) {
    if (std::find(out.begin(), out.end(), e.object) == out.end()) out.push_back(e.object);
    return;
  }
  for (const auto& c : e.children) csgObjects(c, out);
}

bool remapCsg(CsgExpr& e, const std::vector<int>& map) {
  if (e.op == CsgExpr::Op::Object) {
    if (map[e.object] < 0) return false;
    e.object = static_cast<uint32_t>(map[e.object]);
    return true;
  }
  for (auto& c : e.children)
    if (!remapCsg(c, map)) return false;
  return true;
}

// The families whose geometry passes are FragmentCapture's (and so take the opaque depth test).
bool testsAgainstDepth(const MethodInfo& m) {
  return m.family == "a-buffer" || m.family == "k+-buffer" || m.family == "k-buffer";
}

}  // namespace

Scene subScene(const Scene& s, const std::vector<uint32_t>& objects) {
  Scene out;
  out.name = s.name;
  out.source = s.source;
  out.camera = s.camera;
  out.background = s.background;
  out.rule = s.rule;
  out.clip = s.clip;
  out.frame = s.frame;
  std::vector<int> meshMap(s.meshes.size(), -1), objMap(s.objects.size(), -1);
  for (uint32_t o : objects) {
    SceneObject so = s.objects.at(o);
    if (meshMap[so.mesh] < 0) {
      meshMap[so.mesh] = static_cast<int>(out.meshes.size());
      out.meshes.push_back(s.meshes[so.mesh]);
    }
    so.mesh = static_cast<uint32_t>(meshMap[so.mesh]);
    objMap[o] = static_cast<int>(out.objects.size());
    out.objects.push_back(so);
  }
  for (auto& so : out.objects) {
    std::vector<uint32_t> kept;
    for (uint32_t c : so.collideWith)
      if (objMap[c] >= 0) kept.push_back(static_cast<uint32_t>(objMap[c]));
    so.collideWith = kept;
  }
  if (s.csg) {
    CsgExpr e = *s.csg;
    if (remapCsg(e, objMap)) out.csg = e;
  }
  return out;
}

std::string FramePlan::summary() const {
  std::string s;
  const auto list = [](const std::vector<uint32_t>& v) { return std::to_string(v.size()) + " object(s)"; };
  if (!opaque.empty()) s += "opaque: " + list(opaque) + " -> zbuffer\n";
  if (!transparent.empty()) s += "transparent: " + list(transparent) + " -> " + transparentMethod + "\n";
  if (!effect.empty())
    s += std::string(effectMode == TrimMode::Trim  ? "trim"
                     : effectMode == TrimMode::Csg ? "csg"
                                                   : "collide") +
         ": " + list(effect) + " -> " + effectMethod + "\n";
  if (!coplanar.empty()) s += "coplanarity check: " + list(coplanar) + " -> " + coplanarMethod + "\n";
  if (choice) s += choice->line + "\n";
  return s;
}

Frame::Frame(gpu::Context& ctx, const Scene& scene, FrameOptions options)
    : ctx_(ctx), scene_(scene), opt_(std::move(options)) {
  build();
}

Frame::~Frame() = default;

void Frame::setCamera(const Camera& camera) {
  scene_.camera = camera;
  build();
}

void Frame::resize(uint32_t width, uint32_t height) {
  if (width == 0 || height == 0) throw InputError(scene_.source, "frame size must be at least 1x1");
  opt_.width = width;
  opt_.height = height;
  build();
}

void Frame::build() {
  executor_.reset();
  readback_.reset();
  coplanarReadback_.reset();
  bound_.clear();
  methods_.clear();
  scenes_.clear();
  pipelines_.clear();
  layouts_.clear();
  setLayouts_.clear();
  picks_ = {};
  plan_ = {};
  graph_ = std::make_unique<graph::Graph>();
  graph::Graph& g = *graph_;
  const Scene& s = scene_;
  const uint32_t w = opt_.width, h = opt_.height;
  if (s.objects.empty()) throw InputError(s.source, "the scene has no objects to draw");

  std::vector<uint32_t> order = opt_.drawOrder;
  if (order.empty()) {
    order.resize(s.objects.size());
    std::iota(order.begin(), order.end(), 0u);
  }
  {
    std::vector<uint32_t> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (uint32_t i = 0; i < sorted.size(); ++i)
      if (sorted.size() != s.objects.size() || sorted[i] != i)
        throw InputError("frame", "the draw order is not a permutation of the scene's objects");
  }

  // Which objects ask for which effect (assets/scenes/README.md "Materials and requests").
  std::vector<bool> isEffect(s.objects.size(), false);
  if (s.csg) {
    std::vector<uint32_t> ops;
    csgObjects(*s.csg, ops);
    for (uint32_t o : ops) isEffect[o] = true;
    plan_.effectMode = TrimMode::Csg;
  } else {
    for (uint32_t i = 0; i < s.objects.size(); ++i) {
      const SceneObject& o = s.objects[i];
      if (o.trim || o.clipped) {
        isEffect[i] = true;
        plan_.effectMode = TrimMode::Trim;
      }
      for (uint32_t c : o.collideWith) {
        isEffect[i] = isEffect[c] = true;
        plan_.effectMode = TrimMode::Collide;
        plan_.collidePairs.push_back(o.name + "/" + s.objects[c].name);
      }
    }
  }
  for (uint32_t i : order) {
    if (isEffect[i])
      plan_.effect.push_back(i);
    else if (!opt_.captureEverything && materialOf(s.objects[i]) == Material::Opaque)
      plan_.opaque.push_back(i);
    else
      plan_.transparent.push_back(i);
    if (s.objects[i].checkCoplanarity) plan_.coplanar.push_back(i);
  }
  const AccuracyRequirement req = opt_.accuracy.value_or(s.frame.accuracy);
  const uint64_t budget = opt_.memoryBudget.value_or(s.frame.memoryBudget);
  const CostModel* model = opt_.costModel;
  const auto costModel = [&]() -> const CostModel& {
    if (!model) {
      ownModel_ = loadOrCalibrateCostModel(ctx_);
      model = &ownModel_;
    }
    return *model;
  };
  const auto upload = [&](const Scene& sub) -> std::pair<SceneGpu*, SceneGpu::Handles> {
    scenes_.push_back(std::make_unique<SceneGpu>(ctx_, sub, w, h));
    SceneGpu* sg = scenes_.back().get();
    const auto handles = sg->importInto(g);
    bound_.push_back({sg, handles});
    return {sg, handles};
  };
  // An exact capture of `sub` for the effect and the coplanarity detector (they read whole
  // lists): the fixed method when it has lists, else the cheapest exact one.
  // One graph holds one instance of a method (its pass names are its own): a part that would
  // take a method already in the graph takes another.
  std::vector<std::string> used;
  const auto exactCapture = [&](const Scene& sub, std::string& name) -> std::unique_ptr<Method> {
    MethodParams p = opt_.params;
    const auto isUsed = [&](const std::string& m) { return std::find(used.begin(), used.end(), m) != used.end(); };
    if (opt_.method != "auto") {
      // The fixed method, or the first exact self-sizing A-buffer not in the graph yet.
      name = opt_.method;
      for (const char* alt : {"ab_prefix", "sbuffer"})
        if (isUsed(name)) name = alt;
      if (isUsed(name)) throw Error("frame: no exact capture left for another part of the graph");
    } else {
      const SceneStats st = measureSceneStats(ctx_, sub, w, h, nullptr, 0);
      // The effects read whole lists: peeling (composited, no lists) is not a candidate.
      std::vector<std::string> ex = used;
      ex.insert(ex.end(), peelingCandidates().begin(), peelingCandidates().end());
      const AutoChoice c = chooseMethod(st, AccuracyRequirement{}, budget, costModel(), ctx_.features(),
                                        gpu::Buffer::rangeBytes(ctx_, 16), s.source, ex);
      name = c.chosen.method;
      p = c.chosen.params;
    }
    used.push_back(name);
    return findMethod(name).create(ctx_, p);
  };

  graph::ImageHandle frameColor, opaqueDepth;
  Scene opaqueScene;
  if (!plan_.opaque.empty()) {
    opaqueScene = subScene(s, plan_.opaque);
    auto [sg, hd] = upload(opaqueScene);
    auto z = std::make_unique<ZBufferMethod>(ctx_);
    frameColor = z->build(g, *sg, hd);
    opaqueDepth = z->depth;
    methods_.push_back(std::move(z));
  }

  const auto computePass = [&](const std::string& name, const std::string& shader, graph::ImageHandle target,
                               graph::ImageHandle other, graph::BufferHandle picks) {
    std::vector<gpu::Binding> bindings{
        {abi::kBindingFrameImage, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT},
        {abi::kBindingFrameOther, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT}};
    if (picks.valid())
      bindings.push_back({abi::kBindingFramePicks, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT});
    setLayouts_.push_back(std::make_unique<gpu::DescriptorSetLayout>(ctx_, bindings));
    const gpu::DescriptorSetLayout* setLayout = setLayouts_.back().get();
    layouts_.push_back(std::make_unique<gpu::PipelineLayout>(
        ctx_, std::vector<VkDescriptorSetLayout>{setLayout->handle()}, 8, VK_SHADER_STAGE_COMPUTE_BIT));
    const VkPipelineLayout layout = layouts_.back()->handle();
    pipelines_.push_back(std::make_unique<gpu::Pipeline>(ctx_, shader, layout));
    const VkPipeline pipeline = pipelines_.back()->handle();
    struct Data {};
    g.addPass<Data>(
        name,
        [&](graph::PassBuilder& b, Data&) {
          b.write(target, graph::Access::StorageReadWriteCompute);
          b.read(other, graph::Access::StorageReadCompute);
          if (picks.valid()) b.read(picks, graph::Access::StorageReadCompute);
        },
        [this, setLayout, layout, pipeline, target, other, picks, w, h](const Data&, graph::PassContext& pc) {
          auto& vk = gpu::vulkan(pc);
          const VkDescriptorSet set = vk.allocateSet(*setLayout);
          gpu::DescriptorWriter wr;
          wr.storageImage(abi::kBindingFrameImage, pc.view(target));
          wr.storageImage(abi::kBindingFrameOther, pc.view(other));
          if (picks.valid()) wr.buffer(abi::kBindingFramePicks, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(picks));
          wr.update(ctx_, set);
          const VkCommandBuffer cmd = pc.cmd();
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
          vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &set, 0, nullptr);
          const uint32_t size[2] = {w, h};
          vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof size, size);
          vkCmdDispatch(cmd, (w + 7) / 8, (h + 7) / 8, 1);
        });
  };

  // frame.effect_depth (shaders/frame/frame_effect_depth.frag): the effect's objects drawn
  // again into the frame's colour and depth, each pixel keeping only what the effect shows
  // (its picked primitive's fragment, the cap at the plane's depth, or the nearest fragment
  // of a flagged pixel), depth-tested against what is there. Without opaque objects it
  // creates both, cleared to the background and the far plane.
  const auto effectDepthPass = [&](const SceneGpu& sg, const SceneGpu::Handles& hd, const ClipDepth& clip,
                                   graph::ImageHandle effectImage, graph::BufferHandle picks, graph::ImageHandle& color,
                                   graph::ImageHandle& depth) {
    setLayouts_.push_back(std::make_unique<gpu::DescriptorSetLayout>(
        ctx_, SceneGpu::bindings(VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT)));
    const gpu::DescriptorSetLayout* sceneSet = setLayouts_.back().get();
    setLayouts_.push_back(std::make_unique<gpu::DescriptorSetLayout>(
        ctx_, std::vector<gpu::Binding>{
                  {abi::kBindingFrameOther, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_SHADER_STAGE_FRAGMENT_BIT},
                  {abi::kBindingFramePicks, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT}}));
    const gpu::DescriptorSetLayout* effectSet = setLayouts_.back().get();
    layouts_.push_back(std::make_unique<gpu::PipelineLayout>(
        ctx_, std::vector<VkDescriptorSetLayout>{sceneSet->handle(), effectSet->handle()}, sizeof(uint32_t)));
    const VkPipelineLayout layout = layouts_.back()->handle();
    gpu::GraphicsPipelineDesc d;
    d.vertexShader = gpu::shader("zbuffer.vert");
    d.fragmentShader = gpu::shader("frame_effect_depth.frag");
    d.fragmentSpec.set(abi::kSpecTrimClip, static_cast<uint32_t>(clip.mode))
        .set(abi::kSpecClipA, clip.a)
        .set(abi::kSpecClipB, clip.b)
        .set(abi::kSpecClipC, clip.c);
    d.layout = layout;
    d.colorFormats = {ZBufferMethod::kColorFormat};
    d.depthFormat = ZBufferMethod::kDepthFormat;
    d.depthTest = true;
    d.depthWrite = true;
    d.depthCompare = VK_COMPARE_OP_LESS;
    d.vertexStride = SceneGpu::kVertexStride;
    d.attributes = {{0, VK_FORMAT_R32G32B32_SFLOAT, 0}, {1, VK_FORMAT_R32G32B32_SFLOAT, 12}};
    pipelines_.push_back(std::make_unique<gpu::Pipeline>(ctx_, d));
    const VkPipeline pipeline = pipelines_.back()->handle();
    const bool load = color.valid();
    struct Data {
      graph::ImageHandle color, depth;
    };
    const auto& data = g.addPass<Data>(
        "frame.effect_depth",
        [&](graph::PassBuilder& b, Data& dd) {
          sg.declareReads(b, hd);
          dd.color = load ? b.write(color, graph::Access::ColorAttachmentReadWrite)
                          : b.write(b.createImage("frame.color", {w, h, ZBufferMethod::kColorFormat}),
                                    graph::Access::ColorAttachmentWrite);
          dd.depth = b.write(load ? depth : b.createImage("frame.depth", {w, h, ZBufferMethod::kDepthFormat}),
                             graph::Access::DepthAttachmentWrite);
          b.read(effectImage, graph::Access::StorageReadFragment);
          b.read(picks, graph::Access::StorageReadFragment);
        },
        [this, &sg, sceneSet, effectSet, layout, pipeline, load, effectImage, picks, w, h](const Data& dd,
                                                                                           graph::PassContext& pc) {
          auto& vk = gpu::vulkan(pc);
          const VkDescriptorSet sets[2] = {vk.allocateSet(*sceneSet), vk.allocateSet(*effectSet)};
          sg.writeDescriptors(ctx_, sets[0]);
          gpu::DescriptorWriter wr;
          wr.storageImage(abi::kBindingFrameOther, pc.view(effectImage));
          wr.buffer(abi::kBindingFramePicks, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(picks));
          wr.update(ctx_, sets[1]);
          const VkCommandBuffer cmd = pc.cmd();
          VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
          ca.imageView = pc.view(dd.color);
          ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
          ca.loadOp = load ? VK_ATTACHMENT_LOAD_OP_LOAD : VK_ATTACHMENT_LOAD_OP_CLEAR;
          ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
          const glm::vec4 bg = sg.background();
          ca.clearValue.color = {{bg.r, bg.g, bg.b, 1.0f}};
          VkRenderingAttachmentInfo da{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
          da.imageView = pc.view(dd.depth);
          da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
          da.loadOp = load ? VK_ATTACHMENT_LOAD_OP_LOAD : VK_ATTACHMENT_LOAD_OP_CLEAR;
          da.storeOp = VK_ATTACHMENT_STORE_OP_STORE;  // the transparent capture tests against it
          da.clearValue.depthStencil = {1.0f, 0};
          VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
          ri.renderArea = {{0, 0}, {w, h}};
          ri.layerCount = 1;
          ri.colorAttachmentCount = 1;
          ri.pColorAttachments = &ca;
          ri.pDepthAttachment = &da;
          vkCmdBeginRendering(cmd, &ri);
          setViewport(cmd, w, h);
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
          vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 2, sets, 0, nullptr);
          sg.recordDraws(cmd, layout);
          vkCmdEndRendering(cmd);
        });
    color = data.color;
    depth = data.depth;
  };

  // The effect first: its surfaces enter the frame's colour and depth (depth-tested against
  // the opaque objects'), so the transparent capture after it keeps only the fragments in
  // front of both, and composites over both.
  // A fixed method is the transparent objects' capture: the effect, built first, leaves it.
  if (opt_.method != "auto" && !plan_.transparent.empty()) used.push_back(opt_.method);
  if (!plan_.effect.empty()) {
    const Scene sub = subScene(s, plan_.effect);
    auto m = exactCapture(sub, plan_.effectMethod);
    auto [sg, hd] = upload(sub);
    m->prepare(*sg);
    const TrimSetup setup = trimSetupFor(sub, *sg, *plan_.effectMode);
    TrimOutputs out;
    if (!m->buildTrim(g, *sg, hd, setup, out))
      throw InputError(s.source, plan_.effectMethod + ": no trim variant for the scene's trim / csg / collide request");
    picks_ = out.picks;
    g.markOutput(picks_);
    effectDepthPass(*sg, hd, setup.clip, out.image, out.picks, frameColor, opaqueDepth);
    methods_.push_back(std::move(m));
  }

  if (!plan_.transparent.empty()) {
    const Scene sub = subScene(s, plan_.transparent);
    std::string name = opt_.method;
    MethodParams p = opt_.params;
    if (name == "auto") {
      SceneStats st = measureSceneStats(ctx_, sub, w, h, plan_.opaque.empty() ? nullptr : &opaqueScene);
      // Peeling draws the objects itself, without the opaque depth test: a candidate only
      // when nothing else is in the frame's depth.
      std::vector<std::string> ex = used;
      if (opaqueDepth.valid()) ex.insert(ex.end(), peelingCandidates().begin(), peelingCandidates().end());
      const auto choose = [&] {
        return chooseMethod(st, req, budget, costModel(), ctx_.features(), gpu::Buffer::rangeBytes(ctx_, 16), s.source,
                            ex);
      };
      plan_.choice = choose();
      const auto& peel = peelingCandidates();
      if (std::find(peel.begin(), peel.end(), plan_.choice->chosen.method) != peel.end() && !st.cpFullResolution()) {
        // f2b / dual lose coplanar fragments: a sampled Cp of 0 is not enough (auto_method.h).
        if (!measureFullCoplanarity(ctx_, sub, st)) ex.insert(ex.end(), peel.begin(), peel.end());
        plan_.choice = choose();
      }
      name = plan_.choice->chosen.method;
      p = plan_.choice->chosen.params;
    }
    const MethodInfo& info = findMethod(name);
    if (opaqueDepth.valid() && !testsAgainstDepth(info))
      throw InputError(s.source, name + ": the frame tests the transparent objects against the opaque depth, which " +
                                     info.family +
                                     " methods' own geometry passes do not do (use an A-buffer or a "
                                     "k-buffer, or auto)");
    std::string why = unsupportedReason(info, ctx_.features(), p);
    if (!why.empty()) throw InputError(s.source, name + ": " + why);
    auto m = info.create(ctx_, p);
    auto* cap = dynamic_cast<FragmentCapture*>(m.get());
    // Peeling composited pass by pass (no lists, auto's peeling candidates) is the frame
    // itself when nothing else is: its own image.
    const bool peelComposite = info.family == "depth peeling" && p.peelComposite && !frameColor.valid();
    if (!peelComposite && (!cap || !cap->keepsFragments()))
      throw InputError(s.source,
                       name + " keeps no fragment lists; the frame resolves the transparent objects' capture");
    auto [sg, hd] = upload(sub);
    m->prepare(*sg);
    if (peelComposite) {
      frameColor = m->build(g, *sg, hd);
    } else if (frameColor.valid()) {
      if (opaqueDepth.valid()) cap->testAgainstDepth(opaqueDepth);
      cap->capture(g, *sg, hd);
      const graph::ImageHandle over = cap->resolve(g, *sg, Effect::Over).image;
      computePass("frame.composite", "frame_composite.comp", frameColor, over, {});
    } else {
      cap->capture(g, *sg, hd);
      frameColor = cap->resolve(g, *sg, Effect::Transparency).image;
    }
    plan_.transparentMethod = name;
    plan_.transparentParams = p;
    used.push_back(name);
    methods_.push_back(std::move(m));
  }

  if (!plan_.coplanar.empty()) {
    const Scene sub = subScene(s, plan_.coplanar);
    auto m = exactCapture(sub, plan_.coplanarMethod);
    auto* cap = dynamic_cast<FragmentCapture*>(m.get());
    if (!cap || !cap->keepsFragments())
      throw InputError(s.source, plan_.coplanarMethod + " keeps no fragment lists for the coplanarity check");
    auto [sg, hd] = upload(sub);
    m->prepare(*sg);
    cap->capture(g, *sg, hd);
    const graph::ImageHandle img = cap->resolve(g, *sg, Effect::Coplanar).image;
    coplanarReadback_ = std::make_unique<Readback>(ctx_, g, img, "readback.coplanarity");
    methods_.push_back(std::move(m));
  }

  readback_ = std::make_unique<Readback>(ctx_, g, frameColor);
  built_ = static_cast<uint32_t>(g.passes().size());
  executor_ = std::make_unique<gpu::GraphExecutor>(ctx_, g);
  for (const Bound& b : bound_) b.scene->bind(*executor_, b.handles);
  readback_->bind(*executor_);
  if (coplanarReadback_) coplanarReadback_->bind(*executor_);
  executor_->record();
}

uint32_t Frame::passesBuilt() const { return built_; }

std::vector<std::string> Frame::livePasses() const {
  std::vector<std::string> out;
  for (const auto& p : graph_->passes())
    if (!p.culled) out.push_back(p.name);
  return out;
}

std::vector<gpu::PassTiming> Frame::run(uint32_t frames) {
  std::vector<gpu::PassTiming> t;
  for (uint32_t i = 0; i < std::max(frames, 1u); ++i) t = executor_->run();
  return t;
}

ImageRGBA8 Frame::image() const { return readback_->image(); }

ImageRGBA8 Frame::coplanarityImage() const { return coplanarReadback_ ? coplanarReadback_->image() : ImageRGBA8{}; }

std::vector<std::array<uint32_t, 2>> Frame::picks() const {
  if (!picks_.valid()) return {};
  const auto bytes = executor_->transientBuffer(picks_).download();
  std::vector<std::array<uint32_t, 2>> out(bytes.size() / 8);
  std::memcpy(out.data(), bytes.data(), out.size() * 8);
  return out;
}

uint64_t Frame::bytesHeld() const {
  uint64_t b = executor_->transientBytes();
  for (const auto& m : methods_) b += m->ownBytes();
  return b;
}

}  // namespace strata::passes
