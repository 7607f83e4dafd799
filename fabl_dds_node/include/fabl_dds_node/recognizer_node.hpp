#pragma once
/// @file recognizer_node.hpp
/// The DDS participant: skeletons in, the behaviour of every tracked person out, statistics beside.
/// Fast DDS's listener only takes samples; a worker of the node's own recognises and publishes.

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "fabl_core/model/fabl_model.hpp"
#include "fabl_core/streaming/streaming_recognizer.hpp"
#include "fabl_dds_node/counted_decoding.hpp"
#include "fabl_dds_node/dds_participant.hpp"
#include "fabl_dds_node/input_counters.hpp"
#include "fabl_dds_node/rviz_markers.hpp"
#include "fabl_dds_node/tracker_input.hpp"
#include "fabl_dds_node/node_config.hpp"
#include "fabl_dds_node/participant_setup.hpp"
#include "fabl_idl/msg/Behavior.h"
#include "fabl_idl/msg/RecognizerStatistics.h"
#include "fabl_idl/msg/SkeletonArray.h"

namespace fabl_dds_node
{

class RecognizerNode
{
public:
  using Log = std::function<void(const std::string & line)>;

  /// Creates the participant, topics, reader and writers, and the worker (processing_thread: worker).
  /// @throws fabl_core::FablError when an entity cannot be created or the config is invalid.
  RecognizerNode(
    const NodeConfig & config, std::shared_ptr<const fabl_core::FablModel> model,
    const ParticipantOptions & participant, Log log = nullptr);
  /// stop(), then deletes the writers and the participant.
  ~RecognizerNode();
  RecognizerNode(const RecognizerNode &) = delete;
  RecognizerNode & operator=(const RecognizerNode &) = delete;

  /// Housekeeping from the owner's loop: forgets persons past the timeout (also when no frames arrive at
  /// all), publishes statistics when they are due. Thread-safe; nothing is written under the node's lock.
  void tick();

  /// Stops taking samples (the reader is deleted), lets the worker finish what is queued and joins it:
  /// every sample taken is processed and counted, and counters() is final. Idempotent; not concurrent
  /// with tick().
  void stop();

  /// A consumer in this process (ROS 2's intra-process communication, by hand): @p sink receives every
  /// behaviour this node publishes, on the thread that processed its skeleton (the worker, or Fast DDS's
  /// receive thread with processing_thread: listener) and before the DDS write, so that it costs a function
  /// call rather than a reliable DDS delivery (on this 2-vCPU VM about a dozen system calls inside Fast
  /// DDS's reliable reader). The behaviours are still published, also when the sink throws (reported in the
  /// log, not passed on). The sink is called outside the node's lock (it may call counters()), but one call
  /// at a time. An empty sink removes it; remove it (or destroy this node) before what it calls goes away.
  using BehaviorSink = std::function<void(const fabl_idl::msg::Behavior & behavior)>;
  void set_behavior_sink(BehaviorSink sink);
  InputCounters counters() const;
  std::size_t person_count() const;
  /// Messages taken and not yet done with by the worker (the one it is on included); 0 with
  /// `processing_thread: listener`.
  std::size_t queued() const;
  /// Readers of the behaviours topic this node's writer has matched (rclcpp's get_subscription_count()).
  /// Matching is learnt by each side on its own: a peer that sees the node's writer may not be seen by it
  /// yet, and what a volatile writer publishes before that does not reach the peer.
  std::size_t behavior_subscription_count() const;

  /// Recognises with @p model from now on, without losing anyone: every tracked person keeps its window and
  /// the next decision is the new model's (StreamingRecognizer::replace_model). tick() calls it itself
  /// when the model file changes (model_check_period). @throws fabl_core::ConfigError for a model of
  /// another layout; the running model stays then.
  void reload_model(std::shared_ptr<const fabl_core::FablModel> model);

private:
  class SkeletonListener;
  /// What processing one message produced, published and logged after the node's lock is released.
  struct Outbox
  {
    std::vector<fabl_idl::msg::Behavior> behaviors;   // reused: the hot path does not allocate
    std::size_t size{0};
    visualization_msgs::msg::MarkerArray markers;     // for RViz (publish_markers)
    std::vector<std::string> lines;
  };

