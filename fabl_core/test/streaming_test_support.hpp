#pragma once
// Shared by the streaming recogniser's tests: models, streams, and the check that every window and
// decision of a recogniser equals the batch computation over the same frames.

#include <gtest/gtest.h>

#include <deque>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "fabl_core/learning/training.hpp"
#include "fabl_core/streaming/streaming_recognizer.hpp"
#include "fabl_core/testing/synthetic_data.hpp"

namespace streaming_test
{
using fabl_core::Decision;
using fabl_core::FrameStatus;
using fabl_core::StreamingRecognizer;
using fabl_core::StreamingSettings;

// Running sums of integer counts: only the final normalisation rounds.
constexpr double kFeatureTolerance = 1e-12;
constexpr double kScoreTolerance = 1e-9;
// Pyramid windows keep running means and sums of squared deviations (Welford) per segment. Their rounding
// is relative to the segment's spread, and it stays behind when a large value leaves a segment (a jump
// between motions): up to ~1e-12 in feature units (values of order 1 after the body-size scaling) before
// the next rebuild. Features are compared in those units (the standardised difference times the training
// scale), scores with what that difference can make of them. A wrong frame or segment is off by 1e-3 or more.
// Decisions read the features out in float and multiply them with float weights (the statistics stay in
// double): their scores carry float rounding of every product, ~2e-6 here for scores of order 1.
constexpr double kPyramidFeatureTolerance = 1e-10;
constexpr double kPyramidScoreTolerance = 2e-5;

inline std::shared_ptr<const fabl_core::FablModel> model()
{
  static const auto m = std::make_shared<const fabl_core::FablModel>(fabl_core::testing::synthetic_model());
  return m;
}

/// The default recipe: temporal-pyramid statistics, standardised; @p levels as `fabl train --levels`,
/// @p second_moments and @p extremes as PyramidRecipe's.
/// With @p second_moments, the angular momentum and the direction histograms too unless @p angular_momentum
/// or @p direction_histograms is false (as the CLI's models).
/// With @p couplings, the left-right couplings of the hand and the foot, made mirror images of each other
/// for the purpose (the synthetic layout has no sides).
inline std::shared_ptr<const fabl_core::FablModel> make_pyramid_model(int levels, bool second_moments = false,
  bool extremes = false, bool angular_momentum = true, bool couplings = false, bool direction_histograms = true,
  double speed_exponent = 0.0)
{
  fabl_core::TrainingOptions o;
  o.kind = fabl_core::FeatureKind::pyramid;
  o.recipe.name = "pyramid";
  o.pyramid.levels = levels;
  o.pyramid.second_moments = second_moments;
  o.pyramid.extremes = extremes;
  o.pyramid.angular_momentum = angular_momentum;
  o.pyramid.direction_histograms = direction_histograms;
  o.pyramid.speed_exponent = speed_exponent;
  o.couplings = couplings;
  o.standardize = true;
  auto ds = fabl_core::testing::synthetic_dataset(2, 4);
  if (couplings) {ds.layout = fabl_core::testing::three_joint_layout_with_sides();}
  std::vector<const fabl_core::LabeledSequence *> train;
  for (const auto & s : ds.sequences) {train.push_back(&s);}
  return std::make_shared<const fabl_core::FablModel>(fabl_core::train_model(train, ds.layout, ds.class_names, o));
}

inline std::shared_ptr<const fabl_core::FablModel> pyramid_model()
{
  static const auto m = make_pyramid_model(fabl_core::PyramidRecipe{}.levels);
  return m;
}

bool is_pyramid(const fabl_core::FablModel & m) {return m.kind == fabl_core::FeatureKind::pyramid;}

/// A long stream: the three motions one after another, with noise, 30 Hz.
inline fabl_core::SkeletonSequence stream(int subject)
{
  fabl_core::SkeletonSequence all;
  all.joint_count = 3;
  std::vector<Eigen::RowVectorXd> rows;
  for (int c : {0, 2, 1, 0}) {
    const auto s = fabl_core::testing::synthetic_skeleton(c, subject, 5);
    for (int t = 0; t < s.frames(); ++t) {rows.push_back(s.positions.row(t));}
  }
  all.positions.resize(static_cast<Eigen::Index>(rows.size()), 9);
  for (std::size_t t = 0; t < rows.size(); ++t) {
    all.positions.row(static_cast<Eigen::Index>(t)) = rows[t];
    all.timestamps.push_back(static_cast<double>(t) / 30.0);
  }
  return all;
}

/// @p n stamps 10 to 70 ms apart (a tracker that drops frames): a seconds window then holds 7 to 50
/// frames and its pyramid segments' ends move by 0, 1 or more frames from one frame to the next.
inline std::vector<double> irregular_stamps(int n)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> gap(0.01, 0.07);
  std::vector<double> stamps{0.0};
  for (int t = 1; t < n; ++t) {stamps.push_back(stamps.back() + gap(rng));}
  return stamps;
}

