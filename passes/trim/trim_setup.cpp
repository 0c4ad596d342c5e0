#include "trim/trim_setup.h"

#include <cstring>

#include "common/scene_gpu.h"

namespace strata::passes {

TrimSetup trimSetupFor(const Scene& scene, const SceneGpu& gpu, TrimMode mode, std::optional<TrimRule> rule,
                       std::optional<ClipPlane> clip, float ghost) {
  TrimSetup s;
  s.program = trimProgramOf(scene, mode, rule);
  const std::optional<ClipPlane> plane = clip ? clip : scene.clip;
  if (plane && plane->normal != glm::vec3(0.0f))
    s.clip = clipDepthOf(*plane, gpu.viewProj(), gpu.width(), gpu.height(), scene.source);
  s.ghost = ghost;
  return s;
}

std::vector<uint32_t> packTrimParams(const TrimSetup& s) {
  const TrimProgram& p = s.program;
  std::vector<uint32_t> w(kTrimParamHeaderWords + kTrimMaxOperands + kTrimMaxProgram + p.operandOfObject.size(), 0u);
  auto f = [](float x) {
    uint32_t u;
    std::memcpy(&u, &x, 4);
    return u;
  };
  w[0] = static_cast<uint32_t>(p.mode);
  w[1] = static_cast<uint32_t>(p.operandRule.size());
  w[2] = static_cast<uint32_t>(p.code.size());
  w[3] = static_cast<uint32_t>(s.clip.mode);
  w[4] = s.clip.cap ? 1u : 0u;
  w[5] = f(s.clip.a);
  w[6] = f(s.clip.b);
  w[7] = f(s.clip.c);
  for (int i = 0; i < 4; ++i) w[8 + i] = f(s.capColor[i]);
  w[12] = f(s.ghost);
  w[13] = static_cast<uint32_t>(p.operandOfObject.size());
  for (size_t i = 0; i < p.operandRule.size() && i < kTrimMaxOperands; ++i)
    w[kTrimParamHeaderWords + i] = static_cast<uint32_t>(p.operandRule[i]);
  for (size_t i = 0; i < p.code.size() && i < kTrimMaxProgram; ++i)
    w[kTrimParamHeaderWords + kTrimMaxOperands + i] = p.code[i];
  for (size_t i = 0; i < p.operandOfObject.size(); ++i)
    w[kTrimParamHeaderWords + kTrimMaxOperands + kTrimMaxProgram + i] = p.operandOfObject[i];
  return w;
}

}  // namespace strata::passes
