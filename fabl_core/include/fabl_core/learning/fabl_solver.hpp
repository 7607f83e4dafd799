#pragma once
/// @file fabl_solver.hpp
/// Simultaneous feature and body-part learning: a linear multi-class model with two structured-sparsity
/// norms, fitted by the authors' iteratively reweighted least squares (IRLS).
///
/// Objective, for X [d x n] (one column per sample), one-hot Y [n x c], W [d x c], b [c]:
///   1/2 |X^T W + 1 b^T - Y|_F^2 + gamma_mod sum_i sum_m |w_{m,i}|_2 + gamma_joint sum_i sum_j |w_{j,i}|_2
///   (+ ridge/2 |W|_F^2, only when a ridge is set or both gammas are zero)
/// where w_{m,i} are class i's weights of feature modality m and w_{j,i} its weights of joint j in all
/// modalities. Each IRLS step solves per class (X X^T + gamma_joint D_joint + gamma_mod D_mod) w_i = X r_i
/// with D = 1/(|w_g| + epsilon) from the previous iterate; it majorises the objective, which therefore
/// never increases.
///
/// The paper writes the data term without the 1/2 (its IRLS weights are 1/(2|w_g|)): its lambda is 2 gamma
/// for the same solution. Every gamma of this code (options, model files, the CLI) is this convention's.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "fabl_core/features/group_structure.hpp"

namespace fabl_core
{

/// How the bias b is obtained.
enum class InterceptMode
{
  fitted,   ///< X and Y centred, b = mean(Y) - W^T mean(X): b minimises the objective jointly with W
  paper,    ///< the authors' code: b = class frequencies, X not centred
};

/// Which linear system each IRLS step solves; both give the same W.
enum class SolveForm
{
  automatic,  ///< the cheaper of the two that fits in memory (choose_solve_form)
  samples,    ///< n x n by the push-through (Woodbury) identity: w = A^-1 X (I + X^T A^-1 X)^-1 r
  features,   ///< d x d by Cholesky: (X X^T + A) w = X r
};

/// Ridge used when both gammas are zero, so that the system stays positive definite
/// (the unregularised least-squares problem is singular when n < d).
constexpr double kAblationRidge = 1e-6;
/// Matlab's eps, which the authors add to every group norm before inverting it.
constexpr double kMatlabEps = 2.220446049250313e-16;

struct SolverSettings
{
  double gamma_modality{1.0};    ///< weight of the norm over feature modalities: half the paper's lambda_view
  double gamma_joint{0.1};       ///< weight of the norm over body parts: half the paper's lambda_joint
  InterceptMode intercept{InterceptMode::fitted};
  int max_iterations{50};
  double tolerance{1e-4};        ///< stop when the objective changes by at most this (absolute) value
  double epsilon{kMatlabEps};    ///< added to group norms before inverting them
  double ridge{0.0};             ///< extra ridge; kAblationRidge is used when this and both gammas are 0
  SolveForm form{SolveForm::automatic};
  int threads{0};                ///< threads over classes and data blocks; 0: every core. W does not depend on it
  double memory_budget{0.0};     ///< bytes the automatic form may use; 0: half the machine's memory

  /// @throws ConfigError naming the setting and its value.
  void validate() const;
  /// The ridge the solver actually adds.
  double effective_ridge() const;
};

struct FablFit
{
  Eigen::MatrixXd weights;         ///< [d x c]
  Eigen::VectorXd bias;            ///< [c]
  std::vector<double> objective;   ///< value after each iteration
  int iterations{0};
  bool converged{false};           ///< false when max_iterations ended it
  SolveForm form{SolveForm::samples};  ///< the form that was used
};

/// What a form needs for n samples, d features, `cells` (modality, joint) cells and `classes` classes on
/// `threads` threads: bytes held at once (besides X and Y), and multiply-adds to set it up and per IRLS
/// iteration. samples: n(n+1)/2 x (cells + classes) packed matrices, setup n^2 d / 2, per iteration
/// n^2 cells classes / 2 + classes n^3 / 6. features: (1 + threads) d^2, setup n d^2 / 2, per iteration
/// classes d^3 / 6.
struct SolveFormCost
{
  double bytes{0.0};
  double setup{0.0};
  double per_iteration{0.0};
};
SolveFormCost solve_form_cost(SolveForm form, Eigen::Index n, Eigen::Index d, int cells, int classes, int threads);

/// Iterations the automatic choice assumes a fit takes (IRLS here typically stops after 10 to 50).
constexpr double kTypicalIterations = 20.0;

/// SolveForm::automatic: of the forms that fit in @p memory_budget bytes, the one with the least
/// setup + kTypicalIterations iterations; if neither fits, the one that needs less memory.
SolveForm choose_solve_form(Eigen::Index n, Eigen::Index d, int cells, int classes, int threads, double memory_budget);

/// Fits W and b. X is [d x n], Y [n x c] (one-hot rows, or any real targets).
/// @throws InvalidInput on shape mismatch, non-finite input or an invalid group structure;
/// @throws ConfigError on invalid settings.
FablFit fit_fabl(
  const Eigen::Ref<const Eigen::MatrixXd> & X, const Eigen::Ref<const Eigen::MatrixXd> & Y,
  const GroupStructure & groups, const SolverSettings & settings);

/// As above, the IRLS starting from @p start [d x c] (e.g. the fit of the same X and Y with neighbouring
/// gammas) instead of W = 0: fewer iterations along a path of gammas towards the same optimum (the
/// problem is convex; the result agrees with a cold start to within the tolerance).
/// @throws InvalidInput also when @p start is not [d x c] or not finite.
FablFit fit_fabl(
  const Eigen::Ref<const Eigen::MatrixXd> & X, const Eigen::Ref<const Eigen::MatrixXd> & Y,
  const GroupStructure & groups, const SolverSettings & settings, const Eigen::Ref<const Eigen::MatrixXd> & start);

/// The objective above at (W, b), with X and Y as given (not centred).
double fabl_objective(
  const Eigen::Ref<const Eigen::MatrixXd> & X, const Eigen::Ref<const Eigen::MatrixXd> & Y,
  const Eigen::Ref<const Eigen::MatrixXd> & W, const Eigen::Ref<const Eigen::VectorXd> & b,
  const GroupStructure & groups, const SolverSettings & settings);

/// Per class, the L2 norm of each modality's weights: [modalities x c].
Eigen::MatrixXd modality_norms(const Eigen::Ref<const Eigen::MatrixXd> & W, const GroupStructure & groups);
/// Per class, the L2 norm of each joint's weights (all modalities): [joints x c].
Eigen::MatrixXd joint_norms(const Eigen::Ref<const Eigen::MatrixXd> & W, const GroupStructure & groups);

/// One-hot targets [n x classes] for labels in 0..classes-1.
/// @throws InvalidInput for a label out of range.
Eigen::MatrixXd one_hot(const std::vector<int> & labels, int classes);

const char * to_string(InterceptMode mode);
const char * to_string(SolveForm form);

}  // namespace fabl_core
