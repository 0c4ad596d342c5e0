// Per-pose, per-vertex features that drive the pose partitioning (thesis 2.2.1, 3.2.5).
// Every feature has the same shape: one value per vertex per pose, so clustering,
// global segmentation and combination do not care which one they get.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace strata::anim {

struct MeshAnimation;

enum class FeatureKind {
  RotationAngle,  // theta_v from deformation gradients against the reference (2.2.1)
  Velocity,       // |x_p - x_{p-1}| (pose 0 against the rest pose)             (3.2.5)
  Acceleration,   // |x_{p+1} - 2 x_p + x_{p-1}| (ends use the rest pose / repeat the last pose)
};

enum class ReferencePose { Rest, Previous };  // the reference of the rotation angle (2.2)

struct FeatureOptions {
  FeatureKind kind = FeatureKind::RotationAngle;
  ReferencePose reference = ReferencePose::Rest;
  int threads = 0;  // 0: all cores
};

/// One V-vector per pose. Finite everywhere (degenerate faces are handled, see
/// deformation_gradient.h).
using FeatureSequence = std::vector<Eigen::VectorXd>;

FeatureSequence computeFeature(const MeshAnimation& anim, const FeatureOptions& options = {});

/// The numerical mean over the poses (the feature of a global segmentation, 3.2.5).
Eigen::VectorXd meanFeature(const FeatureSequence& f);

FeatureKind parseFeatureKind(const std::string& name);  // rotation | velocity | acceleration
const char* featureName(FeatureKind k);

}  // namespace strata::anim
