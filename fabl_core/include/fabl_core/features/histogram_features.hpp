#pragma once
/// @file histogram_features.hpp
/// FABL's four feature modalities, each summarised per joint and axis by a histogram over the sequence.
///
/// Per frame t and joint j:
///  (1) torso displacement        p_j(t) - p_torso(t)          (x, y, z)
///  (2) frame displacement        p_j(t) - p_j(t-1), 0 at t=0  (x, y, z)
///  (3) first-frame displacement  p_j(t) - p_j(0)              (x, y, z)
///  (4) torso distance            |p_j(t) - p_torso(t)|        (one value)
/// The feature vector is modality-major, then joint, then axis, then bin (the authors' layout).

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fabl_core/features/group_structure.hpp"
#include "fabl_core/skeleton/skeleton_sequence.hpp"

namespace fabl_core
{

constexpr int kModalityCount = 4;

enum class Modality : int
{
  torso_displacement = 0,
  frame_displacement = 1,
  first_frame_displacement = 2,
  torso_distance = 3,
};

/// Values per joint of modality @p m: 3 axes for displacements, 1 for the distance.
constexpr int axes_of(int m) {return m == static_cast<int>(Modality::torso_distance) ? 1 : 3;}
/// Short names used in model files, ranges files and reports (4 and 5: the pyramid recipe's second
/// moments, pyramid_features.hpp).
const char * modality_name(int m);

/// How the histograms are made. The defaults are the authors' reference recipe ("paper").
struct HistogramRecipe
{
  /// Most bins per modality: far more than a window of frames can fill, and small enough that the
  /// feature dimension of any layout stays far inside an int.
  static constexpr int kMaxBins = 1000;
  std::string name{"paper"};
  /// Bins per modality. The authors use 12 for positions relative to the torso and the distance, 13 for
  /// the two temporal displacements.
  std::array<int, kModalityCount> bins{12, 13, 13, 12};
  /// The fitted range [lo, hi] is shrunk by this many bin widths (of the unshrunk range) at each end, so
  /// that the bins resolve the bulk of the data and outliers fall into the end bins. "3 is the best" in
  /// the authors' code.
  double shrink_bins{3.0};

  /// @throws ConfigError naming the setting.
  void validate() const;
  /// Length of the feature vector for @p joints joints: joints * sum_m(axes_m * bins_m).
  int dimension(int joints) const;
};

/// Raw histogram ranges [lo, hi] per modality, joint and axis, before the shrink.
struct HistogramRanges
{
  int joint_count{0};
  std::array<Eigen::MatrixXd, kModalityCount> lo;   ///< each [joints x axes_of(m)]
  std::array<Eigen::MatrixXd, kModalityCount> hi;   ///< each [joints x axes_of(m)]

  /// @throws InvalidInput on shape mismatch, non-finite values or lo > hi.
  void validate() const;
};

/// A span this small is treated as empty (the torso relative to itself): the range is replaced by
/// kDummyRange so that the bin width is not zero. [0, 1] is what the authors' published ranges hold there.
constexpr double kZeroSpan = 1e-12;
constexpr double kDummyLo = 0.0;
constexpr double kDummyHi = 1.0;

/// Per-frame values of every modality. Element m is [frames x (joints * axes_of(m))], metres.
std::array<Eigen::MatrixXd, kModalityCount> modality_values(const SkeletonSequence & sequence, int torso);

/// Min and max of every modality, joint and axis over all frames of @p sequences; zero spans get the dummy range.
/// @throws InvalidInput when @p sequences is empty or joint counts differ.
HistogramRanges fit_histogram_ranges(const std::vector<const SkeletonSequence *> & sequences, int torso);

/// Bin of @p value in a histogram of @p bins bins of width 1 / @p inv_width starting at @p lo; values
/// outside go to the end bins. Batch and streaming features both bin through this one expression (a
/// multiplication, so that it vectorises), which keeps them equal to the last bit.
inline int histogram_bin(double value, double lo, double inv_width, int bins)
{
  // Branch-free clamp into [0, bins - 1] (max(0, NaN) is 0), so that loops over values vectorise.
  return static_cast<int>(std::min(std::max(0.0, (value - lo) * inv_width), static_cast<double>(bins - 1)));
}

/// Turns bin counts into the authors' normalised histogram in place: frequencies, mean removed,
/// unit L2 norm (a zero vector stays zero).
void normalize_histogram(Eigen::Ref<Eigen::VectorXd> counts);

/// The FABL feature vector of one sequence, [recipe.dimension(joints)].
/// @throws InvalidInput for an empty or invalid sequence or ranges of another joint count.
Eigen::VectorXd histogram_features(
  const SkeletonSequence & sequence, int torso, const HistogramRecipe & recipe, const HistogramRanges & ranges);

/// The modality and joint of every coordinate of histogram_features() for @p joints joints.
GroupStructure histogram_feature_groups(const HistogramRecipe & recipe, int joints);

/// Reads ranges in the authors' CSV format (`feature,joint,lo,hi`, features HJPD_x..z, temporal_x..z,
/// temporal0_x..z, distance_; joints 1-based; `#` comments).
/// @throws ParseError naming the file and line.
HistogramRanges load_histogram_ranges_csv(const std::string & path, int joints);

}  // namespace fabl_core
