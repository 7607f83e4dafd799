// The node on each tracker input gives the same decisions as on SkeletonArray for the same recording, and
// its RViz markers decode with the right ids, lifetimes and labels.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <functional>
#include <set>
#include <chrono>
#include <mutex>
#include <thread>

#include "fabl_core/model/model_io.hpp"
#include "fabl_core/testing/synthetic_data.hpp"
#include "fabl_idl/message_definitions.hpp"
#include "fabl_dds_node/bag_recorder.hpp"
#include "fabl_dds_node/bag_skeletons.hpp"
#include "fabl_dds_node/dds_participant.hpp"
#include "fabl_dds_node/rosbag2/bag_reader.hpp"
#include "fabl_dds_node/recognizer_node.hpp"
#include "fabl_dds_node/testing/inbox.hpp"
#include "fabl_idl/msg/SkeletonArrayPubSubTypes.h"
#include "tf2_msgs/msg/TFMessagePubSubTypes.h"
#include "tracker_recordings.hpp"
#include "visualization_msgs/msg/MarkerArrayPubSubTypes.h"
#include "fabl_dds_node/testing/test_domain.hpp"

namespace
{

using namespace std::chrono_literals;
using fabl_dds_node::InputKind;

int next_domain()
{
  return fabl_dds_node::testing::reserve_test_domain();
}

struct Decision
{
  std::uint32_t person;
  std::int32_t sec;
  std::uint32_t nanosec;
  std::string label;
  std::vector<double> scores;
  bool operator==(const Decision & o) const
  {
    return person == o.person && sec == o.sec && nanosec == o.nanosec && label == o.label && scores == o.scores;
  }
};

class TrackerNodeTest : public ::testing::Test
{
public:
  void start(InputKind input)
  {
    options_.domain_id = next_domain();
    options_.localhost_only = true;
    config_.model = "in-memory";
    config_.input = fabl_dds_node::to_string(input);
    config_.skeleton_qos = {"reliable", "volatile", 1000};
    config_.behavior_qos = {"reliable", "volatile", 1000};
    config_.streaming.window_frames = 30;
    config_.input_queue_depth = 8192;   // the whole recording at once, none dropped
    config_.warning_period = 100.0;
    node_ = std::make_unique<fabl_dds_node::RecognizerNode>(config_, tracker_test::openni_model(), options_,
        [](const std::string &) {});
    node_->set_behavior_sink([this](const fabl_idl::msg::Behavior & b) {
        std::lock_guard<std::mutex> l(mutex_);
        decisions_.push_back({b.person_id(), b.header().stamp().sec(), b.header().stamp().nanosec(), b.label(),
            std::vector<double>(b.scores().begin(), b.scores().end())});
      });
    peer_ = std::make_unique<fabl_dds_node::DdsParticipant>(options_, "tracker", fabl_dds_node::DdsParticipant::Graph::hidden);
    const fabl_dds_node::TopicQos reliable{"reliable", "volatile", 1000};
    using fabl_dds_node::type_support;
    const auto topic = config_.effective_input_topic();
    if (input == InputKind::skeletons) {
      writer_ = &peer_->writer(topic, type_support<fabl_idl::msg::SkeletonArrayPubSubType>(), reliable);
    } else if (input == InputKind::azure_kinect_markers) {
      writer_ = &peer_->writer(topic, type_support<visualization_msgs::msg::MarkerArrayPubSubType>(), reliable);
    } else {
      writer_ = &peer_->writer(topic, type_support<tf2_msgs::msg::TFMessagePubSubType>(), reliable);
    }
    markers_reader_ = &peer_->reader("/fabl/markers", type_support<visualization_msgs::msg::MarkerArrayPubSubType>(),
        reliable, &markers_);
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    eprosima::fastdds::dds::PublicationMatchedStatus pub;
    eprosima::fastdds::dds::SubscriptionMatchedStatus sub;
    do {
      writer_->get_publication_matched_status(pub);
      markers_reader_->get_subscription_matched_status(sub);
      if (pub.current_count > 0 && sub.current_count > 0) {return;}
      std::this_thread::sleep_for(10ms);
    } while (std::chrono::steady_clock::now() < deadline);
    FAIL() << "the tracker and the node did not match";
  }

