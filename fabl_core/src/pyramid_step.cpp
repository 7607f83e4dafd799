#include "pyramid_step.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define FABL_PYRAMID_STEP_X86 1
// GCC 12's AVX-512 intrinsics start from a self-initialised "undefined" register (`__Y = __Y`), which it
// then reports at every use as possibly uninitialised: false alarms, silenced in this file only.
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace fabl_core
{
namespace detail
{

namespace
{

/// Chan's factors for samples of na and nb values, as combine_statistics() computes them.
void chan_factors(long na, long nb, double & wb, double & cross)
{
  const double n = static_cast<double>(na + nb);
  wb = static_cast<double>(nb) / n;
  cross = static_cast<double>(na) * static_cast<double>(nb) / n;
}

/// The step's block of the fold_coarse_means() column @p o (of 10 joints): value columns, then velocities.
int block_of_column(int o, int joints)
{
  const int value_blocks = padded_columns(7 * joints) / kStepBlock;
  return o < 7 * joints ? o / kStepBlock : value_blocks + (o - 7 * joints) / kStepBlock;
}

/// The exponent k of quantize_weights() for a group of weights whose largest magnitude is @p largest.
int quantization_exponent(double largest)
{
  int k = -149 - 126;
  while (largest > 32767.0 * std::ldexp(1.0, k)) {++k;}
  return k;
}

/// The column scale of quantize_weights(): the smallest power of two at least @p largest (1 for 0).
double column_scale(double largest)
{
  if (!(largest > 0.0)) {return 1.0;}
  int e = 0;
  const double m = std::frexp(largest, &e);   // largest = m 2^e, 0.5 <= m < 1
  return std::ldexp(1.0, m == 0.5 ? e - 1 : e);
}

}  // namespace

WeightQuantization quantize_weights(Eigen::MatrixXf & w, int joints)
{
  const int F = 10 * joints;
  const auto groups = static_cast<int>((w.cols() + kStepClasses - 1) / kStepClasses);
  const int blocks = padded_columns(7 * joints) / kStepBlock + padded_columns(3 * joints) / kStepBlock;
  if (w.rows() != PyramidStepWeights::kFeatures * F) {
    throw std::logic_error("quantize_weights: the weights do not have 11 x 10 joints rows");
  }
  // Each row (a feature of one column) over its own largest magnitude first: standardised models divide
  // a feature's weights by its spread, which differs between columns by orders of magnitude.
  std::vector<double> sigma(static_cast<std::size_t>(w.rows()));
  for (Eigen::Index row = 0; row < w.rows(); ++row) {
    sigma[static_cast<std::size_t>(row)] = column_scale(static_cast<double>(w.row(row).cwiseAbs().maxCoeff()));
  }
  std::vector<double> largest(static_cast<std::size_t>(PyramidStepWeights::kFeatures * blocks * groups), 0.0);
  const auto group_of = [&](Eigen::Index row, Eigen::Index c) {
      const int q = static_cast<int>(row / F), o = static_cast<int>(row % F);
      return static_cast<std::size_t>((q * blocks + block_of_column(o, joints)) * groups + static_cast<int>(c) / kStepClasses);
    };
  for (Eigen::Index c = 0; c < w.cols(); ++c) {
    for (Eigen::Index row = 0; row < w.rows(); ++row) {
      auto & m = largest[group_of(row, c)];
      m = std::max(m, std::abs(static_cast<double>(w(row, c))) / sigma[static_cast<std::size_t>(row)]);
    }
  }
  WeightQuantization out;
  out.blocks = blocks;
  out.groups = groups;
  for (const double m : largest) {out.group_exponent.push_back(quantization_exponent(m));}
  for (Eigen::Index c = 0; c < w.cols(); ++c) {
    for (Eigen::Index row = 0; row < w.rows(); ++row) {
      // n sigma 2^k with |n| <= 32767: 16 significant bits at most, exact in float (sigma 2^k is not
      // below float's smallest power in practice; if it were, the product rounds like any float).
      const double unit = sigma[static_cast<std::size_t>(row)] * std::ldexp(1.0, out.group_exponent[group_of(row, c)]);
      w(row, c) = static_cast<float>(std::nearbyint(static_cast<double>(w(row, c)) / unit) * unit);
    }
  }
  out.row_scale = std::move(sigma);
  return out;
}

PyramidStepWeights::PyramidStepWeights(const Eigen::MatrixXf & w, int joints_, int frames_,
  const WeightQuantization * quantization)
: joints(joints_), frames(frames_), value_blocks(padded_columns(7 * joints) / kStepBlock),
  velocity_blocks(padded_columns(3 * joints) / kStepBlock),
  groups(static_cast<int>((w.cols() + kStepClasses - 1) / kStepClasses)), classes(static_cast<int>(w.cols())),
  quantized(quantization != nullptr)
{
  const int F = 10 * joints;
  if (w.rows() != kFeatures * F || frames < kStepMinFrames || !supports(joints, classes)) {
    throw std::logic_error("pyramid step: full-window weights do not have 11 x 10 joints rows, the window is too "
      "short, or the model too large for the step");
  }
  // pyramid_features()' finest segments, p T / 4 .. (p + 1) T / 4 (3 frames or more each).
  for (int p = 0; p <= 4; ++p) {bounds[p] = p * frames / 4;}
  long n[4], c[4];
  for (int p = 0; p < 4; ++p) {n[p] = bounds[p + 1] - bounds[p];}
  // Central differences exist inside the window only: the first and last segments' cores lack one frame.
  c[0] = n[0] - 1;
  c[1] = n[1];
  c[2] = n[2];
  c[3] = n[3] - 1;
  auto & k = factors;
  for (int p = 0; p < 4; ++p) {
    k.inv[p] = 1.0 / static_cast<double>(n[p]);
    k.core_inv[p] = 1.0 / static_cast<double>(c[p]);
    k.core_count[p] = static_cast<double>(c[p]);
  }
  k.inv_a = 1.0 / static_cast<double>(n[0] + n[1]);
  k.inv_b = 1.0 / static_cast<double>(n[2] + n[3]);
  k.inv_all = 1.0 / static_cast<double>(frames);
  chan_factors(n[0], n[1], k.wb_a, k.cross_a);
  chan_factors(n[2], n[3], k.wb_b, k.cross_b);
  double unused_wb = 0.0;   // the whole window's mean of values is not read (its weights are folded)
  chan_factors(n[0] + n[1], n[2] + n[3], unused_wb, k.cross_all);
  chan_factors(c[0], c[1], k.core_wb_a, k.core_cross_a);
  chan_factors(c[2], c[3], k.core_wb_b, k.core_cross_b);
  chan_factors(c[0] + c[1], c[2] + c[3], k.core_wb_all, k.core_cross_all);
  k.core_count_a = static_cast<double>(c[0] + c[1]);
  k.core_count_b = static_cast<double>(c[2] + c[3]);
  k.core_count_all = static_cast<double>(c[0] + c[1] + c[2] + c[3]);
  k.root_inv[0] = std::sqrt(k.inv_all);
  k.root_inv[1] = std::sqrt(k.inv_a);
  k.root_inv[2] = std::sqrt(k.inv_b);
  for (int p = 0; p < 4; ++p) {k.root_inv[3 + p] = std::sqrt(k.inv[p]);}
  // Lanes l of the 8 columns from col with begin <= col + l < end.
  const auto lanes_between = [](int col, int begin, int end) {
      const int lo = std::clamp(begin - col, 0, 8), hi = std::clamp(end - col, 0, 8);
      return static_cast<unsigned char>(((1u << hi) - 1u) & ~((1u << lo) - 1u));
    };
  for (int col = 0; col < value_blocks * kStepBlock; col += 8) {
    position_lanes.push_back(lanes_between(col, 3 * joints, 6 * joints));
  }
  for (int col = 0; col < velocity_blocks * kStepBlock; col += 8) {
    velocity_lanes.push_back(lanes_between(col, 0, 3 * joints));
  }
  const int blocks = value_blocks + velocity_blocks;
  lanes.assign(static_cast<std::size_t>(blocks * groups * kFeatures * kStepClasses), Lanes{});
  for (int b = 0; b < blocks; ++b) {
    for (int l = 0; l < kStepBlock; ++l) {
      // Column o of a segment's 10J values: the 7J value columns, then the 3J velocities. Padding: weight 0.
      const int o = column_of(b, l);
      if (o < 0) {continue;}   // padding: weight 0
      // fold_coarse_means() rows: the 4 finest segments' means, then the deviations of segments 0..6,
      // 10J each: feature q of column o is row q F + o.
      for (int q = 0; q < kFeatures; ++q) {
        for (int c = 0; c < classes; ++c) {
          lanes[block_index(b, c / kStepClasses) + static_cast<std::size_t>(q * kStepClasses + c % kStepClasses)].v[l] =
            w(q * F + o, c);
        }
      }
    }
  }
  if (quantized) {
    const auto & z = *quantization;
    if (z.blocks != blocks || z.groups != groups || z.row_scale.size() != static_cast<std::size_t>(w.rows())) {
      throw std::logic_error("pyramid step: the quantization is not of these weights");
    }
    int_lanes.resize(lanes.size() / 2);
    int_scales.resize(lanes.size() / kStepClasses);
    for (int b = 0; b < blocks; ++b) {
      for (int g = 0; g < groups; ++g) {
        for (int q = 0; q < kFeatures; ++q) {
          const std::size_t r = block_index(b, g) / kStepClasses + static_cast<std::size_t>(q);
          const int k = z.group_exponent[static_cast<std::size_t>((q * blocks + b) * groups + g)];
          for (int l = 0; l < kStepBlock; ++l) {
            // The row of lane l: feature q of column o (padding: no row, weight 0, scale 1).
            const int o = column_of(b, l);
            const double sigma = o >= 0 ? z.row_scale[static_cast<std::size_t>(q * F + o)] : 1.0;
            const double unit = sigma * std::ldexp(1.0, k);
            // The integers are in the high halves of 32 bits once unpacked (n 2^16).
            int_scales[r].v[l] = static_cast<float>(unit * std::ldexp(1.0, -16));
            for (int c = 0; c < kStepClasses; ++c) {
              const double n = static_cast<double>(lanes[r * kStepClasses + static_cast<std::size_t>(c)].v[l]) / unit;
              if (n != std::nearbyint(n) || std::abs(n) > 32767.0) {
                throw std::logic_error("pyramid step: a weight is not an integer of its unit (quantize_weights())");
              }
              // 128-bit lane l / 4 holds columns 4 (l / 4) .. + 3 of class 2p, then the same of class 2p + 1.
              int_lanes[r * kStepClasses / 2 + static_cast<std::size_t>(c / 2)].v[(l / 4) * 8 + (c % 2) * 4 + l % 4] =
                static_cast<std::int16_t>(n);
            }
          }
        }
      }
    }
    std::vector<Lanes>().swap(lanes);
  }
}

#ifdef FABL_PYRAMID_STEP_X86

bool pyramid_step_supported()
{
  // libgcc's check includes the operating system's support for the AVX-512 register state.
  static const bool supported = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw");
  return supported;
}

namespace
{

// The helpers are inlined into run()'s loops, so that 8 columns' values stay in registers from the
// statistics to their read-out.
#define FABL_AVX512 __attribute__((target("avx512f,avx512dq,avx512bw")))
#define FABL_AVX512_INLINE inline __attribute__((always_inline, target("avx512f,avx512dq,avx512bw")))

/// PyramidStepWeights::Factors in registers, and the step's scale.
struct Constants
{
  __m512d inv[4], inv_a, inv_b, inv_all;
  __m512d wb_a, cross_a, wb_b, cross_b, cross_all;
  __m512d core_inv[4], core_count[4], core_count_a, core_count_b, core_count_all;
  __m512d core_wb_a, core_cross_a, core_wb_b, core_cross_b, core_wb_all, core_cross_all;
  __m512d scale;
  __m512 deviation[7];   // scale sqrt(1 / frames) of segments 0..6, in float
};

FABL_AVX512_INLINE __m512d broadcast(double x) {return _mm512_set1_pd(x);}

FABL_AVX512 Constants make_constants(const PyramidStepWeights::Factors & f, double scale)
{
  Constants k;
  for (int p = 0; p < 4; ++p) {
    k.inv[p] = broadcast(f.inv[p]);
    k.core_inv[p] = broadcast(f.core_inv[p]);
    k.core_count[p] = broadcast(f.core_count[p]);
  }
  k.inv_a = broadcast(f.inv_a);
  k.inv_b = broadcast(f.inv_b);
  k.inv_all = broadcast(f.inv_all);
  k.wb_a = broadcast(f.wb_a);
  k.cross_a = broadcast(f.cross_a);
  k.wb_b = broadcast(f.wb_b);
  k.cross_b = broadcast(f.cross_b);
  k.cross_all = broadcast(f.cross_all);
  k.core_count_a = broadcast(f.core_count_a);
  k.core_count_b = broadcast(f.core_count_b);
  k.core_count_all = broadcast(f.core_count_all);
  k.core_wb_a = broadcast(f.core_wb_a);
  k.core_cross_a = broadcast(f.core_cross_a);
  k.core_wb_b = broadcast(f.core_wb_b);
  k.core_cross_b = broadcast(f.core_cross_b);
  k.core_wb_all = broadcast(f.core_wb_all);
  k.core_cross_all = broadcast(f.core_cross_all);
  k.scale = broadcast(scale);
  for (int i = 0; i < 7; ++i) {k.deviation[i] = _mm512_set1_ps(static_cast<float>(scale * f.root_inv[i]));}
  return k;
}

/// Welford's replacement of x_out by x_in in a sample (replace_value() of incremental_pyramid.cpp).
FABL_AVX512_INLINE void replace(__m512d x_in, __m512d x_out, __m512d inv_count, __m512d & mean, __m512d & m2)
{
  const __m512d delta = _mm512_sub_pd(x_in, x_out);
  const __m512d old_mean = mean;
  mean = _mm512_fmadd_pd(delta, inv_count, old_mean);
  m2 = _mm512_fmadd_pd(delta, _mm512_add_pd(_mm512_sub_pd(x_in, mean), _mm512_sub_pd(x_out, old_mean)), m2);
}

/// Chan's combination of two samples' sums of squared deviations (combine_statistics()).
FABL_AVX512_INLINE __m512d combined_m2(__m512d mean_a, __m512d m2_a, __m512d mean_b, __m512d m2_b, __m512d cross)
{
  const __m512d d = _mm512_sub_pd(mean_b, mean_a);
  return _mm512_fmadd_pd(_mm512_mul_pd(d, d), cross, _mm512_add_pd(m2_a, m2_b));
}

/// The same with the combined mean.
FABL_AVX512_INLINE void combine(__m512d mean_a, __m512d m2_a, __m512d mean_b, __m512d m2_b, __m512d wb, __m512d cross,
  __m512d & mean, __m512d & m2)
{
  mean = _mm512_fmadd_pd(_mm512_sub_pd(mean_b, mean_a), wb, mean_a);
  m2 = combined_m2(mean_a, m2_a, mean_b, m2_b, cross);
}

/// A velocity core of nc values (mean, m2) joined with the one-sided value x at one window end, n = nc + 1
/// values in all (read_segment()'s join): the mean and the sum of squared deviations.
FABL_AVX512_INLINE void join_one(__m512d nc, __m512d inv_n, __m512d mean_c, __m512d m2_c, __m512d x,
  __m512d & mean, __m512d & m2)
{
  mean = _mm512_mul_pd(_mm512_fmadd_pd(nc, mean_c, x), inv_n);
  const __m512d dc = _mm512_sub_pd(mean_c, mean), d = _mm512_sub_pd(x, mean);
  m2 = _mm512_fmadd_pd(d, d, _mm512_fmadd_pd(_mm512_mul_pd(nc, dc), dc, m2_c));
}

/// The same with both ends' values (the whole window); only the sum of squared deviations.
FABL_AVX512_INLINE __m512d join_both(__m512d nc, __m512d inv_n, __m512d mean_c, __m512d m2_c, __m512d x0, __m512d x1)
{
  const __m512d mean = _mm512_mul_pd(_mm512_add_pd(_mm512_fmadd_pd(nc, mean_c, x0), x1), inv_n);
  const __m512d dc = _mm512_sub_pd(mean_c, mean), d0 = _mm512_sub_pd(x0, mean), d1 = _mm512_sub_pd(x1, mean);
  return _mm512_fmadd_pd(d1, d1, _mm512_fmadd_pd(d0, d0, _mm512_fmadd_pd(_mm512_mul_pd(nc, dc), dc, m2_c)));
}

FABL_AVX512_INLINE __m256 to_float(__m512d x) {return _mm512_cvtpd_ps(x);}

/// The pointers of one step by value, so that they stay in registers: a store through a vector type may
/// alias any memory, and pointers read from a struct would be read again after every store.
struct Rows
{
  const double * r0, * r1, * r2, * r3, * r4;
};

/// Segment p's sample slides from rows p .. p + 1 (x_out = rows[p], x_in = rows[p + 1]).
FABL_AVX512_INLINE void slide(const double * x_out, const double * x_in, double * mean_at, double * m2_at,
  __m512d inv, __m512d & mean, __m512d & m2)
{
  mean = _mm512_loadu_pd(mean_at);
  m2 = _mm512_loadu_pd(m2_at);
  replace(_mm512_loadu_pd(x_in), _mm512_loadu_pd(x_out), inv, mean, m2);
  _mm512_storeu_pd(mean_at, mean);
  _mm512_storeu_pd(m2_at, m2);
}

/// 8 value columns from @p col: the finest statistics moved on and stored; out: the 4 finest means
/// (scaled, less the origin) and the 7 sums of squared deviations, in float.
FABL_AVX512_INLINE void value_columns(Rows r, double * mean_at, double * m2_at, std::ptrdiff_t stride,
  const double * first, __mmask8 positions, const Constants & k, int col, __m256 * f)
{
  const double * rows[5] = {r.r0 + col, r.r1 + col, r.r2 + col, r.r3 + col, r.r4 + col};
  mean_at += col;
  m2_at += col;
  __m512d mean[4], m2[4];
  for (int p = 0; p < 4; ++p) {slide(rows[p], rows[p + 1], mean_at + p * stride, m2_at + p * stride, k.inv[p], mean[p], m2[p]);}
  __m512d mean_a, m2_a, mean_b, m2_b;
  combine(mean[0], m2[0], mean[1], m2[1], k.wb_a, k.cross_a, mean_a, m2_a);
  combine(mean[2], m2[2], mean[3], m2[3], k.wb_b, k.cross_b, mean_b, m2_b);
  // The first frame's positions under the position columns, 0 elsewhere (masked lanes are not read).
  const __m512d origin = _mm512_maskz_loadu_pd(positions, first + col);
  for (int p = 0; p < 4; ++p) {f[p] = to_float(_mm512_mul_pd(k.scale, _mm512_sub_pd(mean[p], origin)));}
  f[4] = to_float(combined_m2(mean_a, m2_a, mean_b, m2_b, k.cross_all));
  f[5] = to_float(m2_a);
  f[6] = to_float(m2_b);
  for (int p = 0; p < 4; ++p) {f[7 + p] = to_float(m2[p]);}
}

/// 8 velocity columns from @p col: as value_columns(), the cores' statistics joined with the one-sided
/// values of the window's ends where a segment touches them.
FABL_AVX512_INLINE void velocity_columns(Rows r, double * mean_at, double * m2_at, std::ptrdiff_t stride,
  const PyramidStepInput & in, std::ptrdiff_t positions_at, __mmask8 valid, const Constants & k, int col, __m256 * f)
{
  const double * rows[5] = {r.r0 + col, r.r1 + col, r.r2 + col, r.r3 + col, r.r4 + col};
  mean_at += col;
  m2_at += col;
  __m512d mean[4], m2[4];
  for (int p = 0; p < 4; ++p) {
    slide(rows[p], rows[p + 1], mean_at + p * stride, m2_at + p * stride, k.core_inv[p], mean[p], m2[p]);
  }
  __m512d mean_a, m2_a, mean_b, m2_b, mean_all, m2_all;
  combine(mean[0], m2[0], mean[1], m2[1], k.core_wb_a, k.core_cross_a, mean_a, m2_a);
  combine(mean[2], m2[2], mean[3], m2[3], k.core_wb_b, k.core_cross_b, mean_b, m2_b);
  combine(mean_a, m2_a, mean_b, m2_b, k.core_wb_all, k.core_cross_all, mean_all, m2_all);
  // The one-sided differences (p(1) - p(0)) / 1 and (p(T-1) - p(T-2)) / 1 of the positions of the value
  // rows; 0 in the padding.
  const std::ptrdiff_t at = positions_at + col;
  const __m512d head = _mm512_sub_pd(_mm512_maskz_loadu_pd(valid, in.second + at), _mm512_maskz_loadu_pd(valid, in.first + at));
  const __m512d tail = _mm512_sub_pd(_mm512_maskz_loadu_pd(valid, in.last + at), _mm512_maskz_loadu_pd(valid, in.before_last + at));
  __m512d first_mean, first_m2, last_mean, last_m2, a_mean, a_m2, b_mean, b_m2;
  join_one(k.core_count[0], k.inv[0], mean[0], m2[0], head, first_mean, first_m2);
  join_one(k.core_count[3], k.inv[3], mean[3], m2[3], tail, last_mean, last_m2);
  join_one(k.core_count_a, k.inv_a, mean_a, m2_a, head, a_mean, a_m2);
  join_one(k.core_count_b, k.inv_b, mean_b, m2_b, tail, b_mean, b_m2);
  f[0] = to_float(_mm512_mul_pd(k.scale, first_mean));
  f[1] = to_float(_mm512_mul_pd(k.scale, mean[1]));
  f[2] = to_float(_mm512_mul_pd(k.scale, mean[2]));
  f[3] = to_float(_mm512_mul_pd(k.scale, last_mean));
  f[4] = to_float(join_both(k.core_count_all, k.inv_all, mean_all, m2_all, head, tail));
  f[5] = to_float(a_m2);
  f[6] = to_float(b_m2);
  f[7] = to_float(first_m2);
  f[8] = to_float(m2[1]);
  f[9] = to_float(m2[2]);
  f[10] = to_float(last_m2);
}

/// Float weights: one group's 8 classes times feature @p f into the accumulators.
FABL_AVX512_INLINE void multiply_add(__m512 f, const PyramidStepWeights::Lanes * lanes, const PyramidStepWeights &,
  std::size_t, __m512 * acc)
{
  for (int c = 0; c < kStepClasses; ++c) {acc[c] = _mm512_fmadd_ps(f, _mm512_load_ps(lanes[c].v), acc[c]);}
}

/// Quantized weights: the feature times its row's scales (per column) once, then per two classes one load and two
/// unpackings, each putting 16 integers into the high halves of 16 lanes of 32 bits (n 2^16), converted to
/// float exactly. Half the bytes of float weights from the caches, which is what the product loop waits for.
FABL_AVX512_INLINE void multiply_add(__m512 f, const PyramidStepWeights::IntLanes * lanes, const PyramidStepWeights & w,
  std::size_t row, __m512 * acc)
{
  const __m512 fs = _mm512_mul_ps(f, _mm512_load_ps(w.int_scales[row].v));
  const __m512i zero = _mm512_setzero_si512();
  for (int p = 0; p < kStepClasses / 2; ++p) {
    const __m512i x = _mm512_load_si512(lanes[p].v);
    acc[2 * p] = _mm512_fmadd_ps(fs, _mm512_cvtepi32_ps(_mm512_unpacklo_epi16(zero, x)), acc[2 * p]);
    acc[2 * p + 1] = _mm512_fmadd_ps(fs, _mm512_cvtepi32_ps(_mm512_unpackhi_epi16(zero, x)), acc[2 * p + 1]);
  }
}

/// The step with @p Groups groups of 8 classes, weights of type @p WeightLanes (Lanes or IntLanes).
template<int Groups, typename WeightLanes>
FABL_AVX512 void run(const PyramidStepInput & in, const PyramidStepWeights & w, const WeightLanes * weights, float * scores)
{
  constexpr int F = PyramidStepWeights::kFeatures;
  const Constants k = make_constants(w.factors, in.scale);
  const Rows values{in.value_rows[0], in.value_rows[1], in.value_rows[2], in.value_rows[3], in.value_rows[4]};
  const Rows velocities{in.velocity_rows[0], in.velocity_rows[1], in.velocity_rows[2], in.velocity_rows[3], in.velocity_rows[4]};
  double * const mean = in.mean, * const m2 = in.m2, * const vmean = in.vmean, * const vm2 = in.vm2;
  const std::ptrdiff_t stride = in.value_stride, vstride = in.velocity_stride, positions_at = 3 * w.joints;
  const double * const first = in.first;
  const int blocks = w.value_blocks + w.velocity_blocks;
  // First the statistics, 8 columns at a time, their features into a buffer (9 KB for 20 joints, in the
  // first-level cache): each 8 columns are a long chain of dependent steps, and a loop this small lets the
  // processor work on several of them at once. Then the products, block by block. (On the stack: the
  // compiler then knows that no other pointer reaches it; a buffer on the heap measured 7 % slower.)
  alignas(64) float features[kStepMaxBlocks][F][kStepBlock];
  // Two at a time: more independent work in flight (3 % faster than one; four are no better).
#pragma GCC unroll 2
  for (int h = 0; h < 2 * w.value_blocks; ++h) {
    __m256 f[F];
    value_columns(values, mean, m2, stride, first, w.position_lanes[static_cast<std::size_t>(h)], k, 8 * h, f);
    for (int q = 0; q < F; ++q) {_mm256_store_ps(&features[h / 2][q][8 * (h % 2)], f[q]);}
  }
#pragma GCC unroll 2
  for (int h = 0; h < 2 * w.velocity_blocks; ++h) {
    __m256 f[F];
    velocity_columns(velocities, vmean, vm2, vstride, in, positions_at, w.velocity_lanes[static_cast<std::size_t>(h)], k,
      8 * h, f);
    const int b = w.value_blocks + h / 2;
    for (int q = 0; q < F; ++q) {_mm256_store_ps(&features[b][q][8 * (h % 2)], f[q]);}
  }
  const __m512 zero = _mm512_setzero_ps();
  __m512 acc[Groups * kStepClasses];
  for (auto & a : acc) {a = zero;}
  for (int b = 0; b < blocks; ++b) {
    __m512 f[F];
    for (int q = 0; q < 4; ++q) {f[q] = _mm512_load_ps(features[b][q]);}
    // Deviations: sqrt(M2 / n) scale as sqrt(M2) (scale sqrt(1 / n)), M2 rounded to float first, as
    // the portable path rounds the variance; rounding below 0 is taken as 0.
    for (int q = 4; q < F; ++q) {
      f[q] = _mm512_mul_ps(k.deviation[q - 4], _mm512_sqrt_ps(_mm512_max_ps(zero, _mm512_load_ps(features[b][q]))));
    }
    for (int g = 0; g < Groups; ++g) {
      // Lanes (8 classes) or IntLanes (2 classes each) of the group's first feature.
      constexpr int per_feature = std::is_same<WeightLanes, PyramidStepWeights::Lanes>::value ? kStepClasses : kStepClasses / 2;
      const std::size_t first_row = w.block_index(b, g) / kStepClasses;
      const WeightLanes * lanes = weights + first_row * per_feature;
      for (int q = 0; q < F; ++q) {
        multiply_add(f[q], lanes + q * per_feature, w, first_row + static_cast<std::size_t>(q), &acc[g * kStepClasses]);
      }
    }
  }
  for (int c = 0; c < w.classes; ++c) {scores[c] = _mm512_reduce_add_ps(acc[c]);}
}

}  // namespace

namespace
{

template<typename WeightLanes>
void run_groups(const PyramidStepInput & in, const PyramidStepWeights & w, const WeightLanes * weights, float * scores)
{
  switch (w.groups) {
    case 1: run<1>(in, w, weights, scores); return;
    case 2: run<2>(in, w, weights, scores); return;
    case 3: run<3>(in, w, weights, scores); return;
    case 4: run<4>(in, w, weights, scores); return;
    case 5: run<5>(in, w, weights, scores); return;
    case 6: run<6>(in, w, weights, scores); return;
    case 7: run<7>(in, w, weights, scores); return;
    case 8: run<8>(in, w, weights, scores); return;
    default: throw std::logic_error("pyramid step: more than 64 classes");
  }
}

}  // namespace

void pyramid_step(const PyramidStepInput & in, const PyramidStepWeights & weights, float * scores)
{
  if (weights.quantized) {
    run_groups(in, weights, weights.int_lanes.data(), scores);
  } else {
    run_groups(in, weights, weights.lanes.data(), scores);
  }
}

#else   // not x86-64: the portable path decides

bool pyramid_step_supported() {return false;}

void pyramid_step(const PyramidStepInput &, const PyramidStepWeights &, float *)
{
  throw std::logic_error("pyramid step: not available on this CPU");
}

#endif

}  // namespace detail
}  // namespace fabl_core
