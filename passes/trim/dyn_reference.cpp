#include "trim/dyn_reference.h"

#include <cstring>

namespace strata::passes {

namespace {

enum class Origin { Reference, Current, Both, None };

struct Entry {
  uint32_t depthBits;
  float depth;
  uint32_t primitive;
  int sign;
  Origin origin;
  uint32_t surface;
};

bool combine(const DynTrimSetup& s, bool a, bool b) {
  switch (s.csg) {
    case DynCsg::None:
      return a;
    case DynCsg::Union:
      return a || b;
    case DynCsg::Intersection:
      return a && b;
    case DynCsg::Difference:
      return a && !b;
  }
  return a;
}

}  // namespace

DynTrimReference::DynTrimReference(uint32_t width, uint32_t height, const DynTrimSetup& setup)
    : width_(width), height_(height), setup_(setup) {
  for (uint32_t s = 0; s < setup.surfaces; ++s) {
    kept_.emplace_back(size_t(width) * height);
    valid_.emplace_back(size_t(width) * height, false);
  }
}

std::vector<TrimPixel> DynTrimReference::frame(const ReferenceFrame& ref, const std::vector<bool>& moved,
                                               DynFrameKind kind, std::vector<DynTrace>* traces) {
  if (ref.width != width_ || ref.height != height_) throw Error("DynTrimReference: frame size changed");
  const uint32_t S = setup_.surfaces;
  const uint32_t tris[2] = {setup_.triangles, setup_.triangles2};
  const uint32_t bases[2][2] = {{setup_.primitiveBase[0], setup_.primitiveBase[1]},
                                {setup_.primitiveBase2[0], setup_.primitiveBase2[1]}};
  if (moved.size() != size_t(setup_.triangles) + (S > 1 ? setup_.triangles2 : 0))
    throw Error("DynTrimReference: one frame class per triangle expected");
  const uint32_t pixels = width_ * height_;
  std::vector<TrimPixel> out(pixels);
  if (traces) traces->assign(pixels, {});
  violations = 0;
  const bool homogeneous = setup_.rule == DynamicRule::Homogeneous;
  const bool keep = kind != DynFrameKind::Follow;
  std::vector<Entry> list;
  for (uint32_t p = 0; p < pixels; ++p) {
    const uint32_t x = p % width_, y = p / width_;
    // frame.class of each fragment (8.1.2); the reference copy of an unmoved triangle is S_t's.
    list.clear();
    for (uint32_t i = ref.begin[p]; i < ref.begin[p + 1]; ++i) {
      const FragmentWords& f = ref.fragments[i];
      const uint32_t object = f[3] >> 8, surface = object / 2, copy = object % 2;
      Entry e{f[0], 0.0f, f[2], (f[3] & 1u) ? 1 : -1, Origin::None, surface};
      std::memcpy(&e.depth, &f[0], 4);
      if (surface < S) {
        const uint32_t tri = f[2] - 1 - bases[surface][copy];
        if (tri < tris[surface]) {
          const bool m = moved[(surface ? setup_.triangles : 0) + tri];
          if (copy == 0)
            e.origin = m ? Origin::Current : Origin::Both;
          else if (m)
            e.origin = Origin::Reference;
        }
      }
      if (e.origin != Origin::None) list.push_back(e);
    }
    TrimPixel& r = out[p];
    bool trusted = true;
    for (uint32_t s = 0; s < S; ++s) trusted = trusted && (kind == DynFrameKind::First || valid_[s][p]);
    auto refClass = [&](uint32_t s, size_t k, int wr) -> bool {
      if (kind == DynFrameKind::First) return staticRuleInside(wr, setup_.firstRule);
      const std::vector<bool>& bits = kept_[s][p];
      if (k >= bits.size()) {
        trusted = false;
        return false;
      }
      return bits[k];
    };
    // Per surface: w(p, S_t), w(p, S_r), reference groups passed, i(p, S_r), i(p, S_t).
    int wc[2] = {0, 0}, wr[2] = {0, 0}, sumC[2] = {0, 0}, sumR[2] = {0, 0};
    size_t refGroups[2] = {0, 0};
    bool inRef[2], inCur[2];
    std::vector<bool> classes[2];  // this frame's S_t gap classes per surface
    for (uint32_t s = 0; s < 2; ++s) {
      inRef[s] = s < S ? refClass(s, 0, 0) : false;
      inCur[s] = dynamicRuleInside(0, 0, inRef[s], setup_.rule);
      classes[s] = {inCur[s]};
    }
    bool inAll = combine(setup_, inCur[0], inCur[1]);
    DynTrace* tr = traces ? &(*traces)[p] : nullptr;
    auto trace = [&](bool behindCurrent) {
      if (!tr) return;
      tr->wc.push_back(wc[0]);
      tr->wr.push_back(wr[0]);
      tr->inRef.push_back(inRef[0]);
      tr->inCur.push_back(S > 1 ? inAll : inCur[0]);
      tr->behindCurrent.push_back(behindCurrent);
    };
    trace(false);
    const ClipDepth::Mode mode = setup_.clip.mode;
    const float zc = mode == ClipDepth::Mode::None ? 0.0f : clipDepthAt(setup_.clip, x, y);
    const bool planeOnRay = mode != ClipDepth::Mode::None && zc >= 0.0f && zc <= 1.0f;
    bool found = false, planeSeen = mode == ClipDepth::Mode::None;
    auto capAtPlane = [&] {
      planeSeen = true;
      if (setup_.clip.cap && inAll && planeOnRay && !found) {
        r.pick = kTrimPickCap;
        found = true;
      }
    };
    for (size_t i = 0; i < list.size();) {
      size_t j = i;
      while (j < list.size() && list[j].depthBits == list[i].depthBits) ++j;
      const float depth = list[i].depth;
      if (!planeSeen &&
          ((mode == ClipDepth::Mode::Near && depth > zc) || (mode == ClipDepth::Mode::Far && depth >= zc)))
        capAtPlane();
      bool current[2] = {false, false}, reference[2] = {false, false}, referenceOnly[2] = {false, false};
      int firstCurrent = -1;
      for (size_t k = i; k < j; ++k) {
        const Entry& e = list[k];
        const uint32_t s = e.surface;
        if (e.origin != Origin::Current) {
          wr[s] += e.sign;
          sumR[s] += e.sign;
          reference[s] = true;
          referenceOnly[s] = referenceOnly[s] || e.origin == Origin::Reference;
        }
        if (e.origin != Origin::Reference) {
          wc[s] += e.sign;
          sumC[s] += e.sign;
          current[s] = true;
          if (firstCurrent < 0) firstCurrent = static_cast<int>(k);
        }
      }
      const bool allBefore = inAll;
      for (uint32_t s = 0; s < S; ++s) {
        if (!current[s] && !reference[s]) continue;
        const bool classBefore = inCur[s];
        if (reference[s]) {
          const bool refBefore = inRef[s];
          ++refGroups[s];
          inRef[s] = refClass(s, refGroups[s], wr[s]);
          if (homogeneous && referenceOnly[s] && refBefore == inRef[s]) r.flags |= kTrimFlagViolation;
        }
        inCur[s] = dynamicRuleInside(wc[s], wr[s], inRef[s], setup_.rule);
        if (current[s])
          classes[s].push_back(inCur[s]);
        else if (homogeneous && inCur[s] != classBefore)
          r.flags |= kTrimFlagViolation;
      }
      inAll = combine(setup_, inCur[0], inCur[1]);
      const bool behindNear = mode != ClipDepth::Mode::Near || depth > zc;
      const bool beforeFar = mode != ClipDepth::Mode::Far || depth < zc;
      if (firstCurrent >= 0 && !found && behindNear && beforeFar && inAll != allBefore) {
        r.pick = list[firstCurrent].primitive;
        for (uint32_t q = ref.begin[p]; q < ref.begin[p + 1]; ++q)
          if (ref.fragments[q][2] == r.pick) r.pickIndex = static_cast<int32_t>(q - ref.begin[p]);
        found = true;
      }
      trace(firstCurrent >= 0);
      i = j;
    }
    if (!planeSeen) capAtPlane();
    for (uint32_t s = 0; s < S; ++s) {
      if (kind != DynFrameKind::First && refGroups[s] + 1 != kept_[s][p].size()) trusted = false;
      if (sumC[s] != 0 || sumR[s] != 0) r.flags |= kTrimFlagOpen;
    }
    if (!trusted) r.flags |= kTrimFlagOverflow;
    if (r.flags & kTrimFlagViolation) ++violations;
    if (keep)
      for (uint32_t s = 0; s < S; ++s) {
        const bool ok = trusted && classes[s].size() <= kDynMaxReferenceGroups + 1;
        valid_[s][p] = ok;
        kept_[s][p] = ok ? classes[s] : std::vector<bool>{};
      }
  }
  return out;
}

}  // namespace strata::passes