  /// Streams the recording as two persons (ids 5 and 8, the second a mirror-free copy shifted in space).
  std::vector<Decision> run(InputKind input)
  {
    start(input);
    const auto rec = tracker_test::recording();
    for (int t = 0; t < rec.frames(); ++t) {
      for (std::uint32_t person : {5u, 8u}) {
        if (input == InputKind::skeletons) {
          auto m = tracker_test::as_skeletons(rec, t, person);
          writer_->write(&m);
        } else if (input == InputKind::azure_kinect_markers) {
          auto m = tracker_test::as_markers(rec, t, person);
          writer_->write(&m);
        } else {
          for (auto & m : tracker_test::as_tf(rec, t, person)) {writer_->write(&m);}
        }
      }
    }
    const auto expected = static_cast<std::uint64_t>(2 * rec.frames());
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while (node_->counters().accepted < expected && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(10ms);
    }
    node_->stop();
    EXPECT_EQ(node_->counters().accepted, expected) << node_->counters().summary();
    EXPECT_EQ(node_->counters().dropped_total(), 0u) << node_->counters().summary();
    std::lock_guard<std::mutex> l(mutex_);
    return decisions_;
  }

  void TearDown() override
  {
    if (node_) {node_->set_behavior_sink(nullptr);}
    node_.reset();
    peer_.reset();
  }

  fabl_dds_node::ParticipantOptions options_;
  fabl_dds_node::NodeConfig config_;
  std::unique_ptr<fabl_dds_node::RecognizerNode> node_;
  std::unique_ptr<fabl_dds_node::DdsParticipant> peer_;
  eprosima::fastdds::dds::DataWriter * writer_{nullptr};
  eprosima::fastdds::dds::DataReader * markers_reader_{nullptr};
  fabl_dds_node::testing::Inbox<visualization_msgs::msg::MarkerArray> markers_;
  std::mutex mutex_;
  std::vector<Decision> decisions_;
};

std::vector<Decision> reference_decisions()
{
  static const auto d = [] {
      struct Run : TrackerNodeTest {void TestBody() override {}};
      Run r;
      auto out = r.run(InputKind::skeletons);
      r.TearDown();
      return out;
    }();
  return d;
}

}  // namespace

TEST_F(TrackerNodeTest, azure_kinect_markers_give_the_decisions_of_skeleton_arrays)
{
  const auto reference = reference_decisions();
  ASSERT_GT(reference.size(), 100u);
  // Both gestures are recognised in the reference, so that equal decisions mean something.
  EXPECT_TRUE(std::any_of(reference.begin(), reference.end(), [](const Decision & d) {return d.label == "right_arm_up";}));
  EXPECT_TRUE(std::any_of(reference.begin(), reference.end(), [](const Decision & d) {return d.label == "left_pour";}));
  const auto markers = run(InputKind::azure_kinect_markers);
  EXPECT_TRUE(markers == reference) << markers.size() << " vs " << reference.size() << " decisions";
}

TEST_F(TrackerNodeTest, openni_tf_frames_give_the_decisions_of_skeleton_arrays)
{
  const auto reference = reference_decisions();
  const auto tf = run(InputKind::openni_tf);
  EXPECT_TRUE(tf == reference) << tf.size() << " vs " << reference.size() << " decisions";
}

