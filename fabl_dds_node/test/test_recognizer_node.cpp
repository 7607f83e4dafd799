// fabl_dds_node in-process: a test participant publishes skeletons and reads behaviours and statistics.
// All traffic on 127.0.0.1, a domain of its own per test; waits are for matches and messages, never sleeps.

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
#include "fabl_dds_node/recognizer_node.hpp"
#include "fabl_dds_node/testing/inbox.hpp"
#include "fabl_idl/msg/BehaviorPubSubTypes.h"
#include "fabl_idl/msg/RecognizerStatisticsPubSubTypes.h"
#include "fabl_idl/msg/SkeletonArrayPubSubTypes.h"

namespace
{

namespace dds = eprosima::fastdds::dds;
using namespace std::chrono_literals;

constexpr auto kMatchTimeout = 10s;
constexpr auto kMessageTimeout = 10s;

std::shared_ptr<const fabl_core::FablModel> model()
{
  static const auto m = std::make_shared<const fabl_core::FablModel>(fabl_core::testing::synthetic_model());
  return m;
}

int next_domain()
{
  static std::atomic<int> d{120 + static_cast<int>(::getpid() % 50)};
  return d++;
}

template<typename Msg>
using Inbox = fabl_dds_node::testing::Inbox<Msg>;

/// The other side of the node: a tracker and a consumer in one participant.
class Peer
{
public:
  explicit Peer(const fabl_dds_node::ParticipantOptions & o)
  {
    participant_ = fabl_dds_node::create_participant(o);
    dds::TypeSupport sk(new fabl_idl::msg::SkeletonArrayPubSubType()), be(new fabl_idl::msg::BehaviorPubSubType()),
    st(new fabl_idl::msg::RecognizerStatisticsPubSubType());
    sk.register_type(participant_);
    be.register_type(participant_);
    st.register_type(participant_);
    auto * pub = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    auto * sub = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    const fabl_dds_node::TopicQos reliable{"reliable", "volatile", 1000};
    writer_ = pub->create_datawriter(
      participant_->create_topic("rt/fabl/skeletons", sk.get_type_name(), dds::TOPIC_QOS_DEFAULT),
      fabl_dds_node::writer_qos(*pub, reliable));
    behaviors_reader_ = sub->create_datareader(
      participant_->create_topic("rt/fabl/behaviors", be.get_type_name(), dds::TOPIC_QOS_DEFAULT),
      fabl_dds_node::reader_qos(*sub, reliable), &behaviors);
    statistics_reader_ = sub->create_datareader(
      participant_->create_topic("rt/fabl/statistics", st.get_type_name(), dds::TOPIC_QOS_DEFAULT),
      fabl_dds_node::reader_qos(*sub, reliable), &statistics);
  }
  ~Peer()
  {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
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

private:
  dds::DomainParticipant * participant_{nullptr};
  dds::DataWriter * writer_{nullptr};
  dds::DataReader * behaviors_reader_{nullptr};
  dds::DataReader * statistics_reader_{nullptr};
};

fabl_idl::msg::Skeleton skeleton(std::uint32_t person, double stamp, const Eigen::VectorXd & x, const std::string & layout)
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
    config_.statistics_period = 0.05;
    config_.warning_period = 100.0;
    node_ = std::make_unique<fabl_dds_node::RecognizerNode>(config_, model(), options_,
        [this](const std::string & line) {std::lock_guard<std::mutex> l(log_mutex_); log_.push_back(line);});
    peer_ = std::make_unique<Peer>(options_);
    ASSERT_TRUE(peer_->wait_for_node()) << "node and peer did not match";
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

TEST_F(RecognizerNodeTest, known_sequence_in_expected_behaviour_out)
{
  stream({{5, 2}}, 3);
  const int frames = fabl_core::testing::synthetic_skeleton(2, 3, 3).frames();
  // One decision per frame once the 20-frame window is full.
  const std::size_t expected = static_cast<std::size_t>(frames - 20 + 1);
  ASSERT_TRUE(peer_->behaviors.wait_for([&](const auto & m) {return m.size() >= expected;}, kMessageTimeout))
    << peer_->behaviors.messages().size() << " behaviours";
  const auto last = peer_->behaviors.messages().back();
  EXPECT_EQ(last.person_id(), 5u);
  EXPECT_EQ(last.label(), "foot swing");
  EXPECT_EQ(last.class_index(), 2);
  EXPECT_EQ(last.frames(), 20u);
  EXPECT_EQ(last.scores().size(), 3u);
  EXPECT_EQ(last.header().frame_id(), "camera");
  const auto c = node_->counters();
  EXPECT_EQ(c.received, static_cast<std::uint64_t>(frames));
  EXPECT_EQ(c.accepted, static_cast<std::uint64_t>(frames));
  EXPECT_EQ(c.published, expected);
}

TEST_F(RecognizerNodeTest, behavior_sink_sees_what_is_published)
{
  // A consumer in the node's process gets every behaviour by a call, the DDS peer the same ones.
  std::mutex m;
  std::vector<fabl_idl::msg::Behavior> sunk;
  node_->set_behavior_sink([&](const fabl_idl::msg::Behavior & b) {
      std::lock_guard<std::mutex> l(m);
      sunk.push_back(b);
    });
  stream({{5, 2}}, 3);
  const int frames = fabl_core::testing::synthetic_skeleton(2, 3, 3).frames();
  const std::size_t expected = static_cast<std::size_t>(frames - 20 + 1);
  ASSERT_TRUE(peer_->behaviors.wait_for_count(expected, kMessageTimeout));
  node_->set_behavior_sink(nullptr);   // what it calls goes away at the end of this test
  const auto published = peer_->behaviors.messages();
  std::lock_guard<std::mutex> l(m);
  ASSERT_EQ(sunk.size(), published.size());
  for (std::size_t i = 0; i < sunk.size(); ++i) {
    EXPECT_EQ(sunk[i].label(), published[i].label()) << i;
    EXPECT_EQ(sunk[i].scores(), published[i].scores()) << i;
    EXPECT_EQ(sunk[i].header().stamp().nanosec(), published[i].header().stamp().nanosec()) << i;
  }
  EXPECT_EQ(sunk.back().label(), "foot swing");
}

TEST_F(RecognizerNodeTest, failing_behavior_sink_is_reported_and_publishing_goes_on)
{
  std::atomic<int> calls{0};
  node_->set_behavior_sink([&](const fabl_idl::msg::Behavior &) {
      ++calls;
      throw std::runtime_error("consumer broke");
    });
  stream({{5, 2}}, 3);
  const int frames = fabl_core::testing::synthetic_skeleton(2, 3, 3).frames();
  const std::size_t expected = static_cast<std::size_t>(frames - 20 + 1);
  ASSERT_TRUE(peer_->behaviors.wait_for_count(expected, kMessageTimeout));
  node_->set_behavior_sink(nullptr);
  EXPECT_EQ(calls.load(), static_cast<int>(expected));
  EXPECT_EQ(node_->counters().published, expected);
  std::lock_guard<std::mutex> l(log_mutex_);
  int reports = 0;
  for (const auto & line : log_) {
    if (line.find("behaviour sink failed") != std::string::npos) {
      ++reports;
      EXPECT_NE(line.find("consumer broke"), std::string::npos) << line;
    }
  }
  // Rate-limited: the 1st, 2nd, 4th, 8th ... failure.
  int powers = 0;
  for (std::size_t n = 1; n <= expected; n *= 2) {++powers;}
  EXPECT_EQ(reports, powers);
}

TEST_F(RecognizerNodeTest, bad_input_is_counted_dropped_and_reported)
{
  const Eigen::VectorXd good = fabl_core::testing::synthetic_skeleton(0, 1, 1).positions.row(0).transpose();
  Eigen::VectorXd nan = good;
  nan(3) = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd inf = good;
  inf(0) = std::numeric_limits<double>::infinity();
  fabl_idl::msg::SkeletonArray m;
  m.skeletons().push_back(skeleton(1, 10.0, good, "three_joints"));              // accepted
  m.skeletons().push_back(skeleton(1, 10.0, good, "three_joints"));              // duplicate
  m.skeletons().push_back(skeleton(1, 9.0, good, "three_joints"));               // backwards
  m.skeletons().push_back(skeleton(2, 10.0, nan, "three_joints"));               // NaN
  m.skeletons().push_back(skeleton(2, 10.0, inf, "three_joints"));               // infinite
  m.skeletons().push_back(skeleton(3, 10.0, good.head(6), "three_joints"));      // wrong joint count
  m.skeletons().push_back(skeleton(4, 10.0, good, "kinect_v1_20"));              // unknown layout
  peer_->send(m);
  using fabl_dds_node::DropReason;
  ASSERT_TRUE(tick_until([&] {return node_->counters().received == 7;}));
  const auto c = node_->counters();
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(c.dropped[static_cast<int>(DropReason::duplicate)], 1u);
  EXPECT_EQ(c.dropped[static_cast<int>(DropReason::timestamp_backwards)], 1u);
  EXPECT_EQ(c.dropped[static_cast<int>(DropReason::non_finite)], 2u);
  EXPECT_EQ(c.dropped[static_cast<int>(DropReason::wrong_joint_count)], 1u);
  EXPECT_EQ(c.dropped[static_cast<int>(DropReason::unknown_layout)], 1u);
  // Published as statistics...
  ASSERT_TRUE(tick_until([&] {
      return peer_->statistics.wait_for([](const auto & s) {return !s.empty() && s.back().dropped_non_finite() == 2;}, 0s);
    }));
  const auto s = peer_->statistics.messages().back();
  EXPECT_EQ(s.skeletons_received(), 7u);
  EXPECT_EQ(s.dropped_unknown_layout(), 1u);
  EXPECT_EQ(s.class_names().size(), 3u);
  // ... and warned about once per reason (rate-limited), naming topic and person.
  {
    std::lock_guard<std::mutex> l(log_mutex_);
    std::vector<std::string> warnings;
    for (const auto & line : log_) {
      if (line.find("warning") != std::string::npos) {warnings.push_back(line);}
    }
    ASSERT_EQ(warnings.size(), 5u);   // five reasons, each warned once within warning_period
    EXPECT_NE(warnings.front().find("/fabl/skeletons"), std::string::npos) << warnings.front();
    EXPECT_NE(warnings.front().find("person 1"), std::string::npos) << warnings.front();
  }
  // The node still works: a good frame of person 1 later is accepted.
  fabl_idl::msg::SkeletonArray later;
  later.skeletons().push_back(skeleton(1, 10.1, good, "three_joints"));
  peer_->send(later);
  EXPECT_TRUE(tick_until([&] {return node_->counters().accepted == 2;}));
}

TEST_F(RecognizerNodeTest, person_times_out_without_frames)
{
  // Stamps near the steady clock's mapping: the node maps its clock onto the newest stamp.
  const Eigen::VectorXd x = fabl_core::testing::synthetic_skeleton(0, 1, 1).positions.row(0).transpose();
  fabl_idl::msg::SkeletonArray m;
  m.skeletons().push_back(skeleton(9, 50.0, x, "three_joints"));
  peer_->send(m);
  ASSERT_TRUE(tick_until([&] {return node_->person_count() == 1;}));
  // person_timeout is 1 s: within a few seconds of silence the person is gone.
  ASSERT_TRUE(tick_until([&] {return node_->person_count() == 0;}, 5s));
  EXPECT_EQ(node_->counters().timed_out, 1u);
}

TEST_F(RecognizerNodeTest, two_persons_interleaved_are_recognised_separately)
{
  stream({{1, 0}, {2, 1}}, 4);
  const int frames = fabl_core::testing::synthetic_skeleton(0, 4, 3).frames();
  const std::size_t per_person = static_cast<std::size_t>(frames - 20 + 1);
  ASSERT_TRUE(peer_->behaviors.wait_for([&](const auto & m) {return m.size() >= 2 * per_person;}, kMessageTimeout));
  std::map<std::uint32_t, std::string> last;
  for (const auto & b : peer_->behaviors.messages()) {last[b.person_id()] = b.label();}
  EXPECT_EQ(last[1], "hand up-down");
  EXPECT_EQ(last[2], "hand sideways");
}

}  // namespace
