#include "column_products.hpp"

#include "cpu_dispatch.hpp"

namespace fabl_core
{
namespace detail
{

namespace
{

/// 32 bytes of T (an AVX register; two SSE registers in the baseline version), loaded from any address.
template<typename T>
struct Vec;
template<>
struct Vec<float> {typedef float type __attribute__((vector_size(32), aligned(4)));};
template<>
struct Vec<double> {typedef double type __attribute__((vector_size(32), aligned(8)));};

/// Columns c .. c + C - 1 at once (C = 1, 2, 4 or 8), each with 8 / C accumulators: each value of x is
/// loaded once for all of them, and 8 multiply-add chains are in flight, enough that none waits for the
/// one before (a multiply-add takes ~4 cycles, two start per cycle). With @p lo and @p hi (Clamp), each
/// value of x is clamped to [lo, hi] as it is loaded: no pass of its own over x.
template<int C, bool Clamp, typename T>
[[gnu::always_inline]] inline void column_block(const T * w, Eigen::Index rows, Eigen::Index c, const T * x,
  const T * lo, const T * hi, T * out)
{
  constexpr int N = 32 / sizeof(T), A = 8 / C, step = A * N;
  const Eigen::Index whole = rows / step * step;
  using V = typename Vec<T>::type;
  V acc[C][A] = {};
  for (Eigen::Index k = 0; k < whole; k += step) {
    for (int a = 0; a < A; ++a) {
      V xv = *reinterpret_cast<const V *>(x + k + a * N);
      if constexpr (Clamp) {
        const V l = *reinterpret_cast<const V *>(lo + k + a * N), h = *reinterpret_cast<const V *>(hi + k + a * N);
        // In the operand order of maxps / minps (a > b ? a : b), so that each is one instruction.
        xv = xv > l ? xv : l;
        xv = xv < h ? xv : h;
      }
      for (int j = 0; j < C; ++j) {acc[j][a] += *reinterpret_cast<const V *>(w + (c + j) * rows + k + a * N) * xv;}
    }
  }
  for (int j = 0; j < C; ++j) {
    V s = acc[j][0];
    for (int a = 1; a < A; ++a) {s += acc[j][a];}
    T sum = 0;
    for (int l = 0; l < N; ++l) {sum += s[l];}
    const T * col = w + (c + j) * rows;
    for (Eigen::Index k = whole; k < rows; ++k) {
      T v = x[k];
      if constexpr (Clamp) {v = v < lo[k] ? lo[k] : v > hi[k] ? hi[k] : v;}
      sum += col[k] * v;
    }
    out[c + j] = sum;
  }
}

/// Always inlined: so that each version of column_products() gets these loops compiled for its own
/// instruction set (a call would reach one compiled for the baseline).
template<bool Clamp, typename T>
[[gnu::always_inline]] inline void products(const T * w, Eigen::Index rows, Eigen::Index classes, const T * x,
  const T * lo, const T * hi, T * out)
{
  Eigen::Index c = 0;
  for (; c + 8 <= classes; c += 8) {column_block<8, Clamp>(w, rows, c, x, lo, hi, out);}
  if (classes - c >= 4) {column_block<4, Clamp>(w, rows, c, x, lo, hi, out); c += 4;}
  if (classes - c >= 2) {column_block<2, Clamp>(w, rows, c, x, lo, hi, out); c += 2;}
  if (classes - c >= 1) {column_block<1, Clamp>(w, rows, c, x, lo, hi, out);}
}

}  // namespace

FABL_DISPATCH void column_products(const float * w, Eigen::Index rows, Eigen::Index classes, const float * x, float * out)
{
  products<false>(w, rows, classes, x, static_cast<const float *>(nullptr), static_cast<const float *>(nullptr), out);
}

FABL_DISPATCH void column_products(const double * w, Eigen::Index rows, Eigen::Index classes, const double * x, double * out)
{
  products<false>(w, rows, classes, x, static_cast<const double *>(nullptr), static_cast<const double *>(nullptr), out);
}

FABL_DISPATCH void clamped_column_products(const float * w, Eigen::Index rows, Eigen::Index classes, const float * x,
  const float * lo, const float * hi, float * out)
{
  products<true>(w, rows, classes, x, lo, hi, out);
}

}  // namespace detail
}  // namespace fabl_core
