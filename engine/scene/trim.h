// Self-trimmed surfaces (thesis ch. 8): the static classification rules of 8.1.1 and the
// per-pixel result every trim variant (buffer-based, peeling, two-pass) and the CPU
// reference produce, so that they can be compared exactly. shaders/include/trim_rules.glsl
// is the GLSL side of the same definitions; keep the two in step.
#pragma once

#include <cstdint>
#include <string>

#include <glm/vec3.hpp>

#include "core/error.h"

namespace strata {

/// Static rules (8.1.1) on the point index w (sect. 2.1, 8.1.2: front-facing fragments in
/// front of the point count +1, back-facing ones -1).
enum class TrimRule : uint32_t {
  Parity = 0,    // interior where w is odd (orientation invariant)
  Positive = 1,  // interior where w >= 1
  Border = 2,    // alternating border: interior where ceil(w/2) mod 2 = 1
};

/// ceil(a / 2) for any sign of a, in integers.
constexpr int ceilHalf(int a) { return a >= 0 ? (a + 1) / 2 : -((-a) / 2); }

/// The static rule applied to the point index w: true = interior.
constexpr bool staticRuleInside(int w, TrimRule rule) {
  switch (rule) {
    case TrimRule::Parity:
      return (w & 1) != 0;  // two's complement: also right for negative w
    case TrimRule::Positive:
      return w >= 1;
    case TrimRule::Border:
      return (ceilHalf(w) & 1) != 0;
  }
  return false;
}

inline const char* trimRuleName(TrimRule rule) {
  switch (rule) {
    case TrimRule::Parity:
      return "parity";
    case TrimRule::Positive:
      return "positive";
    case TrimRule::Border:
      return "border";
  }
  return "?";
}

/// "parity", "positive", "border"; `source` names where the name came from in the message.
inline TrimRule trimRuleFromName(const std::string& name, const std::string& source) {
  if (name == "parity") return TrimRule::Parity;
  if (name == "positive") return TrimRule::Positive;
  if (name == "border") return TrimRule::Border;
  throw InputError(source, "unknown trim rule '" + name + "' (parity, positive, border)");
}

/// A clipping (or capping) plane: world-space point and normal; the half-space the normal
/// points into is cut away (the viewer looks into the solid through the plane).
struct ClipPlane {
  glm::vec3 point{0.0f};
  glm::vec3 normal{0.0f, 0.0f, 1.0f};
  bool cap = false;  // draw the plane where its point is interior (capping, Fig. 8.14)
};

/// Per-pixel result of a trim / CSG / clip evaluation (uvec2 per pixel on the GPU):
/// x = primitive id of the fragment shown (primitive ids are never 0), kTrimPickNone for
///     none (background), kTrimPickCap where the cap plane is shown;
/// y = flags below.
constexpr uint32_t kTrimPickNone = 0u;
constexpr uint32_t kTrimPickCap = 0xfffffffeu;
constexpr uint32_t kTrimFlagOpen = 1u;      // the walk ended with w != 0: open surface / lost fragments
constexpr uint32_t kTrimFlagOverflow = 2u;  // the capture could not hold the pixel: result not trusted
constexpr uint32_t kTrimFlagUnresolved = 4u;  // peeling bound reached before the pixel found its answer

}  // namespace strata
