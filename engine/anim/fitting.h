// Transformation fitting of thesis 4.1.1: rest-pose fitting (the classic baseline: pose t
// from the rest pose, eq. 4.1-4.5) and pose-to-pose fitting (eq. 4.7-4.8: pose t from
// pose t-1), affine for LBS and rigid for DQS; reproduction of any pose from the rest pose
// by the recursion of eq. 4.9-4.11.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "anim/mesh_animation.h"
#include "anim/skinning.h"

namespace strata::anim {

enum class SkinModel { Lbs, Dqs };
enum class FitMethod { RestPose, PoseToPose };
/// LBS bone transforms: a free affine 3x4 per bone and pose (not a skeleton: scale, shear
/// and reflections are allowed), or rigid (rotation + translation, a skeleton any rig tool
/// imports). DQS bones are always rigid.
enum class TransformKind { Affine, Rigid };

const char* toString(SkinModel m);
const char* toString(FitMethod m);
const char* toString(TransformKind k);

struct FitOptions {
  SkinModel model = SkinModel::Lbs;
  FitMethod method = FitMethod::PoseToPose;
  /// LBS only. The library default stays affine (the thesis' 4.1.1 LBS fit); strata-anim
  /// defaults to rigid. Rigid LBS bones start from per-bone weighted Kabsch and are then
  /// refined on the LBS objective itself (rigidSweeps).
  TransformKind transformKind = TransformKind::Affine;
  /// Rigid LBS: sweeps of block coordinate descent over the bones after the Kabsch start
  /// (each bone's exact rigid minimiser of the LBS error with the others fixed, the
  /// transform step of SSDR, Le & Deng 2012); never raises the pose's error.
  int rigidSweeps = 4;
  /// Worker threads for per-pose work of rest-pose fits (0 = hardware concurrency).
  int threads = 0;
  /// Relative Tikhonov weight: every bone's unknowns are pulled toward a prior transform
  /// with weight `regularization` x (the bone's own mean normal-matrix diagonal). Keeps
  /// bones with few or coplanar/collinear vertices (rank-deficient normal equations)
  /// solvable and NaN-free, and changes well-determined bones by O(regularization).
  double regularization = 1e-9;
  /// Pose-to-pose only: true fits Q^t from the reproduced pose t-1 (closed loop, the
  /// default); false from the original pose t-1 (open loop, eq. 4.7 read literally), kept
  /// to measure how much the reproduction then drifts.
  bool closedLoop = true;
  /// Pose-to-pose LBS only (an extension, not in the thesis): after the greedy pass, this
  /// many forward sweeps of block coordinate descent on the whole sequence's error. Q^t
  /// moves every later pose, so each block step minimises sum_{s>=t} |x_j^s - v_j^s|^2
  /// over Q^t. With the later steps fixed x_j^s is affine in x_j^t, so the cost-to-go of
  /// each vertex is a quadratic x^T H_j^t x - 2 g_j^t . x, found by a backward recursion
  /// (H^t = I + N^T H^(t+1) N, g^t = v^t + N^T (g^(t+1) - H^(t+1) d) for the step x -> N x + d);
  /// the block step is then one linear least squares (12B unknowns). Each step is exact
  /// (with the Tikhonov term toward the current Q^t), so the total error never rises.
  int refineSweeps = 0;
  /// Pose-to-pose only (closed loop; an extension, not in the thesis): the drift bound
  /// beta (0 = off, the plain greedy chain). The rest-pose fit of the same model and
  /// weights is computed first; its reproduction y^t and per-pose error e_rest(t) are used
  /// while fitting. Each step fits Q^t(s) from the reproduced pose t-1 to the blended
  /// target (1 - s) y^t + s v^t with the smallest s in [0, 1] whose pose-t error is
  /// <= beta * e_rest(t) (s = 1 is the greedy step, the least error at pose t). Where even
  /// s = 1 exceeds the bound, pose t becomes an *anchor*: its transform is the rest-pose
  /// fit's M^t and the recursion of eq. 4.9-4.11 restarts there from the rest pose
  /// (SkinFit::anchors, part of the stored model: one flag per pose, the same 12B numbers
  /// per pose as a step). So every pose's error is <= beta * e_rest(t) by construction
  /// (beta >= 1), and the anchor count says how far p2p steps alone got.
  double driftBound = 1.0;
  /// DQS only: Levenberg-Marquardt iterations on the actual DQS objective after the
  /// per-bone Kabsch start (which ignores the blend), 6 parameters per bone (rotation about
  /// the bone's weighted centroid, translation), Jacobian by forward differences; a step
  /// is kept only when it lowers the pose's error. 0 = Kabsch only; -1 = automatic: 1 for
  /// rest-pose fits (on horse the 2nd and 3rd add < 0.1 %) and for drift-bounded p2p (more
  /// steps stay under the bound: anchors horse 47 -> 29 of 48, pcow 191 -> 91 of 204), 0
  /// for the plain greedy p2p chain (measured on samba and pcow: the greedy per-step gain
  /// raises the whole sequence's error there, on horse it lowers it).
  int dqsIterations = -1;
  /// Pose-to-pose with a drift bound: the rest-pose fit to bound against and anchor to
  /// (M^t per pose, e.g. the transforms of an alternating fit with the same weights and
  /// model). Empty: the rest-pose fit is computed (fitSkin with method RestPose).
  std::vector<BonePose> directTransforms;
  /// Called after each fitted pose with (poses done, pose count).
  std::function<void(int, int)> progress;
};

/// A fitted skinning representation. For FitMethod::RestPose transforms[t] are M^t (rest ->
/// pose t); for PoseToPose they are Q^t (pose t-1 -> pose t; Q^0 from the rest pose, the
/// thesis' Q^1). With SkinModel::Dqs every transform is rigid (rotation part orthonormal,
/// det +1) and is used as a dual quaternion.
struct SkinFit {
  SkinModel model = SkinModel::Lbs;
  FitMethod method = FitMethod::PoseToPose;
  TransformKind transformKind = TransformKind::Affine;  // LBS only (DQS is rigid)
  int rigidSweeps = 4;
  int threads = 0;
  /// Every bone transform is rigid (rigid LBS or DQS): exported as a skeleton.
  bool rigidBones() const { return model == SkinModel::Dqs || transformKind == TransformKind::Rigid; }
  Eigen::Matrix3Xd rest;  // reference pose (corrected in place by vertex corrections)
  SkinWeights weights;
  std::vector<BonePose> transforms;
  double regularization = 1e-9;
  bool closedLoop = true;
  int refineSweeps = 0;
  int dqsIterations = 0;  // resolved (never -1)
  double driftBound = 0;  // FitOptions::driftBound as used (0 for rest-pose fits, open loop)
  /// PoseToPose only, part of the model: anchors[t] != 0 means transforms[t] maps the rest
  /// pose (not pose t-1) to pose t, and the recursion restarts: T_j^t = sum_b w_bj Q_b^t.
  /// Empty (the default, and always without a drift bound): no anchors. Pose 0 is always
  /// from the rest pose and is not counted as an anchor.
  std::vector<char> anchors;
  /// Diagnostic of the drift bound (not needed to reproduce): per pose the blend s chosen
  /// (1 = greedy step, 0 = the step tracks the rest-pose fit, -1 = anchor). Empty when off.
  std::vector<double> driftBlend;

