// IncrementalPyramid: one pyramid model's sliding window (incremental_pyramid.hpp says how).
// One file past 400 lines because it is one data structure: the ring of per-frame values, the segments'
// running statistics and their read-out keep one set of invariants (which frames each statistic
// describes), and they are easier to check side by side.

#include "streaming/incremental_pyramid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fabl_core/features/histogram_features.hpp"
#include "common/cpu_dispatch.hpp"

namespace fabl_core
{
namespace detail
{

namespace
{

/// First ring capacity; it doubles whenever the window (and the frames not yet taken out of the
/// statistics) would not fit.
constexpr int kInitialCapacity = 16;

/// Welford's update of a mean and a sum of squared deviations by one value in or out of n.
inline void add_value(double x, double inv_count, double & mean, double & m2)
{
  const double delta = x - mean;
  mean += delta * inv_count;   // inv_count: 1 / (n + 1)
  m2 += delta * (x - mean);
}

inline void remove_value(double x, double inv_count, double & mean, double & m2)
{
  const double delta = x - mean;
  mean -= delta * inv_count;   // inv_count: 1 / (n - 1)
  m2 -= delta * (x - mean);
}

/// Both at once, the common case of a window sliding by one frame: x_in replaces x_out in a sample of n.
inline void replace_value(double x_in, double x_out, double inv_count, double & mean, double & m2)
{
  const double delta = x_in - x_out;
  const double old_mean = mean;
  mean = old_mean + delta * inv_count;   // inv_count: 1 / n
  m2 += delta * ((x_in - mean) + (x_out - old_mean));
}

/// The cross products a x b of each joint's three values @p a, @p b [3J] into @p out [3J].
inline void joint_cross_products(const double * __restrict a, const double * __restrict b, int joints,
  double * __restrict out)
{
  for (int j = 0; j < joints; ++j) {
    const double * p = a + 3 * j;
    const double * v = b + 3 * j;
    out[3 * j] = p[1] * v[2] - p[2] * v[1];
    out[3 * j + 1] = p[2] * v[0] - p[0] * v[2];
    out[3 * j + 2] = p[0] * v[1] - p[1] * v[0];
  }
}

/// The products xy, xz, yz of each joint's three values @p v [3J] into @p out [3J].
inline void axis_products(const double * __restrict v, int joints, double * __restrict out)
{
  for (int j = 0; j < joints; ++j) {
    out[3 * j] = v[3 * j] * v[3 * j + 1];
    out[3 * j + 1] = v[3 * j] * v[3 * j + 2];
    out[3 * j + 2] = v[3 * j + 1] * v[3 * j + 2];
  }
}

/// The products r_a l_a of each pair's values in @p v [3J], axis by axis, into @p out [3 pairs].
inline void left_right_couplings(const double * __restrict v, const std::vector<JointPair> & pairs, double * __restrict out)
{
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    const double * r = v + 3 * pairs[q].first;
    const double * l = v + 3 * pairs[q].second;
    for (int a = 0; a < 3; ++a) {out[3 * q + a] = r[a] * l[a];}
  }
}

/// The couplings' values per frame, of pose or of velocity: 3 per pair.
int coupling_width(const PyramidRecipe & recipe) {return 3 * static_cast<int>(recipe.couplings.size());}

}  // namespace

int IncrementalPyramid::frame_width(int joints, const PyramidRecipe & recipe)
{
  return (recipe.second_moments ? 10 : 7) * joints + coupling_width(recipe);
}

int IncrementalPyramid::velocity_width(int joints, const PyramidRecipe & recipe)
{
  return (recipe.second_moments ? 6 : 3) * joints + coupling_width(recipe);
}

IncrementalPyramid::IncrementalPyramid(int joints, int torso, const PyramidRecipe & recipe, int rebuild_interval)
: joints_(joints), torso_(torso), j3_(3 * joints), width_(frame_width(joints, recipe)),
  vwidth_(velocity_width(joints, recipe)), values_per_segment_(width_ + vwidth_),
  xwidth_(width_ - coupling_width(recipe)), xvwidth_(vwidth_ - coupling_width(recipe)),
  extremes_per_segment_(xwidth_ + xvwidth_),
  recipe_(recipe), rebuild_interval_(rebuild_interval), segment_count_(recipe.segments()), capacity_(kInitialCapacity),
  turning_on_(recipe.has_angular_momentum()),
  dwidth_(recipe.has_direction_histograms() ? kDirectionsPerJoint * joints : 0)
{
  const auto S = static_cast<std::size_t>(segment_count_);
  values_.assign(static_cast<std::size_t>(capacity_) * width_, 0.0);
  velocity_.assign(static_cast<std::size_t>(capacity_) * vwidth_, 0.0);
  body_.assign(static_cast<std::size_t>(capacity_), 0.0);
  speed_.assign(static_cast<std::size_t>(capacity_), 0.0);
  stamp_.assign(static_cast<std::size_t>(capacity_), 0.0);
  have_.resize(S);
  have_core_.resize(S);
  mean_.assign(S * width_, 0.0);
  m2_.assign(S * width_, 0.0);
  vmean_.assign(S * vwidth_, 0.0);
  vm2_.assign(S * vwidth_, 0.0);
  if (turning_on_) {
    turning_.assign(static_cast<std::size_t>(capacity_) * j3_, 0.0);
    tmean_.assign(S * j3_, 0.0);
  }
  directions_.assign(static_cast<std::size_t>(capacity_) * dwidth_, 0.0);
  dmean_.assign(S * dwidth_, 0.0);
  low_.assign(static_cast<std::size_t>(extremes_per_segment_), 0.0);
  high_.assign(static_cast<std::size_t>(extremes_per_segment_), 0.0);
  value_extremes_.resize(static_cast<std::size_t>(1) << (recipe.levels - 1));
  velocity_extremes_.resize(value_extremes_.size());
}

FABL_DISPATCH void IncrementalPyramid::frame_values(const double * x, double * row, double & body) const
{
  // modality_values()' and body_size()'s expressions, so that each value is the same number up to the
  // contraction of the squared norm; the square roots in one loop of their own, which vectorises.
  const double cx = x[3 * torso_], cy = x[3 * torso_ + 1], cz = x[3 * torso_ + 2];
  double * __restrict rel = row;
  double * __restrict distance = row + 2 * j3_;
  for (int j = 0; j < joints_; ++j) {
    const double dx = x[3 * j] - cx, dy = x[3 * j + 1] - cy, dz = x[3 * j + 2] - cz;
    rel[3 * j] = dx;
    rel[3 * j + 1] = dy;
    rel[3 * j + 2] = dz;
    distance[j] = dx * dx + dy * dy + dz * dz;
  }
  std::copy_n(x, j3_, row + j3_);
  for (int j = 0; j < joints_; ++j) {distance[j] = std::sqrt(distance[j]);}
  if (recipe_.second_moments) {axis_products(rel, joints_, distance + joints_);}
  if (recipe_.has_couplings()) {left_right_couplings(rel, recipe_.couplings, row + width_ - coupling_width(recipe_));}
  double sum = 0.0;
  for (int j = 0; j < joints_; ++j) {sum += distance[j];}
  body = sum / joints_;
}

namespace
{

/// Where @p x goes into (or is, for removal) the ascending @p sorted: the count of values below it (or at
/// most it). A count rather than a binary search: ~45 values, no mispredicted branches, and it vectorises.
std::size_t rank(const std::vector<double> & sorted, double x, bool or_equal)
{
  std::size_t n = 0;
  for (const double v : sorted) {n += or_equal ? (v <= x) : (v < x);}
  return n;
}

}  // namespace

long IncrementalPyramid::oldest_needed() const
{
  // The window and any frame the statistics have not let go of yet (cores lie inside their segments).
  long oldest = start_;
  for (const auto & r : have_) {if (r.end > r.begin) {oldest = std::min(oldest, r.begin);}}
  return oldest;
}

void IncrementalPyramid::grow()
{
  const long oldest = std::min(oldest_needed(), std::max(0L, frames_ - 2));
  const int cap = 2 * capacity_;
  std::vector<double> values(static_cast<std::size_t>(cap) * width_);
  std::vector<double> velocity(static_cast<std::size_t>(cap) * vwidth_);
  std::vector<double> body(static_cast<std::size_t>(cap)), stamp(static_cast<std::size_t>(cap));
  std::vector<double> speed(static_cast<std::size_t>(cap));
  std::vector<double> turning(turning_on_ ? static_cast<std::size_t>(cap) * j3_ : 0);
  std::vector<double> directions(static_cast<std::size_t>(cap) * dwidth_);
  for (long f = oldest; f < frames_; ++f) {
    const auto from = static_cast<std::size_t>(slot(f)), to = static_cast<std::size_t>(f % cap);
    std::copy_n(&values_[from * width_], width_, &values[to * width_]);
    std::copy_n(&velocity_[from * vwidth_], vwidth_, &velocity[to * vwidth_]);
    if (turning_on_) {std::copy_n(&turning_[from * j3_], j3_, &turning[to * j3_]);}
    if (dwidth_ > 0) {std::copy_n(&directions_[from * dwidth_], dwidth_, &directions[to * dwidth_]);}
    body[to] = body_[from];
    speed[to] = speed_[from];
    stamp[to] = stamp_[from];
  }
  values_.swap(values);
  velocity_.swap(velocity);
  turning_.swap(turning);
  directions_.swap(directions);
  body_.swap(body);
  speed_.swap(speed);
  stamp_.swap(stamp);
  capacity_ = cap;
}

void IncrementalPyramid::push(double stamp, const double * x)
{
  // Before the new frame may overwrite a slot: let the statistics follow the window as it is now (after
  // any pop_oldest()), while the frames that left are still in the ring.
  if (frames_ > start_ && !statistics_current_) {follow_window();}
  // The new frame takes the slot of frame frames_ - capacity_, which must be older than every frame
  // still needed, and the central difference below reads frame frames_ - 2.
  if (frames_ + 1 - std::min(oldest_needed(), std::max(0L, frames_ - 2)) > capacity_) {grow();}
  const long f = frames_;
  const auto s = static_cast<std::size_t>(slot(f));
  double body = 0.0;
  frame_values(x, &values_[s * static_cast<std::size_t>(width_)], body);
  // The previous frame's central difference, now that its successor is here (pyramid_features():
  // (p(t + 1) - p(t - 1)) / 2 inside the window).
  if (f >= 2) {
    const double * before = values(f - 2) + j3_;
    double * v = &velocity_[static_cast<std::size_t>(slot(f - 1)) * vwidth_];
    for (int k = 0; k < j3_; ++k) {v[k] = (x[k] - before[k]) / 2;}
    if (recipe_.second_moments) {axis_products(v, joints_, v + j3_);}
    if (recipe_.has_couplings()) {left_right_couplings(v, recipe_.couplings, v + vwidth_ - coupling_width(recipe_));}
    if (turning_on_) {
      joint_cross_products(values(f - 1), v, joints_, &turning_[static_cast<std::size_t>(slot(f - 1)) * j3_]);
    }
    if (dwidth_ > 0) {direction_histograms(v, joints_, &directions_[static_cast<std::size_t>(slot(f - 1)) * dwidth_]);}
    if (recipe_.speed_exponent > 0.0) {speed_[static_cast<std::size_t>(slot(f - 1))] = joint_speed(v);}
  }
  body_[s] = body;
  stamp_[s] = stamp;
  sorted_body_.insert(sorted_body_.begin() + static_cast<std::ptrdiff_t>(rank(sorted_body_, body, true)), body);
  ++frames_;
  ++since_rebuild_;
  statistics_current_ = false;
}

double IncrementalPyramid::joint_speed(const double * v) const
{
  double sum = 0.0;
  for (int j = 0; j < joints_; ++j) {
    if (j != torso_) {sum += std::sqrt(v[3 * j] * v[3 * j] + v[3 * j + 1] * v[3 * j + 1] + v[3 * j + 2] * v[3 * j + 2]);}
  }
  return sum;
}

void IncrementalPyramid::pop_oldest()
{
  // Any one of equal values will do: they are the same number.
  const double body = body_[static_cast<std::size_t>(slot(start_))];
  sorted_body_.erase(sorted_body_.begin() + static_cast<std::ptrdiff_t>(rank(sorted_body_, body, false)));
  ++start_;
  statistics_current_ = false;
}

template<typename RowOf>
FABL_DISPATCH void IncrementalPyramid::move_range(
  Range & have, Range want, bool rebuild, int columns, const RowOf & row_of, double * mean, double * m2)
{
  const long steps = std::abs(want.begin - have.begin) + std::abs(want.end - have.end);
  const bool overlap = have.begin < have.end && want.begin < want.end && want.begin < have.end && have.begin < want.end;
  if (want.begin >= want.end) {   // empty (a core of a window of one or two frames)
    have = want;
    return;
  }
  if (rebuild || !overlap || steps >= want.end - want.begin) {
    // From scratch, two-pass as pyramid_features(): a new range, a jump, or a rebuild.
    std::fill(mean, mean + columns, 0.0);
    for (long t = want.begin; t < want.end; ++t) {
      const double * __restrict row = row_of(t);
      for (int k = 0; k < columns; ++k) {mean[k] += row[k];}
    }
    const double inv = 1.0 / static_cast<double>(want.end - want.begin);
    for (int k = 0; k < columns; ++k) {mean[k] *= inv;}
    have = want;
    if (!m2) {return;}
    std::fill(m2, m2 + columns, 0.0);
    for (long t = want.begin; t < want.end; ++t) {
      const double * __restrict row = row_of(t);
      for (int k = 0; k < columns; ++k) {
        const double d = row[k] - mean[k];
        m2[k] += d * d;
      }
    }
    return;
  }
  long n = have.end - have.begin;
  if (want.begin == have.begin + 1 && want.end == have.end + 1) {   // slid by one frame: one pass
    const double * __restrict in = row_of(have.end);
    const double * __restrict out = row_of(have.begin);
    const double inv = 1.0 / static_cast<double>(n);
    if (m2) {
      for (int k = 0; k < columns; ++k) {replace_value(in[k], out[k], inv, mean[k], m2[k]);}
    } else {
      for (int k = 0; k < columns; ++k) {mean[k] += (in[k] - out[k]) * inv;}   // replace_value()'s mean
    }
    have = want;
    return;
  }
  // Values in before values out, so that the count never reaches zero.
  // Without m2, add_value()'s and remove_value()'s means alone.
  const auto add = [&](long t) {
      const double * __restrict row = row_of(t);
      const double inv = 1.0 / static_cast<double>(++n);
      if (m2) {
        for (int k = 0; k < columns; ++k) {add_value(row[k], inv, mean[k], m2[k]);}
      } else {
        for (int k = 0; k < columns; ++k) {mean[k] += (row[k] - mean[k]) * inv;}
      }
    };
  const auto remove = [&](long t) {
      const double * __restrict row = row_of(t);
      const double inv = 1.0 / static_cast<double>(--n);
      if (m2) {
        for (int k = 0; k < columns; ++k) {remove_value(row[k], inv, mean[k], m2[k]);}
      } else {
        for (int k = 0; k < columns; ++k) {mean[k] -= (row[k] - mean[k]) * inv;}
      }
    };
  while (have.end < want.end) {add(have.end++);}
  while (have.begin > want.begin) {add(--have.begin);}
  while (have.begin < want.begin) {remove(have.begin++);}
  while (have.end > want.end) {remove(--have.end);}
}

namespace
{

/// Segments above the finest level: they are numbered first, 0 .. coarse_segments() - 1.
int coarse_segments(const PyramidRecipe & recipe) {return (1 << (recipe.levels - 1)) - 1;}

}  // namespace

bool IncrementalPyramid::combines(const PyramidRecipe & recipe, int frames)
{
  // From this length (the finest level's segment count) on the segments of each level are exactly the
  // unions of two of the next level's.
  return recipe.levels > 1 && frames >= coarse_segments(recipe) + 1;
}

bool IncrementalPyramid::finest_only() const {return combines(recipe_, size());}

Eigen::MatrixXd IncrementalPyramid::fold_coarse_means(
  const Eigen::MatrixXd & weights, int joints, const PyramidRecipe & recipe, int frames)
{
  const int F = frame_width(joints, recipe) + velocity_width(joints, recipe);
  const int coarse = coarse_segments(recipe), finest_level = recipe.levels - 1;
  const int skip = coarse * F;
  Eigen::MatrixXd folded = weights.bottomRows(weights.rows() - skip);
  const auto bounds = [&](int i, int & b, int & e) {
      int level = 0;
      while ((2 << level) - 1 <= i) {++level;}
      pyramid_segment(frames, level, i - ((1 << level) - 1), b, e);
    };
  for (int i = 0; i < coarse; ++i) {
    int b = 0, e = 0;
    bounds(i, b, e);
    for (int p = 0; p < (1 << finest_level); ++p) {
      int fb = 0, fe = 0;
      pyramid_segment(frames, finest_level, p, fb, fe);
      if (fb < b || fe > e) {continue;}
      // Row block of finest segment p's means in the folded rows: it follows the coarse segments' means.
      const double share = static_cast<double>(fe - fb) / static_cast<double>(e - b);
      folded.middleRows(static_cast<Eigen::Index>(p) * F, F) += share * weights.middleRows(static_cast<Eigen::Index>(i) * F, F);
    }
  }
  return folded;
}

void IncrementalPyramid::follow_window()
{
  const int T = size();
  const bool rebuild = since_rebuild_ >= rebuild_interval_;
  if (rebuild) {since_rebuild_ = 0;}
  const bool finest = finest_only();
  const int first_finest = coarse_segments(recipe_);
  int i = 0;
  for (int level = 0; level < recipe_.levels; ++level) {
    for (int p = 0; p < (1 << level); ++p, ++i) {
      if (finest && i < first_finest) {
        // Combined from the finest segments when read (combine_coarse_segments()); an empty range here
        // holds no frame in the ring and makes a later direct update start from scratch.
        have_[static_cast<std::size_t>(i)] = have_core_[static_cast<std::size_t>(i)] = Range{};
        continue;
      }
      int b = 0, e = 0;
      pyramid_segment(T, level, p, b, e);
      const auto k = static_cast<std::size_t>(i);
      move_range(have_[k], {start_ + b, start_ + e}, rebuild, width_, [&](long t) {return values(t);},
        &mean_[k * width_], &m2_[k * width_]);
      // Central differences exist for window positions 1 .. T-2. Pose x velocity and the direction
      // histograms follow the same frames.
      Range turning_had = have_core_[k], directions_had = have_core_[k];
      move_range(have_core_[k], {start_ + std::max(b, 1), start_ + std::min(e, T - 1)}, rebuild, vwidth_,
        [&](long t) {return velocity(t);}, &vmean_[k * vwidth_], &vm2_[k * vwidth_]);
      if (turning_on_) {
        move_range(turning_had, have_core_[k], rebuild, j3_, [&](long t) {return turning(t);},
          &tmean_[k * j3_], nullptr);
      }
      if (dwidth_ > 0) {
        move_range(directions_had, have_core_[k], rebuild, dwidth_, [&](long t) {return directions(t);},
          &dmean_[k * dwidth_], nullptr);
      }
      if (i >= first_finest && queued_extremes()) {
        const auto q = static_cast<std::size_t>(i - first_finest);
        // The couplings, last in each row, have no extremes.
        value_extremes_[q].move_to(have_[k].begin, have_[k].end, xwidth_, [&](long t) {return values(t);});
        velocity_extremes_[q].move_to(have_core_[k].begin, have_core_[k].end, xvwidth_, [&](long t) {return velocity(t);});
      }
    }
  }
  if (recipe_.extremes && !queued_extremes()) {
    // Segments that share frames (a window shorter than the finest level) are scanned when read.
    for (auto & q : value_extremes_) {q.clear();}
    for (auto & q : velocity_extremes_) {q.clear();}
  }
  statistics_current_ = true;
}

bool IncrementalPyramid::queued_extremes() const
{
  // From this length on the finest segments are disjoint and their ends only move forwards.
  return recipe_.extremes && size() >= (1 << (recipe_.levels - 1));
}

namespace
{

/// Chan et al.'s pairwise combination of the means and sums of squared deviations of two disjoint samples
/// of na and nb values (na + nb > 0; a sample of no values has no meaningful mean). @p m2_a, @p m2_b and
/// @p m2 all null: the means alone.
FABL_DISPATCH void combine_statistics(
  long na, const double * __restrict mean_a, const double * __restrict m2_a,
  long nb, const double * __restrict mean_b, const double * __restrict m2_b,
  int columns, double * __restrict mean, double * __restrict m2)
{
  if (na == 0 || nb == 0) {
    std::copy_n(na == 0 ? mean_b : mean_a, columns, mean);
    if (m2) {std::copy_n(na == 0 ? m2_b : m2_a, columns, m2);}
    return;
  }
  const double n = static_cast<double>(na + nb);
  const double wb = static_cast<double>(nb) / n, cross = static_cast<double>(na) * static_cast<double>(nb) / n;
  if (!m2) {
    for (int k = 0; k < columns; ++k) {mean[k] = mean_a[k] + (mean_b[k] - mean_a[k]) * wb;}
    return;
  }
  for (int k = 0; k < columns; ++k) {
    const double d = mean_b[k] - mean_a[k];
    mean[k] = mean_a[k] + d * wb;
    m2[k] = m2_a[k] + m2_b[k] + d * d * cross;
  }
}

}  // namespace

void IncrementalPyramid::combine_coarse_segments()
{
  // Segment i's halves are segments 2i + 1 and 2i + 2 (level by level numbering); children first.
  const auto length = [](const Range & r) {return std::max(0L, r.end - r.begin);};
  // The union of two adjacent ranges, either possibly empty.
  const auto join = [&](const Range & x, const Range & y) {return length(x) == 0 ? y : length(y) == 0 ? x : Range{x.begin, y.end};};
  for (int i = coarse_segments(recipe_) - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i), a = 2 * k + 1, b = 2 * k + 2;
    const std::size_t vs = width_, cs = vwidth_;
    combine_statistics(length(have_[a]), &mean_[a * vs], &m2_[a * vs], length(have_[b]), &mean_[b * vs],
      &m2_[b * vs], width_, &mean_[k * vs], &m2_[k * vs]);
    have_[k] = join(have_[a], have_[b]);
    const long ca = length(have_core_[a]), cb = length(have_core_[b]);
    if (ca + cb > 0) {
      combine_statistics(ca, &vmean_[a * cs], &vm2_[a * cs], cb, &vmean_[b * cs], &vm2_[b * cs], vwidth_,
        &vmean_[k * cs], &vm2_[k * cs]);
    }
    if (turning_on_ && ca + cb > 0) {
      combine_statistics(ca, &tmean_[a * j3_], nullptr, cb, &tmean_[b * j3_], nullptr, j3_, &tmean_[k * j3_], nullptr);
    }
    if (dwidth_ > 0 && ca + cb > 0) {
      const std::size_t d = dwidth_;
      combine_statistics(ca, &dmean_[a * d], nullptr, cb, &dmean_[b * d], nullptr, dwidth_, &dmean_[k * d], nullptr);
    }
    have_core_[k] = join(have_core_[a], have_core_[b]);
  }
}

