#pragma once
// The fixture of the node's in-process tests: a test participant (Peer) publishes skeletons and reads
// behaviours and statistics of a RecognizerNode. All traffic on 127.0.0.1, a domain of its own per test;
// waits are for matches and messages, never sleeps.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "fabl_core/testing/synthetic_data.hpp"
#include "fabl_core/learning/training.hpp"
#include "fabl_dds_node/conversions.hpp"
#include "fabl_dds_node/dds_participant.hpp"
#include "fabl_dds_node/recognizer_node.hpp"
#include "fabl_dds_node/testing/inbox.hpp"
#include "fabl_idl/msg/BehaviorPubSubTypes.h"
#include "fabl_idl/msg/RecognizerStatisticsPubSubTypes.h"
#include "fabl_idl/msg/SkeletonArrayPubSubTypes.h"
#include "fabl_dds_node/testing/test_domain.hpp"

namespace recognizer_node_test
{

namespace dds = eprosima::fastdds::dds;
using namespace std::chrono_literals;

constexpr auto kMatchTimeout = 10s;
constexpr auto kMessageTimeout = 10s;

inline std::shared_ptr<const fabl_core::FablModel> model()
{
  static const auto m = std::make_shared<const fabl_core::FablModel>(fabl_core::testing::synthetic_model());
  return m;
}

inline int next_domain()
{
  return fabl_dds_node::testing::reserve_test_domain();
}

template<typename Msg>
using Inbox = fabl_dds_node::testing::Inbox<Msg>;

/// The other side of the node: a tracker and a consumer in one participant.
class Peer
{
public:
  explicit Peer(const fabl_dds_node::ParticipantOptions & o) : dds_(o, "test peer", fabl_dds_node::DdsParticipant::Graph::hidden)
  {
    using fabl_dds_node::type_support;
    const fabl_dds_node::TopicQos reliable{"reliable", "volatile", 1000};
    writer_ = &dds_.writer("/fabl/skeletons", type_support<fabl_idl::msg::SkeletonArrayPubSubType>(), reliable);
    behaviors_reader_ = &dds_.reader("/fabl/behaviors", type_support<fabl_idl::msg::BehaviorPubSubType>(), reliable, &behaviors);
    statistics_reader_ = &dds_.reader("/fabl/statistics", type_support<fabl_idl::msg::RecognizerStatisticsPubSubType>(),
        reliable, &statistics);
  }

  bool wait_for_node()
  {
    const auto deadline = std::chrono::steady_clock::now() + kMatchTimeout;
    dds::PublicationMatchedStatus pub;
    dds::SubscriptionMatchedStatus sub;
    while (std::chrono::steady_clock::now() < deadline) {
      writer_->get_publication_matched_status(pub);
      behaviors_reader_->get_subscription_matched_status(sub);
      if (pub.current_count > 0 && sub.current_count > 0) {return true;}
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }

  void send(fabl_idl::msg::SkeletonArray & m) {writer_->write(&m);}

  Inbox<fabl_idl::msg::Behavior> behaviors;
  Inbox<fabl_idl::msg::RecognizerStatistics> statistics;

  fabl_dds_node::DdsParticipant & dds() {return dds_;}

private:
  fabl_dds_node::DdsParticipant dds_;
  dds::DataWriter * writer_{nullptr};
  dds::DataReader * behaviors_reader_{nullptr};
  dds::DataReader * statistics_reader_{nullptr};
};

inline fabl_idl::msg::Skeleton skeleton(std::uint32_t person, double stamp, const Eigen::VectorXd & x, const std::string & layout)
{
  fabl_idl::msg::Skeleton s;
  s.person_id(person);
  s.header().stamp(fabl_dds_node::to_time(stamp));
  s.header().frame_id("camera");
  s.layout(layout);
  s.positions().assign(x.data(), x.data() + x.size());
  return s;
}

class RecognizerNodeTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    options_.domain_id = next_domain();
    options_.localhost_only = true;
    config_.model = "in-memory";
    config_.streaming.window_frames = 20;
    config_.skeleton_qos = {"reliable", "volatile", 1000};   // deterministic delivery for the test
    config_.behavior_qos = {"reliable", "volatile", 1000};   // a burst of behaviours, none replaced unsent
    // The tests write whole recordings at once: a worker slowed by a loaded machine must not drop any
    // of them as queue_full (CI met it, a test of its own covers that drop).
    config_.input_queue_depth = 4096;
    config_.statistics_period = 0.05;
    config_.warning_period = 100.0;
    node_ = std::make_unique<fabl_dds_node::RecognizerNode>(config_, model(), options_,
        [this](const std::string & line) {std::lock_guard<std::mutex> l(log_mutex_); log_.push_back(line);});
    peer_ = std::make_unique<Peer>(options_);
    ASSERT_TRUE(matched()) << "node and peer did not match";
  }

  /// The peer has matched the node's reader and writer, and the node's writer the peer's reader (each side
  /// learns of the other on its own; behaviours published before the second would not reach the peer).
  bool matched()
  {
    if (!peer_->wait_for_node()) {return false;}
    const auto deadline = std::chrono::steady_clock::now() + kMatchTimeout;
    while (node_->behavior_subscription_count() == 0) {
      if (std::chrono::steady_clock::now() > deadline) {return false;}
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }

  /// Sends frames of @p label's motion for each person in @p persons, all persons in one message per frame.
  void stream(const std::vector<std::pair<std::uint32_t, int>> & persons, int subject, double t0 = 100.0)
  {
    std::vector<fabl_core::SkeletonSequence> seqs;
    for (const auto & p : persons) {seqs.push_back(fabl_core::testing::synthetic_skeleton(p.second, subject, 3));}
    for (int t = 0; t < seqs.front().frames(); ++t) {
      fabl_idl::msg::SkeletonArray m;
      for (std::size_t i = 0; i < persons.size(); ++i) {
        m.skeletons().push_back(skeleton(persons[i].first, t0 + t / 30.0, seqs[i].positions.row(t).transpose(), "three_joints"));
      }
      peer_->send(m);
    }
  }

  /// Ticks the node until @p done holds for the statistics received, or the timeout.
  bool tick_until(const std::function<bool()> & done, std::chrono::seconds timeout = kMessageTimeout)
  {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      node_->tick();
      if (done()) {return true;}
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }

  fabl_dds_node::ParticipantOptions options_;
  fabl_dds_node::NodeConfig config_;
  std::unique_ptr<fabl_dds_node::RecognizerNode> node_;
  std::unique_ptr<Peer> peer_;
  std::mutex log_mutex_;
  std::vector<std::string> log_;
};

}  // namespace recognizer_node_test
