// The loops of ExtremesQueue (extremes_queue.hpp), compiled for the CPU found at run time.

#include "streaming/extremes_queue.hpp"

#include <algorithm>

#include "common/cpu_dispatch.hpp"

namespace fabl_core
{
namespace detail
{

FABL_DISPATCH void extend_extremes(const double * __restrict x, int n, double * __restrict lo, double * __restrict hi)
{
  for (int k = 0; k < n; ++k) {
    lo[k] = std::min(lo[k], x[k]);
    hi[k] = std::max(hi[k], x[k]);
  }
}

FABL_DISPATCH void join_extremes(const double * a_lo, const double * a_hi, const double * b_lo, const double * b_hi,
  int n, double * lo, double * hi)
{
  // Elementwise, so an output that is also an input is read before it is written, lane by lane.
  for (int k = 0; k < n; ++k) {
    lo[k] = std::min(a_lo[k], b_lo[k]);
    hi[k] = std::max(a_hi[k], b_hi[k]);
  }
}

}  // namespace detail
}  // namespace fabl_core
