#pragma once
/// @file pyramid_step.hpp
/// Internal to fabl_core: the decision of a full pyramid window in frames, sliding by one frame, in one
/// step over its columns (three levels: four finest segments, three combined from them).
///
/// IncrementalPyramid's portable path makes a decision in four passes: the running statistics of the
/// finest segments move on by a frame, the coarse segments are combined from them, all of them are read
/// out into a feature vector, and the vector is multiplied with the weights. Each pass stores what the
/// next one loads. Here 8 columns at a time go through the first three while they are in registers
/// (AVX-512: 8 doubles per register): the finest statistics move on, the coarse ones are combined and never
/// stored, and the column's 11 features are read out into a small scratch (9 KB for 20 joints, which stays
/// in the first-level cache); then a second loop takes the square roots and multiplies 16 columns at a time
/// (16 floats per register) with the weights. (One loop through all four steps, 16 columns at a time,
/// measured a few per cent slower: each 8 columns are a long chain of dependent steps, and the small first
/// loop lets the processor overlap several.) The statistics are the portable
/// path's, formula for formula in double (Welford replacement, Chan's combination, the velocity's one-sided
/// ends), so the ones it leaves are the same numbers up to the order of rounding. A deviation is read as
/// sqrt(M2) scale sqrt(1 / n) (one multiplication fewer than sqrt(M2 / n) scale), M2 rounded to float as the
/// portable path rounds M2 / n: the scores differ from the portable path's by float rounding only.
///
/// The product loop waits for its weights (73 KB in float for 20 joints and 8 classes, more than the
/// first-level cache holds beside the statistics): with StreamingSettings::quantized_weights (the
/// default) they are 16-bit integers (quantize_weights(), which the portable path's weights go through
/// too, so that both paths score with the same weights), unpacked into floats two classes per load.
///
/// Used only where it applies (IncrementalPyramid::score_full_window() checks) and only on CPUs with
/// AVX-512F/DQ/BW (checked at run time); everywhere else the portable path decides.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace fabl_core
{
namespace detail
{

/// Columns per block of the fused step; statistics rows are padded to whole blocks.
constexpr int kStepBlock = 16;
/// Shortest window the fused step takes: 3 frames per finest segment. (With 2, the portable path
/// recomputes a segment from its two frames rather than sliding it, and so must the step to give the same
/// numbers.)
constexpr int kStepMinFrames = 12;
/// Classes per group of accumulators (the weights of a group of classes are padded with zeros).
constexpr int kStepClasses = 8;
/// Most classes the fused step scores (more: the portable path decides).
constexpr int kStepMaxClasses = 64;
/// Most blocks of 16 columns (7J / 16 + 3J / 16, rounded up; 32: up to 45 joints), the size of the step's
/// buffer of features on the stack (22 KB; more: the portable path decides).
constexpr int kStepMaxBlocks = 32;

inline int padded_columns(int columns) {return (columns + kStepBlock - 1) / kStepBlock * kStepBlock;}

/// Whether this CPU runs the fused step (x86-64 with AVX-512F, AVX-512DQ and AVX-512BW).
bool pyramid_step_supported();

/// The scales quantize_weights() chose.
struct WeightQuantization
{
  std::vector<double> row_scale;      ///< s_r per row of the weights
  std::vector<int> group_exponent;    ///< k per feature, block and group of classes: [(q blocks + b) groups + g]
  int blocks{0}, groups{0};
};

/// Rounds the full-window weights @p w (PyramidStepWeights' rows, [11 x 10 joints rows x classes]) to 16-bit
/// integers n times s_r 2^k: s_r per row (a feature of one column), the smallest power of two at least
/// its largest |w| over the classes; 2^k per feature, block of 16 columns and group of 8 classes, the
/// smallest with every |w| / s_r 2^-k <= 32767 (2^-15 or 2^-14: the row scales leave at most 1). So
/// every weight moves by at most half of s_r 2^k, at most 2^-14 of the largest weight of its row (2^-15
/// mostly): what standardisation gives a column (its weights divided by the feature's spread) it keeps. Used as
/// StreamingSettings::quantized_weights asks, on every CPU and path alike. @returns the scales it chose,
/// for PyramidStepWeights (which must not recompute them from the rounded weights: rounding can move a
/// row's largest weight onto a power of two and so change its scale).
WeightQuantization quantize_weights(Eigen::MatrixXf & w, int joints);

/// A model's full-window weights rearranged for the fused step: for each block of columns (value blocks,
/// then velocity blocks), each group of 8 classes, each of the 11 features of a column (the means of the 4
/// finest segments, then the deviations of segments 0..6), 8 classes x 16 columns of floats.
struct PyramidStepWeights
{
  static constexpr int kFeatures = 11;
  struct alignas(64) Lanes
  {
    float v[kStepBlock];
  };
  /// Two classes' 16 weights as 16-bit integers, 64 bytes, interleaved as the unpacking instructions read
  /// them (per 128 bits: 4 of class c, then the same 4 columns of class c + 1).
  struct alignas(64) IntLanes
  {
    std::int16_t v[2 * kStepBlock];
  };
  /// What a window of `frames` frames divides by, as the portable path computes each number: 1 / the
  /// frames of the finest segments, of the halves and of the whole window; Chan's factors (nb / n,
  /// na nb / n) for combining the finest segments into halves and the halves into the whole; the same for
  /// the velocities' cores (one frame fewer in the first and the last finest segment).
  struct Factors
  {
    double inv[4], inv_a, inv_b, inv_all;
    double wb_a, cross_a, wb_b, cross_b, cross_all;
    double core_inv[4], core_count[4], core_count_a, core_count_b, core_count_all;
    double core_wb_a, core_cross_a, core_wb_b, core_cross_b, core_wb_all, core_cross_all;
    /// sqrt(1 / frames) of segments 0..6 (whole, halves, finest): a deviation is sqrt(M2) times this.
    double root_inv[7];
  };
  int joints{0}, frames{0};
  int bounds[5]{};   ///< window positions where the finest segments begin (and the window ends)
  Factors factors{};
  int value_blocks{0}, velocity_blocks{0}, groups{0}, classes{0};
  /// Float weights: `lanes` [blocks x groups x kFeatures x kStepClasses]. Quantized weights (see
  /// quantize_weights()): `int_lanes` [blocks x groups x kFeatures x kStepClasses / 2], and per block,
  /// group and feature the 16 column scales s_r 2^(k - 16) that turn the unpacked integers (the 16 bits
  /// in the high half of 32) back into the weights; `lanes` is then empty.
  std::vector<Lanes> lanes;
  std::vector<IntLanes> int_lanes;
  std::vector<Lanes> int_scales;
  bool quantized{false};
  /// Per 8 columns: the value lanes under the positions [3J, 6J) (the first frame's positions are their
  /// origin), and the velocity lanes that are not padding.
  std::vector<unsigned char> position_lanes, velocity_lanes;

  /// @p full_window_weights: IncrementalPyramid::fold_coarse_means() of the weights in
  /// unordered_features() order, [11 x 10 joints rows x classes], for a 3-level pyramid and windows of
  /// @p frames >= kStepMinFrames frames; at most kStepMaxBlocks blocks (see supports()). @p quantization:
  /// what quantize_weights() returned for these weights (which it rounded); the step then keeps them as
  /// 16-bit integers and reads half the bytes. Null: float weights. (@throws std::logic_error if a weight
  /// is not an integer of its unit.)
  PyramidStepWeights(const Eigen::MatrixXf & full_window_weights, int joints, int frames,
    const WeightQuantization * quantization = nullptr);
  /// Whether the step takes a model of @p joints joints and @p classes classes.
  static bool supports(int joints, int classes)
  {
    return classes <= kStepMaxClasses && padded_columns(7 * joints) / kStepBlock + padded_columns(3 * joints) / kStepBlock <= kStepMaxBlocks;
  }
  /// The fold_coarse_means() column (of 10 joints: 7J values, then 3J velocities) under lane @p l of
  /// block @p b; -1 for padding.
  int column_of(int b, int l) const
  {
    const bool value = b < value_blocks;
    const int column = (value ? b : b - value_blocks) * kStepBlock + l;
    if (column >= (value ? 7 * joints : 3 * joints)) {return -1;}
    return value ? column : 7 * joints + column;
  }
  /// Index of the first lanes of block @p b, group @p group.
  std::size_t block_index(int b, int group) const
  {
    return (static_cast<std::size_t>(b) * static_cast<std::size_t>(groups) + static_cast<std::size_t>(group)) *
           kFeatures * kStepClasses;
  }
};

/// What one fused step reads and updates: pointers into IncrementalPyramid's rings and statistics.
struct PyramidStepInput
{
  /// The frames at the finest segments' ends, oldest first: rows[0] leaves segment 0, rows[p] moves from
  /// segment p - 1 into segment p (p = 1..3), rows[4] enters segment 3. Value rows, and velocity rows for
  /// the velocities' cores (whose outer ends are one frame inside the window).
  const double * value_rows[5], * velocity_rows[5];
  /// The first finest segment's statistics (IncrementalPyramid's segment 3); segment p's are p strides on.
  double * mean, * m2;       // value statistics
  double * vmean, * vm2;     // velocity statistics
  std::ptrdiff_t value_stride, velocity_stride;
  /// Value rows of the window's first two and last two frames: the first frame's positions are subtracted
  /// from the position means; the one-sided velocities at the window's ends are their differences.
  const double * first, * second, * before_last, * last;
  double scale;            // 1 / body size
};

/// Moves the finest statistics on by one frame and writes the scores (before the bias) of the window to
/// @p scores [weights.classes]. Only when pyramid_step_supported().
void pyramid_step(const PyramidStepInput & in, const PyramidStepWeights & weights, float * scores);

}  // namespace detail
}  // namespace fabl_core