std::vector<int> IncrementalPyramid::feature_order(int joints, const PyramidRecipe & recipe)
{
  // pyramid_features(): modality (pose, velocity, displacement, reach, pose products, velocity products),
  // coordinate, segment, then mean and deviation (then minimum and maximum); the angular momentum's means
  // and the couplings (pose, velocity; mean and deviation) last. Here: the statistic, segment, then [pose 3J |
  // displacement 3J | reach J (| pose products 3J) (| pose couplings 3P) | velocity 3J (| velocity products
  // 3J) (| velocity couplings 3P)], the couplings only in the means and deviations; then the angular
  // momentum's means.
  const int S = recipe.segments(), J = joints, j3 = 3 * J, stats = recipe.statistics(), per = stats * S;
  const int c3 = coupling_width(recipe), w = frame_width(J, recipe), F = w + velocity_width(J, recipe);
  const int couplings = recipe.dimension(J) - recipe.coupling_dimension();   // their first feature there
  std::vector<int> order;
  for (int stat = 0; stat < stats; ++stat) {
    // The extremes' rows hold no couplings: their velocities follow w - c3 values kept per frame.
    const int cw = stat < 2 ? c3 : 0, wx = w - c3 + cw, Fx = F - 2 * c3 + 2 * cw;
    for (int i = 0; i < S; ++i) {
      for (int o = 0; o < Fx; ++o) {
        // The modality's first feature there, the coordinate in it, its features per coordinate and this one's.
        int base = 0, column = o, stride = per, at = stats * i + stat;
        if (o < j3) {
        } else if (o < 2 * j3) {
          base = 6 * J * per, column = o - j3;
        } else if (o < 7 * J) {
          base = 9 * J * per, column = o - 2 * j3;
        } else if (o < wx - cw) {
          base = 10 * J * per, column = o - 7 * J;
        } else if (o < wx) {
          base = couplings, column = o - (wx - cw), stride = 2 * S, at = 2 * i + stat;
        } else if (o < wx + j3) {
          base = 3 * J * per, column = o - wx;
        } else if (o < Fx - cw) {
          base = 13 * J * per, column = o - wx - j3;
        } else {
          base = couplings, column = c3 + o - (Fx - cw), stride = 2 * S, at = 2 * i + stat;
        }
        order.push_back(base + column * stride + at);
      }
    }
  }
  // The angular momentum's means, then the direction histograms', segment by segment here, coordinate by
  // coordinate there; last here.
  const int directions = couplings - recipe.direction_dimension(J);
  const int turning = directions - recipe.angular_momentum_dimension(J), S_ = recipe.has_angular_momentum() ? S : 0;
  for (int i = 0; i < S_; ++i) {
    for (int o = 0; o < j3; ++o) {order.push_back(turning + o * S + i);}
  }
  const int D = recipe.has_direction_histograms() ? kDirectionsPerJoint * J : 0;
  for (int i = 0; i < (D > 0 ? S : 0); ++i) {
    for (int o = 0; o < D; ++o) {order.push_back(directions + o * S + i);}
  }
  return order;
}

