#include "fabl_core/features/pyramid_features.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "fabl_core/errors.hpp"
#include "fabl_core/features/histogram_features.hpp"

namespace fabl_core
{

namespace
{

constexpr int kValuesPerJoint = 3 + 3 + 3 + 1;
constexpr int kProductsPerJoint = 3 + 3;

/// Values per joint of pyramid modality @p m (the four of FABL and the products).
int pyramid_axes_of(int m) {return m < kModalityCount ? axes_of(m) : 3;}

/// The products xy, xz, yz of each joint's three values in @p v [T x 3J].
Eigen::MatrixXd axis_products(const Eigen::MatrixXd & v)
{
  Eigen::MatrixXd p(v.rows(), v.cols());
  for (Eigen::Index k = 0; k < v.cols(); k += 3) {
    p.col(k) = v.col(k).cwiseProduct(v.col(k + 1));
    p.col(k + 1) = v.col(k).cwiseProduct(v.col(k + 2));
    p.col(k + 2) = v.col(k + 1).cwiseProduct(v.col(k + 2));
  }
  return p;
}
/// The products r_a l_a of each pair's joints' values @p v [T x 3J], axis by axis: [T x 3 pairs].
Eigen::MatrixXd left_right_couplings(const Eigen::MatrixXd & v, const std::vector<JointPair> & pairs)
{
  Eigen::MatrixXd c(v.rows(), 3 * static_cast<Eigen::Index>(pairs.size()));
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    for (int a = 0; a < 3; ++a) {
      c.col(static_cast<Eigen::Index>(3 * q) + a) = v.col(3 * pairs[q].first + a).cwiseProduct(v.col(3 * pairs[q].second + a));
    }
  }
  return c;
}

constexpr int kMaxLevels = 6;

double body_size(const SkeletonSequence & s, int torso)
{
  std::vector<double> per_frame;
  per_frame.reserve(static_cast<std::size_t>(s.frames()));
  for (int t = 0; t < s.frames(); ++t) {
    const Eigen::Vector3d c = s.position(t, torso);
    double sum = 0.0;
    for (int j = 0; j < s.joint_count; ++j) {sum += (s.position(t, j) - c).norm();}
    per_frame.push_back(sum / s.joint_count);
  }
  std::nth_element(per_frame.begin(), per_frame.begin() + per_frame.size() / 2, per_frame.end());
  const double m = per_frame[per_frame.size() / 2];
  return m > kPyramidMinBodySize ? m : 1.0;
}

}  // namespace

void pyramid_segment(int frames, int level, int part, int & begin, int & end)
{
  const int parts = 1 << level;
  begin = std::min(frames - 1, part * frames / parts);
  end = std::max(begin + 1, (part + 1) * frames / parts);
}

void PyramidRecipe::validate() const
{
  if (levels < 1 || levels > kMaxLevels) {
    throw ConfigError("pyramid recipe: levels = " + std::to_string(levels) + ", expected 1.." + std::to_string(kMaxLevels));
  }
  if (!(speed_exponent >= 0.0 && speed_exponent <= 1.0)) {
    throw ConfigError("pyramid recipe: speed_exponent = " + std::to_string(speed_exponent) + ", expected 0..1");
  }
}

double pyramid_speed_factor(double summed_speed, int frames, int joints, double exponent)
{
  if (exponent == 0.0) {return 1.0;}
  const double mean_speed = summed_speed / (static_cast<double>(frames) * std::max(1, joints - 1));
  return std::pow(std::max(mean_speed, kPyramidMinMeanSpeed), -exponent);
}

int PyramidRecipe::dimension(int joints) const
{
  return joints * (kValuesPerJoint + (second_moments ? kProductsPerJoint : 0)) * segments() * statistics() +
         angular_momentum_dimension(joints) + direction_dimension(joints) + coupling_dimension();
}

std::string PyramidRecipe::modality_name(int m) const
{
  if (has_couplings() && m == coupling_modality()) {return "left_right_couplings";}
  if (has_direction_histograms() && m == direction_modality()) {return "direction_histograms";}
  return fabl_core::modality_name(m);
}

