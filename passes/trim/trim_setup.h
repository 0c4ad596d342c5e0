// What a trim / CSG / collide effect is asked to compute for one frame (thesis ch. 8): the
// compiled per-pixel program of engine/scene/trim.h, the clipping plane in window space,
// the cap colour and the opacity of the trimmed-away surface. The GPU effects get it as the
// parameter words below; the CPU reference (trim_reference.h) reads the struct itself.
#pragma once

#include <optional>
#include <vector>

#include <glm/vec4.hpp>

#include "scene/scene.h"
#include "scene/trim.h"

namespace strata::passes {

class SceneGpu;

struct TrimSetup {
  TrimProgram program;
  ClipDepth clip;
  glm::vec4 capColor{0.95f, 0.75f, 0.25f, 1.0f};
  float ghost = 0.0f;  // > 0: the trimmed surface in front of the one shown, composited with this alpha
};

/// The setup for `scene` as uploaded in `gpu` (its size and camera): mode, an optional rule
/// override (vkbench --effect trim:RULE), the scene's clip plane unless `clip` replaces it
/// (a ClipPlane with normal 0 turns clipping off). Throws InputError naming the scene.
TrimSetup trimSetupFor(const Scene& scene, const SceneGpu& gpu, TrimMode mode, std::optional<TrimRule> rule = {},
                       std::optional<ClipPlane> clip = {}, float ghost = 0.0f);

/// The parameter words of shaders/include/trim_effect.glsl (binding 2 of the resolve set).
std::vector<uint32_t> packTrimParams(const TrimSetup& s);
constexpr uint32_t kTrimParamHeaderWords = 16;  // then 16 rules, 64 code words, operand per object

}  // namespace strata::passes
