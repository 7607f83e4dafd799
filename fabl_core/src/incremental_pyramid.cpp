#include "incremental_pyramid.hpp"

#include <algorithm>
#include <cmath>

#include "fabl_core/histogram_features.hpp"

namespace fabl_core
{
namespace detail
{

IncrementalPyramid::IncrementalPyramid(
  int joints, int torso, const PyramidRecipe & recipe, int window_frames, int rebuild_interval)
: joints_(joints), torso_(torso), window_(window_frames), j3_(3 * joints), width_(7 * joints), recipe_(recipe),
  rebuild_interval_(rebuild_interval)
{
  const int T = window_;
  // The segments of pyramid_features() for a sequence of T frames.
  for (int level = 0; level < recipe_.levels; ++level) {
    const int parts = 1 << level;
    for (int p = 0; p < parts; ++p) {
      Segment s{};
      s.begin = std::min(T - 1, p * T / parts);
      s.end = std::max(s.begin + 1, (p + 1) * T / parts);
      s.core_begin = std::max(s.begin, 1);
      s.core_end = std::min(s.end, T - 1);
      segments_.push_back(s);
    }
  }
  const auto n = segments_.size();
  values_.assign(static_cast<std::size_t>(T) * width_, 0.0);
  velocity_.assign(static_cast<std::size_t>(T) * j3_, 0.0);
  body_.assign(static_cast<std::size_t>(T), 0.0);
  mean_.assign(n * width_, 0.0);
  m2_.assign(n * width_, 0.0);
  vmean_.assign(n * j3_, 0.0);
  vm2_.assign(n * j3_, 0.0);
  row_.resize(static_cast<std::size_t>(width_));
  for (const auto & g : segments_) {inverse_length_.push_back(1.0 / (g.end - g.begin));}
  scratch_.resize(static_cast<std::size_t>(T));
}

void IncrementalPyramid::frame_values(const double * x, double * row, double & body) const
{
  // The very expressions of modality_values() and body_size(), so that each value is the same number.
  const Eigen::Map<const Eigen::VectorXd> p(x, j3_);
  const Eigen::Vector3d c = p.segment<3>(3 * torso_);
  double sum = 0.0;
  for (int j = 0; j < joints_; ++j) {
    const Eigen::Vector3d rel = Eigen::Vector3d(p.segment<3>(3 * j)) - c;
    const double distance = rel.norm();
    for (int a = 0; a < 3; ++a) {
      row[3 * j + a] = rel(a);
      row[j3_ + 3 * j + a] = x[3 * j + a];
    }
    row[2 * j3_ + j] = distance;
    sum += distance;
  }
  body = sum / joints_;
}

void IncrementalPyramid::push(const double * x)
{
  const long f = frames_;
  double body = 0.0;
  frame_values(x, row_.data(), body);
  // The previous frame's central difference, now that its successor is here (pyramid_features():
  // (p(t + 1) - p(t - 1)) / 2 inside the window).
  if (f >= 2) {
    const double * before = values(f - 2) + j3_;
    double * v = &velocity_[static_cast<std::size_t>(slot(f - 1)) * j3_];
    for (int k = 0; k < j3_; ++k) {v[k] = (x[k] - before[k]) / 2;}
  }
  if (f >= window_ && valid_) {slide(row_.data());}   // before the entering frame overwrites the leaving one
  const auto s = static_cast<std::size_t>(slot(f));
  std::copy(row_.begin(), row_.end(), values_.begin() + static_cast<std::ptrdiff_t>(s * width_));
  body_[s] = body;
  ++frames_;
  ++since_rebuild_;
}

namespace
{

/// One value of a fixed-size sample is replaced: the running mean and sum of squared deviations (M2)
/// are updated in the stable form of Welford's method, whose rounding is relative to the deviations,
/// not to the values.
inline void replace(double x_in, double x_out, double n, double & mean, double & m2)
{
  const double delta = x_in - x_out;
  const double old_mean = mean;
  mean = old_mean + delta / n;
  m2 += delta * ((x_in - mean) + (x_out - old_mean));
}

}  // namespace

void IncrementalPyramid::slide(const double * entering)
{
  // The window moves from [s, s + T) to [s + 1, s + T + 1): each segment loses the frame at its begin and
  // gains the one at its end; its core of central differences likewise.
  const long s = frames_ - window_;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const auto & g = segments_[i];
    const double n = g.end - g.begin;
    const double * __restrict out = values(s + g.begin);
    const double * __restrict in = g.end == window_ ? entering : values(s + g.end);
    double * __restrict mean = &mean_[i * width_];
    double * __restrict m2 = &m2_[i * width_];
    for (int k = 0; k < width_; ++k) {replace(in[k], out[k], n, mean[k], m2[k]);}
    if (g.core_begin < g.core_end) {
      const double nc = g.core_end - g.core_begin;
      const double * __restrict vout = velocity(s + g.core_begin);
      const double * __restrict vin = velocity(s + g.core_end);
      double * __restrict vmean = &vmean_[i * j3_];
      double * __restrict vm2 = &vm2_[i * j3_];
      for (int k = 0; k < j3_; ++k) {replace(vin[k], vout[k], nc, vmean[k], vm2[k]);}
    }
  }
}

void IncrementalPyramid::rebuild()
{
  // Two-pass per segment, as pyramid_features() computes mean and deviation; row by row, so that the
  // loops run over contiguous values.
  const long s = frames_ - window_;
  const auto two_pass = [](int from, int to, int width, const auto & row_of, double * __restrict mean, double * __restrict m2) {
      std::fill(mean, mean + width, 0.0);
      std::fill(m2, m2 + width, 0.0);
      for (int t = from; t < to; ++t) {
        const double * __restrict row = row_of(t);
        for (int k = 0; k < width; ++k) {mean[k] += row[k];}
      }
      const double n = to - from;
      for (int k = 0; k < width; ++k) {mean[k] /= n;}
      for (int t = from; t < to; ++t) {
        const double * __restrict row = row_of(t);
        for (int k = 0; k < width; ++k) {
          const double d = row[k] - mean[k];
          m2[k] += d * d;
        }
      }
    };
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const auto & g = segments_[i];
    two_pass(g.begin, g.end, width_, [&](int t) {return values(s + t);}, &mean_[i * width_], &m2_[i * width_]);
    if (g.core_begin < g.core_end) {
      two_pass(g.core_begin, g.core_end, j3_, [&](int t) {return velocity(s + t);}, &vmean_[i * j3_], &vm2_[i * j3_]);
    }
  }
  valid_ = true;
  since_rebuild_ = 0;
}

