// The streaming recogniser with pyramid models (the default recipe): windows and decisions equal the batch.

#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <random>
#include <string>

#include "fabl_core/errors.hpp"
#include "streaming_test_support.hpp"

namespace
{

using namespace streaming_test;

/// The pyramid recipe's optional statistics, every combination: second moments (with or without the
/// angular momentum and the direction histograms, each alone or both), extremes; and the left-right
/// couplings alone, with the extremes, and with everything; and the speed normalisation with none of them,
/// with each and with all (every value made of the velocities scales by it).
struct Variant
{
  bool second_moments, extremes, angular_momentum, directions, couplings;
  double speed{0.0};   // PyramidRecipe::speed_exponent
  std::string name() const
  {
    return std::string(second_moments ? "second moments, " : "") +
           (second_moments && angular_momentum ? "angular momentum, " : "") +
           (second_moments && directions ? "direction histograms, " : "") +
           (extremes ? "extremes, " : "") + (couplings ? "couplings, " : "") +
           (speed > 0.0 ? "speed exponent " + std::to_string(speed) + ", " : "");
  }
};
const Variant kVariants[] = {{false, false, false, false, false}, {true, false, false, false, false},
  {true, false, true, false, false}, {true, false, false, true, false}, {true, false, true, true, false},
  {false, true, false, false, false}, {true, true, false, false, false}, {true, true, true, true, false},
  {true, true, false, true, false}, {false, false, false, false, true}, {false, true, false, false, true},
  {true, true, true, true, true}, {false, false, false, false, false, 0.25}, {false, true, false, false, true, 1.0},
  {true, false, true, false, false, 0.5}, {true, false, false, true, false, 0.25}, {true, true, true, true, true, 0.25}};

TEST(StreamingRecognizer, pyramid_windows_equal_the_batch_features)
{
  // Long enough to slide far past several rebuilds of the running sums (every 128 frames).
  StreamingSettings s;
  s.window_frames = 20;
  StreamingRecognizer r(pyramid_model(), s);
  auto seq = stream(3);
  const auto again = stream(5);
  const int first = seq.frames();
  seq.positions.conservativeResize(first + again.frames(), Eigen::NoChange);
  seq.positions.bottomRows(again.frames()) = again.positions;
  for (int t = 0; t < again.frames(); ++t) {seq.timestamps.push_back((first + t) / 30.0);}
  ASSERT_GT(seq.frames(), 300);
  expect_matches_batch(r, 7, seq, seq.timestamps, s);
  // The extremes are read by a pass over the window, not followed: the same frames, far past any rebuild.
  StreamingRecognizer e(make_pyramid_model(3, false, true), s);
  expect_matches_batch(e, 8, seq, seq.timestamps, s);
  // The angular momentum's running means too (with the second moments and extremes, as the CLI's models).
  StreamingRecognizer a(make_pyramid_model(3, true, true), s);
  expect_matches_batch(a, 9, seq, seq.timestamps, s);
  // And the left-right couplings' per-frame values (the CLI's models have them too), with the direction
  // histograms' running means.
  StreamingRecognizer c(make_pyramid_model(3, true, true, true, true), s);
  expect_matches_batch(c, 10, seq, seq.timestamps, s);
  // And the speed normalisation's summed speeds, kept per frame, on all of them (the CLI's models).
  StreamingRecognizer v(make_pyramid_model(3, true, true, true, true, true, 0.25), s);
  expect_matches_batch(v, 11, seq, seq.timestamps, s);
}

TEST(StreamingRecognizer, pyramid_windows_of_every_short_length_equal_the_batch_features)
{
  // Lengths 2 and 3 make segments of one frame and windows whose both ends are one-sided differences
  // (and their products, with second moments).
  for (const auto & v : kVariants) {
    for (int window : {2, 3, 5, 8}) {
      SCOPED_TRACE(v.name() + "window " + std::to_string(window));
      StreamingSettings s;
      s.window_frames = window;
      s.stride = window % 2 + 1;
      StreamingRecognizer r(make_pyramid_model(3, v.second_moments, v.extremes, v.angular_momentum, v.couplings, v.directions, v.speed), s);
      const auto seq = stream(2);
      expect_matches_batch(r, 1, seq, seq.timestamps, s);
    }
  }
}

TEST(StreamingRecognizer, pyramids_of_every_depth_equal_the_batch_features)
{
  // `fabl eval --select` chooses 2 or 3 levels, --levels any; 1 is the whole window alone. Windows shorter than the
  // finest level's segment count repeat frames across segments.
  for (const auto & v : kVariants) {
    for (int levels : {1, 2, 4}) {
      SCOPED_TRACE(v.name() + "levels " + std::to_string(levels));
      for (int window : {3, 20}) {
        StreamingSettings s;
        s.window_frames = window;
        StreamingRecognizer r(make_pyramid_model(levels, v.second_moments, v.extremes, v.angular_momentum, v.couplings, v.directions, v.speed), s);
        const auto seq = stream(2);
        expect_matches_batch(r, 1, seq, seq.timestamps, s);
      }
    }
  }
}

TEST(StreamingRecognizer, pyramid_decisions_while_the_window_fills_equal_the_batch)
{
  // Decisions from the second frame on: windows of every length up to the full one, before and after the
  // finest segments alone are followed (4 frames with 3 levels), then full windows.
  StreamingSettings s;
  s.window_frames = 20;
  s.min_frames = 2;
  for (const bool extremes : {false, true}) {
    SCOPED_TRACE(extremes ? "extremes" : "mean and deviation");
    StreamingRecognizer r(make_pyramid_model(3, false, extremes), s);
    const auto seq = stream(1);
    expect_matches_batch(r, 1, seq, seq.timestamps, s);
  }
}

/// A raw (unstandardised) pyramid model of @p joints joints and @p classes classes with random weights.
std::shared_ptr<const fabl_core::FablModel> random_pyramid_model(int joints, int classes, const Variant & v)
{
  auto m = std::make_shared<fabl_core::FablModel>();
  m->kind = fabl_core::FeatureKind::pyramid;
  m->pyramid.second_moments = v.second_moments;
  m->pyramid.extremes = v.extremes;
  m->pyramid.angular_momentum = v.angular_momentum;
  m->pyramid.direction_histograms = v.directions;
  m->pyramid.speed_exponent = v.speed;
  m->recipe.name = "pyramid";
  m->layout.name = "random";
  for (int j = 0; j < joints; ++j) {m->layout.joints.push_back({"j" + std::to_string(j), j == 0 ? -1 : 0});}
  m->layout.torso = 0;
  if (v.couplings) {   // j1 and j2, j3 and j4, ... are mirror images (a last odd joint has none)
    for (int j = 1; j + 1 < joints; j += 2) {
      m->layout.joints[static_cast<std::size_t>(j)].side = fabl_core::BodySide::right;
      m->layout.joints[static_cast<std::size_t>(j)].mirror = j + 1;
      m->layout.joints[static_cast<std::size_t>(j + 1)].side = fabl_core::BodySide::left;
      m->layout.joints[static_cast<std::size_t>(j + 1)].mirror = j;
    }
    m->pyramid.couplings = fabl_core::mirrored_joint_pairs(m->layout, {});
  }
  for (int c = 0; c < classes; ++c) {m->class_names.push_back("c" + std::to_string(c));}
  std::mt19937 rng(static_cast<unsigned>(17 * joints + classes));
  std::uniform_real_distribution<double> w(-1.0, 1.0);
  m->weights = Eigen::MatrixXd::NullaryExpr(m->pyramid.dimension(joints), classes, [&]() {return w(rng);});
  m->bias = Eigen::VectorXd::NullaryExpr(classes, [&]() {return w(rng);});
  return m;
}

/// @p joints joints moving at different speeds, with a jump every 130 frames, 30 Hz.
fabl_core::SkeletonSequence moving_joints(int joints, int frames)
{
  fabl_core::SkeletonSequence s;
  s.joint_count = joints;
  s.positions.resize(frames, 3 * joints);
  std::mt19937 rng(23);
  std::normal_distribution<double> noise(0.0, 0.004);
  for (int t = 0; t < frames; ++t) {
    for (int j = 0; j < joints; ++j) {
      for (int a = 0; a < 3; ++a) {
        s.positions(t, 3 * j + a) = (t / 130) * 0.35 + 0.1 * j + 0.2 * std::sin((j % 4) * 0.7 * t / 30.0 + a) + noise(rng);
      }
    }
    s.timestamps.push_back(t / 30.0);
  }
  return s;
}

TEST(StreamingRecognizer, raw_pyramid_models_of_any_size_score_as_the_batch)
{
  // Joint and class counts that are and are not multiples of a vector width, the shortest window that
  // combines segments and the default one, 400 frames: past three rebuilds of the statistics and three
  // jumps of every joint. Whatever kernel the CPU dispatches to, a decision scores the batch features.
  for (int joints : {3, 20}) {
    for (int classes : {8, 21}) {
      for (int window : {4, 45}) {
        for (const auto & v : kVariants) {
          SCOPED_TRACE(v.name() + std::to_string(joints) + " joints, " + std::to_string(classes) + " classes, window " +
            std::to_string(window));
          const auto m = random_pyramid_model(joints, classes, v);
          StreamingSettings settings;
          settings.window_frames = window;
          StreamingRecognizer r(m, settings);
          const auto seq = moving_joints(joints, 400);
          Decision d;
          int decisions = 0;
          for (int t = 0; t < seq.frames(); ++t) {
            const Eigen::VectorXd x = seq.positions.row(t).transpose();
            if (!r.push(1, seq.timestamps[static_cast<std::size_t>(t)], x, d).decided) {continue;}
            ++decisions;
            const int first = std::max(0, t - window + 1);
            fabl_core::SkeletonSequence w;
            w.joint_count = joints;
            w.positions = seq.positions.middleRows(first, t - first + 1);
            w.timestamps.assign(seq.timestamps.begin() + first, seq.timestamps.begin() + t + 1);
            const auto expected = m->classify(w);
            // Random weights on raw features make scores of order 100 here: float rounding relative to them.
            ASSERT_LT((d.scores - expected.scores).cwiseAbs().maxCoeff(),
              kPyramidScoreTolerance * std::max(1.0, expected.scores.cwiseAbs().maxCoeff())) << "frame " << t;
            ASSERT_EQ(d.best_class, expected.label) << "frame " << t;
          }
          EXPECT_EQ(decisions, seq.frames() - window + 1);
        }
      }
    }
  }
}

TEST(StreamingRecognizer, clipped_pyramid_models_score_as_the_batch)
{
  // A standardisation narrow enough that many features of every window are clamped (FablModel::
  // feature_clip), in every variant, a window short enough to combine segments, the default one and
  // one in seconds: each decision scores the clamped batch features.
  const int joints = 20, classes = 8;
  const auto seq = moving_joints(joints, 300);
  for (const auto & v : kVariants) {
    auto m = std::make_shared<fabl_core::FablModel>(*random_pyramid_model(joints, classes, v));
    std::vector<Eigen::VectorXd> samples;
    for (int end : {45, 120, 200, 290}) {
      fabl_core::SkeletonSequence w;
      w.joint_count = joints;
      w.positions = seq.positions.middleRows(end - 45, 45);
      w.timestamps.assign(seq.timestamps.begin() + end - 45, seq.timestamps.begin() + end);
      samples.push_back(m->features(w));
    }
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(samples[0].size()), spread = mean;
    for (const auto & x : samples) {mean += x / samples.size();}
    for (const auto & x : samples) {spread += (x - mean).cwiseAbs() / samples.size();}
    m->feature_mean = mean;
    // Not far below the features' own size: the folded weights (W / scale) times the float rounding of
    // a raw feature would otherwise exceed the tolerance, clamped or not. A clip of 0.75 of that spread
    // clamps many features of most windows.
    m->feature_scale = spread.cwiseMax(0.1 * mean.cwiseAbs()).cwiseMax(1e-3);
    m->feature_clip = 0.75;
    auto unclamped = std::make_shared<fabl_core::FablModel>(*m);
    unclamped->feature_clip = 0.0;
    for (const double window : {4.0, 45.0, -1.0}) {   // -1: 1.5 s
      SCOPED_TRACE(v.name() + (window > 0 ? "window " + std::to_string(static_cast<int>(window)) : "1.5 s window"));
      StreamingSettings settings;
      if (window > 0) {settings.window_frames = static_cast<int>(window);} else {settings.window_seconds = 1.5;}
      StreamingRecognizer r(m, settings);
      std::deque<std::pair<double, Eigen::VectorXd>> frames;
      Decision d;
      int decisions = 0, clamped_apart = 0;
      for (int t = 0; t < seq.frames(); ++t) {
        const Eigen::VectorXd x = seq.positions.row(t).transpose();
        frames.emplace_back(seq.timestamps[static_cast<std::size_t>(t)], x);
        if (window > 0) {
          if (static_cast<int>(frames.size()) > settings.window_frames) {frames.pop_front();}
        } else {
          while (frames.back().first - frames.front().first > settings.window_seconds) {frames.pop_front();}
        }
        if (!r.push(1, seq.timestamps[static_cast<std::size_t>(t)], x, d).decided) {continue;}
        ++decisions;
        const auto w = window_of(frames);
        const auto expected = m->classify(w);
        const auto without = unclamped->classify(w);
        // Float rounding is relative to the raw terms summed (a clamped feature's bound is rounded as a raw
        // value is), which the unclamped scores measure: the clamped ones are smaller.
        const double size = std::max({1.0, expected.scores.cwiseAbs().maxCoeff(), without.scores.cwiseAbs().maxCoeff()});
        ASSERT_LT((d.scores - expected.scores).cwiseAbs().maxCoeff(), kPyramidScoreTolerance * size) << "frame " << t;
        // The clamp matters here: without it the scores are far from these.
        if ((without.scores - expected.scores).cwiseAbs().maxCoeff() > 0.01 * size) {++clamped_apart;}
      }
      EXPECT_GT(decisions, 100);
      EXPECT_GT(clamped_apart, decisions / 2);
    }
  }
}

TEST(StreamingRecognizer, body_part_selection_windows_equal_the_batch_features)
{
  // A 5-joint layout of which the model keeps 3: frames carry all 5, the window follows the 3.
  const auto ds = fabl_core::testing::synthetic_dataset_with_distractors(2, 3);
  std::vector<const fabl_core::LabeledSequence *> train;
  for (const auto & q : ds.sequences) {train.push_back(&q);}
  fabl_core::TrainingOptions o;
  o.kind = fabl_core::FeatureKind::pyramid;
  o.recipe.name = "pyramid";
  o.standardize = true;
  o.pyramid.speed_exponent = 0.25;   // of the kept joints' speeds (their torso left out)
  o.keep_joints = 3;
  const auto m = std::make_shared<const fabl_core::FablModel>(fabl_core::train_model(train, ds.layout, ds.class_names, o));
  ASSERT_EQ(m->feature_joint_count(), 3);
  fabl_core::SkeletonSequence seq;
  seq.joint_count = 5;
  for (const auto & q : ds.sequences) {
    const auto & k = q.skeleton;
    seq.positions.conservativeResize(seq.positions.rows() + k.frames(), 15);
    seq.positions.bottomRows(k.frames()) = k.positions;
  }
  for (int t = 0; t < seq.positions.rows(); ++t) {seq.timestamps.push_back(t / 30.0);}
  for (int window : {20, 45}) {
    StreamingSettings s;
    s.window_frames = window;
    StreamingRecognizer r(m, s);
    expect_matches_batch(r, 9, seq, seq.timestamps, s);
  }
  StreamingSettings s;
  s.window_seconds = 1.0;
  StreamingRecognizer r(m, s);
  expect_matches_batch(r, 10, seq, seq.timestamps, s);
}

TEST(StreamingRecognizer, pyramid_windows_in_seconds_equal_the_batch_features)
{
  expect_seconds_windows_match(pyramid_model());
  expect_seconds_windows_match(make_pyramid_model(3, true, true));
  expect_seconds_windows_match(make_pyramid_model(3, true, true, true, true, true, 0.25));
}

}  // namespace
