// Self-trimmed surfaces (thesis ch. 8): the static classification rules of 8.1.1 and the
// per-pixel result every trim variant (buffer-based, peeling, two-pass) and the CPU
// reference produce, so that they can be compared exactly. shaders/include/trim_rules.glsl
// is the GLSL side of the same definitions; keep the two in step.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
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
constexpr uint32_t kTrimFlagOpen = 1u;        // the walk ended with w != 0: open surface / lost fragments
constexpr uint32_t kTrimFlagOverflow = 2u;    // the capture could not hold the pixel: result not trusted
constexpr uint32_t kTrimFlagUnresolved = 4u;  // peeling bound reached before the pixel found its answer

constexpr uint32_t kTrimFlagCollide = 8u;  // collide: two objects' interiors overlap on the ray

// ---- Additions (trim helper): CSG expressions, the compiled per-pixel program and the
// clipping plane in screen space, shared by the GPU effects' parameters and the CPU
// reference (passes/trim/trim_reference.h) as input data; neither shares the other's walk.

/// A CSG expression over scene objects (thesis 5.1.3, 8.1.2). An operator has two or more
/// children: union and intersection are n-ary, difference is the first child minus all the
/// others. A leaf names a scene object (index into Scene::objects), classified by its rule.
struct CsgExpr {
  enum class Op : uint32_t { Object = 0, Union = 1, Intersection = 2, Difference = 3 };
  Op op = Op::Object;
  uint32_t object = 0;
  std::vector<CsgExpr> children;
};

constexpr uint32_t kTrimMaxOperands = 16;    // CSG operands (objects named in the expression)
constexpr uint32_t kTrimMaxProgram = 64;     // postfix instructions
constexpr uint32_t kTrimMaxStack = 32;       // expression depth
constexpr uint32_t kCollideMaxObjects = 11;  // 55 object pairs fit the pixel's 64 pair bits
constexpr uint32_t kTrimNoOperand = 0xffffffffu;

/// What the walk evaluates: Trim, one operand = the whole scene (w summed over every
/// object, the scene's rule); Csg, one operand per object of the expression (its own w and
/// rule; objects outside the expression are ignored); Collide, one operand per object,
/// colliding where two or more are interior at once.
enum class TrimMode : uint32_t { Trim = 0, Csg = 1, Collide = 2 };

/// Postfix code: op << 24 | arity << 16 | operand (Op::Object pushes operand's in/out).
constexpr uint32_t trimInstruction(CsgExpr::Op op, uint32_t arity, uint32_t operand) {
  return (static_cast<uint32_t>(op) << 24) | (arity << 16) | operand;
}

struct TrimProgram {
  TrimMode mode = TrimMode::Trim;
  std::vector<uint32_t> operandOfObject;  // per scene object: its operand, or kTrimNoOperand
  std::vector<TrimRule> operandRule;      // per operand
  std::vector<uint32_t> operandObject;    // per operand: the object (Csg, Collide), 0 for Trim
  std::vector<uint32_t> code;             // postfix over operands (one Object push for Trim)
};

/// The clip plane in window space. Planes stay planes under the perspective divide, so the
/// plane's depth at pixel centre (x + 0.5, y + 0.5) is the affine zc = a*x' + b*y' + c
/// (float, no fused multiply-add: both sides compute it the same way, bit for bit).
/// Near: the part of the ray in front of the plane is cut (kept: depth > zc); Far: the part
/// behind it (kept: depth < zc). A plane through the eye is refused (every ray would lie on
/// one side of it, with no depth to start the walk at).
struct ClipDepth {
  enum class Mode : uint32_t { None = 0, Near = 1, Far = 2 };
  Mode mode = Mode::None;
  float a = 0.0f, b = 0.0f, c = 0.0f;
  bool cap = false;
};

/// Unpacks (point, normal) with the frame's view-projection (Vulkan clip space, depth in
/// [0, 1]) into window-space coefficients for a width x height viewport. Throws
/// InputError(source, ...) for a zero normal or a plane through the eye.
ClipDepth clipDepthOf(const ClipPlane& plane, const glm::mat4& viewProj, uint32_t width, uint32_t height,
                      const std::string& source);
/// zc at pixel (x, y), as the GPU computes it (precise: no contraction).
float clipDepthAt(const ClipDepth& d, uint32_t x, uint32_t y);

}  // namespace strata
