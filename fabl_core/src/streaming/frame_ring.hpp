#pragma once
/// @file frame_ring.hpp
/// Internal to fabl_core: the stamps and positions of a window of frames, oldest first, in a ring that
/// doubles when full. The streaming recogniser keeps one per person for models without an incremental
/// window, and turns it into a SkeletonSequence at each decision.

#include <algorithm>
#include <vector>

#include "fabl_core/skeleton/skeleton_sequence.hpp"

namespace fabl_core
{
namespace detail
{

class FrameRing
{
public:
  FrameRing() = default;
  explicit FrameRing(int joints) : j3_(3 * joints) {}

  int size() const {return size_;}
  double oldest_stamp() const {return stamp_[static_cast<std::size_t>(head_)];}

  /// Appends a frame [3 * joints] taken at @p stamp.
  void push(double stamp, const double * frame)
  {
    if (size_ == capacity_) {grow();}
    const auto s = static_cast<std::size_t>(slot(size_));
    stamp_[s] = stamp;
    std::copy_n(frame, j3_, &pos_[s * j3_]);
    ++size_;
  }
  /// Removes the oldest frame (size() > 0).
  void pop_oldest()
  {
    head_ = slot(1);
    --size_;
  }
  /// The window as a sequence, oldest frame first.
  SkeletonSequence sequence() const
  {
    SkeletonSequence w;
    w.joint_count = j3_ / 3;
    w.positions.resize(size_, j3_);
    w.timestamps.resize(static_cast<std::size_t>(size_));
    for (int i = 0; i < size_; ++i) {
      const auto s = static_cast<std::size_t>(slot(i));
      w.positions.row(i) = Eigen::Map<const Eigen::RowVectorXd>(&pos_[s * j3_], j3_);
      w.timestamps[static_cast<std::size_t>(i)] = stamp_[s];
    }
    return w;
  }

private:
  int slot(int i) const {return (head_ + i) % capacity_;}
  void grow()
  {
    const int cap = std::max(kInitialCapacity, 2 * capacity_);
    std::vector<double> stamp(static_cast<std::size_t>(cap)), pos(static_cast<std::size_t>(cap) * j3_);
    for (int i = 0; i < size_; ++i) {
      const auto s = static_cast<std::size_t>(slot(i));
      stamp[static_cast<std::size_t>(i)] = stamp_[s];
      std::copy_n(&pos_[s * j3_], j3_, &pos[static_cast<std::size_t>(i) * j3_]);
    }
    stamp_.swap(stamp);
    pos_.swap(pos);
    capacity_ = cap;
    head_ = 0;
  }

  static constexpr int kInitialCapacity = 8;
  int j3_{0}, capacity_{0}, head_{0}, size_{0};
  std::vector<double> stamp_, pos_;   // [cap], [cap x 3J]
};

}  // namespace detail
}  // namespace fabl_core