TEST_F(TrackerNodeTest, rviz_markers_decode_with_person_ids_lifetimes_and_labels)
{
  config_.marker_lifetime = 0.75;
  const auto decisions = run(InputKind::skeletons);
  ASSERT_TRUE(markers_.wait_for([&](const auto & m) {return m.size() >= decisions.size();}, 10s))
    << markers_.messages().size() << " marker arrays for " << decisions.size() << " decisions";
  const auto arrays = markers_.messages();
  const auto model = tracker_test::openni_model();
  std::set<std::string> labels;
  for (const auto & a : arrays) {
    ASSERT_EQ(a.markers().size(), 3u);   // one person per message here
    const auto & bones = a.markers()[0], & joints = a.markers()[1], & label = a.markers()[2];
    EXPECT_EQ(bones.ns(), "fabl/skeleton");
    EXPECT_EQ(bones.type(), visualization_msgs::msg::Marker_Constants::LINE_LIST);
    EXPECT_EQ(bones.points().size(), 2u * 14u);   // 14 bones of 15 joints
    EXPECT_EQ(joints.ns(), "fabl/joints");
    EXPECT_EQ(joints.type(), visualization_msgs::msg::Marker_Constants::SPHERE_LIST);
    EXPECT_EQ(joints.points().size(), 15u);
    EXPECT_EQ(joints.colors().size(), 15u);
    EXPECT_EQ(label.ns(), "fabl/label");
    EXPECT_EQ(label.type(), visualization_msgs::msg::Marker_Constants::TEXT_VIEW_FACING);
    for (const auto * m : {&bones, &joints, &label}) {
      EXPECT_TRUE(m->id() == 5 || m->id() == 8) << m->id();
      EXPECT_EQ(m->id(), bones.id());
      EXPECT_EQ(m->lifetime().sec(), 0);
      EXPECT_EQ(m->lifetime().nanosec(), 750000000u);
      EXPECT_EQ(m->header().frame_id(), "camera");
      EXPECT_EQ(m->action(), visualization_msgs::msg::Marker_Constants::ADD);
    }
    labels.insert(label.text().substr(0, label.text().find(' ')));
    // The label stands above the head (z up in this recording).
    EXPECT_GT(label.pose().position().z(), joints.points()[0].z());
  }
  EXPECT_TRUE(labels.count("right_arm_up")) ;
  EXPECT_TRUE(labels.count("left_pour"));
  // The joints' colours come from the class's joint norms, scaled to the largest.
  const auto importance = fabl_dds_node::joint_importance(*model);
  EXPECT_DOUBLE_EQ(importance.col(0).maxCoeff(), 1.0);
  EXPECT_GE(importance.minCoeff(), 0.0);
}

TEST_F(TrackerNodeTest, a_model_reloaded_mid_stream_keeps_the_persons_and_decides_with_the_new_model_from_the_next_frame)
{
  start(InputKind::skeletons);
  const auto rec = tracker_test::recording();
  const int half = rec.frames() / 2;
  const auto send = [&](int from, int to) {
      for (int t = from; t < to; ++t) {
        for (std::uint32_t person : {5u, 8u}) {
          auto m = tracker_test::as_skeletons(rec, t, person);
          writer_->write(&m);
        }
      }
      const auto deadline = std::chrono::steady_clock::now() + 20s;
      while (node_->counters().accepted < static_cast<std::uint64_t>(2 * to) && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(5ms);
      }
      while (node_->queued() > 0 && std::chrono::steady_clock::now() < deadline) {std::this_thread::sleep_for(5ms);}
      ASSERT_EQ(node_->counters().accepted, static_cast<std::uint64_t>(2 * to));
    };
  send(0, half);
  std::size_t before = 0;
  {
    std::lock_guard<std::mutex> l(mutex_);
    before = decisions_.size();
    ASSERT_GT(before, 0u);
    for (const auto & d : decisions_) {EXPECT_EQ(d.scores.size(), 3u);}
  }
  ASSERT_EQ(node_->person_count(), 2u);
  const auto b = tracker_test::openni_model_b();
  node_->reload_model(b);
  EXPECT_EQ(node_->person_count(), 2u);                 // nobody lost
  EXPECT_EQ(node_->counters().model_reloads, 1u);
  send(half, rec.frames());
  node_->stop();
  std::lock_guard<std::mutex> l(mutex_);
  // Every frame after the reload is decided (no new warm-up), each by the new model.
  ASSERT_EQ(decisions_.size() - before, static_cast<std::size_t>(2 * (rec.frames() - half)));
  for (std::size_t i = before; i < decisions_.size(); ++i) {
    EXPECT_EQ(decisions_[i].scores.size(), 4u);
    EXPECT_TRUE(decisions_[i].label == "none" ||
      std::find(b->class_names.begin(), b->class_names.end(), decisions_[i].label) != b->class_names.end()) << decisions_[i].label;
  }
  // The first decision after the reload is the new model's over the window the old one decided last.
  auto window = rec;
  const int w = config_.streaming.window_frames;
  window.positions = rec.positions.middleRows(half + 1 - w, w);
  window.timestamps.assign(rec.timestamps.begin() + (half + 1 - w), rec.timestamps.begin() + half + 1);
  const auto expected = b->classify(window).scores;
  const auto & first = decisions_[before];
  for (int c = 0; c < 4; ++c) {EXPECT_NEAR(first.scores[static_cast<std::size_t>(c)], expected(c), 1e-9) << c;}
}

