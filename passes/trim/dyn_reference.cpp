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
};

}  // namespace

DynTrimReference::DynTrimReference(uint32_t width, uint32_t height, const DynTrimSetup& setup)
    : width_(width), height_(height), setup_(setup), kept_(size_t(width) * height), valid_(size_t(width) * height) {}

std::vector<TrimPixel> DynTrimReference::frame(const ReferenceFrame& ref, const std::vector<bool>& moved,
                                               DynFrameKind kind, std::vector<DynTrace>* traces) {
  if (ref.width != width_ || ref.height != height_) throw Error("DynTrimReference: frame size changed");
  if (moved.size() != setup_.triangles) throw Error("DynTrimReference: one frame class per triangle expected");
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
      const uint32_t object = f[3] >> 8;
      Entry e{f[0], 0.0f, f[2], (f[3] & 1u) ? 1 : -1, Origin::None};
      std::memcpy(&e.depth, &f[0], 4);
      if (object <= 1) {
        const uint32_t tri = f[2] - 1 - setup_.primitiveBase[object];
        if (tri < setup_.triangles) {
          if (object == 0)
            e.origin = moved[tri] ? Origin::Current : Origin::Both;
          else if (moved[tri])
            e.origin = Origin::Reference;
        }
      }
      if (e.origin != Origin::None) list.push_back(e);
    }
    TrimPixel& r = out[p];
    const std::vector<bool>& bits = kept_[p];
    bool trusted = kind == DynFrameKind::First || valid_[p];
    auto refClass = [&](size_t k, int wr) -> bool {
      if (kind == DynFrameKind::First) return staticRuleInside(wr, setup_.firstRule);
      if (k >= bits.size()) {
        trusted = false;
        return false;
      }
      return bits[k];
    };
    // Gap 0: in front of everything.
    int wc = 0, wr = 0;
    size_t refGroups = 0;
    bool inRef = refClass(0, 0);
    bool inCur = dynamicRuleInside(wc, wr, inRef, setup_.rule);
    std::vector<bool> classes{inCur};  // of this frame's S_t gaps (kept on First / Reference frames)
    DynTrace* tr = traces ? &(*traces)[p] : nullptr;
    auto trace = [&](bool behindCurrent) {
      if (!tr) return;
      tr->wc.push_back(wc);
      tr->wr.push_back(wr);
      tr->inRef.push_back(inRef);
      tr->inCur.push_back(inCur);
      tr->behindCurrent.push_back(behindCurrent);
    };
    trace(false);
    const ClipDepth::Mode mode = setup_.clip.mode;
    const float zc = mode == ClipDepth::Mode::None ? 0.0f : clipDepthAt(setup_.clip, x, y);
    const bool planeOnRay = mode != ClipDepth::Mode::None && zc >= 0.0f && zc <= 1.0f;
    bool found = false, planeSeen = mode == ClipDepth::Mode::None;
    auto capAtPlane = [&] {
      planeSeen = true;
      if (setup_.clip.cap && inCur && planeOnRay && !found) {
        r.pick = kTrimPickCap;
        found = true;
      }
    };
    int sumC = 0, sumR = 0;
    for (size_t i = 0; i < list.size();) {
      size_t j = i;
      while (j < list.size() && list[j].depthBits == list[i].depthBits) ++j;
      const float depth = list[i].depth;
      if (!planeSeen &&
          ((mode == ClipDepth::Mode::Near && depth > zc) || (mode == ClipDepth::Mode::Far && depth >= zc)))
        capAtPlane();
      bool current = false, reference = false, referenceOnly = false;
      int firstCurrent = -1;
      for (size_t k = i; k < j; ++k) {
        const Entry& e = list[k];
        if (e.origin != Origin::Current) {
          wr += e.sign;
          sumR += e.sign;
          reference = true;
          referenceOnly = referenceOnly || e.origin == Origin::Reference;
        }
        if (e.origin != Origin::Reference) {
          wc += e.sign;
          sumC += e.sign;
          current = true;
          if (firstCurrent < 0) firstCurrent = static_cast<int>(k);
        }
      }
      const bool classBefore = inCur;
      if (reference) {
        const bool refBefore = inRef;
        ++refGroups;
        inRef = refClass(refGroups, wr);
        if (homogeneous && referenceOnly && refBefore == inRef)
          r.flags |= kTrimFlagViolation;  // trimmed-off part moved
      }
      inCur = dynamicRuleInside(wc, wr, inRef, setup_.rule);
      if (current) {
        classes.push_back(inCur);
        const bool behindNear = mode != ClipDepth::Mode::Near || depth > zc;
        const bool beforeFar = mode != ClipDepth::Mode::Far || depth < zc;
        if (!found && behindNear && beforeFar && inCur != classBefore) {
          r.pick = list[firstCurrent].primitive;
          // pickIndex: the index in the pixel's full sorted list
          for (uint32_t q = ref.begin[p]; q < ref.begin[p + 1]; ++q)
            if (ref.fragments[q][2] == r.pick) r.pickIndex = static_cast<int32_t>(q - ref.begin[p]);
          found = true;
        }
      } else if (homogeneous && inCur != classBefore) {
        r.flags |= kTrimFlagViolation;  // a class change on no current surface
      }
      trace(current);
      i = j;
    }
    if (!planeSeen) capAtPlane();
    if (kind != DynFrameKind::First && refGroups + 1 != bits.size()) trusted = false;
    if (sumC != 0 || sumR != 0) r.flags |= kTrimFlagOpen;
    if (!trusted) r.flags |= kTrimFlagOverflow;
    if (r.flags & kTrimFlagViolation) ++violations;
    if (keep) {
      const bool ok = trusted && classes.size() <= kDynMaxReferenceGroups + 1;
      valid_[p] = ok;
      kept_[p] = ok ? classes : std::vector<bool>{};
    }
  }
  return out;
}

}  // namespace strata::passes
