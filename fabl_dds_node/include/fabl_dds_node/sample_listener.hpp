#pragma once
/// @file sample_listener.hpp
/// A reader's listener for one message type: takes every sample and hands each valid one to a function.
/// One listener per reader, so that a callback never needs to ask which reader fired: a reader may call
/// its listener before create_datareader() has returned (a writer already discovered matches at once),
/// so a dispatch on reader pointers that the owner has yet to store takes the sample as the wrong type.

#include <functional>
#include <mutex>
#include <utility>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

namespace fabl_dds_node
{

template<typename Msg>
class SampleListener : public eprosima::fastdds::dds::DataReaderListener
{
public:
  using Handler = std::function<void(const Msg &)>;
  explicit SampleListener(Handler handler) : handler_(std::move(handler)) {}

  void on_data_available(eprosima::fastdds::dds::DataReader * reader) override
  {
    // The sample buffer is reused (no allocation per message); the lock keeps it one callback's at a time.
    std::lock_guard<std::mutex> lock(mutex_);
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {handler_(sample_);}
    }
  }

private:
  Handler handler_;
  std::mutex mutex_;
  Msg sample_;
};

}  // namespace fabl_dds_node
