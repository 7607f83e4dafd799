#pragma once
// The two forms of fit_fabl's IRLS step (fabl_solver.hpp), each parallel over classes: internal to fabl_core.

#include <vector>

#include <Eigen/Core>

#include "fabl_core/features/group_structure.hpp"
#include "fabl_core/learning/fabl_solver.hpp"

namespace fabl_core::detail
{

/// Coordinates that share both a modality and a joint share one IRLS weight, so the regulariser A is
/// constant on each such cell. Sorting the coordinates by cell lets the n x n system be assembled from
/// one precomputed Gram matrix per cell instead of a fresh d-long product every iteration.
struct Cells
{
  std::vector<int> order;      ///< order[p] = original coordinate at permuted position p
  std::vector<int> start;      ///< cell c spans permuted positions [start[c], start[c+1])
  std::vector<int> modality;   ///< per cell
  std::vector<int> joint;      ///< per cell
  int count() const {return static_cast<int>(modality.size());}
  int length(int c) const {return start[static_cast<std::size_t>(c) + 1] - start[static_cast<std::size_t>(c)];}
};

Cells make_cells(const GroupStructure & g);

/// The IRLS weights 1/(|w_g| + eps) of every group and class, and the penalty of the current iterate.
class GroupWeights
{
public:
  GroupWeights(const Cells & cells, const GroupStructure & g, const SolverSettings & s, int classes);

  /// Diagonal of A on cell c for class i.
  double coefficient(int c, int i) const
  {
    return s_.gamma_joint * joint_(cells_.joint[static_cast<std::size_t>(c)], i) +
           s_.gamma_modality * modality_(cells_.modality[static_cast<std::size_t>(c)], i) + ridge_;
  }

  /// Takes class i's new weights (in cell order) and returns their penalty. Different classes may be
  /// updated at the same time, from different threads.
  double update(int i, const Eigen::Ref<const Eigen::VectorXd> & w);

  /// True before the first update: every class has the same weights (W = 0), hence the same system,
  /// and one factorisation serves them all.
  bool classes_alike() const {return classes_alike_;}
  void mark_updated() {classes_alike_ = false;}

private:
  const Cells & cells_;
  const SolverSettings & s_;
  double ridge_;
  int joints_, modalities_;
  Eigen::MatrixXd joint_;      // [joints x classes]
  Eigen::MatrixXd modality_;   // [modalities x classes]
  bool classes_alike_{true};
};

/// One IRLS pass over all classes in the n x n form. Returns the objective of the new iterate.
///
/// M_i = I + X^T A_i^-1 X = I + sum_c s_ci G_c, with G_c = X_c^T X_c the Gram matrix of cell c and
/// s_ci = 1 / A_i on that cell. The lower triangles of all G_c are packed as the columns of one
/// matrix, so that assembling every class's M is a single [tri x cells] x [cells x classes] product
/// that streams the Gram matrices once per iteration instead of once per class.
/// The residual of class i is X^T w_i - r_i = -z_i (from M z = r), so the data term costs nothing extra.
class SamplesFormSolver
{
public:
  /// @p Xp: X in cell order (centred if the intercept is fitted), [d x n].
  SamplesFormSolver(const Eigen::MatrixXd & Xp, const Cells & cells, int threads);
  double iterate(const Eigen::MatrixXd & R, GroupWeights & weights, Eigen::MatrixXd & Wp);

private:
  const Eigen::MatrixXd & Xp_;
  const Cells & cells_;
  int threads_;
  Eigen::Index n_;
  Eigen::MatrixXd packed_grams_;   // [n(n+1)/2 x cells], lower triangles, column by column
  Eigen::MatrixXd S_;              // [cells x classes]
  Eigen::MatrixXd packed_M_;       // [n(n+1)/2 x classes]
  std::vector<Eigen::MatrixXd> M_; // per thread, [n x n]
  Eigen::MatrixXd Z_;              // [n x classes]
};

/// One IRLS pass over all classes in the d x d form: (X X^T + A_i) w_i = X r_i by Cholesky.
/// X X^T and X R are accumulated from X in column blocks, so X itself is never copied (at n = 50 000 and
/// d = 2800 a copy would be 1.1 GB); the data term comes from them as 1/2 (w'XX'w - 2 w'Xr + r'r).
class FeaturesFormSolver
{
public:
  /// @p X in its own coordinate order, [d x n]; centred by @p x_mean unless it is null.
  FeaturesFormSolver(const Eigen::Ref<const Eigen::MatrixXd> & X, const Eigen::VectorXd * x_mean,
    const Eigen::MatrixXd & R, const Cells & cells, int threads);
  double iterate(const Eigen::MatrixXd & R, GroupWeights & weights, Eigen::MatrixXd & Wp);

private:
  const Cells & cells_;
  int threads_;
  Eigen::MatrixXd XXt_;             // [d x d] in cell order, lower triangle
  Eigen::MatrixXd XR_;              // [d x c]
  Eigen::VectorXd rr_;              // |r_i|^2 per class
  std::vector<Eigen::MatrixXd> H_;  // per thread, [d x d]
};

}  // namespace fabl_core::detail
