#include "trim/trim_reference.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

namespace strata::passes {

namespace {

float depthOf(const FragmentWords& f) {
  float d;
  std::memcpy(&d, &f[0], 4);
  return d;
}
bool frontFacing(const FragmentWords& f) { return (f[3] & 1u) != 0; }
uint32_t objectOf(const FragmentWords& f) { return f[3] >> 8; }

uint32_t operandOf(const TrimProgram& p, const FragmentWords& f) {
  const uint32_t o = objectOf(f);
  return o < p.operandOfObject.size() ? p.operandOfObject[o] : kTrimNoOperand;
}

// The in/out state of a gap: each operand by its static rule (8.1.1), then the expression.
bool classify(const TrimProgram& p, const std::vector<int>& w) {
  if (p.mode == TrimMode::Collide) return false;  // collide has no single state
  std::vector<bool> stack;
  for (uint32_t ins : p.code) {
    const auto op = static_cast<CsgExpr::Op>(ins >> 24);
    const uint32_t arity = (ins >> 16) & 0xffu, operand = ins & 0xffffu;
    if (op == CsgExpr::Op::Object) {
      stack.push_back(staticRuleInside(w[operand], p.operandRule[operand]));
      continue;
    }
    const size_t first = stack.size() - arity;
    bool v = stack[first];
    if (op == CsgExpr::Op::Difference) {
      bool rest = false;
      for (size_t i = first + 1; i < stack.size(); ++i) rest = rest || stack[i];
      v = v && !rest;
    } else {
      for (size_t i = first + 1; i < stack.size(); ++i)
        v = op == CsgExpr::Op::Union ? (v || stack[i]) : (v && stack[i]);
    }
    stack.resize(first);
    stack.push_back(v);
  }
  return !stack.empty() && stack.back();
}

uint64_t insideMask(const TrimProgram& p, const std::vector<int>& w) {
  uint64_t m = 0;
  for (size_t o = 0; o < w.size(); ++o)
    if (staticRuleInside(w[o], p.operandRule[o])) m |= uint64_t(1) << o;
  return m;
}

uint64_t pairsOf(uint64_t mask) {
  uint64_t bits = 0;
  for (uint32_t a = 0; a < 64; ++a)
    for (uint32_t b = a + 1; b < 64; ++b)
      if ((mask >> a & 1) && (mask >> b & 1)) bits |= uint64_t(1) << collidePairIndex(a, b);
  return bits;
}

}  // namespace

uint32_t collidePairIndex(uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return b * (b - 1) / 2 + a;
}

TrimPixel trimPixel(const FragmentWords* f, uint32_t n, const TrimSetup& setup, uint32_t x, uint32_t y,
                    TrimTrace* trace) {
  const TrimProgram& p = setup.program;
  const bool collide = p.mode == TrimMode::Collide;
  TrimPixel r;
  std::vector<int> w(p.operandRule.size(), 0);

  // The open-surface check: every operand's w summed over the whole ray must return to 0.
  {
    std::vector<int> total(w.size(), 0);
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t o = operandOf(p, f[i]);
      if (o != kTrimNoOperand) total[o] += frontFacing(f[i]) ? 1 : -1;
    }
    for (int t : total)
      if (t != 0) r.flags |= kTrimFlagOpen;
  }

