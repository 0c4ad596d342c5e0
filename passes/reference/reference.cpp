#include "reference/reference.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <glm/glm.hpp>

#include "ab_prefix/ab_prefix.h"
#include "core/error.h"
#include "gpu/graph_executor.h"
#include "gpu/queries.h"

namespace strata::passes {

std::array<uint32_t, 2> digestOf(const FragmentWords* f, uint32_t n) {
  uint32_t x = 2166136261u, y = 374761393u;
  for (uint32_t i = 0; i < n; ++i) {
    x = (x ^ f[i][0]) * 16777619u;
    x = (x ^ f[i][2]) * 16777619u;
    y = (y ^ f[i][2]) * 2246822519u;
    y = (y ^ f[i][0]) * 3266489917u;
    y ^= y >> 15;
  }
  return {x, y};
}

std::array<float, 3> compositeOf(const FragmentWords* f, uint32_t n, const glm::vec4& bg) {
  float c[3] = {0, 0, 0};
  float t = 1.0f;
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t rgba = f[i][1];
    const float a = static_cast<float>((rgba >> 24) & 0xffu) / 255.0f;
    for (int k = 0; k < 3; ++k) c[k] += t * a * (static_cast<float>((rgba >> (8 * k)) & 0xffu) / 255.0f);
    t *= 1.0f - a;
  }
  return {c[0] + t * bg.r, c[1] + t * bg.g, c[2] + t * bg.b};
}

uint32_t coplanarCount(const ReferenceFrame& ref, uint32_t pixel) {
  const FragmentWords* f = ref.fragments.data() + ref.begin[pixel];
  const uint32_t n = ref.count(pixel);
  uint32_t c = 0;
  for (uint32_t i = 0; i < n; ++i)
    if ((i > 0 && f[i - 1][0] == f[i][0]) || (i + 1 < n && f[i + 1][0] == f[i][0])) ++c;
  return c;
}

Coplanarity coplanarityOf(const ReferenceFrame& ref) {
  Coplanarity c;
  c.fragments = ref.total();
  for (uint32_t p = 0; p < ref.width * ref.height; ++p) {
    const uint32_t n = ref.count(p);
    if (n == 0) continue;
    ++c.coveredPixels;
    const FragmentWords* f = ref.fragments.data() + ref.begin[p];
    for (uint32_t i = 0; i < n; ++i) c.distinctDepths += (i == 0 || f[i - 1][0] != f[i][0]) ? 1 : 0;
    const uint32_t k = coplanarCount(ref, p);
    c.coplanarPixels += k > 0 ? 1 : 0;
    c.coplanarFragments += k;
    c.maxPerPixel = std::max(c.maxPerPixel, k);
  }
  return c;
}

std::array<uint8_t, 3> coplanarPalette(uint32_t count) {
  static const std::array<uint8_t, 3> palette[10] = {{128, 128, 128}, {128, 128, 128}, {255, 0, 0},   {0, 0, 255},
                                                     {0, 255, 0},     {0, 255, 255},   {127, 255, 212}, {255, 0, 255},
                                                     {255, 255, 0},   {165, 42, 42}};
  return palette[std::min(count, 9u)];
}

ImageRGBA8 coplanarityImage(const ReferenceFrame& ref, const glm::vec4& background) {
  ImageRGBA8 img;
  img.width = ref.width;
  img.height = ref.height;
  img.pixels.resize(size_t(ref.width) * ref.height * 4);
  const uint8_t bg[3] = {static_cast<uint8_t>(std::lround(std::clamp(background.r, 0.0f, 1.0f) * 255.0f)),
                         static_cast<uint8_t>(std::lround(std::clamp(background.g, 0.0f, 1.0f) * 255.0f)),
                         static_cast<uint8_t>(std::lround(std::clamp(background.b, 0.0f, 1.0f) * 255.0f))};
  for (uint32_t p = 0; p < ref.width * ref.height; ++p) {
    uint8_t* px = &img.pixels[size_t(p) * 4];
    if (ref.count(p) == 0) {
      std::copy(bg, bg + 3, px);
    } else {
      const auto c = coplanarPalette(coplanarCount(ref, p));
      std::copy(c.begin(), c.end(), px);
    }
    px[3] = 255;
  }
  return img;
}

