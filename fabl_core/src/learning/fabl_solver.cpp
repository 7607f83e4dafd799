#include "fabl_core/learning/fabl_solver.hpp"

#include <unistd.h>

#include <cmath>
#include <string>

#include "common/parallel_for.hpp"
#include "fabl_core/errors.hpp"
#include "irls_forms.hpp"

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
  check(threads >= 0, "threads", threads, "an integer >= 0 (0: every core)");
  check(std::isfinite(memory_budget) && memory_budget >= 0, "memory_budget", memory_budget, "bytes >= 0 (0: half the memory)");
}

double SolverSettings::effective_ridge() const
{
  return (ridge == 0.0 && gamma_modality == 0.0 && gamma_joint == 0.0) ? kAblationRidge : ridge;
}

SolveFormCost solve_form_cost(SolveForm form, Eigen::Index n, Eigen::Index d, int cells, int classes, int threads)
{
  const double N = static_cast<double>(n), D = static_cast<double>(d), C = classes, T = std::max(1, threads);
  SolveFormCost cost;
  if (form == SolveForm::samples) {
    const double packed = N * (N + 1) / 2;
    // The packed Gram matrices and M of every class, X in cell order, one n x n matrix per thread.
    cost.bytes = 8.0 * (packed * (cells + C) + D * N + T * N * N);
    cost.setup = packed * D;
    cost.per_iteration = packed * cells * C + C * (N * N * N / 6 + N * N) + D * N * C;
  } else {
    // X X^T, one d x d matrix per thread (an accumulator, then the Cholesky factor), a column block of X per
    // thread, X R and W.
    cost.bytes = 8.0 * (D * D * (1 + T) + T * D * 512 + 2 * D * C);
    cost.setup = N * D * D / 2 + N * D * C;
    cost.per_iteration = C * (D * D * D / 6 + 2 * D * D);
  }
  return cost;
}

SolveForm choose_solve_form(Eigen::Index n, Eigen::Index d, int cells, int classes, int threads, double memory_budget)
{
  const auto s = solve_form_cost(SolveForm::samples, n, d, cells, classes, threads);
  const auto f = solve_form_cost(SolveForm::features, n, d, cells, classes, threads);
  const bool s_fits = s.bytes <= memory_budget, f_fits = f.bytes <= memory_budget;
  if (s_fits != f_fits) {return s_fits ? SolveForm::samples : SolveForm::features;}
  if (!s_fits) {return s.bytes <= f.bytes ? SolveForm::samples : SolveForm::features;}
  const auto work = [](const SolveFormCost & k) {return k.setup + kTypicalIterations * k.per_iteration;};
  return work(s) <= work(f) ? SolveForm::samples : SolveForm::features;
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

template<typename Solver>
void run_irls(
  Solver & solver, const Eigen::MatrixXd & R, detail::GroupWeights & weights, const SolverSettings & s,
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

/// Half the machine's memory, when the settings give no budget.
double default_memory_budget()
{
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? 0.5 * static_cast<double>(pages) * static_cast<double>(page) : 4.0 * (1ull << 30);
}


}  // namespace

namespace
{

FablFit fit_from(
  const Eigen::Ref<const Eigen::MatrixXd> & X, const Eigen::Ref<const Eigen::MatrixXd> & Y,
  const GroupStructure & groups, const SolverSettings & settings, const Eigen::MatrixXd * start)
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

  const detail::Cells cells = detail::make_cells(groups);
  const int threads = detail::resolve_threads(settings.threads);
  FablFit fit;
  fit.form = settings.form != SolveForm::automatic ? settings.form :
    choose_solve_form(n, d, cells.count(), static_cast<int>(c), threads,
      settings.memory_budget > 0 ? settings.memory_budget : default_memory_budget());

  // Centre (fitted intercept) or fix b to the class frequencies (the authors' choice).
  const Eigen::VectorXd x_mean = X.rowwise().mean();
  const Eigen::VectorXd y_mean = Y.colwise().mean().transpose();
  const bool centred = settings.intercept == InterceptMode::fitted;
  const Eigen::MatrixXd R = Y.rowwise() - y_mean.transpose();

  detail::GroupWeights weights(cells, groups, settings, static_cast<int>(c));
  Eigen::MatrixXd Wp = Eigen::MatrixXd::Zero(d, c);
  if (start) {
    if (start->rows() != d || start->cols() != c || !start->allFinite()) {
      throw InvalidInput("fit_fabl: the start weights must be finite and [" + std::to_string(d) + " x " +
              std::to_string(c) + "], not [" + std::to_string(start->rows()) + " x " + std::to_string(start->cols()) + "]");
    }
    for (Eigen::Index p = 0; p < d; ++p) {Wp.row(p) = start->row(cells.order[static_cast<std::size_t>(p)]);}
    for (Eigen::Index i = 0; i < c; ++i) {weights.update(static_cast<int>(i), Wp.col(i));}
    weights.mark_updated();
  }
  if (fit.form == SolveForm::samples) {
    Eigen::MatrixXd Xp(d, n);
    for (Eigen::Index p = 0; p < d; ++p) {
      const auto k = cells.order[static_cast<std::size_t>(p)];
      Xp.row(p) = X.row(k);
      if (centred) {Xp.row(p).array() -= x_mean(k);}
    }
    detail::SamplesFormSolver solver(Xp, cells, threads);
    run_irls(solver, R, weights, settings, Wp, fit);
  } else {
    detail::FeaturesFormSolver solver(X, centred ? &x_mean : nullptr, R, cells, threads);
    run_irls(solver, R, weights, settings, Wp, fit);
  }

  fit.weights.resize(d, c);
  for (Eigen::Index p = 0; p < d; ++p) {fit.weights.row(cells.order[static_cast<std::size_t>(p)]) = Wp.row(p);}
  fit.bias = settings.intercept == InterceptMode::fitted ?
    Eigen::VectorXd(y_mean - fit.weights.transpose() * x_mean) : y_mean;
  return fit;
}

}  // namespace

FablFit fit_fabl(
  const Eigen::Ref<const Eigen::MatrixXd> & X, const Eigen::Ref<const Eigen::MatrixXd> & Y,
  const GroupStructure & groups, const SolverSettings & settings)
{
  return fit_from(X, Y, groups, settings, nullptr);
}

FablFit fit_fabl(
  const Eigen::Ref<const Eigen::MatrixXd> & X, const Eigen::Ref<const Eigen::MatrixXd> & Y,
  const GroupStructure & groups, const SolverSettings & settings, const Eigen::Ref<const Eigen::MatrixXd> & start)
{
  const Eigen::MatrixXd s = start;
  return fit_from(X, Y, groups, settings, &s);
}

}  // namespace fabl_core
