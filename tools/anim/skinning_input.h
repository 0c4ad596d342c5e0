// The GPU skinning pass's input from a fit (passes/skinning, engine/anim/SKINNING.md "GPU
// layout"): LBS bones as 3x4 rows, DQS bones as dual quaternions; pose-to-pose fits play
// sequentially (Q^t on pose t-1). Shared by `play` and `render`.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "anim/fitting.h"
#include "anim/skinning.h"
#include "scene/mesh.h"
#include "skinning/skinning_pass.h"

namespace strata::tools {

inline std::vector<float> flattenVec3(const std::vector<glm::vec3>& v) {
  std::vector<float> out;
  out.reserve(3 * v.size());
  for (const glm::vec3& p : v) out.insert(out.end(), {p.x, p.y, p.z});
  return out;
}

inline passes::SkinningInput skinningInputOf(const anim::SkinFit& fit, const Mesh& rest) {
  using namespace strata::anim;
  passes::SkinningInput in;
  in.model = fit.model == SkinModel::Lbs ? passes::SkinningModel::Lbs : passes::SkinningModel::Dqs;
  in.restPositions = flattenVec3(rest.positions);
  in.restNormals = flattenVec3(rest.normals);
  const GpuInfluences inf = packInfluences(fit.weights);
  in.bones = inf.bone;
  in.weights = inf.weight;
  in.boneCount = static_cast<uint32_t>(fit.boneCount());
  for (const BonePose& pose : fit.transforms) {
    const std::vector<float> f =
        fit.model == SkinModel::Lbs ? packBoneMatrices(pose) : packDualQuats(toDualQuats(pose));
    in.frames.insert(in.frames.end(), f.begin(), f.end());
  }
  in.sequential = fit.method == FitMethod::PoseToPose;
  return in;
}

}  // namespace strata::tools