TEST_F(TrackerNodeTest, the_node_loads_a_changed_model_file_and_refuses_one_of_another_layout)
{
  const auto dir = std::filesystem::temp_directory_path() / ("fabl_reload_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = (dir / "model.yaml").string();
  fabl_core::save_model(*tracker_test::openni_model(), file);
  std::vector<std::string> log;
  std::mutex log_mutex;
  start(InputKind::skeletons);
  config_.model = file;
  config_.model_check_period = 0.05;
  node_.reset();
  node_ = std::make_unique<fabl_dds_node::RecognizerNode>(config_, tracker_test::openni_model(), options_,
      [&](const std::string & line) {std::lock_guard<std::mutex> g(log_mutex); log.push_back(line);});
  const auto tick_until = [&](const std::function<bool()> & done) {
      const auto deadline = std::chrono::steady_clock::now() + 10s;
      while (std::chrono::steady_clock::now() < deadline) {
        node_->tick();
        if (done()) {return true;}
        std::this_thread::sleep_for(20ms);
      }
      return false;
    };
  for (int i = 0; i < 10; ++i) {   // a few periods: the file as first seen
    node_->tick();
    std::this_thread::sleep_for(20ms);
  }
  // A model of another layout: refused, the running model stays.
  fabl_core::save_model(fabl_core::testing::synthetic_model(), file);
  EXPECT_TRUE(tick_until([&] {
      std::lock_guard<std::mutex> g(log_mutex);
      return std::any_of(log.begin(), log.end(), [](const std::string & l) {return l.find("was not loaded") != std::string::npos;});
    }));
  EXPECT_EQ(node_->counters().model_reloads, 0u);
  fabl_core::save_model(*tracker_test::openni_model_b(), file);
  EXPECT_TRUE(tick_until([&] {return node_->counters().model_reloads == 1;}));
  {
    std::lock_guard<std::mutex> g(log_mutex);
    EXPECT_TRUE(std::any_of(log.begin(), log.end(), [](const std::string & l) {
        return l.find("model reloaded: 4 classes (serve, left_up, rest, raise)") != std::string::npos;}));
  }
  node_.reset();
  std::filesystem::remove_all(dir);
}

TEST_F(TrackerNodeTest, a_recorded_bag_replays_to_the_decisions_recorded_with_it)
{
  const auto dir = std::filesystem::temp_directory_path() / ("fabl_bag_replay_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  // Record the node's input and output as fabl_record does.
  const auto recorded = [&] {
      start(InputKind::skeletons);
      fabl_dds_node::rosbag2::BagWriter writer(dir, fabl_dds_node::rosbag2::Storage::mcap);
      auto recorder = std::make_unique<fabl_dds_node::BagRecorder>(*peer_, writer, std::vector<std::pair<std::string, std::string>>{
          {"/fabl/skeletons", "fabl_idl/msg/SkeletonArray"}, {"/fabl/behaviors", "fabl_idl/msg/Behavior"}},
          fabl_dds_node::TopicQos{"reliable", "volatile", 1000});
      const auto deadline0 = std::chrono::steady_clock::now() + 10s;
      eprosima::fastdds::dds::PublicationMatchedStatus pub;
      while (writer_->get_publication_matched_status(pub), pub.current_count < 2 && std::chrono::steady_clock::now() < deadline0) {
        std::this_thread::sleep_for(10ms);
      }
      std::this_thread::sleep_for(200ms);   // the node's behaviour writer matches the recorder too
      const auto rec = tracker_test::recording();
      for (int t = 0; t < rec.frames(); ++t) {
        auto m = tracker_test::as_skeletons(rec, t, 5);
        writer_->write(&m);
      }
      const auto deadline = std::chrono::steady_clock::now() + 20s;
      std::size_t decided = 0;
      while (std::chrono::steady_clock::now() < deadline) {
        {
          std::lock_guard<std::mutex> l(mutex_);
          decided = decisions_.size();
        }
        if (node_->counters().accepted == static_cast<std::uint64_t>(rec.frames()) && decided > 0 &&
          recorder->recorded() == static_cast<std::uint64_t>(rec.frames()) + decided) {break;}
        std::this_thread::sleep_for(10ms);
      }
      EXPECT_EQ(recorder->recorded(), static_cast<std::uint64_t>(rec.frames()) + decided);
      peer_->delete_readers();
      recorder.reset();
      writer.close();
      TearDown();
      std::lock_guard<std::mutex> l(mutex_);
      auto d = decisions_;
      decisions_.clear();
      return d;
    }();
  ASSERT_GT(recorded.size(), 50u);
  // The bag's behaviours are what the node decided.
  std::vector<Decision> in_bag;
  {
    fabl_dds_node::rosbag2::BagReader reader(dir);
    // Each topic carries its type's definition, as ROS 2's recorder stores it.
    EXPECT_EQ(reader.topic("/fabl/skeletons")->message_definition, fabl_idl::ros2msg_definition("fabl_idl/msg/SkeletonArray"));
    EXPECT_NE(reader.topic("/fabl/behaviors")->message_definition.find("\nMSG: std_msgs/Header\n"), std::string::npos);
    fabl_dds_node::Sample b(fabl_dds_node::message_type("fabl_idl/msg/Behavior"));
    fabl_dds_node::rosbag2::BagMessage m;
    while (reader.next(m)) {
      if (m.topic != "/fabl/behaviors") {continue;}
      ASSERT_TRUE(b.deserialize(m.data));
      const auto & x = *static_cast<fabl_idl::msg::Behavior *>(b.get());
      in_bag.push_back({x.person_id(), x.header().stamp().sec(), x.header().stamp().nanosec(), x.label(),
          std::vector<double>(x.scores().begin(), x.scores().end())});
    }
  }
  EXPECT_TRUE(in_bag == recorded);
  // Replayed from the bag into a fresh node, the skeletons give those decisions again.
  start(InputKind::skeletons);
  fabl_dds_node::rosbag2::BagReader reader(dir);
  const auto topic = fabl_dds_node::choose_skeleton_topic(reader, "", dir.string());
  EXPECT_EQ(topic.name, "/fabl/skeletons");
  std::size_t undecodable = 0, dropped = 0, frames = 0;
  fabl_dds_node::for_each_skeleton_frame(reader, topic, [&](std::int64_t, const fabl_idl::msg::SkeletonArray & f) {
      writer_->write(const_cast<fabl_idl::msg::SkeletonArray *>(&f));
      ++frames;
    }, undecodable, dropped);
  EXPECT_EQ(undecodable + dropped, 0u);
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (node_->counters().accepted < frames && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(10ms);
  }
  node_->stop();
  std::lock_guard<std::mutex> l(mutex_);
  EXPECT_TRUE(decisions_ == recorded) << decisions_.size() << " vs " << recorded.size();
  std::filesystem::remove_all(dir);
}