  // Where the walk starts and stops (8.1.2, clipping).
  const ClipDepth::Mode mode = setup.clip.mode;
  const float zc = mode == ClipDepth::Mode::None ? 0.0f : clipDepthAt(setup.clip, x, y);
  const bool planeOnRay = mode != ClipDepth::Mode::None && zc >= 0.0f && zc <= 1.0f;
  uint32_t i = 0;
  if (mode == ClipDepth::Mode::Near) {
    // Alg. 8.9 with p.depth = C.z: w at the plane from the fragments in front of it.
    for (; i < n && depthOf(f[i]) <= zc; ++i) {
      const uint32_t o = operandOf(p, f[i]);
      if (o != kTrimNoOperand) w[o] += frontFacing(f[i]) ? 1 : -1;
    }
  }
  bool inside = classify(p, w);
  uint64_t mask = collide ? insideMask(p, w) : 0;
  if (trace) {
    trace->w.push_back(w);
    trace->inside.push_back(collide ? std::popcount(mask) >= 2 : inside);
    trace->fragment.push_back(UINT32_MAX);
  }
  bool found = false;
  if (collide && std::popcount(mask) >= 2) {
    r.pick = kTrimPickCap;  // the overlap already holds where the walk starts
    r.pairs |= pairsOf(mask);
    found = true;
  } else if (!collide && mode == ClipDepth::Mode::Near && setup.clip.cap && inside && planeOnRay) {
    r.pick = kTrimPickCap;  // capping: the plane's point is interior (Fig. 8.14)
    found = true;
  }
  // Fragments at exactly one depth (coplanar) are one crossing: the gaps between them have
  // no extent, so the state is classified only behind the last of them, and the pick is the
  // first operand fragment of the group in the reference order (lowest primitive id).
  int32_t groupFirst = -1;
  for (; i < n && (collide || !found); ++i) {
    if (mode == ClipDepth::Mode::Far && !(depthOf(f[i]) < zc)) break;
    const uint32_t o = operandOf(p, f[i]);
    if (o != kTrimNoOperand) {
      w[o] += frontFacing(f[i]) ? 1 : -1;
      if (groupFirst < 0) groupFirst = static_cast<int32_t>(i);
    }
    if (i + 1 < n && f[i + 1][0] == f[i][0]) continue;  // the group goes on
    const int32_t first = groupFirst;
    groupFirst = -1;
    if (first < 0) continue;  // no operand in the group
    if (collide) {
      mask = insideMask(p, w);
      if (std::popcount(mask) >= 2) {
        r.pairs |= pairsOf(mask);
        if (!found) {
          r.pick = f[first][2];
          r.pickIndex = first;
          found = true;
        }
      }
    } else {
      const bool now = classify(p, w);
      if (now != inside) {  // the boundary: its two sides classify differently
        r.pick = f[first][2];
        r.pickIndex = first;
        found = true;
      }
      inside = now;
    }
    if (trace) {
      trace->w.push_back(w);
      trace->inside.push_back(collide ? std::popcount(mask) >= 2 : inside);
      trace->fragment.push_back(i);
    }
  }
  // Far clipping: the walk reached the plane still inside, so the cap closes it.
  if (!collide && !found && mode == ClipDepth::Mode::Far && setup.clip.cap && inside && planeOnRay)
    r.pick = kTrimPickCap;
  if (collide && r.pairs) r.flags |= kTrimFlagCollide;
  return r;
}

