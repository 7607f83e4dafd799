#pragma once
/// @file extremes_queue.hpp
/// Internal to fabl_core: the per-coordinate minima and maxima of a run of frames that only moves forwards
/// (frames join at its end and leave at its start), in O(coordinates) per frame, amortised: a queue made of
/// two stacks. The frames that joined since the last transfer are summarised by one running minimum and
/// maximum per coordinate; the older ones by their suffix extremes, computed once when the first of them
/// is about to leave. A frame enters each part once, so each costs a constant number of passes over its
/// coordinates, all of them loops over contiguous values that vectorise.
/// Used by IncrementalPyramid for the finest segments' extremes (PyramidRecipe::extremes): the boundaries
/// of those segments never move backwards while the window slides, grows or shrinks.

#include <algorithm>
#include <limits>
#include <vector>

namespace fabl_core
{
namespace detail
{

/// lo = min(lo, x), hi = max(hi, x) elementwise, [n].
void extend_extremes(const double * x, int n, double * lo, double * hi);
/// lo = min(a_lo, b_lo), hi = max(a_hi, b_hi) elementwise, [n] (@p lo, @p hi may be @p a_lo, @p a_hi).
void join_extremes(const double * a_lo, const double * a_hi, const double * b_lo, const double * b_hi, int n,
  double * lo, double * hi);

class ExtremesQueue
{
public:
  /// Moves onto frames [@p begin, @p end) (absolute frame numbers) of @p columns values each;
  /// @p row_of(t) points at frame t's values. Frames that join are read once; the ones that leave are
  /// read again only if they joined after the last transfer. A move that is not forwards (or from a
  /// queue holding no frame, or of another width) starts from scratch.
  template<typename RowOf>
  void move_to(long begin, long end, int columns, const RowOf & row_of)
  {
    const bool forwards = columns == columns_ && begin_ < end_ && begin_ <= begin && end_ <= end && begin < end_;
    if (!forwards) {reset(begin, columns);}
    while (end_ < end) {push(row_of(end_++));}
    while (begin_ < begin) {
      if (begin_ == split_) {transfer(row_of);}
      ++begin_;
    }
  }

  /// Forgets every frame: the next move_to() starts from scratch.
  void clear() {begin_ = end_ = split_ = 0;}

  long size() const {return end_ - begin_;}

  /// The minima into @p lo and the maxima into @p hi [columns] (a queue of at least one frame).
  void read(double * lo, double * hi) const
  {
    if (begin_ == split_) {
      std::copy_n(in_lo_.data(), columns_, lo);
      std::copy_n(in_hi_.data(), columns_, hi);
      return;
    }
    const auto row = static_cast<std::size_t>(begin_ - base_) * static_cast<std::size_t>(columns_);
    join_extremes(&suffix_lo_[row], &suffix_hi_[row], in_lo_.data(), in_hi_.data(), columns_, lo, hi);
  }

private:
  void reset(long begin, int columns)
  {
    columns_ = columns;
    begin_ = end_ = split_ = base_ = begin;
    in_lo_.assign(static_cast<std::size_t>(columns), std::numeric_limits<double>::infinity());
    in_hi_.assign(static_cast<std::size_t>(columns), -std::numeric_limits<double>::infinity());
  }

  void push(const double * row) {extend_extremes(row, columns_, in_lo_.data(), in_hi_.data());}

  /// The older part is empty: the frames [split_, end_) become it, as suffix extremes (newest first).
  template<typename RowOf>
  void transfer(const RowOf & row_of)
  {
    const auto C = static_cast<std::size_t>(columns_);
    const auto n = static_cast<std::size_t>(end_ - split_);
    base_ = split_;
    if (suffix_lo_.size() < n * C) {
      suffix_lo_.resize(n * C);
      suffix_hi_.resize(n * C);
    }
    for (std::size_t r = n; r-- > 0; ) {
      const double * x = row_of(base_ + static_cast<long>(r));
      double * lo = &suffix_lo_[r * C];
      double * hi = &suffix_hi_[r * C];
      if (r + 1 == n) {
        std::copy_n(x, C, lo);
        std::copy_n(x, C, hi);
      } else {
        join_extremes(lo + C, hi + C, x, x, columns_, lo, hi);
      }
    }
    split_ = end_;
    std::fill(in_lo_.begin(), in_lo_.end(), std::numeric_limits<double>::infinity());
    std::fill(in_hi_.begin(), in_hi_.end(), -std::numeric_limits<double>::infinity());
  }

  int columns_{0};
  long begin_{0}, end_{0};   // the frames [begin_, end_)
  long split_{0};            // [begin_, split_): the older part, by suffix_*; [split_, end_): in_*
  long base_{0};             // the frame of suffix_*'s first row
  std::vector<double> suffix_lo_, suffix_hi_;   // [(split_ - base_) x columns_]
  std::vector<double> in_lo_, in_hi_;           // [columns_]
};

}  // namespace detail
}  // namespace fabl_core
