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

struct Frag {
  uint32_t id;
  int sign;
};
struct Layer {
  uint32_t depth;
  std::vector<Frag> frags;  // in id order
  int change() const {
    int c = 0;
    for (const Frag& f : frags) c += f.sign;
    return c;
  }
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
  // May the layer flip the class when walked from w in its id order? Decided by its first
  // fragment, else undecidable unless the class is constant over every reachable w.
  enum class Flip { No, AtFirst, Maybe };
  Flip flipOf(const Layer& l, int w) const {
    const int s1 = l.frags[0].sign;
    if (s.walk == TrimWalk::Classify || inside(w + s1) != inside(w)) return Flip::AtFirst;
    int rf = 0, rb = 0;
    for (size_t i = 1; i < l.frags.size(); ++i) (l.frags[i].sign > 0 ? rf : rb)++;
    if (rf + rb == 0) return Flip::No;
    if (rf + rb <= 4096)
      for (int v = w + s1 - rb; v <= w + s1 + rf; ++v)
        if (inside(v) != inside(w)) return Flip::Maybe;
    return rf + rb <= 4096 ? Flip::No : Flip::Maybe;
  }
};

// The iterations trim_f2b (dual = false) or trim_dual needs at one pixel: a model of their
// state machine (shaders/trim/trim_step.glsl) on the pixel's layers. Per iteration the front
// end counts layer f (or, walking a coplanar layer fragment by fragment, its next fragment)
// and DUAL's back end layer b; the back end marks the nearest layer that may hold the
// boundary, and an undecided mark hands the pixel over to the front walk from that layer.
uint32_t walkIterations(const PixelCtx& c, const std::vector<Layer>& L, int total, bool dual, uint32_t& steps,
                        bool& handedOver) {
  const int n = static_cast<int>(L.size());
  constexpr int kNoBack = -1;
  int f = 0, b = dual ? n - 1 : kNoBack;
  size_t k = 0;  // fragments of layer f already walked
  int wf = 0, wb = total;
  bool crossed = false;
  int mark = -1, markW = 0;
  bool markMaybe = false;
  auto remaining = [&](size_t from, int& rf, int& rb) {
    rf = rb = 0;
    for (size_t j = from; j < L[f].frags.size(); ++j) (L[f].frags[j].sign > 0 ? rf : rb)++;
  };
  for (uint32_t it = 1;; ++it) {
    // Front end.
    const Layer& lf = L[f];
    enum { Advance, Stay, Done } r = Advance;
    if (c.pastEnd(lf.depth)) {
      r = Done;
    } else if (c.beforeWalk(lf.depth)) {
      wf += lf.change();
    } else if (!crossed && (crossed = true, c.capStart(wf))) {
      r = Done;
    } else {
      const int s1 = lf.frags[k].sign;
      if (c.s.walk == TrimWalk::Classify || c.inside(wf + s1) != c.inside(wf)) {
        r = Done;
      } else {
        int rf, rb;
        remaining(k + 1, rf, rb);
        const int w1 = wf + s1;
        bool constant = rf + rb <= 4096;
        for (int u = w1 - rb; u <= w1 + rf && constant; ++u) constant = c.inside(u) == c.inside(wf);
        if (rf + rb == 0 || constant) {
          wf = w1 + rf - rb;
        } else {
          wf = w1;
          ++k;
          ++steps;
          r = Stay;
        }
      }
    }
    if (r == Done) return it;
    // Back end.
    const bool back = b != kNoBack && b > f;
    bool handOver = false;
    if (back) {
      const Layer& lb = L[b];
      const int before = wb - lb.change();
      if (c.beforeWalk(lb.depth)) {  // passed the near plane: every layer of the walk counted
        if (!crossed && c.capStart(wb)) return it;
        if (!(mark >= 0 && markMaybe)) return it;
        handOver = true;
      } else {
        if (!c.pastEnd(lb.depth)) {
          const auto flip = c.flipOf(lb, before);
          if (flip != PixelCtx::Flip::No) {
            mark = b;
            markMaybe = flip == PixelCtx::Flip::Maybe;
            markW = before;
          }
        }
        wb = before;
      }
    }
    if (!handOver && r == Stay) {
      if (back) b = b - f <= 1 ? f : b - 1;
      continue;
    }
    if (!handOver) {
      k = 0;
      if (b == kNoBack) {
        if (f + 1 == n) return it;  // ran out of layers
        ++f;
        continue;
      }
      if (!back || b - f <= 1) {  // the ends met
        if (!crossed && c.capStart(wf)) return it;
        if (!(mark >= 0 && markMaybe)) return it;
        handOver = true;
      } else {
        ++f;
        --b;
        continue;
      }
    }
    // The front walk takes over at the undecided layer, to the end.
    handedOver = true;
    f = mark;
    wf = markW;
    b = kNoBack;
    k = 0;
    crossed = true;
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
      for (; i < n && !found; ++i) {
        if (c.pastEnd(f[i][0])) break;
        const int after = w + ((f[i][3] & 1u) ? 1 : -1);
        if (s.walk == TrimWalk::Classify || c.inside(after) != c.inside(w)) {
          r.pick = f[i][2];
          found = true;
        }
        w = after;
      }
      if (!found && c.capEnd(w)) r.pick = kTrimPickCap;
      // The layer profile and the two peeling variants' iterations.
      layers.clear();
      for (uint32_t k = 0; k < n; ++k) {
        if (layers.empty() || layers.back().depth != f[k][0]) layers.push_back({f[k][0], {}});
        layers.back().frags.push_back({f[k][2], (f[k][3] & 1u) ? 1 : -1});
      }
      r.layers = static_cast<uint32_t>(layers.size());
      if (layers.empty()) continue;
      bool unused = false;
      r.f2bIterations = walkIterations(c, layers, total, false, r.f2bFragmentSteps, unused);
      r.dualIterations = walkIterations(c, layers, total, true, r.dualFragmentSteps, r.dualHandOver);
    }
  return out;
}

}  // namespace strata::passes
