#pragma once
/// @file column_products.hpp
/// Internal to fabl_core: scores = W^T x for a linear model, the inner product of every column of W
/// with x. Eigen's own product is vectorised for the width the library is compiled for (the baseline);
/// this one is dispatched at run time (cpu_dispatch.hpp).

#include <Eigen/Core>

namespace fabl_core
{
namespace detail
{

/// @p out [classes] = @p w^T @p x, @p w column-major [rows x classes], @p x [rows].
void column_products(const float * w, Eigen::Index rows, Eigen::Index classes, const float * x, float * out);
void column_products(const double * w, Eigen::Index rows, Eigen::Index classes, const double * x, double * out);
/// The same with every value of @p x first clamped to [@p lo, @p hi] (each [rows]), in the same pass.
void clamped_column_products(const float * w, Eigen::Index rows, Eigen::Index classes, const float * x,
  const float * lo, const float * hi, float * out);

}  // namespace detail
}  // namespace fabl_core
