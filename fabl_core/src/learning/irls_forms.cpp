#include "irls_forms.hpp"

#include <algorithm>
#include <map>

#include <Eigen/Cholesky>

#include "common/parallel_for.hpp"

namespace fabl_core::detail
{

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

GroupWeights::GroupWeights(const Cells & cells, const GroupStructure & g, const SolverSettings & s, int classes)
: cells_(cells), s_(s), ridge_(s.effective_ridge()), joints_(g.joint_count), modalities_(g.modality_count),
  joint_(Eigen::MatrixXd::Ones(g.joint_count, classes)),          // W = 0 starts with unit weights
  modality_(Eigen::MatrixXd::Ones(g.modality_count, classes))
{}

double GroupWeights::update(int i, const Eigen::Ref<const Eigen::VectorXd> & w)
{
  Eigen::ArrayXd joint_sq = Eigen::ArrayXd::Zero(joints_);
  Eigen::ArrayXd modality_sq = Eigen::ArrayXd::Zero(modalities_);
  for (int c = 0; c < cells_.count(); ++c) {
    const double sq = w.segment(cells_.start[static_cast<std::size_t>(c)], cells_.length(c)).squaredNorm();
    joint_sq(cells_.joint[static_cast<std::size_t>(c)]) += sq;
    modality_sq(cells_.modality[static_cast<std::size_t>(c)]) += sq;
  }
  const Eigen::ArrayXd jn = joint_sq.sqrt();
  const Eigen::ArrayXd mn = modality_sq.sqrt();
  joint_.col(i) = (jn + s_.epsilon).inverse().matrix();
  modality_.col(i) = (mn + s_.epsilon).inverse().matrix();
  return s_.gamma_joint * jn.sum() + s_.gamma_modality * mn.sum() + 0.5 * ridge_ * w.squaredNorm();
}

namespace
{

/// [begin, end) of part k of @p count items split into @p parts nearly equal runs.
std::pair<Eigen::Index, Eigen::Index> run_of(Eigen::Index count, int parts, int k)
{
  return {count * k / parts, count * (k + 1) / parts};
}

/// Sums class objectives in class order, so that the total does not depend on the thread count.
double total(const std::vector<double> & parts)
{
  double sum = 0.0;
  for (double p : parts) {sum += p;}
  return sum;
}

}  // namespace

SamplesFormSolver::SamplesFormSolver(const Eigen::MatrixXd & Xp, const Cells & cells, int threads)
: Xp_(Xp), cells_(cells), threads_(threads), n_(Xp.cols()), packed_grams_(n_ * (n_ + 1) / 2, cells.count()),
  M_(static_cast<std::size_t>(threads), Eigen::MatrixXd(n_, n_))
{
  parallel_for(cells.count(), threads_, [&](int c, int t) {
      auto & G = M_[static_cast<std::size_t>(t)];
      G.setZero();
      G.selfadjointView<Eigen::Lower>().rankUpdate(
        Xp.middleRows(cells.start[static_cast<std::size_t>(c)], cells.length(c)).transpose());
      Eigen::Index p = 0;
      for (Eigen::Index col = 0; col < n_; ++col) {
        packed_grams_.col(c).segment(p, n_ - col) = G.col(col).tail(n_ - col);
        p += n_ - col;
      }
    });
}

double SamplesFormSolver::iterate(const Eigen::MatrixXd & R, GroupWeights & weights, Eigen::MatrixXd & Wp)
{
  const Eigen::Index classes = R.cols();
  S_.resize(cells_.count(), classes);
  for (Eigen::Index i = 0; i < classes; ++i) {
    for (int c = 0; c < cells_.count(); ++c) {S_(c, i) = 1.0 / weights.coefficient(c, static_cast<int>(i));}
  }
  // Every class's packed M at once (one, while all classes are alike), the rows of the product split over
  // the threads.
  const bool alike = weights.classes_alike();
  const Eigen::Index systems = alike ? 1 : classes;
  packed_M_.resize(packed_grams_.rows(), systems);
  parallel_for(threads_, threads_, [&](int k, int) {
      const auto [a, b] = run_of(packed_grams_.rows(), threads_, k);
      packed_M_.middleRows(a, b - a).noalias() = packed_grams_.middleRows(a, b - a) * S_.leftCols(systems);
    });
  Z_.resize(n_, classes);
  parallel_for(static_cast<int>(systems), threads_, [&](int i, int t) {
      auto & M = M_[static_cast<std::size_t>(t)];
      Eigen::Index p = 0;
      for (Eigen::Index col = 0; col < n_; ++col) {
        M.col(col).tail(n_ - col) = packed_M_.col(i).segment(p, n_ - col);
        p += n_ - col;
      }
      M.diagonal().array() += 1.0;
      Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(M);   // in place
      if (alike) {
        Z_ = llt.solve(R);
      } else {
        Z_.col(i) = llt.solve(R.col(i));
      }
    });
  // W = A^-1 X Z: one product per run of classes (a matrix product, not one per class).
  const int runs = static_cast<int>(std::min<Eigen::Index>(threads_, classes));
  parallel_for(runs, runs, [&](int k, int) {
      const auto [a, b] = run_of(classes, runs, k);
      Wp.middleCols(a, b - a).noalias() = Xp_ * Z_.middleCols(a, b - a);
    });
  std::vector<double> objective(static_cast<std::size_t>(classes));
  parallel_for(static_cast<int>(classes), threads_, [&](int i, int) {
      for (int c = 0; c < cells_.count(); ++c) {
        Wp.col(i).segment(cells_.start[static_cast<std::size_t>(c)], cells_.length(c)) *= S_(c, i);
      }
      objective[static_cast<std::size_t>(i)] = 0.5 * Z_.col(i).squaredNorm() + weights.update(i, Wp.col(i));
    });
  weights.mark_updated();
  return total(objective);
}

FeaturesFormSolver::FeaturesFormSolver(const Eigen::Ref<const Eigen::MatrixXd> & X, const Eigen::VectorXd * x_mean,
  const Eigen::MatrixXd & R, const Cells & cells, int threads)
: cells_(cells), threads_(threads), H_(static_cast<std::size_t>(threads))
{
  const Eigen::Index d = X.rows(), n = X.cols(), classes = R.cols();
  // Column blocks of X, gathered into cell order (and centred) one at a time per thread; each thread sums
  // into its own X X^T and X R, added up at the end.
  constexpr Eigen::Index kBlock = 512;
  const int blocks = static_cast<int>((n + kBlock - 1) / kBlock);
  std::vector<Eigen::MatrixXd> xr(static_cast<std::size_t>(threads_), Eigen::MatrixXd::Zero(d, classes));
  std::vector<Eigen::MatrixXd> block(static_cast<std::size_t>(threads_));
  for (auto & h : H_) {h.setZero(d, d);}
  parallel_for(blocks, threads_, [&](int b, int t) {
      const Eigen::Index c0 = b * kBlock, len = std::min(kBlock, n - c0);
      auto & B = block[static_cast<std::size_t>(t)];
      B.resize(d, len);
      for (Eigen::Index j = 0; j < len; ++j) {
        const auto column = X.col(c0 + j);
        for (Eigen::Index p = 0; p < d; ++p) {
          const auto k = cells.order[static_cast<std::size_t>(p)];
          B(p, j) = x_mean ? column(k) - (*x_mean)(k) : column(k);
        }
      }
      H_[static_cast<std::size_t>(t)].selfadjointView<Eigen::Lower>().rankUpdate(B);
      xr[static_cast<std::size_t>(t)].noalias() += B * R.middleRows(c0, len);
    });
  XXt_ = std::move(H_[0]);
  XR_ = std::move(xr[0]);
  for (std::size_t t = 1; t < H_.size(); ++t) {
    XXt_.triangularView<Eigen::Lower>() += H_[t];
    XR_ += xr[t];
  }
  H_[0].resize(d, d);
  rr_ = R.colwise().squaredNorm().transpose();
}

double FeaturesFormSolver::iterate(const Eigen::MatrixXd & R, GroupWeights & weights, Eigen::MatrixXd & Wp)
{
  const auto factor = [&](int i, int t) {
      auto & H = H_[static_cast<std::size_t>(t)];
      H.triangularView<Eigen::Lower>() = XXt_;
      for (int c = 0; c < cells_.count(); ++c) {
        H.diagonal().segment(cells_.start[static_cast<std::size_t>(c)], cells_.length(c)).array() +=
          weights.coefficient(c, i);
      }
      return Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower>(H);   // in place
    };
  const bool alike = weights.classes_alike();
  if (alike) {Wp = factor(0, 0).solve(XR_);}   // one system for every class
  std::vector<double> objective(static_cast<std::size_t>(R.cols()));
  parallel_for(static_cast<int>(R.cols()), threads_, [&](int i, int t) {
      if (!alike) {Wp.col(i) = factor(i, t).solve(XR_.col(i));}
      const auto w = Wp.col(i);
      const double quadratic = w.dot(XXt_.selfadjointView<Eigen::Lower>() * w);
      const double data = 0.5 * std::max(0.0, quadratic - 2.0 * w.dot(XR_.col(i)) + rr_(i));
      objective[static_cast<std::size_t>(i)] = data + weights.update(i, w);
    });
  weights.mark_updated();
  return total(objective);
}

}  // namespace fabl_core::detail