void IncrementalPyramid::features(Eigen::Ref<Eigen::VectorXd> out)
{
  const auto order = feature_order(joints_, recipe_);
  unordered_.resize(order.size());
  unordered_features(unordered_.data());
  for (std::size_t k = 0; k < order.size(); ++k) {out[order[k]] = unordered_[k];}
}

template<typename Out>
void IncrementalPyramid::unordered_features(Out * out, bool coarse_means)
{
  follow_window();
  const int T = size();
  const double m = median_body_size();
  const double scale = 1.0 / (m > kPyramidMinBodySize ? m : 1.0);
  const double * first = values(start_) + j3_;   // positions of the window's first frame
  const double * second = values(start_ + std::min(1, T - 1)) + j3_;
  const double * last = values(frames_ - 1) + j3_;
  const double * before_last = values(frames_ - 1 - std::min(1, T - 1)) + j3_;
  // The window's end frames have one-sided differences, (p(1) - p(0)) / 1 and (p(T-1) - p(T-2)) / 1
  // (zero for a window of one frame), joined to the statistics of the central differences between them.
  ends_.resize(static_cast<std::size_t>(2 * vwidth_));
  double * head = ends_.data();
  double * tail = head + vwidth_;
  for (int k = 0; k < j3_; ++k) {
    head[k] = T > 1 ? (second[k] - first[k]) / 1 : 0.0;
    tail[k] = T > 1 ? (last[k] - before_last[k]) / 1 : 0.0;
  }
  if (recipe_.second_moments) {
    axis_products(head, joints_, head + j3_);
    axis_products(tail, joints_, tail + j3_);
  }
  if (recipe_.has_couplings()) {
    left_right_couplings(head, recipe_.couplings, head + vwidth_ - coupling_width(recipe_));
    left_right_couplings(tail, recipe_.couplings, tail + vwidth_ - coupling_width(recipe_));
  }
  // pyramid_features()'s speed factor: the window's mean joint speed (scaled), its ends one-sided.
  double vscale = scale;
  if (recipe_.speed_exponent > 0.0) {
    double sum = T > 1 ? joint_speed(head) + joint_speed(tail) : 0.0;
    for (long t = start_ + 1; t < frames_ - 1; ++t) {sum += speed_[static_cast<std::size_t>(slot(t))];}
    vscale = scale * pyramid_speed_factor(scale * sum, T, joints_, recipe_.speed_exponent);
  }
  // (The coarse ranges set here are let go at the next push(), before any slot of the ring is reused.)
  if (finest_only()) {combine_coarse_segments();}
  const int F = values_per_segment_, all = segment_count_ * F;
  const int unread = coarse_means ? 0 : coarse_segments(recipe_);
  for (int i = 0; i < segment_count_; ++i) {
    read_segment(i, scale, vscale, first, head, tail, i < unread ? nullptr : out + i * F, out + all + i * F);
  }
  const int X = extremes_per_segment_, extremes = recipe_.extremes ? segment_count_ * X : 0;
  if (turning_on_) {read_angular_momentum(scale, vscale, head, tail, out + 2 * all + 2 * extremes);}
  if (dwidth_ > 0) {
    read_direction_histograms(vscale, head, tail, out + 2 * all + 2 * extremes + (turning_on_ ? segment_count_ * j3_ : 0));
  }
  if (!recipe_.extremes) {return;}
  Out * minimum = out + 2 * all;
  Out * maximum = minimum + extremes;
  const bool combined = finest_only();
  // Children before parents: a coarse segment of a combined window is the union of its two halves.
  for (int i = segment_count_ - 1; i >= 0; --i) {
    Out * lo = minimum + i * X;
    Out * hi = maximum + i * X;
    if (combined && i < coarse_segments(recipe_)) {
      const Out * lo_a = minimum + (2 * i + 1) * X, * lo_b = minimum + (2 * i + 2) * X;
      const Out * hi_a = maximum + (2 * i + 1) * X, * hi_b = maximum + (2 * i + 2) * X;
      for (int k = 0; k < X; ++k) {
        lo[k] = std::min(lo_a[k], lo_b[k]);
        hi[k] = std::max(hi_a[k], hi_b[k]);
      }
      continue;
    }
    segment_extremes(i, head, tail);
    read_extremes(scale, vscale, first, lo, hi);
  }
}

