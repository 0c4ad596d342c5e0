#include "peel/trim_peel.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace strata::passes {

namespace {

float depthOf(uint32_t bits) {
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

struct Layer {
  uint32_t depth;
  int front = 0, back = 0;
  int change() const { return front - back; }
};

struct PixelCtx {
  const TrimPeelSetup& s;
  float zc;
  bool inside(int w) const { return staticRuleInside(w, s.rule); }
  bool beforeWalk(uint32_t z) const { return s.clip.mode == ClipDepth::Mode::Near && !(depthOf(z) > zc); }
  bool pastEnd(uint32_t z) const { return s.clip.mode == ClipDepth::Mode::Far && !(depthOf(z) < zc); }
  bool onRay() const { return zc >= 0.0f && zc <= 1.0f; }
  bool capStart(int w) const { return s.clip.cap && s.clip.mode == ClipDepth::Mode::Near && onRay() && inside(w); }
  bool capEnd(int w) const { return s.clip.cap && s.clip.mode == ClipDepth::Mode::Far && onRay() && inside(w); }
};

// The iterations trim_f2b (dual = false) or trim_dual needs at one pixel: a model of their
// walk (shaders/trim/trim_step.glsl) on the pixel's layers. Per iteration the front end
// counts layer f and DUAL's back end layer b (keeping the nearest boundary it saw); the walk
// ends at the front's answer, when the back end passes the near plane, or when the ends meet.
uint32_t walkIterations(const PixelCtx& c, const std::vector<Layer>& L, bool dual) {
  const int n = static_cast<int>(L.size());
  int f = 0, b = dual ? n - 1 : -1;
  int wf = 0;
  bool crossed = false;
  for (uint32_t it = 1;; ++it) {
    const Layer& lf = L[f];
    if (c.pastEnd(lf.depth)) return it;
    if (!c.beforeWalk(lf.depth)) {
      if (!crossed && (crossed = true, c.capStart(wf))) return it;
      if (c.s.walk == TrimWalk::Classify || c.inside(wf) != c.inside(wf + lf.change())) return it;
    }
    wf += lf.change();
    const bool back = b > f;
    if (back && c.beforeWalk(L[b].depth)) return it;  // every layer of the walk counted
    if (b < 0) {
      if (f + 1 == n) return it;
      ++f;
      continue;
    }
    if (!back || b - f <= 1) return it;  // the ends met
    ++f;
    --b;
  }
}

}  // namespace

std::vector<TrimPeelPixel> trimPeelReference(const ReferenceFrame& ref, const TrimPeelSetup& s) {
  std::vector<TrimPeelPixel> out(uint64_t(ref.width) * ref.height);
  std::vector<Layer> layers;
  for (uint32_t y = 0; y < ref.height; ++y)
    for (uint32_t x = 0; x < ref.width; ++x) {
      const uint32_t p = y * ref.width + x;
      TrimPeelPixel& r = out[p];
      const FragmentWords* f = ref.fragments.data() + ref.begin[p];
      const uint32_t n = ref.count(p);
      const PixelCtx c{s, s.clip.mode == ClipDepth::Mode::None ? 0.0f : clipDepthAt(s.clip, x, y)};
      int total = 0;
      for (uint32_t i = 0; i < n; ++i) total += (f[i][3] & 1u) ? 1 : -1;
      if (total != 0) r.flags |= kTrimFlagOpen;
      // The walk over the sorted list.
      int w = 0;
      uint32_t i = 0;
      for (; i < n && c.beforeWalk(f[i][0]); ++i) w += (f[i][3] & 1u) ? 1 : -1;
      bool found = false;
      if (c.capStart(w)) {
        r.pick = kTrimPickCap;
        found = true;
      }
      // Layer by layer: the fragments at one depth are one crossing, shown by the first.
      for (; i < n && !found;) {
        if (c.pastEnd(f[i][0])) break;
        uint32_t j = i;
        int after = w;
        for (; j < n && f[j][0] == f[i][0]; ++j) after += (f[j][3] & 1u) ? 1 : -1;
        if (s.walk == TrimWalk::Classify || c.inside(after) != c.inside(w)) {
          r.pick = f[i][2];
          found = true;
        }
        w = after;
        i = j;
      }
      if (!found && c.capEnd(w)) r.pick = kTrimPickCap;
      // The layer profile and the two peeling variants' iterations.
      layers.clear();
      for (uint32_t k = 0; k < n; ++k) {
        if (layers.empty() || layers.back().depth != f[k][0]) layers.push_back({f[k][0]});
        ((f[k][3] & 1u) ? layers.back().front : layers.back().back)++;
      }
      r.layers = static_cast<uint32_t>(layers.size());
      if (layers.empty()) continue;
      r.f2bIterations = walkIterations(c, layers, false);
      r.dualIterations = walkIterations(c, layers, true);
    }
  return out;
}

}  // namespace strata::passes
