// The streaming recogniser: incremental windows equal batch features, decisions, bad frames, persons.

#include <gtest/gtest.h>

#include <deque>
#include <random>
#include <string>

#include "fabl_core/errors.hpp"
#include "fabl_core/streaming/streaming_recognizer.hpp"
#include "fabl_core/learning/training.hpp"
#include "fabl_core/testing/synthetic_data.hpp"

namespace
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

std::shared_ptr<const fabl_core::FablModel> model()
{
  static const auto m = std::make_shared<const fabl_core::FablModel>(fabl_core::testing::synthetic_model());
  return m;
}

/// The default recipe: temporal-pyramid statistics, standardised; @p levels as `fabl train --levels`.
std::shared_ptr<const fabl_core::FablModel> make_pyramid_model(int levels)
{
  fabl_core::TrainingOptions o;
  o.kind = fabl_core::FeatureKind::pyramid;
  o.recipe.name = "pyramid";
  o.pyramid.levels = levels;
  o.standardize = true;
  return std::make_shared<const fabl_core::FablModel>(fabl_core::testing::synthetic_model(o));
}

std::shared_ptr<const fabl_core::FablModel> pyramid_model()
{
  static const auto m = make_pyramid_model(fabl_core::PyramidRecipe{}.levels);
  return m;
}

bool is_pyramid(const fabl_core::FablModel & m) {return m.kind == fabl_core::FeatureKind::pyramid;}

/// A long stream: the three motions one after another, with noise, 30 Hz.
fabl_core::SkeletonSequence stream(int subject)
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
std::vector<double> irregular_stamps(int n)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> gap(0.01, 0.07);
  std::vector<double> stamps{0.0};
  for (int t = 1; t < n; ++t) {stamps.push_back(stamps.back() + gap(rng));}
  return stamps;
}

fabl_core::SkeletonSequence window_of(const std::deque<std::pair<double, Eigen::VectorXd>> & frames)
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
void expect_matches_batch(StreamingRecognizer & r, std::uint32_t id, const fabl_core::SkeletonSequence & s,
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
void expect_seconds_windows_match(const std::shared_ptr<const fabl_core::FablModel> & m)
{
  for (double seconds : {0.5, 0.06}) {
    StreamingSettings s;
    s.window_seconds = seconds;
    StreamingRecognizer r(m, s);
    const auto seq = stream(4);
    expect_matches_batch(r, 1, seq, irregular_stamps(seq.frames()), s);
  }
}

TEST(StreamingRecognizer, every_window_equals_the_batch_features)
{
  StreamingSettings s;
  s.window_frames = 20;
  StreamingRecognizer r(model(), s);
  const auto seq = stream(3);
  expect_matches_batch(r, 7, seq, seq.timestamps, s);
}

TEST(StreamingRecognizer, seconds_window_with_irregular_timestamps_equals_the_batch_features)
{
  expect_seconds_windows_match(model());
}

/// A 20-joint model over a stream that exercises every path of the incremental first-frame histograms:
/// still joints (one bin), slow and fast ones (few and many bins), jumps between "people" (all bins), and
/// coordinates on a 1-mm grid, as trackers quantise them, so that values fall exactly on bin edges.
struct TwentyJointCase
{
  std::shared_ptr<const fabl_core::FablModel> model;
  fabl_core::SkeletonSequence stream;
};

TwentyJointCase twenty_joint_case()
{
  constexpr int kJoints = 20, kFrames = 400;
  constexpr double kGrid = 0.001;   // metres
  TwentyJointCase c;
  auto & s = c.stream;
  s.joint_count = kJoints;
  s.positions.resize(kFrames, 3 * kJoints);
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.004);
  for (int t = 0; t < kFrames; ++t) {
    const double offset = (t / 130) * 0.35;   // a jump every 130 frames
    for (int j = 0; j < kJoints; ++j) {
      const double speed = (j % 4) * 0.7;     // 0: still ... 2.1: fast
      for (int a = 0; a < 3; ++a) {
        const double v = offset + 0.1 * j + 0.2 * std::sin(speed * t / 30.0 + a) + (j % 4 ? noise(rng) : 0.0);
        s.positions(t, 3 * j + a) = std::round(v / kGrid) * kGrid;
      }
    }
    s.timestamps.push_back(t / 30.0);
  }
  auto m = std::make_shared<fabl_core::FablModel>();
  m->layout.name = "twenty";
  for (int j = 0; j < kJoints; ++j) {m->layout.joints.push_back({"j" + std::to_string(j), j == 0 ? -1 : 0});}
  m->layout.torso = 0;
  m->class_names = {"a", "b", "c", "d", "e", "f", "g", "h"};
  // Ranges from short pieces, as training fits them on segmented sequences: first-frame ranges are
  // narrow, so a window spans many bins.
  std::vector<fabl_core::SkeletonSequence> pieces;
  for (int t0 = 0; t0 + 30 <= 130; t0 += 30) {
    fabl_core::SkeletonSequence p;
    p.joint_count = kJoints;
    p.positions = s.positions.middleRows(t0, 30);
    p.timestamps.assign(s.timestamps.begin() + t0, s.timestamps.begin() + t0 + 30);
    pieces.push_back(p);
  }
  std::vector<const fabl_core::SkeletonSequence *> ptrs;
  for (const auto & p : pieces) {ptrs.push_back(&p);}
  m->ranges = fabl_core::fit_histogram_ranges(ptrs, 0);
  std::mt19937 wrng(5);
  std::uniform_real_distribution<double> w(-1.0, 1.0);
  m->weights = Eigen::MatrixXd::NullaryExpr(m->recipe.dimension(kJoints), 8, [&]() {return w(wrng);});
  m->bias = Eigen::VectorXd::NullaryExpr(8, [&]() {return w(wrng);});
  c.model = m;
  return c;
}