void IncrementalPyramid::segment_extremes(int i, const double * head, const double * tail)
{
  const auto & r = have_[static_cast<std::size_t>(i)];
  const auto & c = have_core_[static_cast<std::size_t>(i)];
  const int w = xwidth_, vw = xvwidth_;   // the values with extremes: all but the couplings
  double * lo = low_.data();
  double * hi = high_.data();
  std::fill(lo + w, lo + w + vw, std::numeric_limits<double>::infinity());
  std::fill(hi + w, hi + w + vw, -std::numeric_limits<double>::infinity());
  const int finest = i - coarse_segments(recipe_);
  if (finest >= 0 && queued_extremes()) {
    const auto q = static_cast<std::size_t>(finest);
    value_extremes_[q].read(lo, hi);
    if (velocity_extremes_[q].size() > 0) {velocity_extremes_[q].read(lo + w, hi + w);}
  } else {
    std::fill(lo, lo + w, std::numeric_limits<double>::infinity());
    std::fill(hi, hi + w, -std::numeric_limits<double>::infinity());
    for (long t = r.begin; t < r.end; ++t) {extend_extremes(values(t), w, lo, hi);}
    for (long t = c.begin; t < c.end; ++t) {extend_extremes(velocity(t), vw, lo + w, hi + w);}
  }
  // Velocities at a window end the segment touches are one-sided (as pyramid_features() has them).
  if (r.begin == start_) {extend_extremes(head, vw, lo + w, hi + w);}
  if (r.end == frames_) {extend_extremes(tail, vw, lo + w, hi + w);}
}

