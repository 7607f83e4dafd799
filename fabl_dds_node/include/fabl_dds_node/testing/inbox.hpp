#pragma once
/// @file inbox.hpp
/// Test helper shared by the DDS component tests of this workspace: a reader listener that collects
/// messages and lets a test wait for a condition on them (no bare sleeps). Not part of the node's API.

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <vector>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

namespace fabl_dds_node::testing
{

template<typename Msg>
class Inbox : public eprosima::fastdds::dds::DataReaderListener
{
public:
  void on_data_available(eprosima::fastdds::dds::DataReader * reader) override
  {
    Msg m;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) {continue;}
      std::lock_guard<std::mutex> lock(mutex_);
      messages_.push_back(m);
      cv_.notify_all();
    }
  }

  /// Waits until @p done holds for the messages so far, or the timeout; returns whether it holds.
  bool wait_for(const std::function<bool(const std::vector<Msg> &)> & done, std::chrono::seconds timeout)
  {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] {return done(messages_);});
  }
  /// Waits until at least @p n messages arrived.
  bool wait_for_count(std::size_t n, std::chrono::seconds timeout)
  {
    return wait_for([n](const std::vector<Msg> & m) {return m.size() >= n;}, timeout);
  }
  std::vector<Msg> messages()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_;
  }
  void clear()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    messages_.clear();
  }
  std::size_t size()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_.size();
  }

private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<Msg> messages_;
};

}  // namespace fabl_dds_node::testing
