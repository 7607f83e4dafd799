// The streaming recogniser: histogram windows equal the batch features; decisions, bad frames, persons.

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "fabl_core/errors.hpp"
#include "streaming_test_support.hpp"

namespace
{

using namespace streaming_test;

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
