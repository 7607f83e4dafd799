// FABL features: hand-computed histograms, layout of the vector, range fitting, invariances, ranges files.

#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "fabl_core/errors.hpp"
#include "fabl_core/features/histogram_features.hpp"
#include "fabl_core/testing/synthetic_data.hpp"

namespace
{

using fabl_core::HistogramRanges;
using fabl_core::HistogramRecipe;
using fabl_core::kModalityCount;

constexpr double kExact = 1e-12;

/// Ranges with every [lo, hi] = [0, 1].
HistogramRanges unit_ranges(int joints)
{
  HistogramRanges r;
  r.joint_count = joints;
  for (int m = 0; m < kModalityCount; ++m) {
    r.lo[m] = Eigen::MatrixXd::Zero(joints, fabl_core::axes_of(m));
    r.hi[m] = Eigen::MatrixXd::Ones(joints, fabl_core::axes_of(m));
  }
  return r;
}

/// Two joints (0 = torso), positions given per frame for joint 1; the torso stays at the origin.
fabl_core::SkeletonSequence two_joint_sequence(const std::vector<Eigen::Vector3d> & joint1)
{
  fabl_core::SkeletonSequence s;
  s.joint_count = 2;
  s.positions = fabl_core::FrameMatrix::Zero(static_cast<Eigen::Index>(joint1.size()), 6);
  for (std::size_t t = 0; t < joint1.size(); ++t) {
    s.positions.row(static_cast<Eigen::Index>(t)).segment<3>(3) = joint1[t].transpose();
    s.timestamps.push_back(static_cast<double>(t));
  }
  return s;
}

TEST(HistogramFeatures, dimension_matches_the_authors_layout)
{
  const HistogramRecipe paper;
  // 15 joints: 15*3*12 + 15*3*13 + 15*3*13 + 15*12 = 540 + 585 + 585 + 180.
  EXPECT_EQ(paper.dimension(15), 1890);
  EXPECT_EQ(paper.dimension(20), 2520);
  const auto g = fabl_core::histogram_feature_groups(paper, 15);
  EXPECT_EQ(g.dimension(), 1890);
  EXPECT_EQ(g.modality_of[539], 0);
  EXPECT_EQ(g.modality_of[540], 1);
  EXPECT_EQ(g.joint_of[539], 14);
  EXPECT_EQ(g.joint_of[540], 0);
  EXPECT_EQ(g.modality_of[1889], 3);
  EXPECT_EQ(g.joint_of[1889], 14);
}

TEST(HistogramFeatures, torso_displacement_histogram_by_hand)
{
  // Joint 1's x relative to the torso: 0.0, 0.5, 1.0. Range [0, 1], 12 bins, shrink 3 bins:
  // [0 + 3/12, 1 - 3/12] = [0.25, 0.75], width 1/24. 0.0 clamps into bin 0, 0.5 is (0.5 - 0.25) * 24 = 6,
  // 1.0 clamps into bin 11. Frequencies 1/3 at bins 0, 6, 11; mean 1/12; centred 1/4 there and -1/12
  // elsewhere; norm sqrt(3/16 + 9/144) = 1/2; so 1/2 at bins 0, 6, 11 and -1/6 elsewhere.
  const auto s = two_joint_sequence({{0.0, 0.3, 0.3}, {0.5, 0.3, 0.3}, {1.0, 0.3, 0.3}});
  const auto f = fabl_core::histogram_features(s, 0, HistogramRecipe{}, unit_ranges(2));
  const int joint1_x = 1 * 3 * 12;   // modality 0, joint 1, axis x
  for (int b = 0; b < 12; ++b) {
    const double expected = (b == 0 || b == 6 || b == 11) ? 0.5 : -1.0 / 6.0;
    EXPECT_NEAR(f(joint1_x + b), expected, kExact) << "bin " << b;
  }
  // y is 0.3 in every frame: (0.3 - 0.25) * 24 = 1.2 -> bin 1 holds everything.
  // Frequencies e_1, centred e_1 - 1/12, norm sqrt((11/12)^2 + 11/144) = sqrt(11/12).
  const double norm = std::sqrt(11.0 / 12.0);
  EXPECT_NEAR(f(joint1_x + 12 + 1), (11.0 / 12.0) / norm, kExact);
  EXPECT_NEAR(f(joint1_x + 12 + 0), (-1.0 / 12.0) / norm, kExact);
}

TEST(HistogramFeatures, temporal_modalities_by_hand)
{
  // x of joint 1: 0.2, 0.6, 0.6. Frame displacement: 0 (first frame), 0.4, 0.0; first-frame displacement:
  // 0, 0.4, 0.4. 13 bins over [0, 1] shrunk by 3/13 each end: [3/13, 10/13], width 7/169.
  const auto s = two_joint_sequence({{0.2, 0, 0}, {0.6, 0, 0}, {0.6, 0, 0}});
  const auto f = fabl_core::histogram_features(s, 0, HistogramRecipe{}, unit_ranges(2));
  const double lo = 3.0 / 13.0, width = (7.0 / 13.0) / 13.0;
  // 0.4 falls in bin (0.4 - 3/13) / (7/169) = 4.09 -> 4; 0 clamps into bin 0.
  ASSERT_EQ(fabl_core::histogram_bin(0.4, lo, 1.0 / width, 13), 4);
  // Frame displacement: counts 2 in bin 0, 1 in bin 4 -> freq 2/3, 1/3; mean 1/13.
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(13);
  expected(0) = 2.0 / 3.0;
  expected(4) = 1.0 / 3.0;
  expected.array() -= 1.0 / 13.0;
  expected.normalize();
  const int frame_disp_joint1_x = 2 * 3 * 12 + 1 * 3 * 13;
  EXPECT_LT((f.segment(frame_disp_joint1_x, 13) - expected).norm(), kExact);
  // First-frame displacement: 1 in bin 0, 2 in bin 4.
  expected.setZero();
  expected(0) = 1.0 / 3.0;
  expected(4) = 2.0 / 3.0;
  expected.array() -= 1.0 / 13.0;
  expected.normalize();
  const int first_disp_joint1_x = 2 * 3 * 12 + 2 * 3 * 13 + 1 * 3 * 13;
  EXPECT_LT((f.segment(first_disp_joint1_x, 13) - expected).norm(), kExact);
}

TEST(HistogramFeatures, every_histogram_is_centred_and_unit_length)
{
  const auto s = fabl_core::testing::synthetic_skeleton(1, 2, 3);
  const auto r = fabl_core::fit_histogram_ranges({&s}, 0);
  const HistogramRecipe recipe;
  const auto f = fabl_core::histogram_features(s, 0, recipe, r);
  int offset = 0;
  for (int m = 0; m < kModalityCount; ++m) {
    for (int h = 0; h < 3 * fabl_core::axes_of(m); ++h, offset += recipe.bins[m]) {
      const auto seg = f.segment(offset, recipe.bins[m]);
      EXPECT_NEAR(seg.sum(), 0.0, kExact);
      EXPECT_NEAR(seg.norm(), 1.0, kExact);
    }
  }
  EXPECT_EQ(offset, f.size());
}

TEST(HistogramFeatures, normalising_a_uniform_histogram_keeps_it_zero)
{
  Eigen::VectorXd h = Eigen::VectorXd::Constant(6, 2.0);   // uniform: centred it is zero
  fabl_core::normalize_histogram(h);
  EXPECT_TRUE(h.isZero(0.0));
  Eigen::VectorXd empty = Eigen::VectorXd::Zero(4);
  fabl_core::normalize_histogram(empty);
  EXPECT_TRUE(empty.allFinite());
  EXPECT_TRUE(empty.isZero(0.0));
}

TEST(HistogramFeatures, fitted_ranges_are_min_and_max_with_a_dummy_for_the_torso)
{
  const auto s = two_joint_sequence({{0.1, -0.2, 0.0}, {0.4, 0.3, 0.0}, {0.2, 0.1, 0.0}});
  const auto r = fabl_core::fit_histogram_ranges({&s}, 0);
  EXPECT_DOUBLE_EQ(r.lo[0](1, 0), 0.1);
  EXPECT_DOUBLE_EQ(r.hi[0](1, 0), 0.4);
  EXPECT_DOUBLE_EQ(r.lo[0](1, 1), -0.2);
  EXPECT_DOUBLE_EQ(r.hi[0](1, 1), 0.3);
  // The torso relative to itself, and z of joint 1, never move: dummy range.
  EXPECT_EQ(r.lo[0](0, 0), fabl_core::kDummyLo);
  EXPECT_EQ(r.hi[0](0, 0), fabl_core::kDummyHi);
  EXPECT_EQ(r.hi[0](1, 2), fabl_core::kDummyHi);
  // Frame displacement of x: 0 (first frame), 0.3, -0.2.
  EXPECT_DOUBLE_EQ(r.lo[1](1, 0), 0.2 - 0.4);
  EXPECT_DOUBLE_EQ(r.hi[1](1, 0), 0.4 - 0.1);
  EXPECT_NO_THROW(r.validate());
}

TEST(HistogramFeatures, invariant_to_translating_the_whole_skeleton)
{
  const auto s = fabl_core::testing::synthetic_skeleton(0, 1, 2);
  const auto r = fabl_core::fit_histogram_ranges({&s}, 0);
  const HistogramRecipe recipe;
  const auto f = fabl_core::histogram_features(s, 0, recipe, r);

  // A constant offset changes none of the four modalities.
  auto moved = s;
  for (int t = 0; t < moved.frames(); ++t) {
    for (int j = 0; j < 3; ++j) {moved.positions.row(t).segment<3>(3 * j) += Eigen::RowVector3d(2.0, -1.0, 0.5);}
  }
  EXPECT_LT((fabl_core::histogram_features(moved, 0, recipe, r) - f).norm(), 1e-9);

  // A person walking (offset growing with time) leaves the torso-relative modalities unchanged.
  auto walking = s;
  for (int t = 0; t < walking.frames(); ++t) {
    for (int j = 0; j < 3; ++j) {walking.positions.row(t).segment<3>(3 * j) += Eigen::RowVector3d(0.05 * t, 0.0, 0.0);}
  }
  const auto fw = fabl_core::histogram_features(walking, 0, recipe, r);
  const int n_torso = 3 * 3 * 12, n_temporal = 3 * 3 * 13;
  const int distance_offset = n_torso + 2 * n_temporal;
  EXPECT_LT((fw.head(n_torso) - f.head(n_torso)).norm(), 1e-9);
  EXPECT_LT((fw.tail(3 * 12) - f.tail(3 * 12)).norm(), 1e-9);
  EXPECT_EQ(distance_offset + 3 * 12, f.size());
  // ... while the temporal ones see the walk.
  EXPECT_GT((fw.segment(n_torso, 2 * n_temporal) - f.segment(n_torso, 2 * n_temporal)).norm(), 0.1);
}

TEST(HistogramFeatures, rejects_empty_sequences_and_mismatched_ranges)
{
  fabl_core::SkeletonSequence empty;
  empty.joint_count = 2;
  empty.positions.resize(0, 6);
  EXPECT_THROW(fabl_core::histogram_features(empty, 0, HistogramRecipe{}, unit_ranges(2)), fabl_core::InvalidInput);
  const auto s = two_joint_sequence({{0, 0, 0}});
  EXPECT_THROW(fabl_core::histogram_features(s, 0, HistogramRecipe{}, unit_ranges(3)), fabl_core::InvalidInput);
  auto nan = s;
  nan.positions(0, 4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fabl_core::histogram_features(nan, 0, HistogramRecipe{}, unit_ranges(2)), fabl_core::InvalidInput);
}

TEST(HistogramFeatures, recipe_validation_names_the_problem)
{
  HistogramRecipe r;
  r.shrink_bins = 6.0;   // 2 * 6 >= 12 bins: nothing left
  EXPECT_THROW(r.validate(), fabl_core::ConfigError);
  r = HistogramRecipe{};
  r.bins[2] = 1;
  EXPECT_THROW(r.validate(), fabl_core::ConfigError);
}

class RangesCsv : public ::testing::Test
{
protected:
  std::string write(const std::string & text)
  {
    // One file per process: ctest runs every test case as a process of its own, in parallel.
    path_ = ::testing::TempDir() + "ranges_test_" + std::to_string(::getpid()) + ".csv";
    std::ofstream(path_) << text;
    return path_;
  }
  void TearDown() override {std::remove(path_.c_str());}
  std::string path_;
};

std::string complete_csv(int joints)
{
  std::string csv = "# comment\nfeature,joint,lo,hi\n";
  for (const char * f : {"HJPD_x", "HJPD_y", "HJPD_z", "temporal_x", "temporal_y", "temporal_z",
      "temporal0_x", "temporal0_y", "temporal0_z", "distance_"})
  {
    for (int j = 1; j <= joints; ++j) {csv += std::string(f) + "," + std::to_string(j) + ",-0.5,0.25\n";}
  }
  return csv;
}

TEST_F(RangesCsv, reads_the_authors_format)
{
  const auto r = fabl_core::load_histogram_ranges_csv(write(complete_csv(2)), 2);
  EXPECT_DOUBLE_EQ(r.lo[2](1, 2), -0.5);
  EXPECT_DOUBLE_EQ(r.hi[3](0, 0), 0.25);
}

TEST_F(RangesCsv, errors_name_the_line)
{
  auto csv = complete_csv(2);
  csv.replace(csv.find("HJPD_y,1,-0.5"), 13, "HJPD_y,1,abc");
  try {
    fabl_core::load_histogram_ranges_csv(write(csv), 2);
    FAIL();
  } catch (const fabl_core::ParseError & e) {
    EXPECT_EQ(e.line(), 5u) << e.what();   // comment, header, 2 x HJPD_x, then this line
  }
  EXPECT_THROW(fabl_core::load_histogram_ranges_csv(write("feature,joint,lo,hi\nHJPD_x,1,0,1\n"), 2),
    fabl_core::ParseError);   // incomplete
  EXPECT_THROW(fabl_core::load_histogram_ranges_csv(write("feature,joint,lo,hi\nfoo,1,0,1\n"), 2), fabl_core::ParseError);
  EXPECT_THROW(fabl_core::load_histogram_ranges_csv(write("a,b\n"), 2), fabl_core::ParseError);
  EXPECT_THROW(fabl_core::load_histogram_ranges_csv(write(complete_csv(3)), 2), fabl_core::ParseError);  // joint 3
}

}  // namespace