template<typename Out>
void IncrementalPyramid::read_extremes(double scale, double vscale, const double * first, Out * minimum, Out * maximum) const
{
  // The scalings of read_segment()'s means: positive factors, so they keep minima minima.
  const int j3 = j3_, j6 = 2 * j3_, products = 7 * joints_, w = xwidth_, vw = xvwidth_;
  const double scale2 = scale * scale, vscale2 = vscale * vscale;
  const auto put = [&](int k, double s, double offset) {
      minimum[k] = static_cast<Out>(s * (low_[static_cast<std::size_t>(k)] - offset));
      maximum[k] = static_cast<Out>(s * (high_[static_cast<std::size_t>(k)] - offset));
    };
  for (int k = 0; k < j3; ++k) {put(k, scale, 0.0);}
  for (int k = j3; k < j6; ++k) {put(k, scale, first[k - j3]);}
  for (int k = j6; k < products; ++k) {put(k, scale, 0.0);}
  for (int k = products; k < w; ++k) {put(k, scale2, 0.0);}
  for (int k = 0; k < j3; ++k) {put(w + k, vscale, 0.0);}
  for (int k = j3; k < vw; ++k) {put(w + k, vscale2, 0.0);}
}

IncrementalPyramid::EndShares IncrementalPyramid::end_shares(int i) const
{
  const auto & r = have_[static_cast<std::size_t>(i)];
  const auto & c = have_core_[static_cast<std::size_t>(i)];
  const long n = r.end - r.begin, nc = std::max(0L, c.end - c.begin);
  const bool at_head = r.begin == start_, at_tail = r.end == frames_;
  if (n == 1) {return {at_head ? 0 : at_tail ? 1 : 2, 0.0, 0.0, 0.0};}
  const double inv_n = 1.0 / static_cast<double>(n);
  return {-1, static_cast<double>(nc) * inv_n, at_head ? inv_n : 0.0, at_tail ? inv_n : 0.0};
}

