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
/// one before (a multiply-add takes ~4 cycles, two start per cycle).
template<int C, typename T>
[[gnu::always_inline]] inline void column_block(const T * w, Eigen::Index rows, Eigen::Index c, const T * x, T * out)
{
  constexpr int N = 32 / sizeof(T), A = 8 / C, step = A * N;
  const Eigen::Index whole = rows / step * step;
  using V = typename Vec<T>::type;
  V acc[C][A] = {};
  for (Eigen::Index k = 0; k < whole; k += step) {
    for (int a = 0; a < A; ++a) {
      const V xv = *reinterpret_cast<const V *>(x + k + a * N);
      for (int j = 0; j < C; ++j) {acc[j][a] += *reinterpret_cast<const V *>(w + (c + j) * rows + k + a * N) * xv;}
    }
  }
  for (int j = 0; j < C; ++j) {
    V s = acc[j][0];
    for (int a = 1; a < A; ++a) {s += acc[j][a];}
    T sum = 0;
    for (int l = 0; l < N; ++l) {sum += s[l];}
    const T * col = w + (c + j) * rows;
    for (Eigen::Index k = whole; k < rows; ++k) {sum += col[k] * x[k];}
    out[c + j] = sum;
  }
}

/// Always inlined: so that each version of column_products() gets these loops compiled for its own
/// instruction set (a call would reach one compiled for the baseline).
template<typename T>
[[gnu::always_inline]] inline void products(const T * w, Eigen::Index rows, Eigen::Index classes, const T * x, T * out)
{
  Eigen::Index c = 0;
  for (; c + 8 <= classes; c += 8) {column_block<8>(w, rows, c, x, out);}
  if (classes - c >= 4) {column_block<4>(w, rows, c, x, out); c += 4;}
  if (classes - c >= 2) {column_block<2>(w, rows, c, x, out); c += 2;}
  if (classes - c >= 1) {column_block<1>(w, rows, c, x, out);}
}

}  // namespace

FABL_DISPATCH void column_products(const float * w, Eigen::Index rows, Eigen::Index classes, const float * x, float * out)
{
  products(w, rows, classes, x, out);
}

FABL_DISPATCH void column_products(const double * w, Eigen::Index rows, Eigen::Index classes, const double * x, double * out)
{
  products(w, rows, classes, x, out);
}

}  // namespace detail
}  // namespace fabl_core
