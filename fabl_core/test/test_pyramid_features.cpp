// The pyramid recipe: layout, invariances, short sequences; a model of this kind round-trips and streams.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "fabl_core/errors.hpp"
#include "fabl_core/evaluation/evaluation.hpp"
#include "fabl_core/model/model_io.hpp"
#include "fabl_core/features/pyramid_features.hpp"
#include "fabl_core/streaming/streaming_recognizer.hpp"
#include "fabl_core/testing/synthetic_data.hpp"
#include "fabl_core/learning/training.hpp"

namespace
{

constexpr double kTight = 1e-9;

fabl_core::FablModel pyramid_model()
{
  fabl_core::TrainingOptions o;
  o.kind = fabl_core::FeatureKind::pyramid;
  o.recipe.name = "pyramid";
  o.standardize = true;
  return fabl_core::testing::synthetic_model(o);
}

/// @p text without the whole line (indentation included) on which @p at lies: a model file from before a key.
std::string without_line(std::string text, std::size_t at)
{
  const auto line = text.rfind('\n', at) + 1;
  text.erase(line, text.find('\n', at) - line + 1);
  return text;
}

/// parse_model(@p text, @p source) fails with a ParseError whose message names each of @p words.
void expect_parse_error_naming(const std::string & text, const std::string & source, const std::vector<std::string> & words)
{
  try {
    fabl_core::parse_model(text, source);
    ADD_FAILURE() << source << " was taken";
  } catch (const fabl_core::ParseError & e) {
    for (const auto & w : words) {EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << w << ": " << e.what();}
  }
}

TEST(PyramidFeatures, layout_is_modality_joint_axis_segment_statistic)
{
  const fabl_core::PyramidRecipe r;   // 3 levels: 7 segments, mean and spread
  EXPECT_EQ(r.segments(), 7);
  EXPECT_EQ(r.dimension(15), 15 * 10 * 7 * 2);
  const auto g = fabl_core::pyramid_feature_groups(r, 15);
  ASSERT_EQ(g.dimension(), r.dimension(15));
  // Modality 0 (pose) holds 15 joints x 3 axes x 14 values; joint 1 starts after joint 0's 42.
  EXPECT_EQ(g.modality_of[15 * 42 - 1], 0);
  EXPECT_EQ(g.modality_of[15 * 42], 1);
  EXPECT_EQ(g.joint_of[42], 1);
  EXPECT_EQ(g.modality_of.back(), 3);
}

TEST(PyramidFeatures, whole_sequence_mean_of_a_static_pose_by_hand)
{
  // Torso at the origin, one joint at (0.3, 0, 0.4): distance 0.5, body size = mean distance of both
  // joints to the torso = 0.25. Pose x = 0.3 / 0.25 = 1.2 in every segment, spread 0; velocity 0; reach 2.
  fabl_core::SkeletonSequence s;
  s.joint_count = 2;
  s.positions = fabl_core::FrameMatrix::Zero(8, 6);
  for (int t = 0; t < 8; ++t) {
    s.positions(t, 3) = 0.3;
    s.positions(t, 5) = 0.4;
    s.timestamps.push_back(t);
  }
  const fabl_core::PyramidRecipe r;
  const auto f = fabl_core::pyramid_features(s, 0, r);
  const int per_axis = 14;
  const int joint1_x = 1 * 3 * per_axis;
  EXPECT_NEAR(f(joint1_x + 0), 1.2, kTight);       // mean over the whole sequence
  EXPECT_NEAR(f(joint1_x + 1), 0.0, kTight);       // spread
  EXPECT_NEAR(f(joint1_x + 13), 0.0, kTight);      // spread of the last quarter
  const int reach_joint1 = 3 * (2 * 3 * per_axis) + 1 * per_axis;   // after 3 modalities of 2 joints x 3 axes
  ASSERT_EQ(f.size(), 3 * (2 * 3 * per_axis) + 2 * per_axis);
  EXPECT_NEAR(f(reach_joint1), 2.0, kTight);
  const int velocity_block = 2 * 3 * per_axis;
  EXPECT_NEAR(f.segment(velocity_block, 2 * 3 * per_axis).cwiseAbs().maxCoeff(), 0.0, kTight);
}

TEST(PyramidFeatures, second_moments_are_the_products_of_each_joints_axes_by_hand)
{
  // Torso at the origin; joint 1 moves along the diagonal x = y at 0.1 per frame, z = 0.5 still, 1 level.
  // Scaled by the body size s, the pose products are xy = x^2 / s^2, xz, yz; the velocity products of
  // (0.1, 0.1, 0) / s are 0.01 / s^2, 0, 0 (also at the ends, whose one-sided steps are the same).
  fabl_core::SkeletonSequence s;
  s.joint_count = 2;
  s.positions = fabl_core::FrameMatrix::Zero(5, 6);
  for (int t = 0; t < 5; ++t) {
    s.positions(t, 3) = s.positions(t, 4) = 0.1 * t;
    s.positions(t, 5) = 0.5;
    s.timestamps.push_back(t);
  }
  fabl_core::PyramidRecipe r;
  r.levels = 1;
  r.second_moments = true;
  const auto f = fabl_core::pyramid_features(s, 0, r);
  ASSERT_EQ(f.size(), r.dimension(2));
  ASSERT_EQ(r.dimension(2), 2 * 16 * 1 * 2);
  const auto g = fabl_core::pyramid_feature_groups(r, 2);
  ASSERT_EQ(g.dimension(), f.size());
  EXPECT_EQ(g.modality_count, fabl_core::kPyramidModalityCount);
  // Body size: the median over frames of (0 + |p_1 - p_torso|) / 2.
  std::vector<double> sizes;
  for (int t = 0; t < 5; ++t) {sizes.push_back(std::sqrt(2 * 0.01 * t * t + 0.25) / 2);}
  std::sort(sizes.begin(), sizes.end());
  const double b = sizes[2];
  // The first-order modalities are those without second moments.
  fabl_core::PyramidRecipe first_order = r;
  first_order.second_moments = false;
  const int d1 = first_order.dimension(2);
  EXPECT_LT((f.head(d1) - fabl_core::pyramid_features(s, 0, first_order)).cwiseAbs().maxCoeff(), kTight);
  // Pose products of joint 1: after joint 0's 3 axes x (mean, spread).
  const int pose1 = d1 + 3 * 2;
  double xy = 0, xz = 0;
  for (int t = 0; t < 5; ++t) {
    xy += (0.1 * t) * (0.1 * t) / (b * b) / 5;
    xz += (0.1 * t) * 0.5 / (b * b) / 5;
  }
  EXPECT_NEAR(f(pose1), xy, kTight);
  EXPECT_NEAR(f(pose1 + 2), xz, kTight);
  EXPECT_NEAR(f(pose1 + 4), xz, kTight);   // yz = xz here
  EXPECT_GT(f(pose1 + 1), 0.0);           // the product changes over the sequence
  const int velocity1 = d1 + 2 * 3 * 2 + 3 * 2;
  EXPECT_NEAR(f(velocity1), 0.01 / (b * b), kTight);
  EXPECT_NEAR(f(velocity1 + 1), 0.0, kTight);   // constant velocity: no spread
  EXPECT_NEAR(f(velocity1 + 2), 0.0, kTight);   // xz
  EXPECT_EQ(g.modality_of[static_cast<std::size_t>(velocity1)], fabl_core::kPyramidModalityCount - 1);
  EXPECT_EQ(g.joint_of[static_cast<std::size_t>(velocity1)], 1);
  EXPECT_STREQ(fabl_core::modality_name(g.modality_of[static_cast<std::size_t>(pose1)]), "pose_products");
}

TEST(PyramidFeatures, angular_momentum_of_a_circle_and_of_a_line_by_hand)
{
  // Joint 1 goes once round a circle of radius 0.3 about (0.2, 0.4, 0.5) in the plane z = 0.5, in 40 frames
  // at angle w = 2 pi / 40 per frame; joint 2 goes to and fro along a line. Torso at the origin, 1 level.
  // (p - mean p) x velocity is r^2 sin(w) along z in every frame, the one-sided ends too (their step is
  // a chord of the same circle); along a line the two are parallel: 0.
  constexpr int T = 40;
  constexpr double r = 0.3, w = 2 * M_PI / T;
  fabl_core::SkeletonSequence s;
  s.joint_count = 3;
  s.positions = fabl_core::FrameMatrix::Zero(T, 9);
  for (int t = 0; t < T; ++t) {
    s.positions.block<1, 3>(t, 3) << 0.2 + r * std::cos(w * t), 0.4 + r * std::sin(w * t), 0.5;
    const double u = std::sin(3 * w * t);
    s.positions.block<1, 3>(t, 6) << 0.1 + 0.2 * u, -0.3 + 0.1 * u, 0.4 - 0.05 * u;
    s.timestamps.push_back(t);
  }
  fabl_core::PyramidRecipe am;
  am.levels = 1;
  am.second_moments = am.angular_momentum = true;
  fabl_core::PyramidRecipe products = am;
  products.angular_momentum = false;
  const auto f = fabl_core::pyramid_features(s, 0, am);
  const int d = products.dimension(3);
  ASSERT_EQ(am.dimension(3), d + 3 * 3 * 1);
  ASSERT_EQ(f.size(), am.dimension(3));
  // The rest of the vector is that of the second moments alone: the angular momentum only follows it.
  EXPECT_LT((f.head(d) - fabl_core::pyramid_features(s, 0, products)).cwiseAbs().maxCoeff(), kTight);
  std::vector<double> sizes;
  for (int t = 0; t < T; ++t) {
    sizes.push_back((s.positions.block<1, 3>(t, 3).norm() + s.positions.block<1, 3>(t, 6).norm()) / 3);
  }
  std::nth_element(sizes.begin(), sizes.begin() + T / 2, sizes.end());
  const double b = sizes[T / 2];
  // Joint j, axis a: d + 3 j + a (one segment).
  EXPECT_NEAR(f(d + 3 * 1 + 0), 0.0, kTight);
  EXPECT_NEAR(f(d + 3 * 1 + 1), 0.0, kTight);
  EXPECT_NEAR(f(d + 3 * 1 + 2), r * r * std::sin(w) / (b * b), kTight);
  for (int a = 0; a < 3; ++a) {EXPECT_NEAR(f(d + 3 * 2 + a), 0.0, kTight) << "axis " << a;}
  // Turning the other way turns the sign.
  fabl_core::SkeletonSequence back = s;
  back.positions = s.positions.colwise().reverse();
  EXPECT_NEAR(fabl_core::pyramid_features(back, 0, am)(d + 3 * 1 + 2), -f(d + 3 * 1 + 2), kTight);
  const auto g = fabl_core::pyramid_feature_groups(am, 3);
  ASSERT_EQ(g.dimension(), f.size());
  EXPECT_EQ(g.modality_count, fabl_core::kAngularMomentumModality + 1);
  EXPECT_EQ(g.modality_of[static_cast<std::size_t>(d + 3 * 1 + 2)], fabl_core::kAngularMomentumModality);
  EXPECT_EQ(g.joint_of[static_cast<std::size_t>(d + 3 * 1 + 2)], 1);
  EXPECT_STREQ(fabl_core::modality_name(fabl_core::kAngularMomentumModality), "angular_momentum");
  // Without the second moments it is not there: it is one of them.
  fabl_core::PyramidRecipe alone;
  alone.levels = 1;
  alone.angular_momentum = true;
  EXPECT_EQ(alone.dimension(3), (fabl_core::PyramidRecipe{1, false, false, false, false, {}}.dimension(3)));
}

TEST(PyramidFeatures, left_right_couplings_by_hand)
{
  // Torso at the origin; joints 1 and 2 a right and left hand, 3 and 4 a right and left foot. The hands
  // swing out and in together (x mirrored, y equal: a clap), the feet against each other (walking).
  constexpr int T = 30;
  fabl_core::JointLayout layout;
  layout.name = "five";
  layout.joints = {{"torso", -1, fabl_core::BodySide::center, -1}, {"r_hand", 0, fabl_core::BodySide::right, 2},
    {"l_hand", 0, fabl_core::BodySide::left, 1}, {"r_foot", 0, fabl_core::BodySide::right, 4},
    {"l_foot", 0, fabl_core::BodySide::left, 3}};
  layout.torso = 0;
  layout.validate();
  const auto pairs = fabl_core::mirrored_joint_pairs(layout, {});
  ASSERT_EQ(pairs, (std::vector<fabl_core::JointPair>{{1, 2}, {3, 4}}));
  // Of the joints 0, 2, 3, 4 only the feet are a pair: positions 2 and 3 of those.
  EXPECT_EQ(fabl_core::mirrored_joint_pairs(layout, {0, 2, 3, 4}), (std::vector<fabl_core::JointPair>{{2, 3}}));
  fabl_core::SkeletonSequence s;
  s.joint_count = 5;
  s.positions = fabl_core::FrameMatrix::Zero(T, 15);
  for (int t = 0; t < T; ++t) {
    const double u = 0.2 + 0.1 * std::sin(0.4 * t), v = 0.15 * std::sin(0.3 * t);
    s.positions.block<1, 3>(t, 3) << u, 0.5, 0.1;
    s.positions.block<1, 3>(t, 6) << -u, 0.5, 0.1;
    s.positions.block<1, 3>(t, 9) << 0.15, -0.8, v;
    s.positions.block<1, 3>(t, 12) << -0.15, -0.8, -v;
    s.timestamps.push_back(t);
  }
  fabl_core::PyramidRecipe plain;
  plain.levels = 1;
  fabl_core::PyramidRecipe r = plain;
  r.couplings = pairs;
  const auto f = fabl_core::pyramid_features(s, 0, r);
  const int d = plain.dimension(5);
  ASSERT_EQ(r.coupling_dimension(), 2 * 6 * 1 * 2);
  ASSERT_EQ(f.size(), d + r.coupling_dimension());
  EXPECT_LT((f.head(d) - fabl_core::pyramid_features(s, 0, plain)).cwiseAbs().maxCoeff(), kTight);
  std::vector<double> sizes;
  for (int t = 0; t < T; ++t) {
    double sum = 0.0;
    for (int j = 1; j < 5; ++j) {sum += s.positions.block<1, 3>(t, 3 * j).norm();}
    sizes.push_back(sum / 5);
  }
  std::nth_element(sizes.begin(), sizes.begin() + T / 2, sizes.end());
  const double b2 = sizes[T / 2] * sizes[T / 2];
  // The mean and deviation over the frames of x(t) / b^2: x the product of two joints' coordinates.
  const auto expect_statistics = [&](int at, const std::vector<double> & x, const std::string & what) {
      double mean = 0.0, var = 0.0;
      for (double e : x) {mean += e / b2;}
      mean /= T;
      for (double e : x) {var += (e / b2 - mean) * (e / b2 - mean);}
      EXPECT_NEAR(f(at), mean, kTight) << what;
      EXPECT_NEAR(f(at + 1), std::sqrt(var / T), kTight) << what;
    };
  // Pose couplings: pair, axis, (one segment) mean, deviation; then the velocity couplings.
  const auto column = [&](int j, int a, bool velocity) {
      std::vector<double> x;
      for (int t = 0; t < T; ++t) {
        const int p = std::max(0, t - 1), n = std::min(T - 1, t + 1);
        x.push_back(velocity ? (s.positions(n, 3 * j + a) - s.positions(p, 3 * j + a)) / (n - p) : s.positions(t, 3 * j + a));
      }
      return x;
    };
  for (int q = 0; q < 2; ++q) {
    for (int a = 0; a < 3; ++a) {
      for (const bool velocity : {false, true}) {
        const auto right = column(pairs[static_cast<std::size_t>(q)].first, a, velocity);
        const auto left = column(pairs[static_cast<std::size_t>(q)].second, a, velocity);
        std::vector<double> x;
        for (int t = 0; t < T; ++t) {x.push_back(right[static_cast<std::size_t>(t)] * left[static_cast<std::size_t>(t)]);}
        expect_statistics(d + (velocity ? 12 : 0) + 2 * (3 * q + a), x,
          (velocity ? "velocity" : "pose") + std::string(" pair ") + std::to_string(q) + " axis " + std::to_string(a));
      }
    }
  }
  // Hands moving mirror-wise: their x velocities are opposite (coupling < 0); feet in z likewise; a clap
  // with the y axis swapped for the feet's z would be > 0. The feet's pose coupling in z is -v^2 <= 0.
  EXPECT_LT(f(d + 12 + 2 * 0), 0.0);
  EXPECT_LT(f(d + 2 * (3 + 2)), 0.0);
  const auto g = fabl_core::pyramid_feature_groups(r, 5);
  ASSERT_EQ(g.dimension(), f.size());
  EXPECT_EQ(g.modality_count, fabl_core::kModalityCount + 1);
  EXPECT_EQ(r.coupling_modality(), fabl_core::kModalityCount);
  // Grouped with the pair's right joint: the feet's velocity couplings with joint 3.
  EXPECT_EQ(g.modality_of[static_cast<std::size_t>(d + 12 + 6)], fabl_core::kModalityCount);
  EXPECT_EQ(g.joint_of[static_cast<std::size_t>(d + 12 + 6)], 3);
  EXPECT_EQ(g.joint_of[static_cast<std::size_t>(d)], 1);
  EXPECT_EQ(r.modality_name(r.coupling_modality()), "left_right_couplings");
  EXPECT_EQ(r.modality_name(1), "frame_displacement");
  // After the second moments and the angular momentum, they are still last.
  fabl_core::PyramidRecipe all = r;
  all.second_moments = all.angular_momentum = true;
  EXPECT_EQ(all.coupling_modality(), fabl_core::kAngularMomentumModality + 1);
  const auto fa = fabl_core::pyramid_features(s, 0, all);
  EXPECT_LT((fa.tail(r.coupling_dimension()) - f.tail(r.coupling_dimension())).cwiseAbs().maxCoeff(), kTight);
  // With the extremes, the couplings keep their mean and deviation alone.
  fabl_core::PyramidRecipe extremes = r;
  extremes.extremes = true;
  EXPECT_EQ(extremes.coupling_dimension(), r.coupling_dimension());
  const auto fe = fabl_core::pyramid_features(s, 0, extremes);
  EXPECT_LT((fe.tail(r.coupling_dimension()) - f.tail(r.coupling_dimension())).cwiseAbs().maxCoeff(), kTight);
  EXPECT_EQ(fabl_core::pyramid_feature_groups(extremes, 5).dimension(), fe.size());
  // A pair that is not two of the sequence's joints is refused.
  fabl_core::PyramidRecipe bad = plain;
  bad.couplings = {{1, 5}};
  EXPECT_THROW(fabl_core::pyramid_features(s, 0, bad), fabl_core::InvalidInput);
  bad.couplings = {{2, 2}};
  EXPECT_THROW(fabl_core::pyramid_features(s, 0, bad), fabl_core::InvalidInput);
}

TEST(PyramidFeatures, extremes_are_each_segments_minimum_and_maximum_by_hand)
{
  // Torso at the origin; joint 1 rises (y = 0.1, 0.3, 0.9, 0.5, 0.2: up and back) at x = 0.4; 2 levels.
  // After mean and deviation, each segment's minimum and maximum: the whole 0.1 .. 0.9, the first half
  // (frames 0-1) 0.1 .. 0.3, the second (2-4) 0.2 .. 0.9, all over the body size.
  fabl_core::SkeletonSequence s;
  s.joint_count = 2;
  s.positions = fabl_core::FrameMatrix::Zero(5, 6);
  const double y[] = {0.1, 0.3, 0.9, 0.5, 0.2};
  for (int t = 0; t < 5; ++t) {
    s.positions(t, 3) = 0.4;
    s.positions(t, 4) = y[t];
    s.timestamps.push_back(t);
  }
  fabl_core::PyramidRecipe r;
  r.levels = 2;
  r.extremes = true;
  const auto f = fabl_core::pyramid_features(s, 0, r);
  ASSERT_EQ(r.statistics(), 4);
  ASSERT_EQ(f.size(), r.dimension(2));
  ASSERT_EQ(r.dimension(2), 2 * 10 * 3 * 4);
  const auto g = fabl_core::pyramid_feature_groups(r, 2);
  ASSERT_EQ(g.dimension(), f.size());
  std::vector<double> sizes;
  for (int t = 0; t < 5; ++t) {sizes.push_back(std::hypot(0.4, y[t]) / 2);}
  std::sort(sizes.begin(), sizes.end());
  const double b = sizes[2];
  // Pose y of joint 1: after joint 0's 3 axes and joint 1's x, 3 segments x 4 statistics each.
  const int pose1y = (3 + 1) * 12;
  EXPECT_NEAR(f(pose1y + 2), 0.1 / b, kTight);
  EXPECT_NEAR(f(pose1y + 3), 0.9 / b, kTight);
  EXPECT_NEAR(f(pose1y + 4 + 2), 0.1 / b, kTight);
  EXPECT_NEAR(f(pose1y + 4 + 3), 0.3 / b, kTight);
  EXPECT_NEAR(f(pose1y + 8 + 2), 0.2 / b, kTight);
  EXPECT_NEAR(f(pose1y + 8 + 3), 0.9 / b, kTight);
  // Velocity y of joint 1 (central differences, one-sided at the ends): 0.2, 0.4, 0.1, -0.35, -0.3.
  const int velocity1y = 2 * 3 * 12 + pose1y;
  EXPECT_NEAR(f(velocity1y + 2), -0.35 / b, kTight);
  EXPECT_NEAR(f(velocity1y + 3), 0.4 / b, kTight);
  // The mean and the deviation are those without extremes, in the same order.
  fabl_core::PyramidRecipe plain = r;
  plain.extremes = false;
  const auto p = fabl_core::pyramid_features(s, 0, plain);
  ASSERT_EQ(p.size() * 2, f.size());
  for (Eigen::Index k = 0; k < p.size(); k += 2) {
    EXPECT_NEAR(f(2 * k), p(k), kTight) << k;
    EXPECT_NEAR(f(2 * k + 1), p(k + 1), kTight) << k;
  }
  // Each segment's minimum is at most its mean, its maximum at least.
  for (Eigen::Index k = 0; k < f.size(); k += 4) {
    EXPECT_LE(f(k + 2), f(k) + kTight) << k;
    EXPECT_GE(f(k + 3), f(k) - kTight) << k;
  }
}

TEST(PyramidFeatures, invariant_to_translation_and_body_size)
{
  const auto s = fabl_core::testing::synthetic_skeleton(1, 2, 3);
  const fabl_core::PyramidRecipe r;
  const auto f = fabl_core::pyramid_features(s, 0, r);
  auto moved = s;
  auto bigger = s;
  for (int t = 0; t < s.frames(); ++t) {
    for (int j = 0; j < 3; ++j) {moved.positions.row(t).segment<3>(3 * j) += Eigen::RowVector3d(1.0, -2.0, 0.3);}
  }
  bigger.positions *= 1.7;   // a taller person, same motion
  EXPECT_LT((fabl_core::pyramid_features(moved, 0, r) - f).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((fabl_core::pyramid_features(bigger, 0, r) - f).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(PyramidFeatures, sequences_shorter_than_the_pyramid_still_give_finite_features)
{
  auto s = fabl_core::testing::synthetic_skeleton(0, 1, 1);
  s.positions.conservativeResize(1, Eigen::NoChange);
  s.timestamps.resize(1);
  const auto f = fabl_core::pyramid_features(s, 0, fabl_core::PyramidRecipe{});
  EXPECT_TRUE(f.allFinite());
  fabl_core::PyramidRecipe bad;
  bad.levels = 0;
  EXPECT_THROW(bad.validate(), fabl_core::ConfigError);
}

TEST(PyramidFeatures, model_round_trips_with_its_standardisation)
{
  const auto m = pyramid_model();
  ASSERT_EQ(m.feature_mean.size(), m.feature_dimension());
  const auto back = fabl_core::parse_model(fabl_core::model_to_yaml(m), "pyramid.yaml");
  EXPECT_EQ(back.kind, fabl_core::FeatureKind::pyramid);
  EXPECT_EQ(back.pyramid.levels, m.pyramid.levels);
  EXPECT_TRUE((back.feature_mean.array() == m.feature_mean.array()).all());
  EXPECT_TRUE((back.feature_scale.array() == m.feature_scale.array()).all());
  for (int c = 0; c < 3; ++c) {EXPECT_EQ(back.classify(fabl_core::testing::synthetic_skeleton(c, 4, 6)).label, c);}
}

/// A flag of the pyramid recipe stored in model files under @p key: a model with it round-trips; a file
/// written before the key existed loads with it false (and its weights must fit that); the key set on
/// weights that do not fit it, or a value that is not a bool, is refused.
void expect_optional_recipe_flag(const std::string & key, bool fabl_core::PyramidRecipe::* flag)
{
  SCOPED_TRACE(key);
  fabl_core::TrainingOptions o;
  o.kind = fabl_core::FeatureKind::pyramid;
  o.recipe.name = "pyramid";
  o.standardize = true;
  o.pyramid.*flag = true;
  const auto m = fabl_core::testing::synthetic_model(o);
  const auto back = fabl_core::parse_model(fabl_core::model_to_yaml(m), key + ".yaml");
  EXPECT_TRUE(back.pyramid.*flag);
  EXPECT_EQ(back.feature_dimension(), m.feature_dimension());
  for (int c = 0; c < 3; ++c) {EXPECT_EQ(back.classify(fabl_core::testing::synthetic_skeleton(c, 4, 6)).label, c);}
  const auto plain = fabl_core::model_to_yaml(pyramid_model());
  const std::string off = key + ": false";
  const auto at = plain.find(off);
  ASSERT_NE(at, std::string::npos);
  const auto old = without_line(plain, at);
  EXPECT_FALSE(fabl_core::parse_model(old, "old.yaml").pyramid.*flag);
  std::string wrong = plain;
  wrong.replace(at, off.size(), key + ": true");
  EXPECT_THROW(fabl_core::parse_model(wrong, "wrong.yaml"), fabl_core::ParseError);
  std::string bad = plain;
  bad.replace(at, off.size(), key + ": maybe");
  EXPECT_THROW(fabl_core::parse_model(bad, "bad.yaml"), fabl_core::ParseError);
}

TEST(PyramidFeatures, second_moments_round_trip_and_older_model_files_have_none)
{
  expect_optional_recipe_flag("second_moments", &fabl_core::PyramidRecipe::second_moments);
}

TEST(PyramidFeatures, angular_momentum_round_trips_and_older_model_files_have_none)
{
  fabl_core::TrainingOptions o;
  o.kind = fabl_core::FeatureKind::pyramid;
  o.recipe.name = "pyramid";
  o.standardize = true;
  o.pyramid.second_moments = o.pyramid.angular_momentum = true;
  const auto with = fabl_core::testing::synthetic_model(o);
  const auto back = fabl_core::parse_model(fabl_core::model_to_yaml(with), "with.yaml");
  EXPECT_TRUE(back.pyramid.has_angular_momentum());
  EXPECT_EQ(back.feature_dimension(), with.feature_dimension());
  for (int c = 0; c < 3; ++c) {EXPECT_EQ(back.classify(fabl_core::testing::synthetic_skeleton(c, 4, 6)).label, c);}
  // A model with the products alone, as every file before the key: without the key it has none.
  o.pyramid.angular_momentum = false;
  const auto products = fabl_core::model_to_yaml(fabl_core::testing::synthetic_model(o));
  const std::string off = "angular_momentum: false";
  const auto at = products.find(off);
  ASSERT_NE(at, std::string::npos);
  const auto old = without_line(products, at);
  const auto old_model = fabl_core::parse_model(old, "old.yaml");
  EXPECT_FALSE(old_model.pyramid.has_angular_momentum());
  // Claimed where the weights do not have it: refused, as is a value that is not true or false.
  std::string wrong = products;
  wrong.replace(at, off.size(), "angular_momentum: true");
  EXPECT_THROW(fabl_core::parse_model(wrong, "wrong.yaml"), fabl_core::ParseError);
  std::string bad = products;
  bad.replace(at, off.size(), "angular_momentum: 2");
  EXPECT_THROW(fabl_core::parse_model(bad, "bad.yaml"), fabl_core::ParseError);
  // Without the second moments the key may not say true (it would mean nothing).
  const auto plain = fabl_core::model_to_yaml(pyramid_model());
  std::string lone = plain;
  const auto p = lone.find(off);
  ASSERT_NE(p, std::string::npos);
  lone.replace(p, off.size(), "angular_momentum: true");
  expect_parse_error_naming(lone, "lone.yaml", {"second_moments"});
}

TEST(PyramidFeatures, direction_histograms_by_hand)
{
  // One joint's velocity at a time, straight into direction_histograms(): along +x the xy and xz planes
  // see angle 0, (atan2 + pi) / (2 pi / 8) = 4, all of its length in direction 4; the yz plane sees none.
  constexpr int B = fabl_core::kDirectionBins;
  ASSERT_EQ(B, 8);
  double h[fabl_core::kDirectionsPerJoint];
  const auto histogram = [&](double x, double y, double z) {
      const double v[3] = {x, y, z};
      fabl_core::direction_histograms(v, 1, h);
    };
  const auto sum = [&] {double s = 0; for (double x : h) {s += x;} return s;};
  histogram(0.5, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(h[0 * B + 4], 0.5);   // xy
  EXPECT_DOUBLE_EQ(h[1 * B + 4], 0.5);   // xz
  EXPECT_DOUBLE_EQ(sum(), 1.0);
  // 22.5 degrees in the xy plane, between directions 4 and 5: the share of 5 is tan(22.5 degrees); at 45
  // degrees all of it; at 67.5 degrees between 5 and 6 the share of 6 is 1 - tan(22.5 degrees).
  histogram(std::cos(M_PI / 8), std::sin(M_PI / 8), 0.0);
  EXPECT_NEAR(h[4], 1 - std::tan(M_PI / 8), kTight);
  EXPECT_NEAR(h[5], std::tan(M_PI / 8), kTight);
  histogram(1.0, 1.0, 0.0);
  EXPECT_NEAR(h[5], std::sqrt(2.0), kTight);
  EXPECT_NEAR(h[4] + h[6], 0.0, kTight);
  histogram(std::cos(3 * M_PI / 8), std::sin(3 * M_PI / 8), 0.0);
  EXPECT_NEAR(h[5], std::tan(M_PI / 8), kTight);
  EXPECT_NEAR(h[6], 1 - std::tan(M_PI / 8), kTight);
  // Every direction k at angle -pi + k pi / 4 is all in bin k, in each octant's order.
  for (int k = 0; k < B; ++k) {
    const double angle = -M_PI + k * M_PI / 4;
    histogram(std::cos(angle), std::sin(angle), 0.0);
    EXPECT_NEAR(h[k], 1.0, 1e-12) << "direction " << k;
    // The lengths in the three planes: 1 in xy, |cos| in xz, |sin| in yz.
    EXPECT_NEAR(sum(), 1 + std::abs(std::cos(angle)) + std::abs(std::sin(angle)), 1e-12) << "direction " << k;
    // Either side of it by a little: almost all still in k, the rest in the neighbour on that side.
    for (const double side : {-1e-7, 1e-7}) {
      histogram(std::cos(angle + side), std::sin(angle + side), 0.0);
      EXPECT_NEAR(h[k], 1.0, 1e-6) << "direction " << k << " side " << side;
      EXPECT_GT(h[(k + (side > 0 ? 1 : B - 1)) % B], 0.0) << "direction " << k << " side " << side;
    }
  }
  histogram(0.0, 0.0, 2.0);
  EXPECT_DOUBLE_EQ(h[1 * B + 6], 2.0);   // xz: atan2(2, 0) = pi / 2
  EXPECT_DOUBLE_EQ(h[2 * B + 6], 2.0);   // yz
  EXPECT_DOUBLE_EQ(sum(), 4.0);
  // Either side of -x (atan2 = pi or -pi) is direction 0: no jump where the angle wraps round.
  histogram(-1.0, 1e-12, 0.0);
  EXPECT_NEAR(h[0], 1.0, 1e-9);
  histogram(-1.0, -1e-12, 0.0);
  EXPECT_NEAR(h[0], 1.0, 1e-9);
  histogram(0.0, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(sum(), 0.0);

  // In the features: joint 1 draws an L in 40 frames, 20 along +x then 20 along +y (torso still at the
  // origin, 2 levels). Its xy histogram's first half is direction 4, its second direction 6 (atan2 = pi/2).
  constexpr int T = 40;
  fabl_core::SkeletonSequence s;
  s.joint_count = 2;
  s.positions = fabl_core::FrameMatrix::Zero(T, 6);
  for (int t = 0; t < T; ++t) {
    s.positions.block<1, 3>(t, 3) << 0.5 + 0.01 * std::min(t, 20), 0.3 + 0.01 * std::max(0, t - 20), 0.2;
    s.timestamps.push_back(t);
  }
  fabl_core::PyramidRecipe with;
  with.levels = 2;
  with.second_moments = with.angular_momentum = with.direction_histograms = true;
  fabl_core::PyramidRecipe without = with;
  without.direction_histograms = false;
  const auto f = fabl_core::pyramid_features(s, 0, with);
  const int d = without.dimension(2), S = 3;
  ASSERT_EQ(with.direction_dimension(2), 2 * fabl_core::kDirectionsPerJoint * S);
  ASSERT_EQ(f.size(), d + with.direction_dimension(2));
  ASSERT_EQ(with.dimension(2), f.size());
  // The rest is the vector without them: they follow the angular momentum's means.
  EXPECT_LT((f.head(d) - fabl_core::pyramid_features(s, 0, without)).cwiseAbs().maxCoeff(), kTight);
  std::vector<double> sizes;   // the body size: the median of the mean joint distance to the torso
  for (int t = 0; t < T; ++t) {sizes.push_back(s.positions.block<1, 3>(t, 3).norm() / 2);}
  std::nth_element(sizes.begin(), sizes.begin() + T / 2, sizes.end());
  const double size = sizes[T / 2];
  // Joint j, plane q, direction k, segment i: d + ((j * 3 + q) * B + k) * S + i. Segment 1 (frames 0-19)
  // moves along +x at 0.01 a frame; segment 2 (20-39) along +y, but for frame 20, the corner, whose central
  // difference (0.005, 0.005) is at 45 degrees: direction 5.
  const auto at = [&](int j, int q, int k, int i) {return f(d + ((j * 3 + q) * B + k) * S + i);};
  const double corner = 0.005 * std::sqrt(2.0);
  EXPECT_NEAR(at(1, 0, 4, 1), 0.01 / size, 1e-12);
  EXPECT_NEAR(at(1, 0, 6, 1), 0.0, 1e-12);
  EXPECT_NEAR(at(1, 0, 6, 2), 0.01 * 19 / 20 / size, 1e-12);
  EXPECT_NEAR(at(1, 0, 5, 2), corner / 20 / size, 1e-12);
  EXPECT_NEAR(at(1, 0, 4, 2), 0.0, 1e-12);
  EXPECT_NEAR(at(1, 0, 4, 0), 0.01 * 20 / 40 / size, 1e-12);   // the whole: both halves
  EXPECT_NEAR(at(1, 0, 5, 0), corner / 40 / size, 1e-12);
  EXPECT_NEAR(at(1, 0, 6, 0), 0.01 * 19 / 40 / size, 1e-12);
  // In the yz plane +y is angle 0, direction 4, and the corner's projection (0.005, 0) is too.
  EXPECT_NEAR(at(1, 2, 4, 2), (0.01 * 19 + 0.005) / 20 / size, 1e-12);
  for (int k = 0; k < B; ++k) {EXPECT_EQ(at(0, 0, k, 0), 0.0) << "the torso does not move";}
  // Their groups: a modality of their own after the angular momentum's, by joint; named in reports.
  const auto g = fabl_core::pyramid_feature_groups(with, 2);
  ASSERT_EQ(g.dimension(), f.size());
  EXPECT_EQ(with.direction_modality(), fabl_core::kAngularMomentumModality + 1);
  EXPECT_EQ(g.modality_count, with.direction_modality() + 1);
  EXPECT_EQ(g.modality_of[static_cast<std::size_t>(d + 3 * B * S)], with.direction_modality());
  EXPECT_EQ(g.joint_of[static_cast<std::size_t>(d + 3 * B * S)], 1);
  EXPECT_EQ(g.joint_of[static_cast<std::size_t>(d + 3 * B * S - 1)], 0);
  EXPECT_EQ(with.modality_name(with.direction_modality()), "direction_histograms");
  // Without the angular momentum they take its place; without the second moments they are not there.
  auto alone = with;
  alone.angular_momentum = false;
  EXPECT_EQ(alone.direction_modality(), fabl_core::kPyramidModalityCount);
  EXPECT_EQ(alone.modality_name(fabl_core::kPyramidModalityCount), "direction_histograms");
  EXPECT_EQ(pyramid_feature_groups(alone, 2).modality_count, fabl_core::kPyramidModalityCount + 1);
  auto none = with;
  none.second_moments = false;
  EXPECT_EQ(none.dimension(2), (fabl_core::PyramidRecipe{2, false, false, false, false, {}}.dimension(2)));
}

TEST(PyramidFeatures, direction_histograms_round_trip_and_older_model_files_have_none)
{
  fabl_core::TrainingOptions o;
  o.kind = fabl_core::FeatureKind::pyramid;
  o.recipe.name = "pyramid";
  o.standardize = true;
  o.pyramid.second_moments = o.pyramid.angular_momentum = o.pyramid.direction_histograms = true;
  const auto with = fabl_core::testing::synthetic_model(o);
  const auto text = fabl_core::model_to_yaml(with);
  const auto back = fabl_core::parse_model(text, "with.yaml");
  EXPECT_TRUE(back.pyramid.has_direction_histograms());
  EXPECT_EQ(back.feature_dimension(), with.feature_dimension());
  for (int c = 0; c < 3; ++c) {EXPECT_EQ(back.classify(fabl_core::testing::synthetic_skeleton(c, 4, 6)).label, c);}
  // Every file before the key had none.
  o.pyramid.direction_histograms = false;
  const auto before = fabl_core::model_to_yaml(fabl_core::testing::synthetic_model(o));
  const std::string off = "direction_histograms: false";
  const auto at = before.find(off);
  ASSERT_NE(at, std::string::npos);
  const auto old = without_line(before, at);
  EXPECT_FALSE(fabl_core::parse_model(old, "old.yaml").pyramid.has_direction_histograms());
  // Claimed where the weights lack them, denied where they have them, or not a bool: refused.
  std::string wrong = before;
  wrong.replace(at, off.size(), "direction_histograms: true");
  expect_parse_error_naming(wrong, "wrong.yaml", {"wrong.yaml"});
  const auto on = text.find("direction_histograms: true");
  ASSERT_NE(on, std::string::npos);
  std::string denied = text;
  denied.replace(on, std::string("direction_histograms: true").size(), "direction_histograms: false");
  expect_parse_error_naming(denied, "denied.yaml", {"denied.yaml"});
  std::string bad = text;
  bad.replace(on, std::string("direction_histograms: true").size(), "direction_histograms: 2");
  expect_parse_error_naming(bad, "bad.yaml", {"direction_histograms", "bad.yaml:"});
  // Without the second moments the key may not say true.
  const auto plain = fabl_core::model_to_yaml(pyramid_model());
  std::string lone = plain;
  const auto p = lone.find(off);
  ASSERT_NE(p, std::string::npos);
  lone.replace(p, off.size(), "direction_histograms: true");
  expect_parse_error_naming(lone, "lone.yaml", {"recipe.direction_histograms", "second_moments", "lone.yaml"});
}

TEST(PyramidFeatures, couplings_round_trip_and_older_model_files_have_none)
{
  auto ds = fabl_core::testing::synthetic_dataset(2, 4);
  ds.layout = fabl_core::testing::three_joint_layout_with_sides();
  std::vector<const fabl_core::LabeledSequence *> train;
  for (const auto & s : ds.sequences) {train.push_back(&s);}
  fabl_core::TrainingOptions o;
  o.kind = fabl_core::FeatureKind::pyramid;
  o.recipe.name = "pyramid";
  o.standardize = true;
  o.couplings = true;
  const auto with = fabl_core::train_model(train, ds.layout, ds.class_names, o);
  ASSERT_EQ(with.pyramid.couplings, (std::vector<fabl_core::JointPair>{{1, 2}}));
  EXPECT_EQ(with.feature_groups().modality_count, fabl_core::kModalityCount + 1);
  EXPECT_EQ(with.modality_name(fabl_core::kModalityCount), "left_right_couplings");
  const auto text = fabl_core::model_to_yaml(with);
  const auto back = fabl_core::parse_model(text, "with.yaml");
  EXPECT_EQ(back.pyramid.couplings, with.pyramid.couplings);
  for (int c = 0; c < 3; ++c) {EXPECT_EQ(back.classify(fabl_core::testing::synthetic_skeleton(c, 4, 6)).label, c);}
  // A layout without mirrored joints has none to couple: the option changes nothing there.
  const auto none = fabl_core::testing::synthetic_model(o);
  EXPECT_FALSE(none.pyramid.has_couplings());
  const auto plain = fabl_core::model_to_yaml(none);
  const std::string off = "couplings: false";
  const auto at = plain.find(off);
  ASSERT_NE(at, std::string::npos);
  const auto old = without_line(plain, at);   // a file from before the key: none
  EXPECT_FALSE(fabl_core::parse_model(old, "old.yaml").pyramid.has_couplings());
  // true on a layout with no mirrored pair: refused, naming the key, the layout and the file.
  std::string lone = plain;
  lone.replace(at, off.size(), "couplings: true");
  expect_parse_error_naming(lone, "lone.yaml", {"recipe.couplings", "three_joints", "lone.yaml"});
  // false where the weights have them, or a value that is not a bool: refused.
  std::string wrong = text;
  const auto on = wrong.find("couplings: true");
  ASSERT_NE(on, std::string::npos);
  wrong.replace(on, std::string("couplings: true").size(), "couplings: false");
  EXPECT_THROW(fabl_core::parse_model(wrong, "wrong.yaml"), fabl_core::ParseError);
  std::string bad = text;
  bad.replace(on, std::string("couplings: true").size(), "couplings: 2");
  EXPECT_THROW(fabl_core::parse_model(bad, "bad.yaml"), fabl_core::ParseError);
  // A model whose pairs are not its layout's (what the file's key stands for) does not validate.
  auto odd = with;
  odd.pyramid.couplings = {{2, 1}};
  EXPECT_THROW(odd.validate(), fabl_core::InvalidInput);
}

TEST(PyramidFeatures, extremes_round_trip_and_older_model_files_have_none)
{
  expect_optional_recipe_flag("extremes", &fabl_core::PyramidRecipe::extremes);
  fabl_core::PyramidRecipe r;
  const int plain = r.dimension(15);
  r.extremes = true;
  EXPECT_EQ(r.dimension(15), 2 * plain);
}

TEST(PyramidFeatures, streaming_window_matches_batch)
{
  const auto m = std::make_shared<const fabl_core::FablModel>(pyramid_model());
  fabl_core::StreamingSettings st;
  st.window_frames = 15;
  fabl_core::StreamingRecognizer r(m, st);
  const auto s = fabl_core::testing::synthetic_skeleton(2, 3, 2);
  fabl_core::Decision d;
  for (int t = 0; t < s.frames(); ++t) {
    const bool decided = r.push(1, s.timestamps[t], s.positions.row(t).transpose(), d).decided;
    if (t < 14) {
      EXPECT_FALSE(decided);
      continue;
    }
    ASSERT_TRUE(decided);
    fabl_core::SkeletonSequence w;
    w.joint_count = 3;
    w.positions = s.positions.middleRows(t - 14, 15);
    w.timestamps.assign(s.timestamps.begin() + t - 14, s.timestamps.begin() + t + 1);
    EXPECT_LT((r.window_features(1) - m->features(w)).cwiseAbs().maxCoeff(), kTight);
    // Decisions multiply float read-outs with float weights (StreamingRecognizer): float rounding.
    EXPECT_LT((d.scores - m->classify(w).scores).cwiseAbs().maxCoeff(), 2e-5);
    EXPECT_EQ(d.best_class, m->classify(w).label);
  }
}

TEST(HyperparameterSelection, picks_a_grid_point_from_the_training_data_only)
{
  const auto ds = fabl_core::testing::synthetic_dataset(3, 3);
  fabl_core::TrainingOptions o;
  o.kind = fabl_core::FeatureKind::pyramid;
  o.standardize = true;
  fabl_core::HyperparameterGrid grid;
  grid.gamma_modality = {0.1, 1.0};
  grid.gamma_joint = {0.1, 1.0};
  grid.levels = {1, 2};
  const auto r = fabl_core::cross_validate(ds, fabl_core::leave_one_subject_out(ds), o, nullptr, &grid);
  ASSERT_EQ(r.folds.size(), 3u);
  for (const auto & f : r.folds) {
    ASSERT_TRUE(f.selection.has_value());
    EXPECT_EQ(f.selection->candidates, 8 + 1);   // the grid, then with second moments
    EXPECT_TRUE(f.selection->gamma_modality == 0.1 || f.selection->gamma_modality == 1.0);
    EXPECT_TRUE(f.selection->levels == 1 || f.selection->levels == 2);
    EXPECT_GE(f.selection->inner_accuracy, 0.0);
    EXPECT_LE(f.selection->inner_accuracy, 100.0);
  }
  // One training subject: the inner folds split its sequences instead.
  std::vector<const fabl_core::LabeledSequence *> one;
  for (const auto & s : ds.sequences) {if (s.subject == 1) {one.push_back(&s);}}
  const auto sel = fabl_core::select_hyperparameters(one, ds.layout, ds.class_names, o, grid);
  EXPECT_EQ(sel.candidates, 8 + 1);
}

TEST(PyramidFeatures, the_speed_exponent_divides_the_velocities_values_by_the_mean_speed_to_its_power)
{
  // The mean joint speed, computed here from the documented formulas: central differences (one-sided at
  // the ends) divided by the body size (the median over frames of the mean joint distance to the torso),
  // |velocity| averaged over frames and over the joints but the torso.
  const auto s = fabl_core::testing::synthetic_skeleton(0, 2, 1);
  const int T = s.frames(), J = s.joint_count, torso = 0;
  std::vector<double> sizes;
  for (int t = 0; t < T; ++t) {
    double sum = 0.0;
    for (int j = 0; j < J; ++j) {sum += (s.position(t, j) - s.position(t, torso)).norm();}
    sizes.push_back(sum / J);
  }
  std::nth_element(sizes.begin(), sizes.begin() + T / 2, sizes.end());
  double speed = 0.0;
  for (int t = 0; t < T; ++t) {
    const int a = std::max(0, t - 1), b = std::min(T - 1, t + 1);
    for (int j = 1; j < J; ++j) {speed += (s.position(b, j) - s.position(a, j)).norm() / (b - a);}
  }
  speed /= sizes[static_cast<std::size_t>(T / 2)] * T * (J - 1);
  ASSERT_GT(speed, 0.0);

  fabl_core::PyramidRecipe r;
  r.levels = 2;
  r.second_moments = r.extremes = r.angular_momentum = r.direction_histograms = true;
  const Eigen::VectorXd f0 = fabl_core::pyramid_features(s, torso, r);
  for (const double p : {0.25, 1.0}) {
    SCOPED_TRACE("exponent " + std::to_string(p));
    r.speed_exponent = p;
    const Eigen::VectorXd f = fabl_core::pyramid_features(s, torso, r);
    const auto groups = fabl_core::pyramid_feature_groups(r, J);
    int scaled = 0;
    for (int k = 0; k < f.size(); ++k) {
      const std::string m = r.modality_name(groups.modality_of[static_cast<std::size_t>(k)]);
      // Degree 1 in the velocities: their own values, the angular momentum, the histograms' lengths;
      // degree 2: the products of their axes; the pose's values not at all.
      const int degree = m == "velocity_products" ? 2 :
        (m == "frame_displacement" || m == "angular_momentum" || m == "direction_histograms") ? 1 : 0;
      scaled += degree > 0;
      EXPECT_NEAR(f(k), f0(k) * std::pow(speed, -p * degree), 1e-12 * (1.0 + std::abs(f(k)))) << m << ", feature " << k;
    }
    EXPECT_GT(scaled, 0);
  }
  for (const double bad : {-0.1, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    r.speed_exponent = bad;
    EXPECT_THROW(r.validate(), fabl_core::ConfigError) << bad;
  }
}

std::vector<const fabl_core::LabeledSequence *> sequences_except_subject(const fabl_core::Dataset & ds, int subject)
{
  std::vector<const fabl_core::LabeledSequence *> out;
  for (const auto & s : ds.sequences) {if (s.subject != subject) {out.push_back(&s);}}
  return out;
}

fabl_core::TrainingOptions standardised_pyramid()
{
  fabl_core::TrainingOptions o;
  o.kind = fabl_core::FeatureKind::pyramid;
  o.standardize = true;
  return o;
}

TEST(HyperparameterSelection, the_inner_accuracy_is_that_of_models_trained_the_ordinary_way)
{
  // The selection reuses features across folds and gammas; its figure must be what train_model and
  // classify give on the same inner folds. Inner fits train on whole sequences even when the final model
  // is to train with temporal crops (they would triple the selection's cost).
  const auto ds = fabl_core::testing::synthetic_dataset(3, 3);
  const auto train = sequences_except_subject(ds, 3);
  for (const double crop : {0.0, 0.2}) {
    SCOPED_TRACE("temporal_crop " + std::to_string(crop));
    auto o = standardised_pyramid();
    o.temporal_crop = crop;
    fabl_core::HyperparameterGrid grid;
    grid.keep_joints = {};   // no body-part stage and no second moments: the figure is the gamma stage's
    grid.second_moments = {false};
    grid.gamma_modality = {0.3};
    grid.gamma_joint = {0.05};
    grid.levels = {2};
    const auto sel = fabl_core::select_hyperparameters(train, ds.layout, ds.class_names, o, grid);
    fabl_core::ConfusionMatrix expected(static_cast<int>(ds.class_names.size()));
    auto direct = o;
    direct.temporal_crop = 0.0;
    direct.pyramid.levels = 2;
    direct.solver.gamma_modality = 0.3;
    direct.solver.gamma_joint = 0.05;
    for (int held_out : {1, 2}) {
      std::vector<const fabl_core::LabeledSequence *> inner;
      for (const auto * s : train) {if (s->subject != held_out) {inner.push_back(s);}}
      const auto m = fabl_core::train_model(inner, ds.layout, ds.class_names, direct);
      for (const auto * s : train) {if (s->subject == held_out) {expected.add(s->label, m.classify(s->skeleton).label);}}
    }
    EXPECT_DOUBLE_EQ(sel.inner_accuracy, expected.mean_class_accuracy());
    EXPECT_EQ(sel.levels, 2);
  }
}

TEST(HyperparameterSelection, the_body_part_stage_is_that_of_models_trained_the_ordinary_way)
{
  // The body-part stage ranks the joints with one model per inner fold for every count; each count's
  // figure must still be that of train_model with keep_joints on the same folds, and the count taken by
  // the stage's rule (a later count on a tie).
  const auto ds = fabl_core::testing::synthetic_dataset_with_distractors(3, 3);
  const auto train = sequences_except_subject(ds, 3);
  auto o = standardised_pyramid();
  fabl_core::HyperparameterGrid grid;
  grid.second_moments = {false};
  grid.gamma_modality = {0.3};
  grid.gamma_joint = {0.05};
  grid.levels = {2};
  grid.keep_joints = {0, 4, 3, 2};
  const auto sel = fabl_core::select_hyperparameters(train, ds.layout, ds.class_names, o, grid);

  auto direct = o;
  direct.pyramid.levels = 2;
  direct.solver.gamma_modality = 0.3;
  direct.solver.gamma_joint = 0.05;
  const auto inner_accuracy = [&](int keep) {
      auto k = direct;
      k.keep_joints = keep;
      fabl_core::ConfusionMatrix c(static_cast<int>(ds.class_names.size()));
      for (int held_out : {1, 2}) {
        std::vector<const fabl_core::LabeledSequence *> inner;
        for (const auto * s : train) {if (s->subject != held_out) {inner.push_back(s);}}
        const auto m = fabl_core::train_model(inner, ds.layout, ds.class_names, k);
        for (const auto * s : train) {if (s->subject == held_out) {c.add(s->label, m.classify(s->skeleton).label);}}
      }
      return c.mean_class_accuracy();
    };
  double expected = inner_accuracy(0);
  int expected_keep = 0;
  std::vector<double> per_count;
  for (int keep : {4, 3, 2}) {
    per_count.push_back(inner_accuracy(keep));
    if (per_count.back() >= expected) {
      expected = per_count.back();
      expected_keep = keep;
    }
  }
  // Two joints (the torso and one more) cannot carry both the hand's and the foot's classes: the counts
  // differ, so a stage that ranked or fitted otherwise would show.
  EXPECT_LT(per_count[2], per_count[1]);
  EXPECT_EQ(sel.keep_joints, expected_keep);
  EXPECT_DOUBLE_EQ(sel.inner_accuracy, expected);
  EXPECT_EQ(sel.candidates, 1 + 3);
}

/// Classes 0 and 1 swing the hand along the two diagonals of the xy plane, class 2 the foot, in whole
/// cycles from a random phase: the per-axis means and deviations of the hand are the same in classes 0
/// and 1, only the products of its axes (the second moments) tell them apart.
fabl_core::Dataset diagonal_swings(int subjects, int repetitions)
{
  fabl_core::Dataset ds;
  ds.name = "diagonals";
  ds.layout = fabl_core::testing::three_joint_layout();
  ds.class_names = {"hand along x = y", "hand along x = -y", "foot swing"};
  for (int subject = 1; subject <= subjects; ++subject) {
    for (int c = 0; c < 3; ++c) {
      for (int r = 0; r < repetitions; ++r) {
        std::mt19937 rng(static_cast<unsigned>(100 * subject + 10 * c + r));
        std::uniform_real_distribution<double> start(0.0, 2.0 * M_PI);
        std::normal_distribution<double> noise(0.0, 0.004);
        const double phase0 = start(rng), size = 1.0 + 0.1 * subject;
        fabl_core::LabeledSequence q;
        q.label = c;
        q.subject = subject;
        q.id = "s" + std::to_string(subject) + "_c" + std::to_string(c) + "_r" + std::to_string(r);
        const int frames = 60;
        q.skeleton.joint_count = 3;
        q.skeleton.positions.resize(frames, 9);
        for (int t = 0; t < frames; ++t) {
          const double swing = 0.3 * size * std::sin(2.0 * 2.0 * M_PI * t / frames + phase0);
          const Eigen::Vector3d torso(0.0, 0.0, size);
          // Above the torso, so that its distance to the torso moves alike along both diagonals.
          Eigen::Vector3d hand = torso + Eigen::Vector3d(0.0, 0.0, 0.4) * size;
          Eigen::Vector3d foot = torso + Eigen::Vector3d(0.0, 0.1, -0.9) * size;
          if (c < 2) {hand += swing * Eigen::Vector3d(1.0, c == 0 ? 1.0 : -1.0, 0.0) / std::sqrt(2.0);}
          if (c == 2) {foot.x() += swing;}
          const Eigen::Vector3d joints[3] = {torso, hand, foot};
          for (int j = 0; j < 3; ++j) {
            for (int a = 0; a < 3; ++a) {q.skeleton.positions(t, 3 * j + a) = joints[j](a) + noise(rng);}
          }
          q.skeleton.timestamps.push_back(t / 30.0);
        }
        ds.sequences.push_back(q);
      }
    }
  }
  return ds;
}

TEST(HyperparameterSelection, second_moments_are_added_only_when_the_inner_folds_need_them)
{
  fabl_core::HyperparameterGrid grid;   // the default recipe's stage: its own gammas and levels fixed
  grid.gamma_modality = {0.1};
  grid.gamma_joint = {0.1};
  grid.levels = {1};
  grid.keep_joints = {};
  auto o = standardised_pyramid();
  o.pyramid.levels = 1;
  o.solver.gamma_modality = o.solver.gamma_joint = 0.1;
  const auto diagonals = diagonal_swings(4, 4);
  std::vector<const fabl_core::LabeledSequence *> train;
  for (const auto & q : diagonals.sequences) {train.push_back(&q);}
  const auto sel = fabl_core::select_hyperparameters(train, diagonals.layout, diagonals.class_names, o, grid);
  EXPECT_EQ(sel.candidates, 2);
  EXPECT_TRUE(sel.second_moments);
  // Its inner figure is that of models trained with them the ordinary way, one subject held out at a time.
  auto direct = o;
  direct.pyramid.second_moments = true;
  fabl_core::ConfusionMatrix expected(3), first_order(3);
  for (int held_out = 1; held_out <= 4; ++held_out) {
    std::vector<const fabl_core::LabeledSequence *> inner;
    for (const auto * q : train) {if (q->subject != held_out) {inner.push_back(q);}}
    const auto m = fabl_core::train_model(inner, diagonals.layout, diagonals.class_names, direct);
    const auto m1 = fabl_core::train_model(inner, diagonals.layout, diagonals.class_names, o);
    for (const auto * q : train) {
      if (q->subject != held_out) {continue;}
      expected.add(q->label, m.classify(q->skeleton).label);
      first_order.add(q->label, m1.classify(q->skeleton).label);
    }
  }
  EXPECT_DOUBLE_EQ(sel.inner_accuracy, expected.mean_class_accuracy());
  EXPECT_GT(expected.mean_class_accuracy(), first_order.mean_class_accuracy() + 10.0)
    << "the data do not need the second moments: the test tests nothing";
  EXPECT_TRUE(sel.applied_to(o).pyramid.second_moments);

  // Classes told apart by the axis a joint swings along need none: the simpler model stays.
  const auto axes = fabl_core::testing::synthetic_dataset(3, 3);
  std::vector<const fabl_core::LabeledSequence *> plain;
  for (const auto & q : axes.sequences) {plain.push_back(&q);}
  EXPECT_FALSE(fabl_core::select_hyperparameters(plain, axes.layout, axes.class_names, o, grid).second_moments);

  // Given as the options' own and only value, there is nothing to choose.
  grid.second_moments = {true};
  direct.pyramid.second_moments = true;
  const auto given = fabl_core::select_hyperparameters(train, diagonals.layout, diagonals.class_names, direct, grid);
  EXPECT_EQ(given.candidates, 1);
  EXPECT_TRUE(given.second_moments);
}

TEST(HyperparameterSelection, another_recipe_replaces_the_choice_only_when_the_inner_folds_show_it_better)
{
  // The default recipe lets the paper's histograms compete (cli_common.cpp); here the other recipe is the
  // pyramid with second moments, which the diagonal swings need and the first-order features lack.
  fabl_core::HyperparameterGrid grid;
  grid.gamma_modality = {0.1};
  grid.gamma_joint = {0.1};
  grid.levels = {1};
  grid.second_moments = {false};
  grid.keep_joints = {2};   // a body-part stage, which a chosen other recipe skips
  auto o = standardised_pyramid();
  o.pyramid.levels = 1;
  o.solver.gamma_modality = o.solver.gamma_joint = 0.1;
  auto other = o;
  other.pyramid.second_moments = true;
  other.recipe.name = "other";
  other.temporal_crop = 0.2;   // inner fits train on whole sequences; the chosen options keep their crops
  grid.other_recipes = {other};
  const auto diagonals = diagonal_swings(4, 4);
  std::vector<const fabl_core::LabeledSequence *> train;
  for (const auto & q : diagonals.sequences) {train.push_back(&q);}
  const auto sel = fabl_core::select_hyperparameters(train, diagonals.layout, diagonals.class_names, o, grid);
  ASSERT_TRUE(sel.other_recipe.has_value());
  EXPECT_EQ(sel.candidates, 2);   // the first-order candidate and the other; no body-part stage
  EXPECT_EQ(sel.applied_to(o).recipe.name, "other");
  const auto chosen = sel.applied_to(o);
  EXPECT_TRUE(chosen.pyramid.second_moments);
  EXPECT_DOUBLE_EQ(chosen.temporal_crop, 0.2);
  EXPECT_EQ(chosen.keep_joints, 0);
  // Its inner figure is that of the other recipe trained the ordinary way on whole sequences.
  auto direct = other;
  direct.temporal_crop = 0.0;
  fabl_core::ConfusionMatrix expected(3);
  for (int held_out = 1; held_out <= 4; ++held_out) {
    std::vector<const fabl_core::LabeledSequence *> inner;
    for (const auto * q : train) {if (q->subject != held_out) {inner.push_back(q);}}
    const auto m = fabl_core::train_model(inner, diagonals.layout, diagonals.class_names, direct);
    for (const auto * q : train) {if (q->subject == held_out) {expected.add(q->label, m.classify(q->skeleton).label);}}
  }
  EXPECT_DOUBLE_EQ(sel.inner_accuracy, expected.mean_class_accuracy());

  // On data the first choice already separates, the other recipe is no better: the choice stays, and the
  // body-part stage runs after it.
  const auto axes = fabl_core::testing::synthetic_dataset(3, 3);
  std::vector<const fabl_core::LabeledSequence *> plain;
  for (const auto & q : axes.sequences) {plain.push_back(&q);}
  const auto kept = fabl_core::select_hyperparameters(plain, axes.layout, axes.class_names, o, grid);
  EXPECT_FALSE(kept.other_recipe.has_value());
  EXPECT_EQ(kept.candidates, 3);
  EXPECT_EQ(kept.applied_to(o).recipe.name, o.recipe.name);
  EXPECT_FALSE(kept.applied_to(o).pyramid.second_moments);

  // The paper's histograms as the other recipe: another feature kind, fitted ranges per inner fold.
  fabl_core::TrainingOptions paper;
  paper.solver.gamma_modality = 1.0;
  paper.solver.gamma_joint = 0.1;
  grid.other_recipes = {paper};
  const auto h = fabl_core::select_hyperparameters(plain, axes.layout, axes.class_names, o, grid);
  EXPECT_EQ(h.candidates, h.other_recipe ? 2 : 3);
  EXPECT_EQ(h.applied_to(o).kind, h.other_recipe ? fabl_core::FeatureKind::histogram : fabl_core::FeatureKind::pyramid);
}

TEST(TemporalCrops, each_sequence_loses_its_start_or_its_end_and_the_model_learns_from_both)
{
  const auto ds = fabl_core::testing::synthetic_dataset(2, 2);
  const auto & s = ds.sequences.front();
  const int T = s.skeleton.frames();
  ASSERT_GE(T, 20);
  const auto crops = fabl_core::temporal_crops(s, 0.1);
  const int cut = static_cast<int>(0.1 * T);
  ASSERT_EQ(crops.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const int first = k == 0 ? cut : 0;
    EXPECT_EQ(crops[k].skeleton.frames(), T - cut);
    EXPECT_EQ(crops[k].label, s.label);
    EXPECT_EQ(crops[k].subject, s.subject);
    EXPECT_TRUE(crops[k].skeleton.positions == s.skeleton.positions.middleRows(first, T - cut));
    EXPECT_EQ(crops[k].skeleton.timestamps.front(), s.skeleton.timestamps[static_cast<std::size_t>(first)]);
    EXPECT_EQ(crops[k].skeleton.timestamps.size(), static_cast<std::size_t>(T - cut));
  }
  EXPECT_TRUE(fabl_core::temporal_crops(s, 0.0).empty());
  EXPECT_TRUE(fabl_core::temporal_crops(s, 0.5 / T).empty()) << "less than one frame to cut";
  EXPECT_THROW(fabl_core::temporal_crops(s, 0.5), fabl_core::InvalidInput);
  EXPECT_THROW(fabl_core::temporal_crops(s, -0.1), fabl_core::InvalidInput);
  // The count without the crops (fabl train's summary) is the number of crops made.
  for (const double f : {0.0, 0.5 / T, 0.1, 0.3}) {
    EXPECT_EQ(static_cast<std::size_t>(fabl_core::temporal_crop_count(s, f)), fabl_core::temporal_crops(s, f).size()) << f;
  }
  EXPECT_THROW(fabl_core::temporal_crop_count(s, 0.5), fabl_core::InvalidInput);

  // Training with crops is training on the crops as sequences of their own, beside the whole ones.
  std::vector<const fabl_core::LabeledSequence *> train;
  for (const auto & x : ds.sequences) {train.push_back(&x);}
  auto o = standardised_pyramid();
  o.temporal_crop = 0.1;
  const auto with = fabl_core::train_model(train, ds.layout, ds.class_names, o);
  std::vector<fabl_core::LabeledSequence> all;
  for (const auto * x : train) {all.push_back(*x);}
  for (const auto * x : train) {for (auto & c : fabl_core::temporal_crops(*x, 0.1)) {all.push_back(std::move(c));}}
  std::vector<const fabl_core::LabeledSequence *> expanded;
  for (const auto & x : all) {expanded.push_back(&x);}
  auto plain = o;
  plain.temporal_crop = 0.0;
  const auto by_hand = fabl_core::train_model(expanded, ds.layout, ds.class_names, plain);
  EXPECT_TRUE(with.weights == by_hand.weights);
  EXPECT_FALSE(with.weights.isApprox(fabl_core::train_model(train, ds.layout, ds.class_names, plain).weights, 1e-6));
  o.temporal_crop = 0.6;
  EXPECT_THROW(fabl_core::train_model(train, ds.layout, ds.class_names, o), fabl_core::InvalidInput);
}

TEST(HyperparameterSelection, ties_go_to_the_simplest_model_and_threads_change_nothing)
{
  // Clean synthetic gestures: every candidate classifies the inner folds perfectly, so all tie.
  const auto ds = fabl_core::testing::synthetic_dataset(3, 3);
  const auto train = sequences_except_subject(ds, 3);
  auto o = standardised_pyramid();
  fabl_core::HyperparameterGrid grid;
  grid.keep_joints = {};
  grid.gamma_modality = {0.01, 0.1};
  grid.gamma_joint = {0.01, 0.1};
  grid.levels = {1, 2};
  o.solver.threads = 1;
  const auto simple = fabl_core::select_hyperparameters(train, ds.layout, ds.class_names, o, grid);
  ASSERT_DOUBLE_EQ(simple.inner_accuracy, 100.0) << "the data no longer make every candidate tie";
  EXPECT_EQ(simple.levels, 1);
  EXPECT_EQ(simple.gamma_joint, 0.1);
  EXPECT_EQ(simple.gamma_modality, 0.1);
  // Without the rule, a tie goes to the last candidate tried: the deepest pyramid, the larger gammas.
  grid.one_standard_error = false;
  const auto last = fabl_core::select_hyperparameters(train, ds.layout, ds.class_names, o, grid);
  EXPECT_EQ(last.levels, 2);
  EXPECT_EQ(last.gamma_joint, 0.1);
  // The same choice on three threads.
  grid.one_standard_error = true;
  o.solver.threads = 3;
  const auto threaded = fabl_core::select_hyperparameters(train, ds.layout, ds.class_names, o, grid);
  EXPECT_EQ(threaded.levels, simple.levels);
  EXPECT_EQ(threaded.gamma_joint, simple.gamma_joint);
  EXPECT_EQ(threaded.gamma_modality, simple.gamma_modality);
  EXPECT_DOUBLE_EQ(threaded.inner_accuracy, simple.inner_accuracy);
}

}  // namespace
