// Alternating optimisation of a rest-pose skin (weights <-> transforms), with sound bones.
// Thesis 4.1.2 corrects the weights once after the transforms; here the two halves are
// iterated to convergence (the SSDR scheme of Le & Deng 2012, with the thesis' exact
// convex weight solver of eq. 4.13-4.15 and at most 4 influences), and bones that end up
// degenerate (too few vertices) or redundant (a near-duplicate of another bone's motion)
// are re-initialised by splitting the worst-fitting bone. One machinery for LBS (affine
// or rigid bones) and DQS; pose-to-pose fits reuse its weights (SKINNING.md).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "anim/fitting.h"

namespace strata::anim {

struct AlternatingOptions {
  SkinModel model = SkinModel::Lbs;
  TransformKind transformKind = TransformKind::Rigid;  // LBS only
  /// Outer iterations (one transform step + one weight step each); 0 = only the initial fit.
  int maxIterations = 30;
  /// Stop when the relative decrease of the squared error over one iteration,
  /// (E_{i-1} - E_i) / E_{i-1}, falls below this.
  double tolerance = 1e-2;
  int threads = 0;  // 0 = hardware concurrency
  /// Candidate bones per vertex in the weight step: the vertex's current bones plus the
  /// bones whose own rigid motion predicts its trajectory best, up to this many (<= 8).
  int candidates = 6;
  /// Rigid LBS: block-coordinate sweeps over the bones per transform step.
  int rigidSweeps = 1;
  /// DQS: Levenberg-Marquardt iterations per transform step.
  int dqsIterations = 1;
  /// Sound bones: a bone dominating fewer vertices than this is degenerate (0 = automatic:
  /// max(4, V / (20 B))).
  int minBoneVertices = 0;
  /// Two bones are redundant when their motions differ by less than this fraction of the
  /// rest pose's bounding radius (RMS over poses, over the bones' vertices).
  double duplicateTolerance = 2e-3;
  /// Re-initialisations allowed in one fit (each splits the worst-fitting bone).
  int maxReinitialisations = 64;
  /// After the alternation, make every bone sound: split-and-refit each unsound bone
  /// (kept only if the error does not rise), else remove it (fitAlternating).
  bool finishSoundBones = true;
  /// Alternation iterations that re-fit a split (or a removal) in the finishing phase.
  int finishIterations = 3;
  /// Further iterations (main-loop stopping rule) for the best sound split while its error
  /// is still above the error before it.
  int finishMaxIterations = 15;
  /// Poses sampled to rank a vertex's candidate bones (all when fewer).
  int samplePoses = 8;
  /// Called after the initial fit (iteration 0) and after every iteration.
  std::function<void(int iteration, double erms, double seconds, const std::string& note)> progress;
};

struct AlternatingReport {
  /// E_RMS (strata's units, rest-pose bounding sphere) after the initial fit and after each
  /// iteration: erms[0] initial, erms[i] after iteration i.
  std::vector<double> erms;
  int iterations = 0;
  bool converged = false;  // the tolerance was met (else maxIterations ran out)
  int reinitialised = 0;   // bones re-initialised by splitting
  int rolledBack = 0;      // re-initialisations undone because the error rose
  /// Bones still degenerate or redundant at the end (0 unless finishSoundBones is off or
  /// the re-initialisation cap was hit).
  int degenerateLeft = 0;
  int removed = 0;  // unsound bones removed by the finishing phase (no sound split found)
  int bones = 0;    // bone count of the returned fit (initial count minus `removed`)
  /// Entries of `erms` after the iterations: one per finishing step (a kept split or a
  /// removal), so erms.size() == iterations + 1 + finishSteps.
  int finishSteps = 0;
  /// E_RMS at the end of the alternation, before the sound-bone finishing phase.
  double errBeforeFinish = 0;
  std::vector<std::string> events;
};

/// Fits a RestPose skin of `rest` to `targets` starting from `initial` weights (e.g.
/// weightsFromSegments), alternating transforms and weights. Every iteration's transform
/// step and weight step are exact block minimisations (rigid LBS: bone-wise Procrustes;
/// affine LBS: the all-bones linear least squares; DQS: LM steps kept only when they
/// lower the error; weights: per vertex the best convex weights with at most 4 non-zeros
/// among its candidates, kept only when they lower that vertex's error), so the error
/// never rises between iterations except across a re-initialisation, which is undone if
/// the iteration after it ends above the error before it. Then the sound-bone finishing
/// phase (AlternatingOptions::finishSoundBones) leaves no unsound bone: split-and-refit
/// steps kept only when the error does not rise, else the bone's removal (report.removed,
/// report.bones) with a grow-back split kept when it does not raise the error.
SkinFit fitAlternating(const Eigen::Matrix3Xd& rest, const std::vector<Eigen::Matrix3Xd>& targets,
                       const SkinWeights& initial, const AlternatingOptions& options,
                       AlternatingReport* report = nullptr);

/// Indices of the degenerate (too few dominated vertices) and redundant (near-duplicate
/// motion of a larger bone) bones of a rest-pose fit, as fitAlternating judges them.
std::vector<int> unsoundBones(const SkinFit& fit, int minBoneVertices, double duplicateTolerance);

/// Best convex weights with at most kMaxInfluences non-zeros of the m <= 8 unknowns of
/// min x^T G x - 2 h^T x (x >= 0, sum x = 1): every support of size <= 4 is solved
/// (sum-to-one by a Lagrange multiplier, the KKT form of eq. 4.15's substitution) and the
/// best feasible one kept: the exact optimum of the sparse problem. Returns the objective.
double solveSparseConvexWeights(const Eigen::MatrixXd& g, const Eigen::VectorXd& h, Eigen::VectorXd& x);

}  // namespace strata::anim
