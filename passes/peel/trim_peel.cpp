#include "peel/trim_peel.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/error.h"

namespace strata::passes {

glm::vec4 clipPlaneNdc(const ClipPlane& plane, const glm::mat4& viewProj, const std::string& source) {
  const float len = std::sqrt(glm::dot(plane.normal, plane.normal));
  if (!(len > 0.0f) || !std::isfinite(len) || !std::isfinite(glm::dot(plane.point, plane.point)))
    throw InputError(source, "clip plane needs a finite point and a non-zero finite normal");
  const glm::vec3 n = plane.normal / len;
  // P . x_world = P . (M^-1 x_clip) = (P M^-1) . x_clip, and x_clip = w (ndc, 1) with w > 0.
  const glm::vec4 world(n, -glm::dot(n, plane.point));
  return world * glm::inverse(viewProj);
}

float clipDepthAt(const glm::vec4& q, uint32_t x, uint32_t y, uint32_t width, uint32_t height) {
  // Same operations, same order, as the GLSL (which is `precise`: no contraction).
  const float nx = float(2u * x + 1u) / float(width) - 1.0f;
  const float ny = float(2u * y + 1u) / float(height) - 1.0f;
  const float ax = q.x * nx;
  const float by = q.y * ny;
  const float g0 = (ax + by) + q.w;
  if (g0 <= 0.0f) return -1.0f;
  if (q.z >= 0.0f) return 2.0f;
  const float z = g0 / -q.z;
  return std::min(z, 2.0f);
}

namespace {

float depthOf(uint32_t bits) {
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

struct Layer {
  uint32_t depth, minId;
  int change;
};

}  // namespace

std::vector<TrimPick> trimPeelReference(const ReferenceFrame& ref, const TrimSetup& s) {
  std::vector<TrimPick> out(uint64_t(ref.width) * ref.height);
  std::vector<Layer> layers;
  for (uint32_t y = 0; y < ref.height; ++y)
    for (uint32_t x = 0; x < ref.width; ++x) {
      const uint32_t p = y * ref.width + x;
      TrimPick& r = out[p];
      layers.clear();
      int total = 0;
      for (uint32_t i = 0; i < ref.count(p); ++i) {
        const FragmentWords& f = ref.fragments[ref.begin[p] + i];
        const int c = (f[3] & 1u) ? 1 : -1;
        total += c;
        if (layers.empty() || layers.back().depth != f[0])
          layers.push_back({f[0], f[2], c});
        else {
          layers.back().change += c;
          layers.back().minId = std::min(layers.back().minId, f[2]);
        }
      }
      r.layers = static_cast<uint32_t>(layers.size());
      if (total != 0) r.flags |= kTrimFlagOpen;
      if (layers.empty()) continue;
      const float d0 = s.clip ? clipDepthAt(s.ndcPlane, x, y, ref.width, ref.height) : -1.0f;
      // w(d0) and the first layer behind d0.
      int w = 0;
      size_t first = 0;
      while (first < layers.size() && !(depthOf(layers[first].depth) > d0)) w += layers[first++].change;
      const bool capHere = s.cap && staticRuleInside(w, s.rule);
      size_t answer = layers.size();  // index of the answer layer; size(): none
      if (!capHere) {
        int v = w;
        for (size_t i = first; i < layers.size(); ++i) {
          const int after = v + layers[i].change;
          if (s.mode == TrimMode::Classify || staticRuleInside(v, s.rule) != staticRuleInside(after, s.rule)) {
            answer = i;
            break;
          }
          v = after;
        }
      }
      if (capHere)
        r.pick = kTrimPickCap;
      else if (answer < layers.size())
        r.pick = layers[answer].minId;
      // Layers a front-to-back walk counts until its answer: up to the answer layer; the cap
      // is decided at the first layer behind d0; no answer: every layer.
      const size_t n = layers.size();
      const size_t frontEnd = capHere ? (first < n ? first + 1 : n) : (answer < n ? answer + 1 : n);
      r.frontLayers = static_cast<uint32_t>(frontEnd);
      // The two-ended walk: iteration k counts front layer k and back layer n-1-k; it ends
      // when the front reaches the answer, when the back end passes d0 (behind it: every
      // layer behind d0 counted), or when the ends meet.
      uint32_t it = 0;
      for (size_t k = 0;; ++k) {
        ++it;
        const size_t b = n - 1 - k;
        if (k + 1 >= frontEnd && frontEnd > 0 && (capHere || answer < n)) break;  // the front end's answer
        if (b > k && !(depthOf(layers[b].depth) > d0)) break;                     // the back end passed d0
        if (k + 1 >= b) break;                                                    // the ends met
      }
      r.dualIterations = it;
    }
  return out;
}

}  // namespace strata::passes
