#include "fabl_core/learning/fabl_solver.hpp"

#include <cmath>
#include <map>
#include <string>

#include <Eigen/Cholesky>

#include "fabl_core/errors.hpp"

namespace fabl_core
{

const char * to_string(InterceptMode mode) {return mode == InterceptMode::paper ? "paper" : "fitted";}

const char * to_string(SolveForm form)
{
  switch (form) {
    case SolveForm::samples: return "samples";
    case SolveForm::features: return "features";
    case SolveForm::automatic: break;
  }
  return "automatic";
}

void SolverSettings::validate() const
{
  auto check = [](bool ok, const std::string & key, double value, const char * expected) {
      if (!ok) {throw ConfigError("solver setting '" + key + "' = " + std::to_string(value) + ": expected " + expected);}
    };
  check(std::isfinite(gamma_modality) && gamma_modality >= 0, "gamma_modality", gamma_modality, "a finite value >= 0");
  check(std::isfinite(gamma_joint) && gamma_joint >= 0, "gamma_joint", gamma_joint, "a finite value >= 0");
  check(max_iterations >= 1, "max_iterations", max_iterations, "an integer >= 1");
  check(std::isfinite(tolerance) && tolerance >= 0, "tolerance", tolerance, "a finite value >= 0");
  check(std::isfinite(epsilon) && epsilon > 0, "epsilon", epsilon, "a finite value > 0");
  check(std::isfinite(ridge) && ridge >= 0, "ridge", ridge, "a finite value >= 0");
}

double SolverSettings::effective_ridge() const
{
  return (ridge == 0.0 && gamma_modality == 0.0 && gamma_joint == 0.0) ? kAblationRidge : ridge;
}

Eigen::MatrixXd one_hot(const std::vector<int> & labels, int classes)
{
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(labels.size()), classes);
  for (std::size_t s = 0; s < labels.size(); ++s) {
    if (labels[s] < 0 || labels[s] >= classes) {
      throw InvalidInput("label " + std::to_string(labels[s]) + " of sample " + std::to_string(s) + " is outside 0.." +
              std::to_string(classes - 1));
    }
    Y(static_cast<Eigen::Index>(s), labels[s]) = 1.0;
  }
  return Y;
}

Eigen::MatrixXd modality_norms(const Eigen::Ref<const Eigen::MatrixXd> & W, const GroupStructure & g)
{
  Eigen::MatrixXd sq = Eigen::MatrixXd::Zero(g.modality_count, W.cols());
  for (int k = 0; k < g.dimension(); ++k) {sq.row(g.modality_of[static_cast<std::size_t>(k)]) += W.row(k).cwiseAbs2();}
  return sq.cwiseSqrt();
}

Eigen::MatrixXd joint_norms(const Eigen::Ref<const Eigen::MatrixXd> & W, const GroupStructure & g)
{
  Eigen::MatrixXd sq = Eigen::MatrixXd::Zero(g.joint_count, W.cols());
  for (int k = 0; k < g.dimension(); ++k) {sq.row(g.joint_of[static_cast<std::size_t>(k)]) += W.row(k).cwiseAbs2();}
  return sq.cwiseSqrt();
}

double fabl_objective(
  const Eigen::Ref<const Eigen::MatrixXd> & X, const Eigen::Ref<const Eigen::MatrixXd> & Y,
  const Eigen::Ref<const Eigen::MatrixXd> & W, const Eigen::Ref<const Eigen::VectorXd> & b,
  const GroupStructure & groups, const SolverSettings & settings)
{
  const Eigen::MatrixXd residual = (X.transpose() * W).rowwise() + b.transpose() - Y;
  return 0.5 * residual.squaredNorm() + settings.gamma_modality * modality_norms(W, groups).sum() +
         settings.gamma_joint * joint_norms(W, groups).sum() + 0.5 * settings.effective_ridge() * W.squaredNorm();
}

namespace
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

Cells make_cells(const GroupStructure & g)
{
  std::map<std::pair<int, int>, std::vector<int>> members;
  for (int k = 0; k < g.dimension(); ++k) {
    members[{g.modality_of[static_cast<std::size_t>(k)], g.joint_of[static_cast<std::size_t>(k)]}].push_back(k);
  }
  Cells cells;
  cells.start.push_back(0);
  for (const auto & [key, ks] : members) {
    cells.modality.push_back(key.first);
    cells.joint.push_back(key.second);
    cells.order.insert(cells.order.end(), ks.begin(), ks.end());
    cells.start.push_back(static_cast<int>(cells.order.size()));
  }
  return cells;
}

/// The IRLS weights 1/(|w_g| + eps) of every group and class, and the penalty of the current iterate.
class GroupWeights
{
public:
  GroupWeights(const Cells & cells, const GroupStructure & g, const SolverSettings & s, int classes)
  : cells_(cells), s_(s), ridge_(s.effective_ridge()),
    joint_(Eigen::MatrixXd::Ones(g.joint_count, classes)),          // W = 0 starts with unit weights
    modality_(Eigen::MatrixXd::Ones(g.modality_count, classes)),
    joint_sq_(g.joint_count), modality_sq_(g.modality_count)
  {}

