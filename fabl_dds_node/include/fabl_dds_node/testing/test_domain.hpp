#pragma once
/// @file test_domain.hpp
/// Test helper shared by the DDS tests of this workspace: a DDS domain id that no other test process on this
/// machine is using. ctest runs tests in parallel, one process per test case, and processes started one
/// after another have neighbouring pids, so ids derived from the pid collide: two nodes then publish on one
/// domain and each test sees the other's messages. Here each id is reserved by an exclusive lock on
/// /tmp/fabl_test_domain_<id>.lock, held until the process exits (the kernel drops it even on a crash).
/// Not part of the node's API.

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <mutex>
#include <stdexcept>
#include <string>

namespace fabl_dds_node::testing
{

/// Ids handed out: above the demos' (42 to 44) and ROS 2's usual ones, within Fast DDS's port range.
constexpr int kFirstTestDomain = 100;
constexpr int kLastTestDomain = 232;

/// A fresh domain id, reserved for the rest of this process; a new one on every call (so that consecutive
/// tests in one process never meet stale discovery data), starting from an offset by pid so that concurrent
/// processes rarely probe the same ids.
/// @throws std::runtime_error when every id of the range is held.
inline int reserve_test_domain()
{
  static std::mutex mutex;
  static int next = kFirstTestDomain + static_cast<int>(::getpid() % (kLastTestDomain - kFirstTestDomain + 1));
  std::lock_guard<std::mutex> lock(mutex);
  const int count = kLastTestDomain - kFirstTestDomain + 1;
  for (int tried = 0; tried < count; ++tried) {
    const int id = next;
    next = next == kLastTestDomain ? kFirstTestDomain : next + 1;
    const std::string path = "/tmp/fabl_test_domain_" + std::to_string(id) + ".lock";
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) {continue;}
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {return id;}   // the descriptor stays open: the lock with it
    ::close(fd);
  }
  throw std::runtime_error("no free DDS test domain in " + std::to_string(kFirstTestDomain) + ".." +
          std::to_string(kLastTestDomain) + " (every lock in /tmp/fabl_test_domain_*.lock is held)");
}

}  // namespace fabl_dds_node::testing
