#pragma once
/// @file recognizer_node.hpp
/// The DDS participant: skeletons in, the behaviour of every tracked person out, statistics beside.

#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "fabl_core/model/fabl_model.hpp"
#include "fabl_core/streaming/streaming_recognizer.hpp"
#include "fabl_dds_node/input_counters.hpp"
#include "fabl_dds_node/node_config.hpp"
#include "fabl_dds_node/participant_setup.hpp"
#include "fabl_dds_node/ros_graph.hpp"
#include "fabl_idl/msg/Behavior.h"
#include "fabl_idl/msg/RecognizerStatistics.h"
#include "fabl_idl/msg/SkeletonArray.h"

namespace fabl_dds_node
{

class RecognizerNode : public eprosima::fastdds::dds::DataReaderListener
{
public:
  using Log = std::function<void(const std::string & line)>;

  /// Creates the participant, topics, reader and writers.
  /// @throws fabl_core::FablError when an entity cannot be created or the config is invalid.
  RecognizerNode(
    const NodeConfig & config, std::shared_ptr<const fabl_core::FablModel> model,
    const ParticipantOptions & participant, Log log = nullptr);
  /// Deletes every entity (Fast DDS's delete_contained_entities) and the participant.
  ~RecognizerNode() override;
  RecognizerNode(const RecognizerNode &) = delete;
  RecognizerNode & operator=(const RecognizerNode &) = delete;

  /// Housekeeping from the owner's loop: forgets persons past the timeout (also when no frames arrive at
  /// all), publishes statistics when they are due.
  void tick();

  /// A consumer in this process (ROS 2's intra-process communication, by hand): @p sink receives every
  /// behaviour this node publishes, on the thread that received its skeleton and before the DDS write, so
  /// that it costs a function call rather than a reliable DDS delivery (on this 2-vCPU VM about a dozen
  /// system calls inside Fast DDS's reliable reader). The behaviours are still published, also when the
  /// sink throws (reported in the log, not passed on). The sink runs under the node's lock: it must not call
  /// back into this node. An empty sink removes it; remove it (or destroy this node) before what it calls
  /// goes away.
  using BehaviorSink = std::function<void(const fabl_idl::msg::Behavior & behavior)>;
  void set_behavior_sink(BehaviorSink sink);
  InputCounters counters() const;
  std::size_t person_count() const;

private:
  void on_data_available(eprosima::fastdds::dds::DataReader * reader) override;
  void handle(const fabl_idl::msg::SkeletonArray & frame);
  void drop(DropReason reason, std::uint32_t person, double now);
  void publish_statistics(double stamp);
  void log_decision(const fabl_core::Decision & d);
  void call_sink();
  double steady_now() const;

  NodeConfig config_;
  std::shared_ptr<const fabl_core::FablModel> model_;
  Log log_;
  BehaviorSink sink_;
  std::uint64_t sink_failures_{0};
  fabl_core::StreamingRecognizer recognizer_;
  InputCounters counters_;
  WarningLimiter warnings_;
  fabl_core::Decision decision_;              // reused: the hot path does not allocate
  fabl_idl::msg::Behavior behavior_msg_;
  fabl_idl::msg::SkeletonArray frame_msg_;
  std::unordered_map<std::uint32_t, int> last_logged_;   // person -> class index last printed
  /// Each tracked person's own clock: the offset of its stamps from the receive clock (set by its first
  /// frame) and when its last frame was accepted, on the receive clock, which time-outs run on.
  struct PersonClock
  {
    double stamp_minus_receive{0.0};
    double last_accepted{0.0};
  };
  std::unordered_map<std::uint32_t, PersonClock> clocks_;
  double next_statistics_{0.0};
  std::chrono::steady_clock::time_point start_{std::chrono::steady_clock::now()};
  mutable std::mutex mutex_;                  // DDS listener thread vs the owner's tick()

  eprosima::fastdds::dds::DomainParticipant * participant_{nullptr};
  eprosima::fastdds::dds::DataReader * reader_{nullptr};
  eprosima::fastdds::dds::DataWriter * behavior_writer_{nullptr};
  eprosima::fastdds::dds::DataWriter * statistics_writer_{nullptr};
  std::unique_ptr<RosGraphNode> graph_;       // this node on the ROS 2 graph
};

}  // namespace fabl_dds_node