std::array<float, 3> trimColor(const FragmentWords* f, uint32_t n, const TrimPixel& r, const TrimSetup& setup,
                               uint32_t x, uint32_t y, const glm::vec4& bg) {
  auto rgb = [](const FragmentWords& g) {
    return std::array<float, 3>{float(g[1] & 0xffu) / 255.0f, float((g[1] >> 8) & 0xffu) / 255.0f,
                                float((g[1] >> 16) & 0xffu) / 255.0f};
  };
  const TrimProgram& p = setup.program;
  if (p.mode == TrimMode::Collide) {
    // The nearest operand fragment the walk keeps, half red where the interiors overlap.
    std::array<float, 3> c{bg.r, bg.g, bg.b};
    const float zc = setup.clip.mode == ClipDepth::Mode::None ? 0.0f : clipDepthAt(setup.clip, x, y);
    for (uint32_t i = 0; i < n; ++i) {
      if (operandOf(p, f[i]) == kTrimNoOperand) continue;
      if (setup.clip.mode == ClipDepth::Mode::Near && depthOf(f[i]) <= zc) continue;
      if (setup.clip.mode == ClipDepth::Mode::Far && !(depthOf(f[i]) < zc)) break;
      c = rgb(f[i]);
      break;
    }
    if (r.flags & kTrimFlagCollide)
      for (int k = 0; k < 3; ++k) c[k] = 0.5f * c[k] + (k == 0 ? 0.5f : 0.0f);
    return c;
  }
  std::array<float, 3> base{bg.r, bg.g, bg.b};
  if (r.pick == kTrimPickCap)
    base = {setup.capColor.r, setup.capColor.g, setup.capColor.b};
  else if (r.pickIndex >= 0)
    base = rgb(f[r.pickIndex]);
  if (setup.ghost <= 0.0f) return base;
  // The trimmed-away surface in front of the shown one (kept by the clip), as a veil.
  const float zc = setup.clip.mode == ClipDepth::Mode::None ? 0.0f : clipDepthAt(setup.clip, x, y);
  const uint32_t end = r.pickIndex >= 0 ? static_cast<uint32_t>(r.pickIndex) : n;
  std::array<float, 3> c{0, 0, 0};
  float t = 1.0f;
  if (r.pick != kTrimPickCap || setup.clip.mode == ClipDepth::Mode::Far)
    for (uint32_t i = 0; i < end; ++i) {
      if (operandOf(p, f[i]) == kTrimNoOperand) continue;
      if (setup.clip.mode == ClipDepth::Mode::Near && depthOf(f[i]) <= zc) continue;
      if (setup.clip.mode == ClipDepth::Mode::Far && !(depthOf(f[i]) < zc)) break;
      const auto g = rgb(f[i]);
      for (int k = 0; k < 3; ++k) c[k] += t * setup.ghost * g[k];
      t *= 1.0f - setup.ghost;
    }
  for (int k = 0; k < 3; ++k) c[k] += t * base[k];
  return c;
}

TrimReference trimReferenceOf(const ReferenceFrame& ref, const TrimSetup& setup, const glm::vec4& background) {
  TrimReference t;
  t.width = ref.width;
  t.height = ref.height;
  const uint32_t pixels = ref.width * ref.height;
  t.pixels.resize(pixels);
  t.image.width = ref.width;
  t.image.height = ref.height;
  t.image.pixels.resize(size_t(pixels) * 4);
  uint64_t pairs = 0;
  for (uint32_t y = 0; y < ref.height; ++y)
    for (uint32_t x = 0; x < ref.width; ++x) {
      const uint32_t p = y * ref.width + x;
      const FragmentWords* f = ref.fragments.data() + ref.begin[p];
      const uint32_t n = ref.count(p);
      const TrimPixel r = trimPixel(f, n, setup, x, y);
      t.pixels[p] = r;
      t.shownPixels += r.pickIndex >= 0 && setup.program.mode != TrimMode::Collide ? 1 : 0;
      t.capPixels += r.pick == kTrimPickCap ? 1 : 0;
      t.openPixels += (r.flags & kTrimFlagOpen) ? 1 : 0;
      t.collidingPixels += (r.flags & kTrimFlagCollide) ? 1 : 0;
      pairs |= r.pairs;
      const auto c = trimColor(f, n, r, setup, x, y, background);
      uint8_t* px = &t.image.pixels[size_t(p) * 4];
      for (int k = 0; k < 3; ++k) px[k] = static_cast<uint8_t>(std::lround(std::clamp(c[k], 0.0f, 1.0f) * 255.0f));
      px[3] = 255;
    }
  const auto& objs = setup.program.operandObject;
  for (uint32_t a = 0; a < objs.size(); ++a)
    for (uint32_t b = a + 1; b < objs.size(); ++b)
      if (pairs >> collidePairIndex(a, b) & 1) t.collidingPairs.emplace_back(objs[a], objs[b]);
  return t;
}

}  // namespace strata::passes
