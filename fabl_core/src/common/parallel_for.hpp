#pragma once
// Work spread over threads without a pool: the solver's work items (classes, column blocks) take
// seconds each at scale, so starting threads per call costs nothing that shows.

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace fabl_core::detail
{

/// @p requested threads, or all the machine's cores for 0; at least 1.
inline int resolve_threads(int requested)
{
  if (requested > 0) {return requested;}
  return std::max(1u, std::thread::hardware_concurrency());
}

/// Calls f(i, t) for every i in [0, count), thread t taking i = t, t + threads, ... (so what each thread
/// computes depends on the thread count only); the caller's thread is thread 0. An exception thrown by
/// any call is rethrown here after every thread has stopped.
template<typename F>
void parallel_for(int count, int threads, F && f)
{
  threads = std::max(1, std::min(threads, count));
  if (threads == 1) {
    for (int i = 0; i < count; ++i) {f(i, 0);}
    return;
  }
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  auto lane = [&](int t) {
      try {
        for (int i = t; i < count; i += threads) {f(i, t);}
      } catch (...) {
        errors[static_cast<std::size_t>(t)] = std::current_exception();
      }
    };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads - 1));
  for (int t = 1; t < threads; ++t) {pool.emplace_back(lane, t);}
  lane(0);
  for (auto & th : pool) {th.join();}
  for (const auto & e : errors) {
    if (e) {std::rethrow_exception(e);}
  }
}

}  // namespace fabl_core::detail
