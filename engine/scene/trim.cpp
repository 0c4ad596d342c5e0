#include "scene/trim.h"

#include <cmath>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/mat4x4.hpp>

#include "scene/scene.h"

namespace strata {

ClipDepth clipDepthOf(const ClipPlane& plane, const glm::mat4& viewProj, uint32_t width, uint32_t height,
                      const std::string& source) {
  const glm::dvec3 n(plane.normal);
  if (!(glm::length(n) > 0.0) || !std::isfinite(glm::length(n)))
    throw InputError(source, "clip: the plane's normal is zero (or not finite)");
  // The world plane n.(X - P) = 0 as a row vector L; in clip space L_c = L M^-1, so that
  // L_c . (M X) = L . X, and after the divide by w_c > 0 (points in front of the eye) the
  // sign is kept: L_c . (x_n, y_n, z_n, 1) > 0 on the side the normal points into (cut).
  const glm::dvec4 lw(n, -glm::dot(n, glm::dvec3(plane.point)));
  const glm::dmat4 m(viewProj);
  const glm::dvec4 lc = glm::transpose(glm::inverse(m)) * lw;
  const double scale = std::abs(lc.x) + std::abs(lc.y) + std::abs(lc.z) + std::abs(lc.w);
  if (!(std::abs(lc.z) > 1e-9 * scale))
    throw InputError(source, "clip: the plane passes through the eye (no depth to clip the rays at)");
  // x_n = 2 x' / W - 1, y_n = 2 y' / H - 1 (Vulkan: y down, depth = z_n): solve for z_n.
  ClipDepth d;
  d.a = static_cast<float>(-2.0 * lc.x / (double(width) * lc.z));
  d.b = static_cast<float>(-2.0 * lc.y / (double(height) * lc.z));
  d.c = static_cast<float>((lc.x + lc.y - lc.w) / lc.z);
  // Cut where lc.z (z - zc) > 0: behind the plane for lc.z > 0, in front of it otherwise.
  d.mode = lc.z > 0.0 ? ClipDepth::Mode::Far : ClipDepth::Mode::Near;
  d.cap = plane.cap;
  return d;
}

float clipDepthAt(const ClipDepth& d, uint32_t x, uint32_t y) {
  // Two products and two sums, each rounded to float, in this order (the GLSL side is
  // `precise`, so no fused multiply-add there either).
  volatile float ax = d.a * (static_cast<float>(x) + 0.5f);
  volatile float by = d.b * (static_cast<float>(y) + 0.5f);
  volatile float s = ax + by;
  return s + d.c;
}

namespace {
void compileCsg(const Scene& scene, const CsgExpr& e, TrimProgram& p, uint32_t depth, uint32_t& stack,
                uint32_t& maxStack) {
  if (depth > kTrimMaxStack) throw InputError(scene.source, "csg: the expression is nested too deeply");
  if (e.op == CsgExpr::Op::Object) {
    if (e.object >= scene.objects.size())
      throw InputError(scene.source, "csg: operand object " + std::to_string(e.object) + " does not exist");
    uint32_t& o = p.operandOfObject[e.object];
    if (o == kTrimNoOperand) {
      if (p.operandRule.size() >= kTrimMaxOperands)
        throw InputError(scene.source,
                         "csg: more than " + std::to_string(kTrimMaxOperands) + " distinct objects in the expression");
      o = static_cast<uint32_t>(p.operandRule.size());
      p.operandObject.push_back(e.object);
      p.operandRule.push_back(TrimRule::Parity);  // set by the caller
    }
    p.code.push_back(trimInstruction(CsgExpr::Op::Object, 0, o));
    maxStack = std::max(maxStack, ++stack);
    return;
  }
  if (e.children.size() < 2) throw InputError(scene.source, "csg: an operator needs at least two operands");
  for (const CsgExpr& c : e.children) compileCsg(scene, c, p, depth + 1, stack, maxStack);
  p.code.push_back(trimInstruction(e.op, static_cast<uint32_t>(e.children.size()), 0));
  stack -= static_cast<uint32_t>(e.children.size()) - 1;
  if (p.code.size() > kTrimMaxProgram)
    throw InputError(scene.source,
                     "csg: the expression compiles to more than " + std::to_string(kTrimMaxProgram) + " instructions");
}
}  // namespace

TrimProgram trimProgramOf(const Scene& scene, TrimMode mode, std::optional<TrimRule> rule) {
  TrimProgram p;
  p.mode = mode;
  const uint32_t objects = static_cast<uint32_t>(scene.objects.size());
  const TrimRule base = rule.value_or(scene.rule);
  switch (mode) {
    case TrimMode::Trim:
      p.operandOfObject.assign(objects, 0u);
      p.operandRule = {base};
      p.operandObject = {0u};
      p.code = {trimInstruction(CsgExpr::Op::Object, 0, 0)};
      break;
    case TrimMode::Csg: {
      if (!scene.csg) throw InputError(scene.source, "csg: the scene has no 'csg' expression");
      p.operandOfObject.assign(objects, kTrimNoOperand);
      uint32_t stack = 0, maxStack = 0;
      compileCsg(scene, *scene.csg, p, 0, stack, maxStack);
      if (maxStack > kTrimMaxStack)
        throw InputError(scene.source, "csg: the expression needs a stack of " + std::to_string(maxStack) +
                                           " operands, more than " + std::to_string(kTrimMaxStack));
      for (size_t o = 0; o < p.operandRule.size(); ++o)
        p.operandRule[o] = scene.objects[p.operandObject[o]].rule.value_or(base);
      break;
    }
    case TrimMode::Collide:
      if (objects > kCollideMaxObjects)
        throw InputError(scene.source, "collide: at most " + std::to_string(kCollideMaxObjects) +
                                           " objects (the scene has " + std::to_string(objects) + ")");
      for (uint32_t o = 0; o < objects; ++o) {
        p.operandOfObject.push_back(o);
        p.operandObject.push_back(o);
        p.operandRule.push_back(scene.objects[o].rule.value_or(base));
      }
      break;
  }
  return p;
}

Mesh flippedMesh(const Mesh& m) {
  Mesh f = m;
  for (size_t t = 0; t + 2 < f.indices.size(); t += 3) std::swap(f.indices[t + 1], f.indices[t + 2]);
  for (glm::vec3& n : f.normals) n = -n;
  return f;
}

void flipObject(Scene& scene, uint32_t object) {
  SceneObject& o = scene.objects.at(object);
  Mesh f = flippedMesh(scene.meshes.at(o.mesh));
  f.name += o.flip ? "" : "~flipped";
  scene.meshes.push_back(std::move(f));
  o.mesh = static_cast<uint32_t>(scene.meshes.size() - 1);
  o.flip = !o.flip;
}

}  // namespace strata