void IncrementalPyramid::features(Eigen::Ref<Eigen::VectorXd> out)
{
  if (frames_ < window_) {
    // Filling up: the segments change with every frame, so the window is computed as a whole.
    SkeletonSequence w;
    w.joint_count = joints_;
    w.positions.resize(frames_, j3_);
    for (long t = 0; t < frames_; ++t) {
      w.positions.row(t) = Eigen::Map<const Eigen::RowVectorXd>(values(t) + j3_, j3_);
      w.timestamps.push_back(static_cast<double>(t));
    }
    out = pyramid_features(w, torso_, recipe_);
    return;
  }
  if (!valid_ || since_rebuild_ >= rebuild_interval_) {rebuild();}
  read_window(out.data());
}

void IncrementalPyramid::read_window(double * out)
{
  const int T = window_;
  const long s = frames_ - T;
  // Median body size of the window, selected as body_size() does.
  auto & sizes = scratch_;
  std::copy(body_.begin(), body_.end(), sizes.begin());
  std::nth_element(sizes.begin(), sizes.begin() + T / 2, sizes.end());
  const double m = sizes[static_cast<std::size_t>(T / 2)];
  const double scale = 1.0 / (m > kPyramidMinBodySize ? m : 1.0);
  const double * first = values(s) + j3_;                // positions of the window's first frame
  const double * second = values(s + 1) + j3_;
  const double * last = values(frames_ - 1) + j3_;
  const double * before_last = values(frames_ - 2) + j3_;
  const int S = static_cast<int>(segments_.size());
  // Means now; deviations first as variances, then square-rooted in one vectorised pass below.
  double * o = out;
  // Modality-major, then coordinate, then segment (level-major), then mean and deviation: pyramid_features().
  // Torso displacement, frame displacement (velocity), first-frame displacement, distance.
  for (int col = 0; col < j3_; ++col, o += 2 * S) {torso_or_position(col, 0.0, scale, o);}
  for (int col = 0; col < j3_; ++col, o += 2 * S) {
    // The window's end frames have one-sided differences, (p(1) - p(0)) / 1 and (p(T-1) - p(T-2)) / 1,
    // joined to the statistics of the central differences between them.
    const double head = (second[col] - first[col]) / 1, tail = (last[col] - before_last[col]) / 1;
    for (int i = 0; i < S; ++i) {
      const auto & g = segments_[static_cast<std::size_t>(i)];
      if (g.end - g.begin == 1) {   // one value: exactly it, deviation 0
        o[2 * i] = scale * (g.begin == 0 ? head : g.end == T ? tail : velocity(s + g.begin)[col]);
        o[2 * i + 1] = 0.0;
        continue;
      }
      // Core (n_c values, mean_c, M2_c) and the end values x combined: mean = (n_c mean_c + sum x) / n,
      // M2 = M2_c + n_c (mean_c - mean)^2 + sum (x - mean)^2 (deviations from the final mean: stable).
      const double nc = g.core_end - g.core_begin;
      const auto j = static_cast<std::size_t>(i) * j3_ + static_cast<std::size_t>(col);
      const double mean_c = nc > 0 ? vmean_[j] : 0.0;
      const double m2_c = nc > 0 ? vm2_[j] : 0.0;
      const double x0 = g.begin == 0 ? head : 0.0, x1 = g.end == T ? tail : 0.0;
      const double mean = (nc * mean_c + x0 + x1) * inverse_length_[static_cast<std::size_t>(i)];
      const double dc = mean_c - mean, d0 = x0 - mean, d1 = x1 - mean;
      const double m2 = m2_c + nc * dc * dc + (g.begin == 0 ? d0 * d0 : 0.0) + (g.end == T ? d1 * d1 : 0.0);
      o[2 * i] = scale * mean;
      o[2 * i + 1] = m2 * inverse_length_[static_cast<std::size_t>(i)];
    }
  }
  // p(t) - p(first): the mean moves with the first frame, the deviation stays.
  for (int col = 0; col < j3_; ++col, o += 2 * S) {torso_or_position(j3_ + col, first[col], scale, o);}
  for (int col = 0; col < joints_; ++col, o += 2 * S) {torso_or_position(2 * j3_ + col, 0.0, scale, o);}

  // Deviations: every second value. Gathered into a contiguous array, so that the loop of square roots
  // vectorises (this file is compiled without errno and FP-exception semantics for that).
  const auto half = static_cast<int>((o - out) / 2);
  variance_.resize(static_cast<std::size_t>(half));
  double * __restrict var = variance_.data();
  for (int i = 0; i < half; ++i) {var[i] = out[2 * i + 1];}
  for (int i = 0; i < half; ++i) {var[i] = scale * std::sqrt(std::max(0.0, var[i]));}
  for (int i = 0; i < half; ++i) {out[2 * i + 1] = var[i];}
}

void IncrementalPyramid::torso_or_position(int k, double shift, double scale, double * o) const
{
  const long s = frames_ - window_;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const auto & g = segments_[i];
    if (g.end - g.begin == 1) {   // one value: exactly it, deviation 0
      o[2 * i] = scale * (values(s + g.begin)[k] - shift);
      o[2 * i + 1] = 0.0;
      continue;
    }
    const auto j = i * width_ + static_cast<std::size_t>(k);
    o[2 * i] = scale * (mean_[j] - shift);
    o[2 * i + 1] = m2_[j] * inverse_length_[i];
  }
}

}  // namespace detail
}  // namespace fabl_core
