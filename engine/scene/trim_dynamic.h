// Dynamic trim rules (thesis 8.1.1 "Dynamic Rules", 8.1.2 "Rendering using Dynamic Rules"):
// the interior of a deforming self-crossing surface classified from the point index in the
// current frame S_t, the point index in the reference frame S_r (the first frame of the
// current sequence of concurrent disjoint deformations) and the point's classification in
// S_r. Every trim variant (GPU effect shaders/include/trim_dynamic.glsl, the CPU reference
// passes/trim/dyn_reference.*) uses these definitions; the GLSL copy is in
// shaders/include/trim_dynamic.glsl (keep both in step).
#pragma once

#include <cstdint>
#include <string>

#include "core/error.h"
#include "scene/trim.h"

namespace strata {

enum class DynamicRule : uint32_t {
  ConstructiveOr = 0,      // additive: i' = i OR (w != w')
  ConstructiveAnd = 1,     // intersection: i' = i AND (w != w')
  ConstructiveAndNot = 2,  // subtractive: i' = i AND NOT (w != w')
  Confluent = 3,           // w' > w: in, w' < w: out, equal: keep i
  Homogeneous = 4,         // confluent, and deformations that break component homogeneity are reported
};

/// The dynamic rule at a point: wc = w(p, S_t), wr = w(p, S_r), inRef = i(p, S_r).
constexpr bool dynamicRuleInside(int wc, int wr, bool inRef, DynamicRule rule) {
  const bool changed = wc != wr;  // the point lies in a volume the deformation created
  switch (rule) {
    case DynamicRule::ConstructiveOr:
      return inRef || changed;
    case DynamicRule::ConstructiveAnd:
      return inRef && changed;
    case DynamicRule::ConstructiveAndNot:
      return inRef && !changed;
    case DynamicRule::Confluent:
    case DynamicRule::Homogeneous:
      // i(p,S') = i(p,S) if w unchanged, else ceil((w' - w)/2) % 2: 1 where the index rose,
      // 0 where it fell (a point is crossed at most once per sequence, so |w' - w| = 1).
      return changed ? wc > wr : inRef;
  }
  return false;
}

inline const char* dynamicRuleName(DynamicRule r) {
  switch (r) {
    case DynamicRule::ConstructiveOr:
      return "constructive-or";
    case DynamicRule::ConstructiveAnd:
      return "constructive-and";
    case DynamicRule::ConstructiveAndNot:
      return "constructive-andnot";
    case DynamicRule::Confluent:
      return "confluent";
    case DynamicRule::Homogeneous:
      return "homogeneous";
  }
  return "?";
}

/// "constructive-or" (also "constructive"), "constructive-and", "constructive-andnot",
/// "confluent", "homogeneous"; `source` names where the name came from.
inline DynamicRule dynamicRuleFromName(const std::string& name, const std::string& source) {
  if (name == "constructive-or" || name == "constructive") return DynamicRule::ConstructiveOr;
  if (name == "constructive-and") return DynamicRule::ConstructiveAnd;
  if (name == "constructive-andnot") return DynamicRule::ConstructiveAndNot;
  if (name == "confluent") return DynamicRule::Confluent;
  if (name == "homogeneous") return DynamicRule::Homogeneous;
  throw InputError(source, "unknown dynamic trim rule '" + name +
                               "' (constructive-or, constructive-and, constructive-andnot, confluent, homogeneous)");
}

/// frame.class of a primitive (8.1.2): drawn from S_r only, from S_t only, or unmoved (its
/// vertices bit for bit equal in both, drawn once).
constexpr uint32_t kFrameClassReference = 0u;
constexpr uint32_t kFrameClassCurrent = 1u;
constexpr uint32_t kFrameClassBoth = 2u;

/// Reference-frame partitioning characterisation: 4 x 32 bits per pixel, bit k the class of
/// the reference gap behind k reference depth groups (bit 0: in front of all of them), so
/// a pixel holds at most kDynMaxReferenceGroups groups; more are flagged and counted.
constexpr uint32_t kDynBitWords = 4;
constexpr uint32_t kDynMaxReferenceGroups = kDynBitWords * 32 - 1;
constexpr uint32_t kDynCountInvalid = 0xffffffffu;  // no trusted bit vector at this pixel

/// Pick flag of the homogeneous confluent rule: a deformation that breaks component
/// homogeneity (the class changes where no current surface passes, or a trimmed-off part
/// was moved) crosses this pixel.
constexpr uint32_t kTrimFlagViolation = 16u;

}  // namespace strata