  void take_samples(eprosima::fastdds::dds::DataReader & reader);
  void check_model_file();
  /// Takes one sample of the input's type and converts it into @p slot (tracker inputs); what could not
  /// become a skeleton goes to input_drops_.
  eprosima::fastrtps::types::ReturnCode_t take_one(eprosima::fastdds::dds::DataReader & reader,
    fabl_idl::msg::SkeletonArray & slot, eprosima::fastdds::dds::SampleInfo & info);
  void account_input_drops();
  void take_into_queue(eprosima::fastdds::dds::DataReader & reader);
  void account_undecodable();
  void run_worker();
  void process(const fabl_idl::msg::SkeletonArray & frame, Outbox & out);
  void publish(Outbox & out);
  void drop(DropReason reason, const std::string & what, double now, std::vector<std::string> & lines,
    std::uint64_t n = 1);
  void log_decision(const fabl_core::Decision & d, std::vector<std::string> & lines);
  void call_sink(const fabl_idl::msg::Behavior & behavior);
  void count_lost(std::uint64_t n);
  double steady_now() const;

  NodeConfig config_;
  std::shared_ptr<const fabl_core::FablModel> model_;
  Log log_;
  const bool use_worker_;

  // The recognition state, under state_mutex_: the processing thread vs tick() and the getters.
  mutable std::mutex state_mutex_;
  fabl_core::StreamingRecognizer recognizer_;
  InputCounters counters_;
  WarningLimiter warnings_;
  fabl_core::Decision decision_;              // reused: the hot path does not allocate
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
  // The model file as last seen (tick() thread only): its time and size, and whether a change waits to be
  // seen unchanged once more before it is loaded.
  struct ModelFileState
  {
    std::int64_t time{0};
    std::uintmax_t size{0};
    bool operator!=(const ModelFileState & o) const {return time != o.time || size != o.size;}
  };
  ModelFileState model_file_;
  bool model_file_known_{false}, model_file_pending_{false};
  double next_model_check_{0.0};
  std::chrono::steady_clock::time_point start_{std::chrono::steady_clock::now()};

  std::mutex sink_mutex_;
  BehaviorSink sink_;
  std::uint64_t sink_failures_{0};

  Eigen::MatrixXd joint_importance_;   // the model's, for the RViz markers
  MarkerStyle marker_style_;
  eprosima::fastdds::dds::DataWriter * markers_writer_{nullptr};

  // The input (listener thread only): its kind, the tracker's message and what of it was dropped.
  InputKind input_kind_{InputKind::skeletons};
  visualization_msgs::msg::MarkerArray input_markers_;
  tf2_msgs::msg::TFMessage input_tf_;
  OpenniTfAssembler tf_assembler_;
  std::vector<InputDrop> input_drops_;
  // A tracker's layout and its mapping onto the model's (empty when the input is in the model's layout).
  std::string tracker_layout_;
  int tracker_joints_{0};
  std::vector<std::vector<int>> tracker_mapping_;
  Eigen::VectorXd mapped_;   // under state_mutex_

  /// Decoding failures of the skeleton type (counted_decoding.hpp), taken into the counters after each take.
  std::shared_ptr<DecodeFailures> undecodable_{std::make_shared<DecodeFailures>(0)};

  // processing_thread: listener. Processing and publishing under one lock, on Fast DDS's thread.
  std::mutex listener_mutex_;
  fabl_idl::msg::SkeletonArray listener_msg_;
  Outbox listener_out_;

  // processing_thread: worker. A ring of input_queue_depth messages, taken into in place by the listener
  // (their buffers reused) and processed in order by the worker; head_ and count_ under queue_mutex_.
  mutable std::mutex queue_mutex_;
  std::condition_variable queue_ready_;
  std::vector<fabl_idl::msg::SkeletonArray> ring_;
  std::size_t head_{0}, count_{0};
  bool stopping_{false};
  fabl_idl::msg::SkeletonArray overflow_msg_;   // a message taken while the ring is full, to be counted
  Outbox worker_out_;
  std::thread worker_;

  std::unique_ptr<SkeletonListener> listener_;
  std::unique_ptr<DdsParticipant> dds_;       // last: its entities go first
  eprosima::fastdds::dds::DataWriter * behavior_writer_{nullptr};
  eprosima::fastdds::dds::DataWriter * statistics_writer_{nullptr};
};

}  // namespace fabl_dds_node