template<typename Out>
FABL_DISPATCH void IncrementalPyramid::read_angular_momentum(double scale, double vscale, const double * head,
  const double * tail, Out * out)
{
  // mean((p - p_mean) x v) = mean(p x v) - p_mean x mean(v) over each segment, the velocity and p x v of
  // its core joined with the one-sided values of a window end it touches (read_segment()'s joining).
  const int j3 = j3_;
  const double scale2 = scale * vscale;   // pose x velocity
  const double * centre = mean_.data();   // segment 0 (the whole window): the mean pose, its first 3J
  turning_scratch_.resize(static_cast<std::size_t>(5 * j3));
  double * __restrict head_turn = turning_scratch_.data();
  double * __restrict tail_turn = head_turn + j3;
  double * __restrict pv = tail_turn + j3;
  double * __restrict v = pv + j3;
  double * __restrict cross = v + j3;
  joint_cross_products(values(start_), head, joints_, head_turn);
  joint_cross_products(values(frames_ - 1), tail, joints_, tail_turn);
  for (int i = 0; i < segment_count_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const auto w = end_shares(i);
    if (w.single >= 0) {
      const double * one = w.single == 0 ? head : w.single == 1 ? tail : velocity(have_[k].begin);
      std::copy_n(one, j3, v);
      joint_cross_products(values(have_[k].begin), one, joints_, pv);
    } else {
      const double wc = w.core, wh = w.head, wt = w.tail;
      const double * __restrict cv = &vmean_[k * vwidth_];
      const double * __restrict cpv = &tmean_[k * j3];
      const double * __restrict h = head;
      const double * __restrict t = tail;
      const double * __restrict ht = head_turn;
      const double * __restrict tt = tail_turn;
#pragma GCC ivdep
      for (int q = 0; q < j3; ++q) {
        v[q] = wc * cv[q] + wh * h[q] + wt * t[q];
        pv[q] = wc * cpv[q] + wh * ht[q] + wt * tt[q];
      }
    }
    joint_cross_products(centre, v, joints_, cross);
    for (int q = 0; q < j3; ++q) {out[i * j3 + q] = static_cast<Out>(scale2 * (pv[q] - cross[q]));}
  }
}

