// IncrementalHistograms: one histogram model's sliding window (incremental_histograms.hpp says how).
// One file past 400 lines because it is one data structure: its bins, first-frame extremes and running
// score terms are updated together on every frame, and splitting the class's methods over files would
// only scatter the invariants they keep between them.

#include "streaming/incremental_histograms.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fabl_core/errors.hpp"

namespace fabl_core
{
namespace detail
{

namespace
{

constexpr double kInf = std::numeric_limits<double>::infinity();
/// A histogram whose squared norm (in counts) is below this is uniform: its normalised form is zero, as in
/// normalize_histogram(). Counts are integers, so any non-uniform histogram has a squared norm >= 1 / bins.
constexpr double kUniformNormSq = 1e-9;
/// Up to this many bins in use, a first-frame histogram is counted bin by bin with vectorised comparisons;
/// beyond, by scattering into interleaved count arrays (measured crossover on the MSR benchmark stream).
constexpr int kCompareCountBins = 5;
/// First capacity of a growing window (seconds mode); it doubles as needed.
constexpr int kInitialCapacity = 8;

// __restrict: the running sums never overlap the weights, and without it the class loops stay scalar.
template<int kClasses>
inline void axpy(double * __restrict y, const double * __restrict x, double a, int classes)
{
  const int c = kClasses > 0 ? kClasses : classes;
  for (int i = 0; i < c; ++i) {y[i] += a * x[i];}
}

/// y += a - b, over the classes; the 8-class case (the Baxter task) unrolled by the compiler.
inline void add_difference(double * __restrict y, const double * __restrict a, const double * __restrict b, int classes)
{
  if (classes == 8) {
    for (int i = 0; i < 8; ++i) {y[i] += a[i] - b[i];}
  } else {
    for (int i = 0; i < classes; ++i) {y[i] += a[i] - b[i];}
  }
}

/// Histogram term: the weights times the normalised histogram, (c - n/B) . w / |c - n/B|, from the running
/// sums (|c - n/B|^2 = sum c^2 - n^2/B); the new term replaces the old one in @p term and in the total.
template<int kClasses>
inline void update_term(
  double mean, double inv, const double * __restrict dot, const double * __restrict wsum,
  double * __restrict term, double * __restrict total, int classes)
{
  const int C = kClasses > 0 ? kClasses : classes;
  double fresh[kClasses > 0 ? kClasses : 1];
  if (kClasses > 0) {
    // Separate passes over a local array: the compiler keeps them in registers and vectorises.
    for (int c = 0; c < C; ++c) {fresh[c] = (dot[c] - mean * wsum[c]) * inv;}
    for (int c = 0; c < C; ++c) {total[c] += fresh[c] - term[c];}
    for (int c = 0; c < C; ++c) {term[c] = fresh[c];}
    return;
  }
  for (int c = 0; c < C; ++c) {
    const double t = (dot[c] - mean * wsum[c]) * inv;
    total[c] += t - term[c];
    term[c] = t;
  }
}

}  // namespace

HistogramTables::HistogramTables(const FablModel & m)
{
  joints = m.layout.size();
  classes = m.class_count();
  torso = m.layout.torso;
  bias = m.bias;
  int h = 0, off = 0;
  for (int mod = 0; mod < kModalityCount; ++mod) {
    base[mod] = h;
    const int B = m.recipe.bins[static_cast<std::size_t>(mod)];
    if (B > 255) {throw InvalidInput("streaming recogniser: at most 255 bins per histogram");}
    for (int j = 0; j < joints; ++j) {
      for (int a = 0; a < axes_of(mod); ++a, ++h, off += B) {
        const double l = m.ranges.lo[static_cast<std::size_t>(mod)](j, a);
        const double u = m.ranges.hi[static_cast<std::size_t>(mod)](j, a);
        const double margin = (u - l) * m.recipe.shrink_bins / B;   // as histogram_features()
        offset.push_back(off);
        bins.push_back(B);
        lo.push_back(l + margin);
        inv_width.push_back(B / (u - l - 2.0 * margin));
      }
    }
  }
  histograms = h;
  dimension = off;
  zero_bin.resize(static_cast<std::size_t>(h));
  for (int i = 0; i < h; ++i) {zero_bin[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(bin(i, 0.0));}
  wt.resize(static_cast<std::size_t>(dimension) * classes);
  for (int k = 0; k < dimension; ++k) {
    for (int c = 0; c < classes; ++c) {wt[static_cast<std::size_t>(k) * classes + c] = m.weights(k, c);}
  }
  wsum.assign(static_cast<std::size_t>(h) * classes, 0.0);
  for (int i = 0; i < h; ++i) {
    for (int b = 0; b < bins[i]; ++b) {
      axpy<0>(&wsum[static_cast<std::size_t>(i) * classes], &wt[static_cast<std::size_t>(offset[i] + b) * classes], 1.0, classes);
    }
  }
}

IncrementalHistograms::IncrementalHistograms(const HistogramTables & tables, int window_frames, int refresh_interval)
: t_(&tables), fixed_(window_frames > 0), refresh_interval_(refresh_interval)
{
  const int J3 = 3 * t_->joints;
  counts_.assign(static_cast<std::size_t>(t_->dimension), 0);
  sumsq_.assign(static_cast<std::size_t>(t_->histograms), 0.0);
  dot_.assign(static_cast<std::size_t>(t_->histograms) * t_->classes, 0.0);
  term_.assign(static_cast<std::size_t>(t_->histograms) * t_->classes, 0.0);
  total_.assign(static_cast<std::size_t>(t_->classes), 0.0);
  is_dirty_.assign(static_cast<std::size_t>(t_->histograms), 0);
  dirty_.reserve(static_cast<std::size_t>(t_->histograms));
  inverse_norm_.reserve(static_cast<std::size_t>(t_->histograms));
  for (int h = 0; h < t_->histograms; ++h) {all_histograms_.push_back(h);}
  first_lo_.assign(static_cast<std::size_t>(J3), 0);
  first_hi_.assign(static_cast<std::size_t>(J3), 0);
  new_bins_.resize(static_cast<std::size_t>(7 * t_->joints));
  if (fixed_) {
    block_min_.assign(static_cast<std::size_t>(J3), kInf);
    block_max_.assign(static_cast<std::size_t>(J3), -kInf);
    tail_min_.assign(static_cast<std::size_t>(window_frames) * J3, kInf);
    tail_max_.assign(static_cast<std::size_t>(window_frames) * J3, -kInf);
  }
  capacity_ = fixed_ ? window_frames : kInitialCapacity;
  bin_scratch_.resize(static_cast<std::size_t>(capacity_));
  stamp_.assign(static_cast<std::size_t>(capacity_), 0.0);
  pos_.assign(static_cast<std::size_t>(capacity_) * J3, 0.0);
  column_.assign(static_cast<std::size_t>(capacity_) * J3, -kInf);
  bin_rel_.assign(static_cast<std::size_t>(capacity_) * J3, 0);
  bin_step_.assign(static_cast<std::size_t>(capacity_) * J3, 0);
  bin_dist_.assign(static_cast<std::size_t>(capacity_) * t_->joints, 0);
}

void IncrementalHistograms::grow()
{
  const int J = t_->joints, J3 = 3 * J;
  const int cap = 2 * capacity_;
  std::vector<double> stamp(static_cast<std::size_t>(cap)), pos(static_cast<std::size_t>(cap) * J3);
  std::vector<double> column(static_cast<std::size_t>(cap) * J3, -kInf);
  std::vector<std::uint8_t> rel(static_cast<std::size_t>(cap) * J3), step(static_cast<std::size_t>(cap) * J3);
  std::vector<std::uint8_t> dist(static_cast<std::size_t>(cap) * J);
  for (int i = 0; i < size_; ++i) {
    const auto s = static_cast<std::size_t>(slot(i));
    const auto d = static_cast<std::size_t>(i);
    stamp[d] = stamp_[s];
    std::copy_n(&pos_[s * J3], J3, &pos[d * J3]);
    std::copy_n(&bin_rel_[s * J3], J3, &rel[d * J3]);
    std::copy_n(&bin_step_[s * J3], J3, &step[d * J3]);
    std::copy_n(&bin_dist_[s * J], J, &dist[d * J]);
    for (int ja = 0; ja < J3; ++ja) {
      column[static_cast<std::size_t>(ja) * cap + d] = column_[static_cast<std::size_t>(ja) * capacity_ + s];
    }
  }
  stamp_.swap(stamp);
  pos_.swap(pos);
  column_.swap(column);
  bin_rel_.swap(rel);
  bin_step_.swap(step);
  bin_dist_.swap(dist);
  capacity_ = cap;
  head_ = 0;
  bin_scratch_.resize(static_cast<std::size_t>(capacity_));
}

void IncrementalHistograms::mark(int h)
{
  if (!is_dirty_[static_cast<std::size_t>(h)]) {
    is_dirty_[static_cast<std::size_t>(h)] = 1;
    dirty_.push_back(h);
  }
}

void IncrementalHistograms::add(int h, int b, int delta)
{
  const int k = t_->offset[h] + b;
  const int c = counts_[static_cast<std::size_t>(k)];
  counts_[static_cast<std::size_t>(k)] = c + delta;
  sumsq_[static_cast<std::size_t>(h)] += static_cast<double>(delta) * (2.0 * c + delta);
  const int C = t_->classes;
  double * dot = &dot_[static_cast<std::size_t>(h) * C];
  const double * w = &t_->wt[static_cast<std::size_t>(k) * C];
  if (C == 8) {axpy<8>(dot, w, delta, 8);} else {axpy<0>(dot, w, delta, C);}
  mark(h);
}

void IncrementalHistograms::move(int h, int from, int to)
{
  if (from == to) {return;}
  const int kf = t_->offset[h] + from, kt = t_->offset[h] + to;
  const int cf = counts_[static_cast<std::size_t>(kf)], ct = counts_[static_cast<std::size_t>(kt)];
  counts_[static_cast<std::size_t>(kf)] = cf - 1;
  counts_[static_cast<std::size_t>(kt)] = ct + 1;
  // (ct + 1)^2 - ct^2 + (cf - 1)^2 - cf^2
  sumsq_[static_cast<std::size_t>(h)] += 2.0 * (ct - cf) + 2.0;
  const int C = t_->classes;
  add_difference(&dot_[static_cast<std::size_t>(h) * C], &t_->wt[static_cast<std::size_t>(kt) * C],
    &t_->wt[static_cast<std::size_t>(kf) * C], C);
  mark(h);
}

void IncrementalHistograms::update_sliding_extremes(const double * x)
{
  // Called before frame number frames_ enters. At the start of a block the ring holds exactly the
  // previous block, frame f in slot f % capacity, so its suffix extremes are taken from there.
  const int J3 = 3 * t_->joints;
  const int position = static_cast<int>(frames_ % capacity_);
  if (position == 0) {
    if (frames_ > 0) {
      const auto last = static_cast<std::size_t>(capacity_ - 1) * J3;
      std::copy_n(&pos_[last], J3, &tail_min_[last]);
      std::copy_n(&pos_[last], J3, &tail_max_[last]);
      for (int i = capacity_ - 2; i >= 0; --i) {
        const double * p = &pos_[static_cast<std::size_t>(i) * J3];
        double * mn = &tail_min_[static_cast<std::size_t>(i) * J3];
        double * mx = &tail_max_[static_cast<std::size_t>(i) * J3];
        const double * mn1 = mn + J3;
        const double * mx1 = mx + J3;
        for (int ja = 0; ja < J3; ++ja) {
          mn[ja] = std::min(p[ja], mn1[ja]);
          mx[ja] = std::max(p[ja], mx1[ja]);
        }
      }
    }
    std::copy_n(x, J3, block_min_.data());
    std::copy_n(x, J3, block_max_.data());
  } else {
    for (int ja = 0; ja < J3; ++ja) {
      block_min_[static_cast<std::size_t>(ja)] = std::min(block_min_[static_cast<std::size_t>(ja)], x[ja]);
      block_max_[static_cast<std::size_t>(ja)] = std::max(block_max_[static_cast<std::size_t>(ja)], x[ja]);
    }
  }
}

void IncrementalHistograms::window_extremes(int ja, double & lo, double & hi) const
{
  if (fixed_) {
    lo = block_min_[static_cast<std::size_t>(ja)];
    hi = block_max_[static_cast<std::size_t>(ja)];
    // Newest frame frames_ - 1 at position p of its block; the oldest, frames_ - capacity, is at position
    // p + 1 of the previous block unless the window is the current block.
    const int p = static_cast<int>((frames_ - 1) % capacity_);
    if (frames_ > capacity_ && p + 1 < capacity_) {
      const auto k = static_cast<std::size_t>(p + 1) * 3 * t_->joints + static_cast<std::size_t>(ja);
      lo = std::min(lo, tail_min_[k]);
      hi = std::max(hi, tail_max_[k]);
    }
    return;
  }
  lo = kInf;
  hi = -kInf;
  const double * col = &column_[static_cast<std::size_t>(ja) * capacity_];
  for (int i = 0; i < capacity_; ++i) {
    if (col[i] != -kInf) {   // free slots hold -inf
      lo = std::min(lo, col[i]);
      hi = std::max(hi, col[i]);
    }
  }
}

void IncrementalHistograms::push(double stamp, const double * x)
{
  const int J = t_->joints, J3 = 3 * J;
  const auto & T = *t_;
  if (fixed_) {update_sliding_extremes(x);}
  // The new frame's bins.
  std::uint8_t * nrel = new_bins_.data();
  std::uint8_t * nstep = nrel + J3;
  std::uint8_t * ndist = nrel + 2 * J3;
  const double * torso = x + 3 * T.torso;
  const double * prev = size_ > 0 ? &pos_[static_cast<std::size_t>(slot(size_ - 1)) * J3] : nullptr;
  for (int j = 0; j < J; ++j) {
    double sq = 0.0;
    for (int a = 0; a < 3; ++a) {
      const int ja = 3 * j + a;
      const double r = x[ja] - torso[a];
      sq += r * r;
      nrel[ja] = static_cast<std::uint8_t>(T.bin(T.base[0] + ja, r));
      // The window's first frame counts as zero displacement.
      nstep[ja] = prev ? static_cast<std::uint8_t>(T.bin(T.base[1] + ja, x[ja] - prev[ja])) : T.zero_bin[static_cast<std::size_t>(T.base[1] + ja)];
    }
    ndist[j] = static_cast<std::uint8_t>(T.bin(T.base[3] + j, std::sqrt(sq)));
  }

  int s;
  if (fixed_ && size_ == capacity_) {
    // The oldest frame leaves as the new one enters: one move per histogram. The frame after the oldest
    // becomes the first, so it counts zero displacement instead of its own; the zero of the leaving frame
    // and that zero cancel.
    s = head_;
    const std::uint8_t * orel = &bin_rel_[static_cast<std::size_t>(s) * J3];
    const std::uint8_t * odist = &bin_dist_[static_cast<std::size_t>(s) * J];
    const std::uint8_t * nextstep = &bin_step_[static_cast<std::size_t>(slot(1)) * J3];
    for (int ja = 0; ja < J3; ++ja) {
      if (orel[ja] != nrel[ja]) {move(T.base[0] + ja, orel[ja], nrel[ja]);}
      if (nextstep[ja] != nstep[ja]) {move(T.base[1] + ja, nextstep[ja], nstep[ja]);}
    }
    for (int j = 0; j < J; ++j) {
      if (odist[j] != ndist[j]) {move(T.base[3] + j, odist[j], ndist[j]);}
    }
    head_ = slot(1);
  } else {
    if (size_ == capacity_) {grow();}
    s = slot(size_);
    for (int ja = 0; ja < J3; ++ja) {
      add(T.base[0] + ja, nrel[ja], +1);
      add(T.base[1] + ja, nstep[ja], +1);
    }
    for (int j = 0; j < J; ++j) {add(T.base[3] + j, ndist[j], +1);}
    ++size_;
  }
  const auto ss = static_cast<std::size_t>(s);
  stamp_[ss] = stamp;
  std::copy_n(x, J3, &pos_[ss * J3]);
  std::copy_n(nrel, J3, &bin_rel_[ss * J3]);
  std::copy_n(nstep, J3, &bin_step_[ss * J3]);
  std::copy_n(ndist, J, &bin_dist_[ss * J]);
  for (int ja = 0; ja < J3; ++ja) {column_[static_cast<std::size_t>(ja) * capacity_ + ss] = x[ja];}
  ++frames_;
  ++since_refresh_;
}

void IncrementalHistograms::pop_oldest()
{
  const auto & T = *t_;
  const int J = T.joints, J3 = 3 * J;
  const auto s = static_cast<std::size_t>(head_);
  const std::uint8_t * rel = &bin_rel_[s * J3];
  const std::uint8_t * dist = &bin_dist_[s * J];
  const bool has_next = size_ > 1;
  const std::uint8_t * next_step = has_next ? &bin_step_[static_cast<std::size_t>(slot(1)) * J3] : nullptr;
  for (int ja = 0; ja < J3; ++ja) {
    add(T.base[0] + ja, rel[ja], -1);
    const int h = T.base[1] + ja;
    // The oldest counted as zero displacement; the next becomes the first and counts zero instead of its own.
    add(h, has_next ? next_step[ja] : T.zero_bin[static_cast<std::size_t>(h)], -1);
    column_[static_cast<std::size_t>(ja) * capacity_ + s] = -kInf;
  }
  for (int j = 0; j < J; ++j) {add(T.base[3] + j, dist[j], -1);}
  head_ = slot(1);
  --size_;
}

void IncrementalHistograms::count_bins(int h, double anchor, const double * column, int blo, int bhi, int * counts)
{
  const auto & T = *t_;
  const double l = T.lo[h], iw = T.inv_width[h], top = T.bins[h] - 1;
  // Binning first, with histogram_bin()'s expression (the loop vectorises), then counting into four
  // interleaved arrays (consecutive values often share a bin; one array would serialise on it).
  // Locals and __restrict: the stores to the bins must not be assumed to alias this object's members,
  // or the loop does not vectorise.
  const int n = capacity_;
  int * __restrict b = bin_scratch_.data();
  const double * __restrict col = column;
  for (int i = 0; i < n; ++i) {
    b[i] = static_cast<int>(std::min(std::max(0.0, ((col[i] - anchor) - l) * iw), top));
  }
  if (bhi - blo < kCompareCountBins) {
    // Few bins in use: count each by comparison (vectorises), the lowest as the rest.
    int rest = n;
    for (int k = blo + 1; k <= bhi; ++k) {
      int c = 0;
      for (int i = 0; i < n; ++i) {c += b[i] == k;}
      counts[k] = c;
      rest -= c;
    }
    counts[blo] = rest;   // -inf in free slots bins at 0 <= blo, so they land here too
  } else {
    // Many bins: count into four interleaved arrays (consecutive values often share a bin; one array
    // would serialise on it).
    constexpr int kLanes = 4;
    int lanes[kLanes][256];
    for (auto & lane : lanes) {std::fill_n(lane, bhi + 1, 0);}
    int i = 0;
    for (; i + kLanes <= n; i += kLanes) {
      ++lanes[0][b[i]];
      ++lanes[1][b[i + 1]];
      ++lanes[2][b[i + 2]];
      ++lanes[3][b[i + 3]];
    }
    for (; i < n; ++i) {++lanes[0][b[i]];}
    for (int k = blo; k <= bhi; ++k) {counts[k] = lanes[0][k] + lanes[1][k] + lanes[2][k] + lanes[3][k];}
    if (blo > 0) {counts[blo] += n - size_;}   // as in the other branch: the free slots, removed below
  }
  // Free slots hold -inf, which bins at 0; they are not frames of the window.
  counts[blo] -= n - size_;
}

void IncrementalHistograms::update_first_frame_histograms()
{
  const auto & T = *t_;
  const int J3 = 3 * T.joints;
  const int C = T.classes;
  const double * anchor = &pos_[static_cast<std::size_t>(head_) * J3];
  int fresh[256];
  for (int ja = 0; ja < J3; ++ja) {
    const int h = T.base[2] + ja;
    const int off = T.offset[h];
    const double r = anchor[ja];
    double mn, mx;
    window_extremes(ja, mn, mx);
    const int blo = T.bin(h, mn - r), bhi = T.bin(h, mx - r);   // histogram_bin() is monotone in the value
    const int olo = first_lo_[static_cast<std::size_t>(ja)], ohi = first_hi_[static_cast<std::size_t>(ja)];
    if (blo == bhi) {
      // The whole window in one bin: the common case of a joint that barely moves.
      if (olo == blo && ohi == bhi && counts_[static_cast<std::size_t>(off + blo)] == size_) {continue;}
      fresh[blo] = size_;
    } else {
      count_bins(h, r, &column_[static_cast<std::size_t>(ja) * capacity_], blo, bhi, fresh);
    }
    // The histogram is new as a whole: its running sums are rebuilt from the few bins in use rather
    // than updated bin by bin.
    int * counts = &counts_[static_cast<std::size_t>(off)];
    for (int b = olo; b < blo; ++b) {counts[b] = 0;}
    for (int b = bhi + 1; b <= ohi; ++b) {counts[b] = 0;}
    double * dot = &dot_[static_cast<std::size_t>(h) * C];
    const double * w = &T.wt[static_cast<std::size_t>(off) * C];
    double sq = 0.0;
    for (int c = 0; c < C; ++c) {dot[c] = fresh[blo] * w[static_cast<std::size_t>(blo) * C + c];}
    for (int b = blo; b <= bhi; ++b) {
      const int c = fresh[b];
      counts[b] = c;
      if (b > blo) {
        if (C == 8) {axpy<8>(dot, w + static_cast<std::size_t>(b) * 8, c, 8);} else {axpy<0>(dot, w + static_cast<std::size_t>(b) * C, c, C);}
      }
      sq += static_cast<double>(c) * c;
    }
    sumsq_[static_cast<std::size_t>(h)] = sq;
    mark(h);
    first_lo_[static_cast<std::size_t>(ja)] = static_cast<std::uint8_t>(blo);
    first_hi_[static_cast<std::size_t>(ja)] = static_cast<std::uint8_t>(bhi);
  }
}

void IncrementalHistograms::update_terms(const int * hs, int count)
{
  const auto & T = *t_;
  const int C = T.classes;
  const double n = size_;
  // The square roots and divisions first, in one loop over all histograms (it vectorises); one at a time
  // their latency would serialise the updates of the total.
  inverse_norm_.resize(static_cast<std::size_t>(count));
  double * __restrict inv = inverse_norm_.data();
  for (int i = 0; i < count; ++i) {
    const int h = hs[i];
    inv[i] = sumsq_[static_cast<std::size_t>(h)] - n * (n / T.bins[h]);
  }
  for (int i = 0; i < count; ++i) {
    // Unconditional arithmetic on a clamped value, then a select: no branch, so the loop vectorises.
    const double r = 1.0 / std::sqrt(std::max(inv[i], kUniformNormSq));
    inv[i] = inv[i] <= kUniformNormSq ? 0.0 : r;
  }
  for (int i = 0; i < count; ++i) {
    const int h = hs[i];
    const auto k = static_cast<std::size_t>(h) * C;
    const double mean = n / T.bins[h];
    if (C == 8) {
      update_term<8>(mean, inv[i], &dot_[k], &T.wsum[k], &term_[k], total_.data(), 8);
    } else {
      update_term<0>(mean, inv[i], &dot_[k], &T.wsum[k], &term_[k], total_.data(), C);
    }
  }
}

void IncrementalHistograms::recompute_dot()
{
  const auto & T = *t_;
  const int C = T.classes;
  for (int h = 0; h < T.histograms; ++h) {
    double * dot = &dot_[static_cast<std::size_t>(h) * C];
    std::fill_n(dot, C, 0.0);
    for (int b = 0; b < T.bins[h]; ++b) {
      const int k = T.offset[h] + b;
      axpy<0>(dot, &T.wt[static_cast<std::size_t>(k) * C], counts_[static_cast<std::size_t>(k)], C);
    }
  }
}

void IncrementalHistograms::scores(double * out)
{
  const auto & T = *t_;
  const int C = T.classes;
  update_first_frame_histograms();
  const bool refresh = since_refresh_ >= refresh_interval_;
  if (refresh) {
    // Running sums are rebuilt from the integer counts now and then, so rounding cannot accumulate.
    recompute_dot();
    since_refresh_ = 0;
  }
  if (refresh || terms_size_ != size_) {
    // All terms depend on the window length; rebuild them (and the total, so that no rounding carries over).
    std::fill(total_.begin(), total_.end(), 0.0);
    std::fill(term_.begin(), term_.end(), 0.0);
    terms_size_ = size_;
    update_terms(all_histograms_.data(), T.histograms);
  } else {
    update_terms(dirty_.data(), static_cast<int>(dirty_.size()));
  }
  for (int h : dirty_) {is_dirty_[static_cast<std::size_t>(h)] = 0;}
  dirty_.clear();
  for (int c = 0; c < C; ++c) {out[c] = T.bias(c) + total_[static_cast<std::size_t>(c)];}
}

Eigen::VectorXd IncrementalHistograms::features()
{
  update_first_frame_histograms();
  const auto & T = *t_;
  Eigen::VectorXd f(T.dimension);
  for (int h = 0; h < T.histograms; ++h) {
    auto seg = f.segment(T.offset[h], T.bins[h]);
    for (int b = 0; b < T.bins[h]; ++b) {seg(b) = counts_[static_cast<std::size_t>(T.offset[h] + b)];}
    normalize_histogram(seg);
  }
  return f;
}

}  // namespace detail
}  // namespace fabl_core