  bool isAnchor(int t) const {
    return t > 0 && static_cast<std::size_t>(t) < anchors.size() && anchors[static_cast<std::size_t>(t)] != 0;
  }
  /// For PoseToPose: transforms[t] is applied to the rest pose (pose 0 or an anchor).
  bool fromRest(int t) const { return method == FitMethod::RestPose || t == 0 || isAnchor(t); }
  int anchorCount() const {
    int c = 0;
    for (int t = 1; t < poseCount(); ++t) c += isAnchor(t) ? 1 : 0;
    return c;
  }

  int poseCount() const { return static_cast<int>(transforms.size()); }
  int boneCount() const { return weights.boneCount; }
};

/// Weighted affine fit of all bones at once: argmin_M sum_j |sum_b w_bj M_b [s_j;1] - d_j|^2
/// + Tikhonov toward `prior` (identity when empty). Normal equations (4B x 4B, shared by
/// the three coordinates) solved by LDLT.
BonePose fitAffineBones(const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target, const SkinWeights& w,
                        double regularization, const BonePose& prior = {});
/// Per bone rigid fit by weighted Kabsch (SVD of the weighted cross-covariance, weights
/// w_bj), reflections removed (det fixed to +1), a Tikhonov term toward `prior`'s rotation
/// so that degenerate (collinear, single-vertex, empty) bones stay determined.
BonePose fitRigidBones(const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target, const SkinWeights& w,
                       double regularization, const BonePose& prior = {});

/// Fits every pose of `targets` (the original poses). Pose-to-pose fitting is closed loop:
/// Q^t maps the *reproduced* pose t-1 to the original pose t, so reproduce() gives back
/// what was fitted. The plain chain (driftBound 0) still carries each pose's
/// non-representable residual forward and drifts above the rest-pose fit on real data
/// (SKINNING.md); with the drift bound (default) every pose's error is <= driftBound x the
/// rest-pose fit's error at that pose, using anchors where p2p steps cannot keep it.
SkinFit fitSkin(const Eigen::Matrix3Xd& rest, const std::vector<Eigen::Matrix3Xd>& targets, const SkinWeights& w,
                const FitOptions& options);
SkinFit fitSkin(const MeshAnimation& anim, const SkinWeights& w, const FitOptions& options);

/// Refits fit.transforms for the current fit.rest and fit.weights (used after weight
/// corrections).
void refitTransforms(SkinFit& fit, const std::vector<Eigen::Matrix3Xd>& targets,
                     const std::function<void(int, int)>& progress = {});

/// One pose's bone transform applied to a vertex by the fit's model: LBS blend (eq. 4.2) or
/// DLB (eq. 4.4) as an affine 3x4 (rigid for DQS).
Affine34 blendedTransform(const SkinFit& fit, const BonePose& bones, int vertex);

/// Calls f(t, T) for t = 0..k-1 with T[j] the per-vertex transform from the rest pose to
/// pose t: for RestPose the blend of M^t; for PoseToPose the recursion T_j^t =
/// (sum_b w_bj Q_b^t) T_j^(t-1) of eq. 4.9 (LBS) or O_j^t = DLB(Q^t) O_j^(t-1) of eq.
/// 4.10-4.11 (DQS, composed as unit dual quaternions, renormalised each step).
void forEachVertexTransform(const SkinFit& fit, const std::function<void(int, const std::vector<Affine34>&)>& f);

/// All poses reproduced from fit.rest through forEachVertexTransform.
std::vector<Eigen::Matrix3Xd> reproduce(const SkinFit& fit);

/// The same poses by applying the fitted transforms step by step (eq. 4.7-4.8 literally:
/// pose t skinned from pose t-1). Equal to reproduce() up to rounding; a check on eq. 4.9.
std::vector<Eigen::Matrix3Xd> reproduceSequential(const SkinFit& fit);

/// Improves rigid bones in place for the DQS objective sum_j |DLB(bones)_j(s_j) - d_j|^2
/// (see FitOptions::dqsIterations). Returns the final squared error.
double refineDqsBones(const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target, const SkinWeights& w,
                      BonePose& bones, int iterations, double regularization);

/// Rigid LBS transform step: `sweeps` rounds of block coordinate descent over the bones on
/// sum_j |sum_b w_bj M_b s_j - d_j|^2 with every M_b rigid. Bone b's block is a weighted
/// Procrustes problem (weights w_bj^2, targets (d_j - sum_{c != b} w_cj M_c s_j) / w_bj),
/// solved exactly by Kabsch, so no step raises the error. Returns the final squared error.
double refineRigidLbsBones(const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target, const SkinWeights& w,
                           BonePose& bones, int sweeps);
/// Per bone the (vertex, weight) pairs with a non-zero weight.
using BoneMembers = std::vector<std::vector<std::pair<int, double>>>;
BoneMembers boneMembers(const SkinWeights& w);
/// The same with the members precomputed (shared by all poses of one weight set).
double refineRigidLbsBones(const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target, const SkinWeights& w,
                           BonePose& bones, int sweeps, const BoneMembers& members);

/// Applies one pose's bones to `source` by the fit's model (LBS or DQS).
Eigen::Matrix3Xd applyBones(const SkinFit& fit, const Eigen::Matrix3Xd& source, const BonePose& bones);

Affine34 compose(const Affine34& a, const Affine34& b);  // a after b
Affine34 identityAffine();

}  // namespace strata::anim
