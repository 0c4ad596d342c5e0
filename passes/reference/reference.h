// The exact reference every method is checked against (METHODS.md "Accuracy"): every
// rasterized fragment of the frame, sorted on the CPU by (depth, primitive id). Taken from
// an exact capture with room for all fragments (ab_prefix sized by a count pass) and checked
// against an occlusion query: the sum of per-pixel counts must equal the samples generated.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/scene_gpu.h"
#include "image/image.h"

namespace strata::passes {

using FragmentWords = std::array<uint32_t, 4>;  // the uvec4 of shaders/include/fragment.glsl

struct ReferenceFrame {
  uint32_t width = 0, height = 0;
  uint64_t generated = 0;       // occlusion-query samples of the count pass
  std::vector<uint32_t> begin;  // W*H + 1: pixel p's fragments are [begin[p], begin[p+1])
  std::vector<FragmentWords> fragments;
  std::vector<std::array<uint32_t, 2>> digests;  // per pixel, as effect "digest" computes it
  uint32_t maxPerPixel = 0;
  ImageRGBA8 transparency;  // order-independent transparency composited on the CPU

  uint32_t count(uint32_t pixel) const { return begin[pixel + 1] - begin[pixel]; }
  uint64_t total() const { return fragments.size(); }
};

/// Captures and sorts the reference for `scene` as uploaded (its draw order included).
/// Throws strata::Error if the capture and the occlusion query disagree.
ReferenceFrame captureReference(gpu::Context& ctx, const SceneGpu& scene);

/// The digest of a sorted list (shaders/include/fragment.glsl, digestStep).
std::array<uint32_t, 2> digestOf(const FragmentWords* frags, uint32_t n);
/// Front-to-back premultiplied compositing, as effect "oit" computes it.
std::array<float, 3> compositeOf(const FragmentWords* frags, uint32_t n, const glm::vec4& background);

/// Coplanarity of a frame (thesis 6.5, Fig. 6.9), from the exact reference: a fragment is
/// coplanar when another fragment of its pixel has exactly its depth (bits).
struct Coplanarity {
  uint64_t coveredPixels = 0;      // pixels with at least one fragment
  uint64_t coplanarPixels = 0;     // covered pixels with at least two fragments at one depth
  uint64_t coplanarFragments = 0;  // fragments that share their depth with another of the pixel
  uint64_t distinctDepths = 0;     // sum over pixels of the distinct depths: what F2B peels
  uint64_t fragments = 0;
  uint32_t maxPerPixel = 0;        // the largest per-pixel coplanar count
  /// Cp: the probability for a covered pixel to suffer from coplanarity with F2B.
  double cp() const { return coveredPixels ? double(coplanarPixels) / double(coveredPixels) : 0.0; }
  /// Rh of F2B: the share of the fragments that F2B captures (one per distinct depth).
  double f2bHitRatio() const { return fragments ? double(distinctDepths) / double(fragments) : 1.0; }
};
/// Pixel p's coplanar count: the fragments of its sorted list that share their depth.
uint32_t coplanarCount(const ReferenceFrame& ref, uint32_t pixel);
Coplanarity coplanarityOf(const ReferenceFrame& ref);
/// The detector's palette (effect "coplanar"): count 0 gray, 2 red, 3 blue, 4 green, 5 cyan,
/// 6 aquamarine, 7 fuchsia, 8 yellow, >= 9 brown.
std::array<uint8_t, 3> coplanarPalette(uint32_t count);
/// The detector's image as effect "coplanar" draws it: the palette, the background where empty.
ImageRGBA8 coplanarityImage(const ReferenceFrame& ref, const glm::vec4& background);

/// The image effect `effect` ("oit", "layer", "heat", "coplanar"; `layer` is layer:N's N or
/// heat:N's full-scale count) draws from the exact lists, computed on the CPU as
/// shaders/include/effects.glsl computes it: the reference image that vkbench --png writes
/// and diffs each method against (issue 18: the diff of a layer view used to be taken
/// against the transparency composite).
ImageRGBA8 referenceEffectImage(const ReferenceFrame& ref, const std::string& effect, uint32_t layer,
                                const glm::vec4& background);

/// Orders by (depth bits, primitive id): the reference order.
inline bool fragmentLess(const FragmentWords& a, const FragmentWords& b) {
  return a[0] < b[0] || (a[0] == b[0] && a[2] < b[2]);
}

}  // namespace strata::passes
