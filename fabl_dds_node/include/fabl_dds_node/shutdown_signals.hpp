#pragma once
/// @file shutdown_signals.hpp
/// SIGINT and SIGTERM for the executables' main loops. Construct it first in main(), before any DDS
/// participant exists: the signals are blocked there and in every thread started later, so that only
/// wait() sees them and shutdown happens in main, where the entities are deleted.

#include <pthread.h>
#include <signal.h>

#include <cmath>
#include <ctime>

namespace fabl_dds_node
{

class ShutdownSignals
{
public:
  ShutdownSignals()
  {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set_, nullptr);
  }

  /// Waits up to @p seconds (0: just checks); true when SIGINT or SIGTERM arrived.
  bool wait(double seconds) const
  {
    const double whole = std::floor(seconds);
    const timespec t{static_cast<time_t>(whole), static_cast<long>((seconds - whole) * 1e9)};
    const int s = sigtimedwait(&set_, nullptr, &t);
    return s == SIGINT || s == SIGTERM;
  }

private:
  sigset_t set_;
};

}  // namespace fabl_dds_node
