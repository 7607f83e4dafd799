// fabl_dds_node in-process: known input in, the expected behaviours and statistics out.

#include "recognizer_node_fixture.hpp"

#include <map>

namespace
{

using namespace recognizer_node_test;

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
  // The peer may get the last behaviour before write() returns to the node and it is counted.
  EXPECT_TRUE(tick_until([&] {return node_->counters().published == expected;}));
  const auto c = node_->counters();
  EXPECT_EQ(c.received, static_cast<std::uint64_t>(frames));
  EXPECT_EQ(c.accepted, static_cast<std::uint64_t>(frames));
  EXPECT_EQ(c.published, expected);
}

TEST_F(RecognizerNodeTest, the_listener_thread_design_publishes_the_same_behaviours_as_the_worker)
{
  const auto run = [&] {
      peer_->behaviors.clear();
      stream({{5, 2}, {6, 0}}, 3);
      const int frames = fabl_core::testing::synthetic_skeleton(2, 3, 3).frames();
      const std::size_t expected = 2 * static_cast<std::size_t>(frames - 20 + 1);
      EXPECT_TRUE(peer_->behaviors.wait_for_count(expected, kMessageTimeout));
      std::map<std::uint32_t, std::vector<std::pair<std::string, std::vector<double>>>> by_person;
      for (const auto & b : peer_->behaviors.messages()) {by_person[b.person_id()].emplace_back(b.label(), b.scores());}
      return by_person;
    };
  const auto worker = run();
  node_.reset();
  config_.processing_thread = "listener";
  node_ = std::make_unique<fabl_dds_node::RecognizerNode>(config_, model(), options_);
  ASSERT_TRUE(matched());
  const auto listener = run();
  ASSERT_EQ(worker.size(), 2u);
  EXPECT_EQ(listener, worker);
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
  // The peer may get the last behaviour before write() returns to the node and it is counted.
  EXPECT_TRUE(tick_until([&] {return node_->counters().published == expected;})) << node_->counters().published;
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
  // ... and warned about once per reason (rate-limited), naming topic and person. The worker writes its
  // lines after it lets go of the counters, so they may come a moment after them (CI met it under ASan).
  const auto warnings_logged = [&] {
      std::lock_guard<std::mutex> l(log_mutex_);
      std::vector<std::string> warnings;
      for (const auto & line : log_) {
        if (line.find("warning") != std::string::npos) {warnings.push_back(line);}
      }
      return warnings;
    };
  tick_until([&] {return warnings_logged().size() >= 5;});
  {
    const auto warnings = warnings_logged();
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
  ASSERT_TRUE(peer_->behaviors.wait_for([&](const auto & m) {return m.size() >= 2 * per_person;}, kMessageTimeout))
    << "received " << node_->counters().received << ", accepted " << node_->counters().accepted << ", dropped "
    << node_->counters().dropped_total();
  std::map<std::uint32_t, std::string> last;
  for (const auto & b : peer_->behaviors.messages()) {last[b.person_id()] = b.label();}
  EXPECT_EQ(last[1], "hand up-down");
  EXPECT_EQ(last[2], "hand sideways");
}

}  // namespace