void direction_histograms(const double * velocity, int joints, double * out)
{
  static_assert(kDirectionBins == 8, "the octants below are 8 directions");
  static constexpr int kPlanes[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  // The octant [k, k + 1) of (a, b), by (b < 0, a < 0, |b| > |a|): directions 0 (-a), 2 (-b), 4 (+a),
  // 6 (+b) and the diagonals between. The ratio t = min / max of |a| and |b| stands in for the angle
  // (atan2 costs ~20 ns, three times per joint and plane at each frame): 0 on an axis, 1 on a diagonal,
  // so the share f of direction k + 1 is t in an octant that starts on an axis and 1 - t in one that
  // starts on a diagonal; continuous across every boundary, -a's two sides included.
  static constexpr int kOctant[8] = {4, 5, 7, 6, 3, 2, 0, 1};
  static constexpr bool kFromDiagonal[8] = {false, true, true, false, true, false, false, true};
  std::fill(out, out + kDirectionsPerJoint * joints, 0.0);
  for (int j = 0; j < joints; ++j) {
    for (int q = 0; q < 3; ++q) {
      const double a = velocity[3 * j + kPlanes[q][0]], b = velocity[3 * j + kPlanes[q][1]];
      const double r = std::sqrt(a * a + b * b);
      if (!(r > 0.0)) {continue;}
      const double x = std::abs(a), y = std::abs(b);
      const bool steep = y > x;
      const int o = (b < 0 ? 4 : 0) + (a < 0 ? 2 : 0) + (steep ? 1 : 0);
      const double t = steep ? x / y : y / x;
      const double f = kFromDiagonal[o] ? 1.0 - t : t;
      double * h = out + kDirectionsPerJoint * j + kDirectionBins * q;
      h[kOctant[o]] += r * (1.0 - f);
      h[(kOctant[o] + 1) % kDirectionBins] += r * f;
    }
  }
}

std::vector<JointPair> mirrored_joint_pairs(const JointLayout & layout, const std::vector<int> & joints)
{
  std::vector<int> index(static_cast<std::size_t>(layout.size()), -1);   // layout joint -> position in joints
  for (std::size_t k = 0; k < (joints.empty() ? index.size() : joints.size()); ++k) {
    index[static_cast<std::size_t>(joints.empty() ? static_cast<int>(k) : joints[k])] = static_cast<int>(k);
  }
  std::vector<JointPair> pairs;
  for (int j = 0; j < layout.size(); ++j) {
    const auto & joint = layout.joints[static_cast<std::size_t>(j)];
    if (joint.side != BodySide::right || joint.mirror < 0 || joint.mirror >= layout.size()) {continue;}
    const int r = index[static_cast<std::size_t>(j)], l = index[static_cast<std::size_t>(joint.mirror)];
    if (r >= 0 && l >= 0) {pairs.emplace_back(r, l);}
  }
  return pairs;
}

Eigen::VectorXd pyramid_features(const SkeletonSequence & s, int torso, const PyramidRecipe & recipe)
{
  s.validate();
  if (s.frames() == 0) {throw InvalidInput("cannot compute features of a sequence without frames");}
  if (torso < 0 || torso >= s.joint_count) {throw InvalidInput("torso index out of range");}
  for (const auto & [r, l] : recipe.couplings) {
    if (r < 0 || l < 0 || r >= s.joint_count || l >= s.joint_count || r == l) {
      throw InvalidInput("left-right coupling (" + std::to_string(r) + ", " + std::to_string(l) +
              ") is not a pair of two of the sequence's " + std::to_string(s.joint_count) + " joints");
    }
  }
  const int T = s.frames(), J = s.joint_count;
  const double scale = 1.0 / body_size(s, torso);

  // Per-frame values, modality-major as in histogram_features(): [T x (J * axes)] per modality.
  const auto first_order = modality_values(s, torso);
  std::vector<Eigen::MatrixXd> v(first_order.begin(), first_order.end());
  // Velocity by central differences instead of the one-sided step: less tracker jitter.
  for (int t = 0; t < T; ++t) {
    const int a = std::max(0, t - 1), b = std::min(T - 1, t + 1);
    v[1].row(t) = b > a ? Eigen::RowVectorXd((s.positions.row(b) - s.positions.row(a)) / (b - a)) :
      Eigen::RowVectorXd::Zero(3 * J);
  }
  for (auto & m : v) {m *= scale;}
  if (recipe.speed_exponent > 0.0) {
    // How fast a person moves overall is the performer's as much as the action's: partly divided out.
    double sum = 0.0;
    for (int t = 0; t < T; ++t) {
      for (int j = 0; j < J; ++j) {
        if (j != torso) {sum += v[1].block<1, 3>(t, 3 * j).norm();}
      }
    }
    v[1] *= pyramid_speed_factor(sum, T, J, recipe.speed_exponent);
  }
  if (recipe.second_moments) {
    v.push_back(axis_products(v[0]));
    v.push_back(axis_products(v[1]));
  }

  Eigen::VectorXd f(recipe.dimension(J));
  int offset = 0;
  // Every statistic of every segment of each column of @p values, column by column (without the extremes
  // when not @p extremes).
  const auto summarise = [&](const Eigen::MatrixXd & values, bool extremes) {
      for (int col = 0; col < values.cols(); ++col) {
        for (int level = 0; level < recipe.levels; ++level) {
          for (int p = 0; p < (1 << level); ++p) {
            int begin = 0, end = 0;
            pyramid_segment(T, level, p, begin, end);
            const auto seg = values.col(col).segment(begin, end - begin);
            const double mean = seg.mean();
            const double var = (seg.array() - mean).square().mean();
            f(offset++) = mean;
            f(offset++) = std::sqrt(var);
            if (extremes) {
              f(offset++) = seg.minCoeff();
              f(offset++) = seg.maxCoeff();
            }
          }
        }
      }
    };
  // The mean alone of every segment of each column of @p values, column by column.
  const auto segment_means = [&](const auto & values) {
      for (int col = 0; col < values.cols(); ++col) {
        for (int level = 0; level < recipe.levels; ++level) {
          for (int p = 0; p < (1 << level); ++p) {
            int begin = 0, end = 0;
            pyramid_segment(T, level, p, begin, end);
            f(offset++) = values.col(col).segment(begin, end - begin).mean();
          }
        }
      }
    };
  for (const auto & values : v) {summarise(values, recipe.extremes);}
  if (recipe.has_angular_momentum()) {
    // (pose - its mean over the sequence) x velocity, segment means: the sequence's mean, not the
    // torso, is the centre, so that a joint far from the torso does not turn a straight track into one.
    const Eigen::MatrixXd & pose = v[0];
    const Eigen::MatrixXd & velocity = v[1];
    const Eigen::RowVectorXd centre = pose.colwise().mean();
    Eigen::MatrixXd turning(T, 3 * J);
    for (int j = 0; j < J; ++j) {
      for (int t = 0; t < T; ++t) {
        const double px = pose(t, 3 * j) - centre(3 * j), py = pose(t, 3 * j + 1) - centre(3 * j + 1),
          pz = pose(t, 3 * j + 2) - centre(3 * j + 2);
        const double vx = velocity(t, 3 * j), vy = velocity(t, 3 * j + 1), vz = velocity(t, 3 * j + 2);
        turning(t, 3 * j) = py * vz - pz * vy;
        turning(t, 3 * j + 1) = pz * vx - px * vz;
        turning(t, 3 * j + 2) = px * vy - py * vx;
      }
    }
    segment_means(turning);
  }
  if (recipe.has_direction_histograms()) {
    // Of the scaled velocity: the lengths scale by 1 / s as the other first-order values, the angles not.
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = v[1];
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> directions(T, kDirectionsPerJoint * J);
    for (int t = 0; t < T; ++t) {direction_histograms(rows.row(t).data(), J, directions.row(t).data());}
    segment_means(directions);
  }
  if (recipe.has_couplings()) {
    // Mean and deviation only: as good on the training subjects as all four statistics, and half the cost.
    summarise(left_right_couplings(v[0], recipe.couplings), false);
    summarise(left_right_couplings(v[1], recipe.couplings), false);
  }
  return f;
}

GroupStructure pyramid_feature_groups(const PyramidRecipe & recipe, int joints)
{
  GroupStructure g;
  g.modality_count = recipe.modalities();
  g.joint_count = joints;
  const int per_value = recipe.segments() * recipe.statistics();
  // The modalities with every statistic of every segment; the angular momentum's means follow.
  const int summarised = recipe.second_moments ? kPyramidModalityCount : kModalityCount;
  for (int m = 0; m < summarised; ++m) {
    for (int j = 0; j < joints; ++j) {
      for (int k = 0; k < pyramid_axes_of(m) * per_value; ++k) {
        g.modality_of.push_back(m);
        g.joint_of.push_back(j);
      }
    }
  }
  if (recipe.has_angular_momentum()) {   // means only, after every other modality
    for (int j = 0; j < joints; ++j) {
      for (int k = 0; k < 3 * recipe.segments(); ++k) {
        g.modality_of.push_back(kAngularMomentumModality);
        g.joint_of.push_back(j);
      }
    }
  }
  if (recipe.has_direction_histograms()) {   // means only, after the angular momentum's
    for (int j = 0; j < joints; ++j) {
      for (int k = 0; k < kDirectionsPerJoint * recipe.segments(); ++k) {
        g.modality_of.push_back(recipe.direction_modality());
        g.joint_of.push_back(j);
      }
    }
  }
  for (int source = 0; source < (recipe.has_couplings() ? 2 : 0); ++source) {   // pose, then velocity
    for (const auto & pair : recipe.couplings) {
      for (int k = 0; k < 3 * recipe.segments() * 2; ++k) {   // mean and deviation
        g.modality_of.push_back(recipe.coupling_modality());
        g.joint_of.push_back(pair.first);
      }
    }
  }
  return g;
}

}  // namespace fabl_core
