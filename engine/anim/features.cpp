#include "anim/features.h"

#include "anim/deformation_gradient.h"
#include "anim/mesh_animation.h"
#include "anim/parallel.h"
#include "core/error.h"
#include "core/parameter_error.h"

namespace strata::anim {

FeatureSequence computeFeature(const MeshAnimation& anim, const FeatureOptions& o) {
  const int P = anim.poseCount();
  FeatureSequence out(static_cast<std::size_t>(P));
  const auto pose = [&](int p) -> const Eigen::Matrix3Xd& {
    if (p < 0) return anim.rest;
    return anim.poses[static_cast<std::size_t>(std::min(p, P - 1))];
  };
  ReferenceFrames restFrames;  // eq. 2.2's reference half, shared by all poses
  if (o.kind == FeatureKind::RotationAngle && o.reference == ReferencePose::Rest)
    restFrames = referenceFrames(anim.faces, anim.rest);
  parallelFor(P, o.threads, [&](int p) {
    Eigen::VectorXd f;
    switch (o.kind) {
      case FeatureKind::RotationAngle:
        f = o.reference == ReferencePose::Rest ? vertexRotationAngles(anim.faces, restFrames, pose(p))
                                               : vertexRotationAngles(anim.faces, pose(p - 1), pose(p));
        break;
      case FeatureKind::Velocity:
        f = (pose(p) - pose(p - 1)).colwise().norm().transpose();
        break;
      case FeatureKind::Acceleration:
        f = (pose(p + 1) - 2.0 * pose(p) + pose(p - 1)).colwise().norm().transpose();
        break;
    }
    for (Eigen::Index v = 0; v < f.size(); ++v)
      if (!std::isfinite(f[v])) f[v] = 0.0;  // inputs are validated finite; this keeps it so
    out[static_cast<std::size_t>(p)] = std::move(f);
  });
  return out;
}

Eigen::VectorXd meanFeature(const FeatureSequence& f) {
  if (f.empty()) throw InputError("mean feature", "no poses");
  Eigen::VectorXd m = Eigen::VectorXd::Zero(f.front().size());
  for (const auto& x : f) m += x;
  return m / static_cast<double>(f.size());
}

FeatureKind parseFeatureKind(const std::string& name) {
  if (name == "rotation") return FeatureKind::RotationAngle;
  if (name == "velocity") return FeatureKind::Velocity;
  if (name == "acceleration") return FeatureKind::Acceleration;
  throw ParameterError("feature", "unknown feature '" + name + "' (rotation, velocity, acceleration)");
}

const char* featureName(FeatureKind k) {
  switch (k) {
    case FeatureKind::RotationAngle:
      return "rotation";
    case FeatureKind::Velocity:
      return "velocity";
    case FeatureKind::Acceleration:
      return "acceleration";
  }
  return "?";
}

}  // namespace strata::anim
