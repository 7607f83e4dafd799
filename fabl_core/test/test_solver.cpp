// The IRLS solver: monotone objective, optimality conditions, the two solve forms, limits in gamma.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Cholesky>

#include "fabl_core/errors.hpp"
#include "fabl_core/learning/fabl_solver.hpp"
#include "fabl_core/testing/synthetic_data.hpp"

namespace
{

using fabl_core::FablFit;
using fabl_core::InterceptMode;
using fabl_core::SolveForm;
using fabl_core::SolverSettings;

// IRLS is a majorise-minimise method, so the objective may only rise by rounding (relative to its size).
constexpr double kMonotoneSlack = 1e-10;
// The n x n and d x d forms solve the same systems in different arithmetic.
constexpr double kFormAgreement = 1e-7;
// First-order optimality after a long run; IRLS converges linearly, so this is loose but meaningful
// against gradients of order 1 at a non-optimal point.
constexpr double kStationarity = 1e-5;
// Groups with a norm below this are taken as zeroed: their subgradient condition is an inequality.
constexpr double kZeroGroup = 1e-6;

struct Problem
{
  Eigen::MatrixXd X, Y;
  fabl_core::GroupStructure groups;
};

Problem random_problem(unsigned seed, int n, int classes = 3)
{
  std::mt19937 rng(seed);
  Problem p;
  p.groups = fabl_core::testing::random_groups(rng, 4, 5, 4);
  p.X = fabl_core::testing::random_matrix(rng, p.groups.dimension(), n);
  p.Y = fabl_core::testing::random_one_hot(rng, n, classes);
  return p;
}

SolverSettings settings(double gm, double gj, InterceptMode mode, SolveForm form = SolveForm::automatic)
{
  SolverSettings s;
  s.gamma_modality = gm;
  s.gamma_joint = gj;
  s.intercept = mode;
  s.form = form;
  return s;
}

/// [X (X^T W + 1 b^T - Y)]_{k,i} + gm w_ki/|w_mod| + gj w_ki/|w_joint|, for groups that are not zero.
double max_stationarity_violation(const Problem & p, const FablFit & f, const SolverSettings & s)
{
  const Eigen::MatrixXd residual = (p.X.transpose() * f.weights).rowwise() + f.bias.transpose() - p.Y;
  const Eigen::MatrixXd grad = p.X * residual;
  const Eigen::MatrixXd mn = fabl_core::modality_norms(f.weights, p.groups);
  const Eigen::MatrixXd jn = fabl_core::joint_norms(f.weights, p.groups);
  double worst = 0.0;
  for (int k = 0; k < p.groups.dimension(); ++k) {
    for (Eigen::Index i = 0; i < f.weights.cols(); ++i) {
      const double m_norm = mn(p.groups.modality_of[k], i), j_norm = jn(p.groups.joint_of[k], i);
      if (m_norm < kZeroGroup || j_norm < kZeroGroup) {continue;}
      const double g = grad(k, i) + s.gamma_modality * f.weights(k, i) / m_norm +
        s.gamma_joint * f.weights(k, i) / j_norm;
      worst = std::max(worst, std::abs(g));
    }
  }
  return worst;
}

TEST(FablSolver, objective_never_increases_on_random_problems)
{
  for (unsigned seed = 0; seed < 40; ++seed) {
    const auto p = random_problem(seed, seed % 2 ? 12 : 90);   // n < d and n > d
    const auto mode = seed % 4 < 2 ? InterceptMode::fitted : InterceptMode::paper;
    auto s = settings(0.5 + seed % 3, 0.1 + 0.4 * (seed % 5), mode);
    s.tolerance = 0.0;
    s.max_iterations = 30;
    const auto f = fabl_core::fit_fabl(p.X, p.Y, p.groups, s);
    // tolerance 0 stops only when the objective repeats exactly
    ASSERT_GE(f.objective.size(), 2u);
    for (std::size_t t = 1; t < f.objective.size(); ++t) {
      EXPECT_LE(f.objective[t], f.objective[t - 1] * (1.0 + kMonotoneSlack)) << "seed " << seed << ", iteration " << t;
    }
  }
}

TEST(FablSolver, reported_objective_is_the_objective_at_the_returned_weights)
{
  for (auto mode : {InterceptMode::fitted, InterceptMode::paper}) {
    for (int n : {10, 80}) {
      const auto p = random_problem(7, n);
      const auto s = settings(1.0, 0.3, mode);
      const auto f = fabl_core::fit_fabl(p.X, p.Y, p.groups, s);
      EXPECT_NEAR(f.objective.back(), fabl_core::fabl_objective(p.X, p.Y, f.weights, f.bias, p.groups, s),
        1e-9 * f.objective.back());
    }
  }
}

TEST(FablSolver, optimality_conditions_hold_at_the_solution)
{
  for (unsigned seed = 0; seed < 10; ++seed) {
    const auto p = random_problem(100 + seed, seed % 2 ? 15 : 70);
    for (auto mode : {InterceptMode::fitted, InterceptMode::paper}) {
      auto s = settings(0.3, 0.2, mode);
      s.tolerance = 0.0;
      s.max_iterations = 3000;
      const auto f = fabl_core::fit_fabl(p.X, p.Y, p.groups, s);
      EXPECT_LT(max_stationarity_violation(p, f, s), kStationarity) << "seed " << seed;
      // The fitted intercept is optimal too: residuals sum to zero per class.
      if (mode == InterceptMode::fitted) {
        const Eigen::MatrixXd residual = (p.X.transpose() * f.weights).rowwise() + f.bias.transpose() - p.Y;
        EXPECT_LT(residual.colwise().sum().cwiseAbs().maxCoeff(), 1e-9);
      }
    }
  }
}

TEST(FablSolver, samples_and_features_forms_give_the_same_weights)
{
  for (unsigned seed = 0; seed < 8; ++seed) {
    const auto p = random_problem(200 + seed, seed % 2 ? 12 : 100);
    for (auto mode : {InterceptMode::fitted, InterceptMode::paper}) {
      const auto a = fabl_core::fit_fabl(p.X, p.Y, p.groups, settings(1.0, 0.1, mode, SolveForm::samples));
      const auto b = fabl_core::fit_fabl(p.X, p.Y, p.groups, settings(1.0, 0.1, mode, SolveForm::features));
      EXPECT_EQ(a.form, SolveForm::samples);
      EXPECT_EQ(b.form, SolveForm::features);
      EXPECT_EQ(a.iterations, b.iterations);
      EXPECT_LT((a.weights - b.weights).norm(), kFormAgreement * (1.0 + b.weights.norm())) << "seed " << seed;
      EXPECT_LT((a.bias - b.bias).norm(), kFormAgreement * (1.0 + b.bias.norm()));
    }
  }
}

TEST(FablSolver, automatic_form_picks_the_smaller_system)
{
  const auto wide = random_problem(1, 10);     // d > n
  const auto tall = random_problem(1, 200);    // n > d
  EXPECT_EQ(fabl_core::fit_fabl(wide.X, wide.Y, wide.groups, settings(1, 1, InterceptMode::fitted)).form, SolveForm::samples);
  EXPECT_EQ(fabl_core::fit_fabl(tall.X, tall.Y, tall.groups, settings(1, 1, InterceptMode::fitted)).form, SolveForm::features);
}

TEST(FablSolver, the_thread_count_leaves_the_fit_unchanged_in_both_forms)
{
  // Enough samples for several column blocks of the d x d form's accumulation, classes not a multiple of
  // the threads.
  const auto p = random_problem(11, 1300, 5);
  for (auto form : {SolveForm::samples, SolveForm::features}) {
    auto s = settings(1.0, 0.1, InterceptMode::fitted, form);
    s.threads = 1;
    const auto one = fabl_core::fit_fabl(p.X, p.Y, p.groups, s);
    s.threads = 3;
    const auto three = fabl_core::fit_fabl(p.X, p.Y, p.groups, s);
    EXPECT_EQ(one.iterations, three.iterations) << fabl_core::to_string(form);
    EXPECT_LT((one.weights - three.weights).norm(), 1e-10 * (1.0 + one.weights.norm())) << fabl_core::to_string(form);
    EXPECT_LT((one.bias - three.bias).norm(), 1e-10) << fabl_core::to_string(form);
    ASSERT_EQ(one.objective.size(), three.objective.size());
    for (std::size_t k = 0; k < one.objective.size(); ++k) {
      EXPECT_NEAR(one.objective[k], three.objective[k], 1e-9 * one.objective[k]) << fabl_core::to_string(form);
    }
  }
}

TEST(FablSolver, the_automatic_form_weighs_cost_and_memory)
{
  using fabl_core::choose_solve_form;
  using fabl_core::solve_form_cost;
  const double plenty = 1e12;
  // Few samples: the n x n form; many: the d x d form.
  EXPECT_EQ(choose_solve_form(160, 2800, 100, 60, 2, plenty), SolveForm::samples);
  EXPECT_EQ(choose_solve_form(50000, 2800, 100, 60, 2, plenty), SolveForm::features);
  // The n x n form's packed Gram matrices grow as n^2: at n = d it needs gigabytes, the d x d form d^2.
  const auto s = solve_form_cost(SolveForm::samples, 2800, 2800, 100, 60, 2);
  const auto f = solve_form_cost(SolveForm::features, 2800, 2800, 100, 60, 2);
  EXPECT_GT(s.bytes, 5e9);
  EXPECT_LT(f.bytes, 3e8);
  EXPECT_NEAR(f.bytes, 8.0 * (3.0 * 2800.0 * 2800.0 + 2 * 2800.0 * 512 + 2 * 2800.0 * 60), 1.0);
  // A budget the cheaper form does not fit in moves the choice to the other.
  const auto small = solve_form_cost(SolveForm::samples, 1000, 2800, 100, 60, 2);
  EXPECT_EQ(choose_solve_form(1000, 2800, 100, 60, 2, plenty), SolveForm::samples);
  EXPECT_EQ(choose_solve_form(1000, 2800, 100, 60, 2, 0.5 * small.bytes), SolveForm::features);
  // Neither fits: the one that needs less.
  EXPECT_EQ(choose_solve_form(1000, 2800, 100, 60, 2, 1e6), SolveForm::features);
  EXPECT_EQ(choose_solve_form(10, 2800, 100, 60, 2, 1e3), SolveForm::samples);
}

TEST(FablSolver, vanishing_gammas_give_least_squares)
{
  const auto p = random_problem(5, 150);   // n > d: least squares has a unique solution
  auto s = settings(1e-9, 1e-9, InterceptMode::fitted);
  const auto f = fabl_core::fit_fabl(p.X, p.Y, p.groups, s);
  // Least squares with intercept: centre, solve the normal equations.
  const Eigen::VectorXd xm = p.X.rowwise().mean();
  const Eigen::MatrixXd Xc = p.X.colwise() - xm;
  const Eigen::RowVectorXd ym = p.Y.colwise().mean();
  const Eigen::MatrixXd Yc = p.Y.rowwise() - ym;
  const Eigen::MatrixXd W = (Xc * Xc.transpose()).ldlt().solve(Xc * Yc);
  const Eigen::VectorXd b = ym.transpose() - W.transpose() * xm;
  EXPECT_LT((f.weights - W).norm(), 1e-6 * W.norm());
  EXPECT_LT((f.bias - b).norm(), 1e-6 * (1.0 + b.norm()));
}

TEST(FablSolver, irrelevant_body_part_gets_a_norm_near_zero)
{
  // Targets depend on joints 0..3 only; joint 4's features are independent noise.
  std::mt19937 rng(11);
  Problem p;
  p.groups = fabl_core::testing::random_groups(rng, 4, 5, 4);
  const int d = p.groups.dimension(), n = 120;
  p.X = fabl_core::testing::random_matrix(rng, d, n);
  Eigen::MatrixXd W_true = fabl_core::testing::random_matrix(rng, d, 2);
  for (int k = 0; k < d; ++k) {
    if (p.groups.joint_of[k] == 4) {W_true.row(k).setZero();}
  }
  p.Y = p.X.transpose() * W_true + 0.01 * fabl_core::testing::random_matrix(rng, n, 2);
  auto s = settings(0.0, 20.0, InterceptMode::fitted);
  s.max_iterations = 500;
  const auto f = fabl_core::fit_fabl(p.X, p.Y, p.groups, s);
  const Eigen::MatrixXd jn = fabl_core::joint_norms(f.weights, p.groups);
  for (int i = 0; i < 2; ++i) {
    // IRLS shrinks a dead group geometrically but never to exactly zero.
    EXPECT_LT(jn(4, i), 1e-3 * jn.col(i).head(4).minCoeff()) << "class " << i << "\n" << jn;
  }
}

TEST(FablSolver, large_gammas_drive_the_weights_to_zero)
{
  const auto p = random_problem(3, 30);
  const auto f = fabl_core::fit_fabl(p.X, p.Y, p.groups, settings(1e6, 1e6, InterceptMode::fitted));
  EXPECT_LT(f.weights.cwiseAbs().maxCoeff(), 1e-5);
  // With W = 0 the fitted bias is the class frequencies.
  EXPECT_LT((f.bias - p.Y.colwise().mean().transpose()).norm(), 1e-5);
}

TEST(FablSolver, both_gammas_zero_uses_a_ridge_and_stays_finite)
{
  const auto p = random_problem(4, 12);   // n < d: plain least squares is singular
  const auto s = settings(0.0, 0.0, InterceptMode::paper);
  EXPECT_EQ(s.effective_ridge(), fabl_core::kAblationRidge);
  const auto f = fabl_core::fit_fabl(p.X, p.Y, p.groups, s);
  EXPECT_TRUE(f.weights.allFinite());
  EXPECT_TRUE(f.bias.allFinite());
  // A tiny ridge interpolates the training targets.
  const Eigen::MatrixXd residual = (p.X.transpose() * f.weights).rowwise() + f.bias.transpose() - p.Y;
  EXPECT_LT(residual.norm(), 1e-3);
}

TEST(FablSolver, one_ablation_gamma_zero_is_handled)
{
  const auto p = random_problem(9, 20);
  for (auto s : {settings(0.0, 0.5, InterceptMode::fitted), settings(0.5, 0.0, InterceptMode::fitted)}) {
    const auto f = fabl_core::fit_fabl(p.X, p.Y, p.groups, s);
    EXPECT_TRUE(f.weights.allFinite());
    EXPECT_GT(f.weights.norm(), 0.0);
  }
}

TEST(FablSolver, stops_when_the_objective_settles)
{
  const auto p = random_problem(2, 20);
  auto s = settings(1.0, 0.1, InterceptMode::fitted);
  s.tolerance = 1e-4;
  const auto f = fabl_core::fit_fabl(p.X, p.Y, p.groups, s);
  ASSERT_TRUE(f.converged);
  ASSERT_GE(f.objective.size(), 2u);
  EXPECT_LE(std::abs(f.objective.back() - f.objective[f.objective.size() - 2]), s.tolerance);
  EXPECT_LT(f.iterations, s.max_iterations);
}

TEST(FablSolver, rejects_mismatched_shapes_and_non_finite_input)
{
  auto p = random_problem(1, 10);
  const auto s = settings(1, 1, InterceptMode::fitted);
  EXPECT_THROW(fabl_core::fit_fabl(p.X, p.Y.topRows(5), p.groups, s), fabl_core::InvalidInput);
  EXPECT_THROW(fabl_core::fit_fabl(p.X.topRows(3), p.Y, p.groups, s), fabl_core::InvalidInput);
  p.X(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fabl_core::fit_fabl(p.X, p.Y, p.groups, s), fabl_core::InvalidInput);
}

TEST(FablSolver, rejects_invalid_settings_naming_the_setting)
{
  const auto p = random_problem(1, 10);
  auto s = settings(-1.0, 1, InterceptMode::fitted);
  try {
    fabl_core::fit_fabl(p.X, p.Y, p.groups, s);
    FAIL() << "expected ConfigError";
  } catch (const fabl_core::ConfigError & e) {
    EXPECT_NE(std::string(e.what()).find("gamma_modality"), std::string::npos) << e.what();
  }
  s = settings(1, 1, InterceptMode::fitted);
  s.max_iterations = 0;
  EXPECT_THROW(fabl_core::fit_fabl(p.X, p.Y, p.groups, s), fabl_core::ConfigError);
}

TEST(FablSolver, one_hot_rejects_labels_out_of_range)
{
  EXPECT_EQ(fabl_core::one_hot({0, 2, 1}, 3), (Eigen::MatrixXd(3, 3) << 1, 0, 0, 0, 0, 1, 0, 1, 0).finished());
  EXPECT_THROW(fabl_core::one_hot({0, 3}, 3), fabl_core::InvalidInput);
}

// Written from the definition alone, with loops, to check fabl_objective() and the solver against: the
// data term 1/2 sum (x_s . w_i + b_i - y_si)^2 and each class's group norms, summed coordinate by coordinate.
double objective_from_the_definition(const Problem & p, const Eigen::MatrixXd & W, const Eigen::VectorXd & b,
  double gm, double gj)
{
  double data = 0.0;
  for (Eigen::Index s = 0; s < p.X.cols(); ++s) {
    for (Eigen::Index i = 0; i < W.cols(); ++i) {
      double f = b(i);
      for (Eigen::Index k = 0; k < p.X.rows(); ++k) {f += p.X(k, s) * W(k, i);}
      data += 0.5 * (f - p.Y(s, i)) * (f - p.Y(s, i));
    }
  }
  double norms = 0.0;
  for (Eigen::Index i = 0; i < W.cols(); ++i) {
    std::vector<double> mod(static_cast<std::size_t>(p.groups.modality_count)), joint(static_cast<std::size_t>(p.groups.joint_count));
    for (int k = 0; k < p.groups.dimension(); ++k) {
      mod[static_cast<std::size_t>(p.groups.modality_of[k])] += W(k, i) * W(k, i);
      joint[static_cast<std::size_t>(p.groups.joint_of[k])] += W(k, i) * W(k, i);
    }
    for (double m : mod) {norms += gm * std::sqrt(m);}
    for (double j : joint) {norms += gj * std::sqrt(j);}
  }
  return data + norms;
}

TEST(FablSolver, the_objective_of_every_iterate_matches_the_definition)
{
  // The solver is deterministic from W = 0: a run stopped after t iterations returns iterate t, whose
  // objective, recomputed from the definition, must be what the full run reported for iteration t.
  for (auto mode : {InterceptMode::fitted, InterceptMode::paper}) {
    const auto p = random_problem(23, 40);
    auto s = settings(0.7, 0.3, mode);
    s.tolerance = 0.0;
    s.max_iterations = 12;
    const auto full = fabl_core::fit_fabl(p.X, p.Y, p.groups, s);
    ASSERT_EQ(full.objective.size(), 12u);
    for (int t = 1; t <= 12; ++t) {
      auto st = s;
      st.max_iterations = t;
      const auto f = fabl_core::fit_fabl(p.X, p.Y, p.groups, st);
      const double independent = objective_from_the_definition(p, f.weights, f.bias, 0.7, 0.3);
      EXPECT_NEAR(independent, full.objective[static_cast<std::size_t>(t - 1)], 1e-9 * independent)
        << to_string(mode) << ", iterate " << t;
      EXPECT_NEAR(independent, fabl_core::fabl_objective(p.X, p.Y, f.weights, f.bias, p.groups, s), 1e-9 * independent);
    }
  }
}

TEST(FablSolver, zero_groups_satisfy_the_subgradient_bound_at_the_optimum)
{
  // At the optimum, a joint group w_{j,i} = 0 (its modality groups not zero) needs |[X r_i]_j| <= gamma_joint:
  // 0 must be in the gradient plus gamma_joint times the unit ball. Joint 4 carries noise only.
  std::mt19937 rng(5);
  Problem p;
  p.groups = fabl_core::testing::random_groups(rng, 3, 5, 3);
  const int d = p.groups.dimension(), n = 150;
  p.X = fabl_core::testing::random_matrix(rng, d, n);
  Eigen::MatrixXd W_true = fabl_core::testing::random_matrix(rng, d, 2);
  for (int k = 0; k < d; ++k) {
    if (p.groups.joint_of[k] == 4) {W_true.row(k).setZero();}
  }
  p.Y = p.X.transpose() * W_true + 0.05 * fabl_core::testing::random_matrix(rng, n, 2);
  auto s = settings(0.5, 25.0, InterceptMode::fitted);
  s.tolerance = 0.0;
  s.max_iterations = 3000;
  const auto f = fabl_core::fit_fabl(p.X, p.Y, p.groups, s);
  const Eigen::MatrixXd residual = (p.X.transpose() * f.weights).rowwise() + f.bias.transpose() - p.Y;
  const Eigen::MatrixXd grad = p.X * residual;
  const Eigen::MatrixXd jn = fabl_core::joint_norms(f.weights, p.groups);
  const Eigen::MatrixXd mn = fabl_core::modality_norms(f.weights, p.groups);
  int zero_groups = 0;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < p.groups.joint_count; ++j) {
      if (jn(j, i) >= kZeroGroup) {continue;}
      ++zero_groups;
      double g2 = 0.0;
      for (int k = 0; k < d; ++k) {
        if (p.groups.joint_of[k] == j) {g2 += grad(k, i) * grad(k, i);}
      }
      EXPECT_GT(mn.col(i).minCoeff(), kZeroGroup);
      EXPECT_LE(std::sqrt(g2), s.gamma_joint * (1.0 + 1e-3)) << "class " << i << ", joint " << j;
      // and the bound is not trivially loose: the noise joint's gradient is of the order of gamma
      EXPECT_GT(std::sqrt(g2), 1e-3 * s.gamma_joint);
    }
  }
  EXPECT_GE(zero_groups, 2) << "the noise joint was not zeroed in both classes:\n" << jn;
  EXPECT_LT(max_stationarity_violation(p, f, s), 1e-4);
}

