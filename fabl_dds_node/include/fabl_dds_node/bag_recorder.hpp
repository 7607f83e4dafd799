#pragma once
/// @file bag_recorder.hpp
/// fabl_record's recording: DDS topics into a rosbag2 bag, every sample stamped with its receive time (as
/// ros2 bag record does).

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "fabl_dds_node/dds_participant.hpp"
#include "fabl_dds_node/message_types.hpp"
#include "fabl_dds_node/rosbag2/bag_writer.hpp"

namespace fabl_dds_node
{

class BagRecorder
{
public:
  struct TopicCounts
  {
    std::string topic;
    std::uint64_t recorded{0}, lost{0}, failed{0};
    std::string error;   ///< the first write error, if any
  };

  /// Declares every (topic, type) in @p writer and subscribes to it in @p dds with @p qos.
  /// @throws fabl_core::ConfigError for a type not known here (message_types.hpp).
  BagRecorder(DdsParticipant & dds, rosbag2::BagWriter & writer,
    const std::vector<std::pair<std::string, std::string>> & topics, const TopicQos & qos);
  ~BagRecorder();

  std::uint64_t recorded() const;
  std::vector<TopicCounts> counts() const;

private:
  class TopicListener;
  rosbag2::BagWriter & writer_;
  mutable std::mutex mutex_;   // the writer's
  std::vector<std::unique_ptr<TopicListener>> listeners_;
};

}  // namespace fabl_dds_node
