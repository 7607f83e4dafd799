// Model files: exact round trip, and a clear error for every kind of corruption.

#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <fstream>
#include <random>

#include "fabl_core/errors.hpp"
#include "fabl_core/model/model_io.hpp"
#include "fabl_core/learning/training.hpp"
#include "fabl_core/testing/synthetic_data.hpp"

namespace
{

fabl_core::FablModel trained_model() {return fabl_core::testing::synthetic_model({}, 1, 4);}

class ModelIo : public ::testing::Test
{
protected:
  void SetUp() override {text_ = fabl_core::model_to_yaml(model_);}

  /// Parses @p text expecting an error that mentions @p fragment.
  static void expect_error(const std::string & text, const std::string & fragment)
  {
    try {
      fabl_core::parse_model(text, "model.yaml");
      FAIL() << "expected ParseError mentioning " << fragment;
    } catch (const fabl_core::ParseError & e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("model.yaml"), std::string::npos) << e.what();
    }
  }

  std::string replaced(const std::string & from, const std::string & to) const
  {
    auto t = text_;
    const auto pos = t.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    return pos == std::string::npos ? t : t.replace(pos, from.size(), to);
  }

  static inline const fabl_core::FablModel model_ = trained_model();
  std::string text_;
};

TEST_F(ModelIo, round_trip_is_exact)
{
  // One file per process: ctest runs every test case as a process of its own, in parallel.
  const auto path = ::testing::TempDir() + "model_io_test_" + std::to_string(::getpid()) + ".yaml";
  fabl_core::save_model(model_, path);
  const auto back = fabl_core::load_model(path);
  std::remove(path.c_str());
  // Bit-for-bit: 17 significant digits.
  EXPECT_TRUE((back.weights.array() == model_.weights.array()).all());
  EXPECT_TRUE((back.bias.array() == model_.bias.array()).all());
  for (int m = 0; m < fabl_core::kModalityCount; ++m) {
    EXPECT_TRUE((back.ranges.lo[m].array() == model_.ranges.lo[m].array()).all());
    EXPECT_TRUE((back.ranges.hi[m].array() == model_.ranges.hi[m].array()).all());
  }
  EXPECT_EQ(back.class_names, model_.class_names);
  EXPECT_EQ(back.layout.name, model_.layout.name);
  EXPECT_EQ(back.recipe.bins, model_.recipe.bins);
  EXPECT_EQ(back.solver.gamma_joint, model_.solver.gamma_joint);
  EXPECT_EQ(back.solver.intercept, model_.solver.intercept);
  // Same predictions.
  const auto seq = fabl_core::testing::synthetic_skeleton(2, 5, 1);
  EXPECT_TRUE((back.classify(seq).scores.array() == model_.classify(seq).scores.array()).all());
}

TEST_F(ModelIo, trained_model_classifies_its_own_kind_of_data)
{
  for (int c = 0; c < 3; ++c) {EXPECT_EQ(model_.classify(fabl_core::testing::synthetic_skeleton(c, 3, 7)).label, c);}
}

TEST_F(ModelIo, rejects_another_format_version)
{
  expect_error(replaced("format_version: 2", "format_version: 99"), "version 99 is not supported");
}

TEST_F(ModelIo, rejects_missing_keys)
{
  expect_error(replaced("bias:", "bias_typo:"), "unknown key 'bias_typo'");
  expect_error(replaced("format: fabl_model\n", ""), "missing key 'format'");
}

TEST_F(ModelIo, rejects_wrong_shapes)
{
  expect_error(replaced("bias: [", "bias: [1, "), "key 'bias': expected 3 numbers, found 4");
  expect_error(replaced("bins: [12, 13, 13, 12]", "bins: [12, 13, 13, 11]"), "weights[0]");
}

TEST_F(ModelIo, rejects_non_finite_and_non_numeric_weights)
{
  expect_error(replaced("bias: [", "bias: [.nan, "), "bias");
  auto t = text_;
  const auto w = t.find("weights:");
  const auto first = t.find('[', w);
  t.insert(first + 1, "abc, ");
  expect_error(t, "weights[0][0]");
}

TEST_F(ModelIo, rejects_truncated_and_foreign_files)
{
  expect_error(text_.substr(0, text_.size() / 2), "model.yaml");
  expect_error("just a string", "not a FABL model file");
  expect_error("format: something_else\nformat_version: 1\n", "expected 'fabl_model'");
  EXPECT_THROW(fabl_core::load_model("/nonexistent/model.yaml"), fabl_core::ParseError);
}

TEST_F(ModelIo, rejects_a_layout_that_does_not_fit_the_weights)
{
  expect_error(replaced("- {name: foot, parent: torso}", "- {name: foot, parent: torso}\n    - {name: extra, parent: torso}"),
    "ranges");
}

/// A default-recipe model (pyramid, standardised) trained with @p clip (TrainingOptions::feature_clip).
fabl_core::FablModel clipped_pyramid_model(double clip)
{
  auto o = fabl_core::testing::pyramid_training_options();
  o.feature_clip = clip;
  return fabl_core::testing::synthetic_model(o, 2, 4);
}