TEST(StreamingRecognizer, twenty_joints_on_a_millimetre_grid_equal_the_batch_at_every_decision)
{
  const auto c = twenty_joint_case();
  for (int stride : {1, 3}) {
    StreamingSettings s;
    s.window_frames = 45;
    s.stride = stride;
    StreamingRecognizer r(c.model, s);
    expect_matches_batch(r, 3, c.stream, c.stream.timestamps, s);
  }
}

TEST(StreamingRecognizer, twenty_joints_in_a_seconds_window_equal_the_batch)
{
  const auto c = twenty_joint_case();
  StreamingSettings s;
  s.window_seconds = 1.2;
  StreamingRecognizer r(c.model, s);
  expect_matches_batch(r, 4, c.stream, c.stream.timestamps, s);
}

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
}

TEST(StreamingRecognizer, pyramid_windows_of_every_short_length_equal_the_batch_features)
{
  // Lengths 2 and 3 make segments of one frame and windows whose both ends are one-sided differences.
  for (int window : {2, 3, 5, 8}) {
    StreamingSettings s;
    s.window_frames = window;
    s.stride = window % 2 + 1;
    StreamingRecognizer r(pyramid_model(), s);
    const auto seq = stream(2);
    expect_matches_batch(r, 1, seq, seq.timestamps, s);
  }
}

