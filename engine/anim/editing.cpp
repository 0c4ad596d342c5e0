#include "anim/editing.h"

#include "core/error.h"

namespace strata::anim {

void editPose(SkinFit& fit, int e, const Eigen::Matrix3Xd& edited) {
  if (e < 0 || e >= fit.poseCount())
    throw InputError("pose edit",
                     "pose " + std::to_string(e) + " is outside 0.." + std::to_string(fit.poseCount() - 1));
  if (edited.cols() != fit.rest.cols() || !edited.allFinite())
    throw InputError("pose edit", "edited pose must have " + std::to_string(fit.rest.cols()) +
                                      " finite vertices, got " + std::to_string(edited.cols()));
  Eigen::Matrix3Xd source = fit.rest;
  if (fit.method == FitMethod::PoseToPose) {
    // Reproduced pose e-1 = T_j^(e-1,0) v_j (eq. 4.18's right factor).
    // An anchor (SkinFit::anchors) restarts the chain from the rest pose.
    for (int t = 0; t < e; ++t)
      source = applyBones(fit, fit.fromRest(t) ? fit.rest : source, fit.transforms[static_cast<std::size_t>(t)]);
    if (fit.fromRest(e)) source = fit.rest;
  }
  const BonePose prior = fit.transforms[static_cast<std::size_t>(e)];
  BonePose q = fit.model == SkinModel::Lbs ? fitAffineBones(source, edited, fit.weights, fit.regularization, prior)
                                           : fitRigidBones(source, edited, fit.weights, fit.regularization, prior);
  if (fit.model == SkinModel::Dqs)
    refineDqsBones(source, edited, fit.weights, q, fit.dqsIterations, fit.regularization);
  fit.transforms[static_cast<std::size_t>(e)] = std::move(q);
}

void editRestPose(SkinFit& fit, const Eigen::Matrix3Xd& newRest) {
  if (newRest.cols() != fit.rest.cols() || !newRest.allFinite())
    throw InputError("rest-pose edit", "new rest pose must have " + std::to_string(fit.rest.cols()) +
                                           " finite vertices, got " + std::to_string(newRest.cols()));
  fit.rest = newRest;
}

Affine34 composedRange(const SkinFit& fit, int vertex, int t0, int t1) {
  Affine34 m = identityAffine();
  for (int t = t0; t <= t1; ++t) {
    const Affine34 b = blendMatrix(fit.weights, vertex, fit.transforms[static_cast<std::size_t>(t)]);
    m = fit.isAnchor(t) && t > t0 ? b : compose(b, m);  // an anchor inside the range restarts it
  }
  return m;
}

}  // namespace strata::anim