inline fabl_core::SkeletonSequence window_of(const std::deque<std::pair<double, Eigen::VectorXd>> & frames)
{
  fabl_core::SkeletonSequence s;
  s.joint_count = static_cast<int>(frames.front().second.size() / 3);
  s.positions.resize(static_cast<Eigen::Index>(frames.size()), frames.front().second.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    s.positions.row(static_cast<Eigen::Index>(i)) = frames[i].second.transpose();
    s.timestamps.push_back(frames[i].first);
  }
  return s;
}

/// Streams @p s as person @p id and checks every window against the batch computation.
inline void expect_matches_batch(StreamingRecognizer & r, std::uint32_t id, const fabl_core::SkeletonSequence & s,
  const std::vector<double> & stamps, const StreamingSettings & settings)
{
  const auto & m = r.model();
  std::deque<std::pair<double, Eigen::VectorXd>> window;
  Decision d;
  int decisions = 0;
  for (int t = 0; t < s.frames(); ++t) {
    const Eigen::VectorXd x = s.positions.row(t).transpose();
    const auto out = r.push(id, stamps[static_cast<std::size_t>(t)], x, d);
    ASSERT_EQ(out.status, FrameStatus::accepted);
    window.emplace_back(stamps[static_cast<std::size_t>(t)], x);
    if (settings.window_seconds > 0) {
      while (window.size() > 1 && window.back().first - window.front().first > settings.window_seconds) {window.pop_front();}
    } else if (static_cast<int>(window.size()) > settings.window_frames) {
      window.pop_front();
    }
    ASSERT_EQ(r.window_size(id), static_cast<int>(window.size()));
    const Eigen::VectorXd batch = m.features(window_of(window));
    const Eigen::VectorXd incremental = r.window_features(id);
    if (is_pyramid(m)) {
      ASSERT_LT(((batch - incremental).array() * m.feature_scale.array()).abs().maxCoeff(), kPyramidFeatureTolerance)
        << "frame " << t;
    } else {
      ASSERT_LT((batch - incremental).cwiseAbs().maxCoeff(), kFeatureTolerance) << "frame " << t;
    }
    if (out.decided) {
      ++decisions;
      const auto expected = m.classify_features(batch);
      const double score_tolerance = is_pyramid(m) ? kPyramidScoreTolerance : kScoreTolerance;
      EXPECT_LT((d.scores - expected.scores).cwiseAbs().maxCoeff(), score_tolerance) << "frame " << t;
      EXPECT_EQ(d.best_class, expected.label);
      EXPECT_EQ(d.frames, static_cast<int>(window.size()));
      EXPECT_EQ(d.person, id);
    }
  }
  EXPECT_GT(decisions, 0);
}

/// Seconds windows over irregular stamps; 0.06 s makes the window shrink to a single frame whenever two
/// stamps are more than 60 ms apart.
inline void expect_seconds_windows_match(const std::shared_ptr<const fabl_core::FablModel> & m)
{
  for (double seconds : {0.5, 0.06}) {
    StreamingSettings s;
    s.window_seconds = seconds;
    StreamingRecognizer r(m, s);
    const auto seq = stream(4);
    expect_matches_batch(r, 1, seq, irregular_stamps(seq.frames()), s);
  }
}

}  // namespace streaming_test