TEST(StreamingRecognizer, pyramids_of_every_depth_equal_the_batch_features)
{
  // `fabl eval --select` chooses 2, 3 or 4 levels; 1 is the whole window alone. Windows shorter than the
  // finest level's segment count repeat frames across segments.
  for (int levels : {1, 2, 4}) {
    SCOPED_TRACE("levels " + std::to_string(levels));
    for (int window : {3, 20}) {
      StreamingSettings s;
      s.window_frames = window;
      StreamingRecognizer r(make_pyramid_model(levels), s);
      const auto seq = stream(2);
      expect_matches_batch(r, 1, seq, seq.timestamps, s);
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
  StreamingRecognizer r(pyramid_model(), s);
  const auto seq = stream(1);
  expect_matches_batch(r, 1, seq, seq.timestamps, s);
}

/// A raw (unstandardised) pyramid model of @p joints joints and @p classes classes with random weights.
std::shared_ptr<const fabl_core::FablModel> random_pyramid_model(int joints, int classes)
{
  auto m = std::make_shared<fabl_core::FablModel>();
  m->kind = fabl_core::FeatureKind::pyramid;
  m->recipe.name = "pyramid";
  m->layout.name = "random";
  for (int j = 0; j < joints; ++j) {m->layout.joints.push_back({"j" + std::to_string(j), j == 0 ? -1 : 0});}
  m->layout.torso = 0;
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
        SCOPED_TRACE(std::to_string(joints) + " joints, " + std::to_string(classes) + " classes, window " +
          std::to_string(window));
        const auto m = random_pyramid_model(joints, classes);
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
}

TEST(StreamingRecognizer, standardised_histogram_models_are_computed_from_the_kept_frames)
{
  // No incremental form for these (the library can make them, no tool does): the window's frames are kept
  // and turned into features at each decision, in frames and in seconds.
  fabl_core::TrainingOptions o;
  o.standardize = true;
  const auto m = std::make_shared<const fabl_core::FablModel>(fabl_core::testing::synthetic_model(o));
  ASSERT_GT(m->feature_mean.size(), 0);
  StreamingSettings frames, seconds;
  frames.window_frames = 12;
  seconds.window_seconds = 0.4;
  const auto seq = stream(1);
  StreamingRecognizer a(m, frames), b(m, seconds);
  expect_matches_batch(a, 1, seq, seq.timestamps, frames);
  expect_matches_batch(b, 2, seq, irregular_stamps(seq.frames()), seconds);
}

TEST(StreamingRecognizer, periodic_refresh_does_not_change_the_scores)
{
  for (const auto & m : {model(), pyramid_model()}) {
    StreamingSettings often, never;
    often.window_frames = never.window_frames = 15;
    often.refresh_interval = 1;
    never.refresh_interval = 1 << 30;
    StreamingRecognizer a(m, often), b(m, never);
    const auto seq = stream(2);
    Decision da, db;
    const double tolerance = is_pyramid(*m) ? kPyramidScoreTolerance : kScoreTolerance;
    for (int t = 0; t < seq.frames(); ++t) {
      const Eigen::VectorXd x = seq.positions.row(t).transpose();
      const bool decided = a.push(0, seq.timestamps[t], x, da).decided;
      ASSERT_EQ(b.push(0, seq.timestamps[t], x, db).decided, decided);
      if (decided) {EXPECT_LT((da.scores - db.scores).cwiseAbs().maxCoeff(), tolerance);}
    }
  }
}

TEST(StreamingRecognizer, recognises_the_motion_in_the_window)
{
  StreamingSettings s;
  s.window_frames = 40;
  StreamingRecognizer r(model(), s);
  for (int c = 0; c < 3; ++c) {
    const auto seq = fabl_core::testing::synthetic_skeleton(c, 5, 2);
    Decision d;
    bool decided = false;
    for (int t = 0; t < seq.frames(); ++t) {
      decided = r.push(static_cast<std::uint32_t>(10 + c), seq.timestamps[t], seq.positions.row(t).transpose(), d).decided;
    }
    ASSERT_TRUE(decided);
    EXPECT_EQ(d.class_index, c);
  }
}

TEST(StreamingRecognizer, decides_every_stride_frames_once_the_window_is_full)
{
  StreamingSettings s;
  s.window_frames = 10;
  s.stride = 3;
  StreamingRecognizer r(model(), s);
  const auto seq = stream(1);
  Decision d;
  std::vector<int> decided_at;
  for (int t = 0; t < 25; ++t) {
    if (r.push(0, seq.timestamps[t], seq.positions.row(t).transpose(), d).decided) {decided_at.push_back(t);}
  }
  // Full at frame 9 (10 frames), then every third accepted frame: 11, 14, ... (the counter starts at 9).
  ASSERT_FALSE(decided_at.empty());
  EXPECT_GE(decided_at.front(), 9);
  for (std::size_t i = 1; i < decided_at.size(); ++i) {EXPECT_EQ(decided_at[i] - decided_at[i - 1], 3);}
}

TEST(StreamingRecognizer, rejects_weak_decisions_as_none)
{
  StreamingSettings s;
  s.window_frames = 10;
  s.min_score = 1e6;   // no score reaches it
  StreamingRecognizer r(model(), s);
  const auto seq = stream(1);
  Decision d;
  for (int t = 0; t < 12; ++t) {r.push(0, seq.timestamps[t], seq.positions.row(t).transpose(), d);}
  EXPECT_TRUE(d.rejected());
  EXPECT_GE(d.best_class, 0);
  s.min_score = -1e6;
  s.min_margin = 1e6;   // no margin reaches it
  StreamingRecognizer by_margin(model(), s);
  for (int t = 0; t < 12; ++t) {by_margin.push(0, seq.timestamps[t], seq.positions.row(t).transpose(), d);}
  EXPECT_TRUE(d.rejected());
}

TEST(StreamingRecognizer, bad_frames_are_reported_and_change_nothing)
{
  StreamingSettings s;
  s.window_frames = 5;
  StreamingRecognizer r(model(), s);
  Decision d;
  const Eigen::VectorXd good = fabl_core::testing::synthetic_skeleton(0, 1, 1).positions.row(0).transpose();
  ASSERT_EQ(r.push(1, 1.0, good, d).status, FrameStatus::accepted);
  EXPECT_EQ(r.push(1, 2.0, Eigen::VectorXd::Zero(6), d).status, FrameStatus::wrong_joint_count);
  Eigen::VectorXd nan = good;
  nan(4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(r.push(1, 2.0, nan, d).status, FrameStatus::non_finite);
  Eigen::VectorXd inf = good;
  inf(0) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(r.push(1, 2.0, inf, d).status, FrameStatus::non_finite);
  EXPECT_EQ(r.push(1, std::numeric_limits<double>::quiet_NaN(), good, d).status, FrameStatus::non_finite);
  EXPECT_EQ(r.push(1, 0.5, good, d).status, FrameStatus::timestamp_backwards);
  EXPECT_EQ(r.push(1, 1.0, good, d).status, FrameStatus::duplicate_timestamp);
  EXPECT_EQ(r.window_size(1), 1);
  EXPECT_EQ(r.push(1, 1.1, good, d).status, FrameStatus::accepted);
  EXPECT_EQ(r.window_size(1), 2);
}

TEST(StreamingRecognizer, interleaved_persons_keep_separate_windows)
{
  StreamingSettings s;
  s.window_frames = 12;
  StreamingRecognizer together(model(), s), alone_a(model(), s), alone_b(model(), s);
  const auto a = stream(1), b = stream(2);
  Decision d1, d2;
  for (int t = 0; t < 60; ++t) {
    together.push(100, a.timestamps[t], a.positions.row(t).transpose(), d1);
    together.push(200, b.timestamps[t] + 0.001, b.positions.row(t).transpose(), d2);
    alone_a.push(100, a.timestamps[t], a.positions.row(t).transpose(), d1);
    alone_b.push(200, b.timestamps[t] + 0.001, b.positions.row(t).transpose(), d2);
  }
  EXPECT_EQ(together.person_count(), 2u);
  EXPECT_LT((together.window_features(100) - alone_a.window_features(100)).norm(), kFeatureTolerance);
  EXPECT_LT((together.window_features(200) - alone_b.window_features(200)).norm(), kFeatureTolerance);
}

TEST(StreamingRecognizer, persons_time_out)
{
  StreamingSettings s;
  s.person_timeout = 0.5;
  StreamingRecognizer r(model(), s);
  Decision d;
  const Eigen::VectorXd x = fabl_core::testing::synthetic_skeleton(0, 1, 1).positions.row(0).transpose();
  r.push(1, 10.0, x, d);
  r.push(2, 10.4, x, d);
  EXPECT_TRUE(r.expire(10.45).empty());
  EXPECT_EQ(r.expire(10.6), std::vector<std::uint32_t>{1});   // 10.0 < 10.6 - 0.5
  EXPECT_EQ(r.person_count(), 1u);
  r.forget(2);
  EXPECT_EQ(r.person_count(), 0u);
  EXPECT_THROW(r.window_features(2), fabl_core::InvalidInput);
}

TEST(StreamingRecognizer, invalid_settings_name_the_setting)
{
  StreamingSettings s;
  s.stride = 0;
  try {
    StreamingRecognizer r(model(), s);
    FAIL();
  } catch (const fabl_core::ConfigError & e) {
    EXPECT_NE(std::string(e.what()).find("stride"), std::string::npos) << e.what();
  }
  s = StreamingSettings{};
  s.window_frames = 1;
  EXPECT_THROW(StreamingRecognizer(model(), s), fabl_core::ConfigError);
  s = StreamingSettings{};
  s.person_timeout = 0;
  EXPECT_THROW(StreamingRecognizer(model(), s), fabl_core::ConfigError);
}

}  // namespace
