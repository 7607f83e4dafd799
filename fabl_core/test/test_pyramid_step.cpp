// quantize_weights() (src/pyramid_step.hpp, internal): what StreamingSettings::quantized_weights does to a
// model's full-window weights, whatever CPU runs the decisions.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <tuple>

#include "pyramid_step.hpp"

namespace
{

using fabl_core::detail::kStepBlock;
using fabl_core::detail::kStepClasses;
using fabl_core::detail::padded_columns;
using fabl_core::detail::quantize_weights;

/// Weights of @p joints joints and @p classes classes whose magnitudes span 10^-6 .. 10^3, with zeros.
Eigen::MatrixXf spread_weights(int joints, int classes)
{
  std::mt19937 rng(static_cast<unsigned>(joints * 31 + classes));
  std::normal_distribution<float> value(0.0f, 1.0f);
  std::uniform_real_distribution<float> decade(-6.0f, 3.0f);
  Eigen::MatrixXf w(11 * 10 * joints, classes);
  for (Eigen::Index k = 0; k < w.size(); ++k) {w.data()[k] = k % 97 == 0 ? 0.0f : value(rng) * std::pow(10.0f, decade(rng));}
  return w;
}

/// The 128-weight group of row @p row, class @p c: feature, block of 16 columns (values 7J, then
/// velocities 3J, each padded to whole blocks), group of 8 classes.
std::tuple<int, int, int> group_of(Eigen::Index row, Eigen::Index c, int joints)
{
  const int F = 10 * joints, q = static_cast<int>(row / F), o = static_cast<int>(row % F);
  const int block = o < 7 * joints ? o / kStepBlock : padded_columns(7 * joints) / kStepBlock + (o - 7 * joints) / kStepBlock;
  return {q, block, static_cast<int>(c) / kStepClasses};
}

TEST(QuantizeWeights, every_weight_is_a_16_bit_integer_times_its_row_and_group_scales)
{
  for (int joints : {3, 20}) {
    for (int classes : {5, 8, 20}) {
      SCOPED_TRACE(std::to_string(joints) + " joints, " + std::to_string(classes) + " classes");
      const Eigen::MatrixXf original = spread_weights(joints, classes);
      Eigen::MatrixXf w = original;
      quantize_weights(w, joints);
      // Row scale: the smallest power of two at least the row's largest |w|; group exponent: the
      // smallest k with every |w| / row scale <= 32767 2^k.
      std::vector<double> row_scale(static_cast<std::size_t>(w.rows()), 1.0);
      for (Eigen::Index row = 0; row < w.rows(); ++row) {
        const double m = original.row(row).cwiseAbs().maxCoeff();
        if (m > 0) {row_scale[static_cast<std::size_t>(row)] = std::exp2(std::ceil(std::log2(m)));}
      }
      std::map<std::tuple<int, int, int>, double> largest;
      for (Eigen::Index c = 0; c < w.cols(); ++c) {
        for (Eigen::Index row = 0; row < w.rows(); ++row) {
          auto & m = largest[group_of(row, c, joints)];
          m = std::max(m, std::abs(static_cast<double>(original(row, c))) / row_scale[static_cast<std::size_t>(row)]);
        }
      }
      for (Eigen::Index c = 0; c < w.cols(); ++c) {
        for (Eigen::Index row = 0; row < w.rows(); ++row) {
          const double m = largest[group_of(row, c, joints)];
          if (m == 0.0) {
            ASSERT_EQ(w(row, c), 0.0f);
            continue;
          }
          const int k = static_cast<int>(std::ceil(std::log2(m / 32767.0)));
          const double unit = row_scale[static_cast<std::size_t>(row)] * std::ldexp(1.0, k);
          const double n = static_cast<double>(w(row, c)) / unit;
          ASSERT_EQ(n, std::nearbyint(n)) << "row " << row << ", class " << c;
          ASSERT_LE(std::abs(n), 32767.0);
          // To nearest: within half a unit, which is at most 2^-14 of the row's largest |w|.
          const double moved = std::abs(static_cast<double>(w(row, c)) - original(row, c));
          ASSERT_LE(moved, unit / 2 * (1 + 1e-7));
          ASSERT_LE(moved, std::ldexp(original.row(row).cwiseAbs().maxCoeff(), -14));
        }
      }
    }
  }
}

TEST(QuantizeWeights, the_step_takes_the_scales_it_was_given)
{
  // Row 0's largest, 0.5 + 2^-20 (scale 1), rounds down onto 0.5, a scale of its own once rounded; row 1
  // in the same group holds an odd multiple of 2^-15. Scales recomputed from the rounded weights would
  // halve row 0's and double the group's unit, and row 1 would no longer be an integer of it.
  Eigen::MatrixXf w = Eigen::MatrixXf::Zero(11 * 10 * 3, 8);
  w(0, 0) = 0.5f + std::ldexp(1.0f, -20);
  w(1, 0) = 32441.0f / 32768.0f;
  const auto quantization = quantize_weights(w, 3);
  EXPECT_EQ(w(0, 0), 0.5f);
  EXPECT_EQ(w(1, 0), 32441.0f / 32768.0f);
  std::unique_ptr<fabl_core::detail::PyramidStepWeights> step;
  ASSERT_NO_THROW(step = std::make_unique<fabl_core::detail::PyramidStepWeights>(w, 3, 45, &quantization));
  EXPECT_TRUE(step->quantized);
  EXPECT_TRUE(step->lanes.empty());
  // Column 0's integers (class 0 in the first half of the first 128 bits): 0.5 and 32441 / 32768 in units
  // of 2^-15.
  EXPECT_EQ(step->int_lanes[0].v[0], 16384);
  EXPECT_EQ(step->int_lanes[0].v[1], 32441);
  EXPECT_EQ(step->int_scales[0].v[0], std::ldexp(1.0f, -15 - 16));
}

TEST(QuantizeWeights, zeros_tiny_and_huge_weights)
{
  Eigen::MatrixXf w = Eigen::MatrixXf::Zero(11 * 10 * 3, 8);
  quantize_weights(w, 3);
  EXPECT_EQ(w.cwiseAbs().maxCoeff(), 0.0f);
  w(16, 0) = 1e-40f;  // float subnormal, alone in its row
  w(1, 0) = 3e38f;    // near float's largest
  w(1, 1) = 1.0f;     // in the same row: far below its largest, 0
  w(2, 1) = 1.0f;     // in the same group but another row: kept exactly (rows have scales of their own)
  quantize_weights(w, 3);
  EXPECT_NEAR(w(16, 0), 1e-40f, 1e-40f / 16384.0f);
  EXPECT_GT(w(16, 0), 0.0f);
  EXPECT_NEAR(w(1, 0), 3e38f, 3e38f / 16384.0f);
  EXPECT_EQ(w(1, 1), 0.0f);
  EXPECT_EQ(w(2, 1), 1.0f);
}

TEST(QuantizeWeights, weights_of_the_wrong_shape_are_refused)
{
  Eigen::MatrixXf w = Eigen::MatrixXf::Ones(11 * 10 * 3 + 1, 8);
  EXPECT_THROW(quantize_weights(w, 3), std::logic_error);
}

}  // namespace
