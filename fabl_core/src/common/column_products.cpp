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

/// Columns c .. c + C - 1 at once: each value of x is loaded once for all of them, and 2C accumulators
/// are in flight, so that the multiply-adds do not wait for each other (their latency is ~4 cycles).
template<int C, typename T>
[[gnu::always_inline]] inline void column_block(const T * w, Eigen::Index rows, Eigen::Index c, const T * x, T * out)
{
  constexpr int N = 32 / sizeof(T);
  const Eigen::Index whole = rows / (2 * N) * (2 * N);
  using V = typename Vec<T>::type;
  V a[C] = {}, b[C] = {};
  for (Eigen::Index k = 0; k < whole; k += 2 * N) {
    const V x0 = *reinterpret_cast<const V *>(x + k), x1 = *reinterpret_cast<const V *>(x + k + N);
    for (int j = 0; j < C; ++j) {
      const T * col = w + (c + j) * rows + k;
      a[j] += *reinterpret_cast<const V *>(col) * x0;
      b[j] += *reinterpret_cast<const V *>(col + N) * x1;
    }
  }
  for (int j = 0; j < C; ++j) {
    const V s = a[j] + b[j];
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
  // Six columns: 12 accumulators and the 2 values of x in 14 of the 16 AVX registers.
  for (; c + 6 <= classes; c += 6) {column_block<6>(w, rows, c, x, out);}
  switch (classes - c) {
    case 5: column_block<5>(w, rows, c, x, out); break;
    case 4: column_block<4>(w, rows, c, x, out); break;
    case 3: column_block<3>(w, rows, c, x, out); break;
    case 2: column_block<2>(w, rows, c, x, out); break;
    case 1: column_block<1>(w, rows, c, x, out); break;
    default: break;
  }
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