  /// Diagonal of A on cell c for class i.
  double coefficient(int c, int i) const
  {
    return s_.gamma_joint * joint_(cells_.joint[static_cast<std::size_t>(c)], i) +
           s_.gamma_modality * modality_(cells_.modality[static_cast<std::size_t>(c)], i) + ridge_;
  }

  /// Takes class i's new weights (in cell order) and returns their penalty.
  double update(int i, const Eigen::Ref<const Eigen::VectorXd> & w)
  {
    joint_sq_.setZero();
    modality_sq_.setZero();
    for (int c = 0; c < cells_.count(); ++c) {
      const double sq = w.segment(cells_.start[static_cast<std::size_t>(c)], cells_.length(c)).squaredNorm();
      joint_sq_(cells_.joint[static_cast<std::size_t>(c)]) += sq;
      modality_sq_(cells_.modality[static_cast<std::size_t>(c)]) += sq;
    }
    const Eigen::ArrayXd jn = joint_sq_.cwiseSqrt();
    const Eigen::ArrayXd mn = modality_sq_.cwiseSqrt();
    joint_.col(i) = (jn + s_.epsilon).inverse().matrix();
    modality_.col(i) = (mn + s_.epsilon).inverse().matrix();
    return s_.gamma_joint * jn.sum() + s_.gamma_modality * mn.sum() + 0.5 * ridge_ * w.squaredNorm();
  }

private:
  const Cells & cells_;
  const SolverSettings & s_;
  double ridge_;
  Eigen::MatrixXd joint_;
  Eigen::MatrixXd modality_;
  Eigen::ArrayXd joint_sq_;
  Eigen::ArrayXd modality_sq_;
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
  SamplesFormSolver(const Eigen::MatrixXd & Xp, const Cells & cells)
  : Xp_(Xp), cells_(cells), n_(Xp.cols()), packed_grams_(n_ * (n_ + 1) / 2, cells.count())
  {
    Eigen::MatrixXd G(n_, n_);
    for (int c = 0; c < cells.count(); ++c) {
      G.setZero();
      G.selfadjointView<Eigen::Lower>().rankUpdate(
        Xp.middleRows(cells.start[static_cast<std::size_t>(c)], cells.length(c)).transpose());
      Eigen::Index p = 0;
      for (Eigen::Index col = 0; col < n_; ++col) {
        packed_grams_.col(c).segment(p, n_ - col) = G.col(col).tail(n_ - col);
        p += n_ - col;
      }
    }
    M_.resize(n_, n_);
  }

  double iterate(const Eigen::MatrixXd & R, GroupWeights & weights, Eigen::MatrixXd & Wp)
  {
    const Eigen::Index classes = R.cols();
    S_.resize(cells_.count(), classes);
    for (Eigen::Index i = 0; i < classes; ++i) {
      for (int c = 0; c < cells_.count(); ++c) {S_(c, i) = 1.0 / weights.coefficient(c, static_cast<int>(i));}
    }
    packed_M_.noalias() = packed_grams_ * S_;
    Z_.resize(n_, classes);
    for (Eigen::Index i = 0; i < classes; ++i) {
      Eigen::Index p = 0;
      for (Eigen::Index col = 0; col < n_; ++col) {
        M_.col(col).tail(n_ - col) = packed_M_.col(i).segment(p, n_ - col);
        p += n_ - col;
      }
      M_.diagonal().array() += 1.0;
      llt_.compute(M_);
      Z_.col(i) = llt_.solve(R.col(i));
    }
    Wp.noalias() = Xp_ * Z_;
    double objective = 0.5 * Z_.squaredNorm();
    for (Eigen::Index i = 0; i < classes; ++i) {
      for (int c = 0; c < cells_.count(); ++c) {
        Wp.col(i).segment(cells_.start[static_cast<std::size_t>(c)], cells_.length(c)) *= S_(c, i);
      }
      objective += weights.update(static_cast<int>(i), Wp.col(i));
    }
    return objective;
  }

private:
  const Eigen::MatrixXd & Xp_;
  const Cells & cells_;
  Eigen::Index n_;
  Eigen::MatrixXd packed_grams_;   // [n(n+1)/2 x cells], lower triangles, column by column
  Eigen::MatrixXd S_;              // [cells x classes]
  Eigen::MatrixXd packed_M_;       // [n(n+1)/2 x classes]
  Eigen::MatrixXd M_;
  Eigen::MatrixXd Z_;              // [n x classes]
  Eigen::LLT<Eigen::MatrixXd, Eigen::Lower> llt_;
};