TEST(ModelIoFeatureClip, round_trips_clamps_and_older_model_files_have_none)
{
  const auto m = clipped_pyramid_model(1.5);
  ASSERT_EQ(m.feature_clip, 1.5);
  const auto text = fabl_core::model_to_yaml(m);
  const auto at = text.find("clip: 1.5");
  ASSERT_NE(at, std::string::npos) << text.substr(0, 2000);
  const auto back = fabl_core::parse_model(text, "clipped.yaml");
  EXPECT_EQ(back.feature_clip, 1.5);
  const auto seq = fabl_core::testing::synthetic_skeleton(1, 5, 3);
  EXPECT_TRUE((back.classify(seq).scores.array() == m.classify(seq).scores.array()).all());

  // A movement five times as large as any trained on: its standardised features stop at the clip, and
  // those within it are as they were.
  auto big = seq;
  big.positions *= 5.0;
  const Eigen::VectorXd raw = m.features(big);
  auto unclamped = m;
  unclamped.feature_clip = 0.0;
  const Eigen::VectorXd z = unclamped.features(big);
  // standardized() of the raw features clamps them the same way.
  const Eigen::VectorXd clamped = m.standardized((z.array() * m.feature_scale.array() + m.feature_mean.array()).matrix());
  EXPECT_LE(raw.cwiseAbs().maxCoeff(), 1.5);
  EXPECT_GT((z.array().abs() > 1.5).count(), 0) << "the test needs features beyond the clip";
  for (Eigen::Index k = 0; k < z.size(); ++k) {
    EXPECT_NEAR(raw(k), std::clamp(z(k), -1.5, 1.5), 1e-12) << "feature " << k;
    EXPECT_NEAR(clamped(k), raw(k), 1e-9) << "feature " << k;
  }

  // Files before the key: no clamping.
  const auto line = text.rfind('\n', at) + 1;
  std::string old = text;
  old.erase(line, text.find('\n', at) - line + 1);
  EXPECT_EQ(fabl_core::parse_model(old, "old.yaml").feature_clip, 0.0);

  for (const std::string bad : {"clip: 0", "clip: -1", "clip: .nan", "clip: wide"}) {
    std::string t = text;
    t.replace(at, std::string("clip: 1.5").size(), bad);
    try {
      fabl_core::parse_model(t, "bad.yaml");
      ADD_FAILURE() << bad << " was taken";
    } catch (const fabl_core::ParseError & e) {
      EXPECT_NE(std::string(e.what()).find("standardization.clip"), std::string::npos) << bad << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << bad << ": " << e.what();
    }
  }
}

TEST(ModelIoSpeedExponent, round_trips_and_older_model_files_have_none)
{
  auto o = fabl_core::testing::pyramid_training_options();
  o.pyramid.speed_exponent = 0.25;
  const auto m = fabl_core::testing::synthetic_model(o, 2, 4);
  const auto text = fabl_core::model_to_yaml(m);
  const auto at = text.find("speed_exponent: 0.25");
  ASSERT_NE(at, std::string::npos) << text.substr(0, 2000);
  const auto back = fabl_core::parse_model(text, "speed.yaml");
  EXPECT_EQ(back.pyramid.speed_exponent, 0.25);
  const auto seq = fabl_core::testing::synthetic_skeleton(1, 5, 3);
  EXPECT_TRUE((back.classify(seq).scores.array() == m.classify(seq).scores.array()).all());

  // Files before the key: no speed normalisation.
  const auto line = text.rfind('\n', at) + 1;
  std::string old = text;
  old.erase(line, text.find('\n', at) - line + 1);
  EXPECT_EQ(fabl_core::parse_model(old, "old.yaml").pyramid.speed_exponent, 0.0);

  for (const std::string bad : {"speed_exponent: 2", "speed_exponent: -1", "speed_exponent: .nan", "speed_exponent: fast"}) {
    std::string t = text;
    t.replace(at, std::string("speed_exponent: 0.25").size(), bad);
    try {
      fabl_core::parse_model(t, "bad.yaml");
      ADD_FAILURE() << bad << " was taken";
    } catch (const fabl_core::ParseError & e) {
      EXPECT_NE(std::string(e.what()).find("speed_exponent"), std::string::npos) << bad << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << bad << ": " << e.what();
    }
  }
}

TEST(ModelIoFeatureClip, a_clip_needs_standardised_features_and_a_number_at_least_zero)
{
  // No standardisation to clamp: refused by validate(), naming the clip.
  auto m = trained_model();
  ASSERT_EQ(m.feature_mean.size(), 0);
  m.feature_clip = 1.0;
  try {
    m.validate();
    ADD_FAILURE() << "a clip without standardisation was taken";
  } catch (const fabl_core::InvalidInput & e) {
    EXPECT_NE(std::string(e.what()).find("feature clip"), std::string::npos) << e.what();
  }
  for (const double bad : {-1.0, std::numeric_limits<double>::quiet_NaN()}) {
    try {
      clipped_pyramid_model(bad);
      ADD_FAILURE() << bad << " was taken";
    } catch (const fabl_core::InvalidInput & e) {
      EXPECT_NE(std::string(e.what()).find("feature_clip"), std::string::npos) << e.what();
    }
  }
  // 0: not clamped, and no key in the file.
  const auto plain = clipped_pyramid_model(0.0);
  EXPECT_EQ(plain.feature_clip, 0.0);
  EXPECT_EQ(fabl_core::model_to_yaml(plain).find("clip:"), std::string::npos);
}

}  // namespace
