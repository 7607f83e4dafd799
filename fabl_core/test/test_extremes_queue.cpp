// ExtremesQueue (src/streaming/extremes_queue.hpp): the minima and maxima of a run of frames that moves
// forwards, against a pass over the same frames, for random moves of every kind.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "streaming/extremes_queue.hpp"

namespace
{

TEST(ExtremesQueue, equals_a_pass_over_its_frames_for_random_moves)
{
  constexpr int kColumns = 7;
  constexpr long kFrames = 3000;
  std::mt19937 rng(5);
  std::normal_distribution<double> value(0.0, 1.0);
  std::vector<double> rows(static_cast<std::size_t>(kFrames * kColumns));
  for (auto & v : rows) {v = value(rng);}
  const auto row_of = [&](long t) {return &rows[static_cast<std::size_t>(t * kColumns)];};
  fabl_core::detail::ExtremesQueue q;
  std::uniform_int_distribution<int> step(0, 3), kind(0, 19);
  long begin = 0, end = 1;
  int checked = 0;
  while (end + 4 < kFrames) {
    // Mostly forwards (a sliding, growing or shrinking run); sometimes empty or a jump back, which
    // start from scratch.
    const int k = kind(rng);
    if (k == 0) {
      begin = std::max(0L, begin - 5);
    } else if (k == 1) {
      begin = end;
    } else {
      end += step(rng);
      begin = std::min(end - 1, begin + step(rng));
    }
    if (k == 1) {
      q.move_to(begin, end, kColumns, row_of);
      EXPECT_EQ(q.size(), 0);
      ++end;
      continue;
    }
    q.move_to(begin, end, kColumns, row_of);
    ASSERT_EQ(q.size(), end - begin);
    double lo[kColumns], hi[kColumns];
    q.read(lo, hi);
    for (int c = 0; c < kColumns; ++c) {
      double want_lo = row_of(begin)[c], want_hi = want_lo;
      for (long t = begin; t < end; ++t) {
        want_lo = std::min(want_lo, row_of(t)[c]);
        want_hi = std::max(want_hi, row_of(t)[c]);
      }
      ASSERT_EQ(lo[c], want_lo) << "frames " << begin << ".." << end << ", column " << c;
      ASSERT_EQ(hi[c], want_hi) << "frames " << begin << ".." << end << ", column " << c;
    }
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

TEST(ExtremesQueue, a_cleared_queue_or_another_width_starts_from_scratch)
{
  std::vector<double> rows = {1, 10, 5, 50, 3, 30, 4, 40};
  const auto two = [&](long t) {return &rows[static_cast<std::size_t>(2 * t)];};
  fabl_core::detail::ExtremesQueue q;
  q.move_to(0, 3, 2, two);
  double lo[2], hi[2];
  q.read(lo, hi);
  EXPECT_EQ(lo[0], 1);
  EXPECT_EQ(hi[1], 50);
  q.clear();
  EXPECT_EQ(q.size(), 0);
  q.move_to(2, 4, 2, two);
  q.read(lo, hi);
  EXPECT_EQ(lo[0], 3);
  EXPECT_EQ(hi[0], 4);
  const auto one = [&](long t) {return &rows[static_cast<std::size_t>(t)];};
  q.move_to(2, 5, 1, one);   // a queue of the same frames but one column: not the same values
  q.read(lo, hi);
  EXPECT_EQ(lo[0], 3);
  EXPECT_EQ(hi[0], 50);
}

}  // namespace