/// One IRLS pass over all classes in the d x d form.
class FeaturesFormSolver
{
public:
  FeaturesFormSolver(const Eigen::MatrixXd & Xp, const Eigen::MatrixXd & R, const Cells & cells)
  : Xp_(Xp), cells_(cells), XR_(Xp * R)
  {
    XXt_.setZero(Xp.rows(), Xp.rows());
    XXt_.selfadjointView<Eigen::Lower>().rankUpdate(Xp);
  }

  double iterate(const Eigen::MatrixXd & R, GroupWeights & weights, Eigen::MatrixXd & Wp)
  {
    double objective = 0.0;
    for (int i = 0; i < R.cols(); ++i) {
      H_ = XXt_;
      for (int c = 0; c < cells_.count(); ++c) {
        H_.diagonal().segment(cells_.start[static_cast<std::size_t>(c)], cells_.length(c)).array() +=
          weights.coefficient(c, i);
      }
      llt_.compute(H_);
      Wp.col(i) = llt_.solve(XR_.col(i));
      objective += 0.5 * (Xp_.transpose() * Wp.col(i) - R.col(i)).squaredNorm() + weights.update(i, Wp.col(i));
    }
    return objective;
  }

private:
  const Eigen::MatrixXd & Xp_;
  const Cells & cells_;
  Eigen::MatrixXd XR_;    // [d x c]
  Eigen::MatrixXd XXt_;   // [d x d], lower triangle
  Eigen::MatrixXd H_;
  Eigen::LLT<Eigen::MatrixXd, Eigen::Lower> llt_;
};

template<typename Solver>
void run_irls(
  Solver & solver, const Eigen::MatrixXd & R, GroupWeights & weights, const SolverSettings & s,
  Eigen::MatrixXd & Wp, FablFit & fit)
{
  for (int it = 0; it < s.max_iterations; ++it) {
    fit.objective.push_back(solver.iterate(R, weights, Wp));
    fit.iterations = it + 1;
    const std::size_t k = fit.objective.size();
    if (k > 1 && std::abs(fit.objective[k - 1] - fit.objective[k - 2]) <= s.tolerance) {
      fit.converged = true;
      return;
    }
  }
}

}  // namespace

FablFit fit_fabl(
  const Eigen::Ref<const Eigen::MatrixXd> & X, const Eigen::Ref<const Eigen::MatrixXd> & Y,
  const GroupStructure & groups, const SolverSettings & settings)
{
  settings.validate();
  groups.validate();
  const Eigen::Index d = X.rows(), n = X.cols(), c = Y.cols();
  if (d == 0 || n == 0 || c == 0) {throw InvalidInput("fit_fabl: X and Y must not be empty");}
  if (Y.rows() != n) {
    throw InvalidInput("fit_fabl: X has " + std::to_string(n) + " samples (columns), Y has " +
            std::to_string(Y.rows()) + " rows");
  }
  if (groups.dimension() != d) {
    throw InvalidInput("fit_fabl: X has " + std::to_string(d) + " features, the group structure " +
            std::to_string(groups.dimension()));
  }
  if (!X.allFinite() || !Y.allFinite()) {throw InvalidInput("fit_fabl: X or Y contains NaN or infinite values");}

  const Cells cells = make_cells(groups);
  FablFit fit;
  fit.form = settings.form == SolveForm::automatic ? (n < d ? SolveForm::samples : SolveForm::features) : settings.form;

  // Centre (fitted intercept) or fix b to the class frequencies (the authors' choice).
  const Eigen::VectorXd x_mean = X.rowwise().mean();
  const Eigen::VectorXd y_mean = Y.colwise().mean().transpose();
  Eigen::MatrixXd Xp(d, n);
  for (Eigen::Index p = 0; p < d; ++p) {Xp.row(p) = X.row(cells.order[static_cast<std::size_t>(p)]);}
  Eigen::MatrixXd R = Y.rowwise() - y_mean.transpose();
  if (settings.intercept == InterceptMode::fitted) {
    for (Eigen::Index p = 0; p < d; ++p) {Xp.row(p).array() -= x_mean(cells.order[static_cast<std::size_t>(p)]);}
  }

  GroupWeights weights(cells, groups, settings, static_cast<int>(c));
  Eigen::MatrixXd Wp = Eigen::MatrixXd::Zero(d, c);
  if (fit.form == SolveForm::samples) {
    SamplesFormSolver solver(Xp, cells);
    run_irls(solver, R, weights, settings, Wp, fit);
  } else {
    FeaturesFormSolver solver(Xp, R, cells);
    run_irls(solver, R, weights, settings, Wp, fit);
  }

  fit.weights.resize(d, c);
  for (Eigen::Index p = 0; p < d; ++p) {fit.weights.row(cells.order[static_cast<std::size_t>(p)]) = Wp.row(p);}
  fit.bias = settings.intercept == InterceptMode::fitted ?
    Eigen::VectorXd(y_mean - fit.weights.transpose() * x_mean) : y_mean;
  return fit;
}

}  // namespace fabl_core