template<typename Out>
void IncrementalPyramid::read_direction_histograms(double vscale, const double * head, const double * tail, Out * out)
{
  // Each segment's mean over its core's histograms joined with those of the one-sided velocities at a
  // window end it touches (read_segment()'s joining); the lengths scale as the velocities.
  const int D = dwidth_;
  directions_scratch_.resize(static_cast<std::size_t>(2 * D));
  double * head_d = directions_scratch_.data();
  double * tail_d = head_d + D;
  direction_histograms(head, joints_, head_d);
  direction_histograms(tail, joints_, tail_d);
  for (int i = 0; i < segment_count_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const auto w = end_shares(i);
    Out * o = out + static_cast<std::size_t>(i) * D;
    if (w.single >= 0) {
      const double * one = w.single == 0 ? head_d : w.single == 1 ? tail_d : directions(have_[k].begin);
      for (int q = 0; q < D; ++q) {o[q] = static_cast<Out>(vscale * one[q]);}
      continue;
    }
    const double wc = vscale * w.core, wh = vscale * w.head, wt = vscale * w.tail;
    const double * __restrict cd = &dmean_[k * static_cast<std::size_t>(D)];
    for (int q = 0; q < D; ++q) {o[q] = static_cast<Out>(wc * cd[q] + wh * head_d[q] + wt * tail_d[q]);}
  }
}

template void IncrementalPyramid::unordered_features<double>(double * out, bool coarse_means);
template void IncrementalPyramid::unordered_features<float>(float * out, bool coarse_means);

