#include "fabl_dds_node/bag_recorder.hpp"

#include <chrono>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "fabl_core/errors.hpp"
#include "fabl_idl/message_definitions.hpp"

namespace fabl_dds_node
{

namespace fdds = eprosima::fastdds::dds;

class BagRecorder::TopicListener : public fdds::DataReaderListener
{
public:
  TopicListener(BagRecorder & owner, std::string topic, fdds::TypeSupport type)
  : owner_(owner), sample_(std::move(type))
  {
    counts_.topic = std::move(topic);
  }

  void on_data_available(fdds::DataReader * reader) override
  {
    fdds::SampleInfo info;
    while (reader->take_next_sample(sample_.get(), &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) {continue;}
      const auto now = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::system_clock::now().time_since_epoch()).count();
      const bool serialized = sample_.serialize(bytes_);   // this listener's own buffers: outside the writer's lock
      std::lock_guard<std::mutex> lock(owner_.mutex_);
      if (!serialized) {
        ++counts_.failed;
        continue;
      }
      try {
        owner_.writer_.write(counts_.topic, now, bytes_);
        ++counts_.recorded;
      } catch (const std::exception & e) {
        ++counts_.failed;
        if (counts_.error.empty()) {counts_.error = e.what();}
      }
    }
  }
  void on_sample_lost(fdds::DataReader *, const fdds::SampleLostStatus & s) override
  {
    std::lock_guard<std::mutex> lock(owner_.mutex_);
    counts_.lost += static_cast<std::uint64_t>(s.total_count_change);
  }

  TopicCounts counts_;   // under the owner's mutex

private:
  BagRecorder & owner_;
  Sample sample_;
  std::vector<std::uint8_t> bytes_;
};

BagRecorder::BagRecorder(DdsParticipant & dds, rosbag2::BagWriter & writer,
  const std::vector<std::pair<std::string, std::string>> & topics, const TopicQos & qos)
: writer_(writer)
{
  for (const auto & [name, type] : topics) {
    auto support = message_type(type);
    if (!support) {throw fabl_core::ConfigError("topic " + name + ": type " + type + " is not known here");}
    rosbag2::TopicInfo info;
    info.name = name;
    info.type = type;
    info.message_definition = fabl_idl::ros2msg_definition(type);
    writer_.add_topic(info);
    listeners_.push_back(std::make_unique<TopicListener>(*this, name, support));
  }
  for (std::size_t i = 0; i < topics.size(); ++i) {
    dds.reader(topics[i].first, message_type(topics[i].second), qos, listeners_[i].get());
  }
}

BagRecorder::~BagRecorder() = default;

std::uint64_t BagRecorder::recorded() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  std::uint64_t n = 0;
  for (const auto & l : listeners_) {n += l->counts_.recorded;}
  return n;
}

std::vector<BagRecorder::TopicCounts> BagRecorder::counts() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<TopicCounts> out;
  for (const auto & l : listeners_) {out.push_back(l->counts_);}
  return out;
}

}  // namespace fabl_dds_node
