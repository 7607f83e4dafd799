#pragma once
/// @file incremental_histograms.hpp
/// Internal to fabl_core: one person's sliding window of FABL histograms, kept up to date frame by frame,
/// and the class scores of a histogram model on it. Used by StreamingRecognizer.
///
/// Where the time goes and why:
///  - torso displacement, frame displacement and torso distance: the new frame adds one count per
///    histogram and the oldest removes one; in a full window the two are a single move between bins,
///    often none at all because both fall into the same bin. O(1) per frame.
///  - first-frame displacement: every value is relative to the window's first frame, so when the window
///    slides every value moves and these histograms must be rebuilt: the one part that is O(window).
///    They are rebuilt lazily, at decisions only. The window's minimum and maximum per coordinate (a van
///    Herk/Gil-Werman sliding extremum, O(1) per frame) give the bins in use; a coordinate whose window
///    stays in one bin needs no counting (a joint that barely moves); the others are binned in one
///    vectorised pass, counted bin by bin, and their running sums rebuilt from the few bins in use.
///  - the score of a histogram model is a sum of per-histogram terms, and only histograms whose counts
///    changed have their term recomputed, in one batch per decision (so that the 1/sqrt loop vectorises).
/// Every count equals what histogram_features() would count on the same frames, to the last bit.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "fabl_core/model/fabl_model.hpp"

namespace fabl_core
{
namespace detail
{

/// Bin geometry and weights of a histogram model, shared by all persons.
struct HistogramTables
{
  explicit HistogramTables(const FablModel & model);

  int joints{0}, classes{0}, torso{0}, histograms{0}, dimension{0};
  int base[kModalityCount]{};           ///< first histogram of each modality; histogram h = base[m] + joint * axes + axis
  std::vector<int> offset, bins;        ///< [H] first feature of histogram h, its bin count
  std::vector<double> lo, inv_width;    ///< [H] start of the shrunk range and 1 / bin width
  std::vector<std::uint8_t> zero_bin;   ///< [H] bin of the value 0 (the window's first frame displacement)
  std::vector<double> wt;               ///< [d x C] row-major: the classes' weights of feature k, contiguous
  std::vector<double> wsum;             ///< [H x C] sum of the weights over the histogram's bins
  Eigen::VectorXd bias;                 ///< [C]

  int bin(int h, double value) const {return histogram_bin(value, lo[h], inv_width[h], bins[h]);}
};

class IncrementalHistograms
{
public:
  /// @p window_frames > 0: a window of that many frames (a full window's oldest frame leaves as the new one
  /// enters); 0: a window that grows until pop_oldest() (windows in seconds).
  IncrementalHistograms(const HistogramTables & tables, int window_frames, int refresh_interval);

  int size() const {return size_;}
  double oldest_stamp() const {return stamp_[static_cast<std::size_t>(head_)];}

  /// Adds one frame [3 * joints], metres (checked finite by the caller).
  void push(double stamp, const double * frame);
  /// Removes the oldest frame (growing windows only; size() > 1).
  void pop_oldest();

  /// bias + W^T (features of the window) into @p scores [classes].
  void scores(double * scores);
  /// The window's feature vector, as histogram_features() computes it. Brings the first-frame
  /// histograms up to date first, which is why it is not const.
  Eigen::VectorXd features();

private:
  int slot(int i) const {return (head_ + i) % capacity_;}
  void grow();
  /// Count of bin b of histogram h changes by delta.
  void add(int h, int b, int delta);
  /// One count of histogram h moves from bin @p from to bin @p to.
  void move(int h, int from, int to);
  void mark(int h);
  void update_sliding_extremes(const double * frame);
  void window_extremes(int coordinate, double & lo, double & hi) const;
  void update_first_frame_histograms();
  /// Counts of bins blo..bhi of first-frame histogram h over the window in @p column (all values fall there).
  void count_bins(int h, double anchor, const double * column, int blo, int bhi, int * counts);
  /// Recomputes the terms of histograms hs[0..count) from their running sums and moves the total by the change.
  void update_terms(const int * hs, int count);
  void recompute_dot();

  const HistogramTables * t_;
  bool fixed_;
  int capacity_{0}, head_{0}, size_{0};
  std::vector<double> stamp_;          // [cap]
  std::vector<double> pos_;            // [cap x 3J], frame-major: the ring of frames
  std::vector<double> column_;         // [3J x cap], coordinate-major copy; -inf in free slots (never counted)
  std::vector<std::uint8_t> bin_rel_, bin_step_, bin_dist_;   // [cap x 3J], [cap x 3J], [cap x J]
  std::vector<int> counts_;            // [d]
  std::vector<double> sumsq_;          // [H] sum of squared counts (exact integers)
  std::vector<double> dot_;            // [H x C] counts . weights
  std::vector<double> term_;           // [H x C] the histogram's share of the scores
  std::vector<double> total_;          // [C] sum of term_ over histograms
  std::vector<int> dirty_;             // histograms whose counts changed since their term was computed
  std::vector<std::uint8_t> is_dirty_; // [H]
  std::vector<int> all_histograms_;    // 0 .. H-1
  std::vector<double> inverse_norm_;   // scratch of update_terms()
  int terms_size_{-1};                 // window size the terms were computed for; -1: none yet
  std::vector<std::uint8_t> first_lo_, first_hi_;   // [3J] range of non-empty first-frame bins
  // Sliding extremes of a fixed window (van Herk/Gil-Werman): frames are cut into blocks of the window's
  // length; the window is a suffix of the previous block and a prefix of the current one.
  long frames_{0};
  std::vector<double> block_min_, block_max_;    // [3J] over the current block so far
  std::vector<double> tail_min_, tail_max_;      // [cap x 3J] over positions i.. of the previous block
  int refresh_interval_;
  int since_refresh_{0};
  std::vector<std::uint8_t> new_bins_; // [3J + 3J + J] the entering frame's bins
  std::vector<int> bin_scratch_;       // [cap]
};

}  // namespace detail
}  // namespace fabl_core