template<typename Out>
FABL_DISPATCH void IncrementalPyramid::read_segment(int i, double scale, double vscale, const double * first, const double * head,
  const double * tail, Out * __restrict mean, Out * __restrict deviation) const
{
  const auto & r = have_[static_cast<std::size_t>(i)];
  const long n = r.end - r.begin;
  // First-order values scale by 1 / s, products by 1 / s^2: frame values [0, products) and velocity
  // values [0, j3) are first-order, the rest products.
  const int j3 = j3_, j6 = 2 * j3_, products = 7 * joints_, w = width_, vw = vwidth_;
  const double scale2 = scale * scale, vscale2 = vscale * vscale;
  // The standard deviation of a variance, scaled; rounded to Out before the square root, so that float
  // read-outs take float square roots (this file is compiled without errno and FP-exception semantics,
  // so that these loops vectorise).
  const auto spread = [](double s, double variance) {
      return static_cast<Out>(s) * std::sqrt(std::max(Out(0), static_cast<Out>(variance)));
    };
  Out * __restrict vdeviation = deviation + w;   // the velocities follow the values kept per frame
  const bool at_head = r.begin == start_, at_tail = r.end == frames_;
  if (n == 1) {   // one value: exactly it, deviation 0
    if (mean) {
      const double * v = values(r.begin);
      for (int k = 0; k < j3; ++k) {mean[k] = static_cast<Out>(scale * v[k]);}
      for (int k = j3; k < j6; ++k) {mean[k] = static_cast<Out>(scale * (v[k] - first[k - j3]));}
      for (int k = j6; k < products; ++k) {mean[k] = static_cast<Out>(scale * v[k]);}
      for (int k = products; k < w; ++k) {mean[k] = static_cast<Out>(scale2 * v[k]);}
      const double * one = at_head ? head : at_tail ? tail : velocity(r.begin);
      for (int k = 0; k < j3; ++k) {mean[w + k] = static_cast<Out>(vscale * one[k]);}
      for (int k = j3; k < vw; ++k) {mean[w + k] = static_cast<Out>(vscale2 * one[k]);}
    }
    std::fill(deviation, deviation + w + vw, Out(0));
    return;
  }
  const double inv_n = 1.0 / static_cast<double>(n);
  const double * __restrict mu = &mean_[static_cast<std::size_t>(i) * width_];
  const double * __restrict m2 = &m2_[static_cast<std::size_t>(i) * width_];
  // Torso displacement and distance as they are; p(t) - p(first): the mean moves with the first frame,
  // the deviation stays.
  if (mean) {
    for (int k = 0; k < j3; ++k) {mean[k] = static_cast<Out>(scale * mu[k]);}
    for (int k = j3; k < j6; ++k) {mean[k] = static_cast<Out>(scale * (mu[k] - first[k - j3]));}
    for (int k = j6; k < products; ++k) {mean[k] = static_cast<Out>(scale * mu[k]);}
    for (int k = products; k < w; ++k) {mean[k] = static_cast<Out>(scale2 * mu[k]);}
  }
  for (int k = 0; k < products; ++k) {deviation[k] = spread(scale, m2[k] * inv_n);}
  for (int k = products; k < w; ++k) {deviation[k] = spread(scale2, m2[k] * inv_n);}
  // Velocity: the central differences inside the segment (its core), joined with the one-sided value of
  // a window end the segment touches: mean = (n_c mean_c + sum x) / n, M2 = M2_c + n_c (mean_c - mean)^2 +
  // sum (x - mean)^2 (deviations from the final mean: stable).
  const auto & c = have_core_[static_cast<std::size_t>(i)];
  const long nc = std::max(0L, c.end - c.begin);
  const double * __restrict cmu = &vmean_[static_cast<std::size_t>(i) * vwidth_];
  const double * __restrict cm2 = &vm2_[static_cast<std::size_t>(i) * vwidth_];
  if (nc == n) {   // a segment inside the window: its core is all of it
    if (mean) {
      for (int k = 0; k < j3; ++k) {mean[w + k] = static_cast<Out>(vscale * cmu[k]);}
      for (int k = j3; k < vw; ++k) {mean[w + k] = static_cast<Out>(vscale2 * cmu[k]);}
    }
    for (int k = 0; k < j3; ++k) {vdeviation[k] = spread(vscale, cm2[k] * inv_n);}
    for (int k = j3; k < vw; ++k) {vdeviation[k] = spread(vscale2, cm2[k] * inv_n);}
    return;
  }
  const double dnc = static_cast<double>(nc);
  const double use_head = at_head ? 1.0 : 0.0, use_tail = at_tail ? 1.0 : 0.0;
  const auto join_ends = [&](int begin, int end, double s) {
      for (int k = begin; k < end; ++k) {
        const double mean_c = nc > 0 ? cmu[k] : 0.0, m2_c = nc > 0 ? cm2[k] : 0.0;
        const double x0 = use_head * head[k], x1 = use_tail * tail[k];
        const double average = (dnc * mean_c + x0 + x1) * inv_n;
        const double dc = mean_c - average, d0 = x0 - average, d1 = x1 - average;
        if (mean) {mean[w + k] = static_cast<Out>(s * average);}
        vdeviation[k] = spread(s, (m2_c + dnc * dc * dc + use_head * d0 * d0 + use_tail * d1 * d1) * inv_n);
      }
    };
  join_ends(0, j3, vscale);
  join_ends(j3, vw, vscale2);
}

}  // namespace detail
}  // namespace fabl_core