ImageRGBA8 referenceEffectImage(const ReferenceFrame& ref, const std::string& effect, uint32_t layer,
                                const glm::vec4& background) {
  if (effect == "coplanar") return coplanarityImage(ref, background);
  if (effect != "layer" && effect != "heat") return ref.transparency;
  ImageRGBA8 img;
  img.width = ref.width;
  img.height = ref.height;
  img.pixels.resize(size_t(ref.width) * ref.height * 4);
  const auto unorm = [](float x) { return static_cast<uint8_t>(std::lround(std::clamp(x, 0.0f, 1.0f) * 255.0f)); };
  for (uint32_t p = 0; p < ref.width * ref.height; ++p) {
    uint8_t* px = &img.pixels[size_t(p) * 4];
    const uint32_t n = ref.count(p);
    float c[3];
    if (effect == "layer") {
      // EFFECT_LAYER: layer `layer` (0 = nearest) opaque, the background below the last.
      if (layer < n) {
        const uint32_t rgba = ref.fragments[ref.begin[p] + layer][1];
        for (int k = 0; k < 3; ++k) c[k] = static_cast<float>((rgba >> (8 * k)) & 0xffu) / 255.0f;
      } else {
        c[0] = background.r, c[1] = background.g, c[2] = background.b;
      }
    } else if (n == 0) {  // EFFECT_HEAT: black where empty, blue -> green -> red up to `layer`
      c[0] = c[1] = c[2] = 0.0f;
    } else {
      const float x = std::clamp(static_cast<float>(n) / static_cast<float>(std::max(layer, 1u)), 0.0f, 1.0f);
      const glm::vec3 blue(0.0f, 0.2f, 1.0f), green(0.0f, 1.0f, 0.2f), red(1.0f, 0.1f, 0.0f);
      const glm::vec3 h = x < 0.5f ? glm::mix(blue, green, x * 2.0f) : glm::mix(green, red, x * 2.0f - 1.0f);
      c[0] = h.r, c[1] = h.g, c[2] = h.b;
    }
    for (int k = 0; k < 3; ++k) px[k] = unorm(c[k]);
    px[3] = 255;
  }
  return img;
}

namespace {
std::vector<uint32_t> words(const std::vector<uint8_t>& bytes) {
  std::vector<uint32_t> w(bytes.size() / 4);
  std::memcpy(w.data(), bytes.data(), w.size() * 4);
  return w;
}
}  // namespace

ReferenceFrame captureReference(gpu::Context& ctx, const SceneGpu& scene) {
  MethodParams params;
  AbPrefixMethod capture(ctx, params);
  gpu::OcclusionQueries query(ctx, 1);
  capture.countSamplesWith(&query);
  capture.prepare(scene);

  graph::Graph g;
  const auto h = scene.importInto(g);
  capture.capture(g, scene, h);
  for (graph::BufferHandle b : {capture.pixelWords, capture.linkWords, capture.nodes, capture.statsBuffer})
    g.markOutput(b);
  gpu::GraphExecutor ex(ctx, g);
  scene.bind(ex, h);
  ex.run();

  ReferenceFrame ref;
  ref.width = scene.width();
  ref.height = scene.height();
  ref.generated = query.results().at("generated");
  const CaptureStats stats = capture.stats(ex);
  const std::vector<uint32_t> counts = words(ex.transientBuffer(capture.pixelWords).download());
  const std::vector<uint32_t> ends = words(ex.transientBuffer(capture.linkWords).download());
  const std::vector<uint32_t> nodes = words(ex.transientBuffer(capture.nodes).download());
  const uint32_t pixels = ref.width * ref.height;
  uint64_t counted = 0;
  for (uint32_t p = 0; p < pixels; ++p) counted += counts[p];
  if (stats.geometryOverflow != 0 || counted != capture.capacity())
    throw Error("reference capture lost fragments: " + std::to_string(stats.geometryOverflow) + " overflowed, " +
                std::to_string(counted) + " counted for a pool sized " + std::to_string(capture.capacity()));
  if (counted != ref.generated)
    throw Error("reference capture disagrees with the occlusion query: per-pixel counts sum to " +
                std::to_string(counted) + ", the query saw " + std::to_string(ref.generated) + " samples");

  ref.begin.resize(pixels + 1);
  ref.fragments.resize(counted);
  ref.digests.resize(pixels);
  ref.transparency.width = ref.width;
  ref.transparency.height = ref.height;
  ref.transparency.pixels.resize(size_t(pixels) * 4);
  uint32_t at = 0;
  for (uint32_t p = 0; p < pixels; ++p) {
    ref.begin[p] = at;
    const uint32_t n = counts[p];
    const uint32_t start = ends[p] - n;  // the store pass advanced the offset past the bin
    // The bins must be the exclusive prefix sum of the counts (checked here on the CPU, so the
    // reference does not rest on the GPU scan it shares with ab_prefix); so they also lie
    // inside the pool (the counts sum to its size).
    if (start != at)
      throw Error("reference capture: pixel " + std::to_string(p) + "'s fragments start at node " +
                  std::to_string(start) + ", after " + std::to_string(at) +
                  " fragments of the pixels before it: the prefix sum of the counts is wrong");
    for (uint32_t i = 0; i < n; ++i) std::memcpy(ref.fragments[at + i].data(), &nodes[size_t(start + i) * 4], 16);
    std::sort(ref.fragments.begin() + at, ref.fragments.begin() + at + n, fragmentLess);
    ref.digests[p] = digestOf(ref.fragments.data() + at, n);
    const auto c = compositeOf(ref.fragments.data() + at, n, scene.background());
    uint8_t* px = &ref.transparency.pixels[size_t(p) * 4];
    for (int k = 0; k < 3; ++k) px[k] = static_cast<uint8_t>(std::lround(std::clamp(c[k], 0.0f, 1.0f) * 255.0f));
    px[3] = 255;
    ref.maxPerPixel = std::max(ref.maxPerPixel, n);
    at += n;
  }
  ref.begin[pixels] = at;
  return ref;
}

}  // namespace strata::passes