TEST(FablSolver, groups_scattered_through_the_feature_vector_give_the_permuted_solution)
{
  // Both partitions in random order over the coordinates: the fit is the fit of the ordered problem with its
  // rows permuted, so the solver relies on no group being contiguous.
  const auto p = random_problem(31, 50);
  std::vector<int> perm(static_cast<std::size_t>(p.groups.dimension()));
  for (std::size_t k = 0; k < perm.size(); ++k) {perm[k] = static_cast<int>(k);}
  std::mt19937 rng(99);
  std::shuffle(perm.begin(), perm.end(), rng);
  Problem q = p;
  for (int k = 0; k < p.groups.dimension(); ++k) {
    const auto from = static_cast<std::size_t>(perm[static_cast<std::size_t>(k)]);
    q.X.row(k) = p.X.row(static_cast<Eigen::Index>(from));
    q.groups.modality_of[static_cast<std::size_t>(k)] = p.groups.modality_of[from];
    q.groups.joint_of[static_cast<std::size_t>(k)] = p.groups.joint_of[from];
  }
  int runs = 0;
  for (std::size_t k = 1; k < perm.size(); ++k) {runs += q.groups.modality_of[k] != q.groups.modality_of[k - 1];}
  ASSERT_GT(runs, p.groups.modality_count * 3) << "the shuffle left the modalities in blocks";
  for (auto form : {SolveForm::samples, SolveForm::features}) {
    auto s = settings(0.4, 0.6, InterceptMode::fitted, form);
    s.tolerance = 0.0;
    s.max_iterations = 40;
    const auto a = fabl_core::fit_fabl(p.X, p.Y, p.groups, s);
    const auto b = fabl_core::fit_fabl(q.X, q.Y, q.groups, s);
    for (int k = 0; k < p.groups.dimension(); ++k) {
      for (Eigen::Index i = 0; i < a.weights.cols(); ++i) {
        EXPECT_NEAR(b.weights(k, i), a.weights(perm[static_cast<std::size_t>(k)], i), 1e-8) << to_string(form);
      }
    }
    EXPECT_NEAR(a.objective.back(), b.objective.back(), 1e-9 * a.objective.back());
  }
}

}  // namespace
