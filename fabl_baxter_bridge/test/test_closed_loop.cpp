// The closed-loop bridge in-process: the test plays the robot (it publishes /robot/joint_states and reads
// the joint commands) and hands behaviours over by BridgeNode::deliver(); the bridge is ticked by the test,
// so that what a tick streams is known. All traffic on 127.0.0.1, a domain of its own.

#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <thread>

#include "baxter_core_msgs/msg/JointCommandPubSubTypes.h"
#include "fabl_baxter_bridge/bridge_node.hpp"
#include "fabl_baxter_bridge/simulated_arm.hpp"
#include "fabl_dds_node/testing/inbox.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "fabl_dds_node/testing/test_domain.hpp"

namespace
{

using namespace std::chrono_literals;
using namespace fabl_baxter_bridge;
using Clock = std::chrono::steady_clock;

class ClosedLoopTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    options_.domain_id = fabl_dds_node::testing::reserve_test_domain();
    options_.localhost_only = true;
    task_ = load_task(std::string(FABL_CONFIG_DIR) + "/serving_drinks.yaml");
    peer_ = std::make_unique<fabl_dds_node::DdsParticipant>(options_, "robot", fabl_dds_node::DdsParticipant::Graph::hidden);
    states_ = &peer_->writer("/robot/joint_states", fabl_dds_node::type_support<sensor_msgs::msg::JointStatePubSubType>(),
        {"reliable", "volatile", 10});
    peer_->reader("/robot/limb/right/joint_command", fabl_dds_node::type_support<baxter_core_msgs::msg::JointCommandPubSubType>(),
      {"reliable", "volatile", 1000}, &right_);
  }
  void TearDown() override
  {
    bridge_.reset();
    peer_.reset();
  }

  void make_bridge()
  {
    bridge_ = std::make_unique<BridgeNode>(task_, BridgeOptions{}, options_, [](const std::string &) {});
    // Commands are read only once the robot's reader matched the bridge's writer, and the writer sends only
    // to readers it has matched in turn (each side learns of the other on its own): a moment for both.
    ASSERT_TRUE(wait_until([&] {return right_matched();}));
    std::this_thread::sleep_for(300ms);
  }
  bool right_matched()
  {
    eprosima::fastdds::dds::SubscriptionMatchedStatus s;
    std::vector<eprosima::fastdds::dds::DataReader *> readers;
    peer_->subscriber().get_datareaders(readers);
    return !readers.empty() && readers.front()->get_subscription_matched_status(s) == ReturnCode_t::RETCODE_OK &&
           s.current_count > 0;
  }

  void publish(const ArmPose & left, const ArmPose & right)
  {
    sensor_msgs::msg::JointState m;
    for (const auto & [arm, pose] : {std::pair<Arm, ArmPose>{Arm::left, left}, {Arm::right, right}}) {
      for (int j = 0; j < kArmJoints; ++j) {
        m.name().push_back(joint_name(arm, j));
        m.position().push_back(pose[static_cast<std::size_t>(j)]);
      }
    }
    states_->write(&m);
  }
  /// Publishes until the bridge has taken @p n more joint states.
  bool publish_until_taken(const ArmPose & left, const ArmPose & right, std::uint64_t n = 1)
  {
    const auto until = bridge_->joint_states_received() + n;
    return wait_until([&] {
        publish(left, right);
        return bridge_->joint_states_received() >= until;
      });
  }

  static fabl_idl::msg::Behavior behavior(const std::string & label, double score = 0.9)
  {
    fabl_idl::msg::Behavior b;
    b.person_id(1);
    b.label(label);
    b.score(score);
    b.class_index(0);
    b.scores({score, 0.1});
    return b;
  }
  /// Holds the first step's trigger long enough to start it (hold_decisions decisions).
  void trigger_first_step()
  {
    for (int i = 0; i < task_.settings.hold_decisions; ++i) {bridge_->deliver(behavior("right arm up"));}
  }

  template<typename Condition>
  static bool wait_until(Condition done, std::chrono::seconds timeout = 10s)
  {
    const auto deadline = Clock::now() + timeout;
    while (!done()) {
      if (Clock::now() > deadline) {return false;}
      std::this_thread::sleep_for(2ms);
    }
    return true;
  }

  fabl_dds_node::ParticipantOptions options_;
  Task task_;
  std::unique_ptr<fabl_dds_node::DdsParticipant> peer_;
  eprosima::fastdds::dds::DataWriter * states_{nullptr};
  fabl_dds_node::testing::Inbox<baxter_core_msgs::msg::JointCommand> right_;
  std::unique_ptr<BridgeNode> bridge_;
};

TEST_F(ClosedLoopTest, the_first_command_is_one_speed_limited_step_from_the_measured_pose_for_any_start)
{
  // Property over random start poses within the limits: a bridge that assumed home would jump.
  std::mt19937 rng(20261217);
  const double rate = task_.settings.command_rate_hz;
  for (int trial = 0; trial < 10; ++trial) {
    right_.clear();
    make_bridge();
    const ArmPose left = random_pose_within_limits(rng), right = random_pose_within_limits(rng);
    ASSERT_TRUE(publish_until_taken(left, right)) << "trial " << trial;
    for (int i = 0; i + 1 < task_.settings.hold_decisions; ++i) {bridge_->deliver(behavior("right arm up"));}
    const auto t0 = Clock::now();
    bridge_->deliver(behavior("right arm up"));   // completes the hold: the motion starts now
    bridge_->tick();
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    ASSERT_EQ(bridge_->status().phase, Phase::running) << "trial " << trial << ": " << bridge_->status().last_ignored;
    ASSERT_TRUE(right_.wait_for_count(1, 10s)) << "trial " << trial;
    ASSERT_LT(elapsed, 1.0 / rate) << "the test's own tick came later than one command period";
    const auto first = right_.messages().front().command();
    ASSERT_EQ(first.size(), static_cast<std::size_t>(kArmJoints));
    for (std::size_t j = 0; j < first.size(); ++j) {
      EXPECT_LE(std::abs(first[j] - right[j]), kMaxSpeed[j] * task_.settings.speed_fraction * (1.0 / rate) + 1e-9)
        << "trial " << trial << ", joint " << kJointSuffixes[j] << ": the measured pose is " << right[j];
    }
    bridge_.reset();
  }
}

TEST_F(ClosedLoopTest, no_joint_state_no_motion_and_the_status_says_why)
{
  make_bridge();
  trigger_first_step();
  for (int i = 0; i < 20; ++i) {
    bridge_->tick();
    std::this_thread::sleep_for(5ms);
  }
  std::this_thread::sleep_for(200ms);   // anything written by those ticks has arrived by now
  EXPECT_EQ(right_.size(), 0u) << "the arm was commanded without a measured pose";
  const auto s = bridge_->status();
  EXPECT_EQ(s.phase, Phase::paused);
  EXPECT_NE(s.last_ignored.find("no joint state of the right arm"), std::string::npos) << s.last_ignored;
  EXPECT_EQ(s.step, 0);
}

TEST_F(ClosedLoopTest, a_bridge_started_while_joint_states_flow_takes_them_as_joint_states)
{
  // A reader's listener may fire before the reader is returned to the bridge (the robot's writer is already
  // known): the bridge once took such a first joint state as a BridgeCommand, and crashed. Here the robot
  // publishes all the time, at 1 kHz, while bridges are made and unmade.
  std::atomic<bool> stop{false};
  std::thread robot([&] {
      while (!stop) {
        publish(task_.left_home, task_.right_home);
        std::this_thread::sleep_for(1ms);
      }
    });
  for (int trial = 0; trial < 10; ++trial) {
    bridge_ = std::make_unique<BridgeNode>(task_, BridgeOptions{}, options_, [](const std::string &) {});
    EXPECT_TRUE(wait_until([&] {return bridge_->joint_states_received() >= 20;})) << "trial " << trial;
    EXPECT_EQ(bridge_->behaviors_received(), 0u) << "trial " << trial;
    EXPECT_EQ(bridge_->status().step, 0) << "trial " << trial;
    bridge_.reset();
  }
  stop = true;
  robot.join();
}

/// Ticks the bridge at its command rate for @p seconds, feeding @p each_tick before every tick.
template<typename Each>
void tick_for(BridgeNode & bridge, double rate, double seconds, Each each_tick)
{
  const auto start = Clock::now();
  for (int k = 0; std::chrono::duration<double>(Clock::now() - start).count() < seconds; ++k) {
    each_tick();
    bridge.tick();
    std::this_thread::sleep_until(start + std::chrono::duration<double>((k + 1) / rate));
  }
}

TEST_F(ClosedLoopTest, joint_states_stopping_mid_motion_stop_the_streaming_within_the_watchdog_time)
{
  make_bridge();
  const double rate = task_.settings.command_rate_hz;
  ASSERT_TRUE(publish_until_taken(task_.left_home, task_.right_home));
  trigger_first_step();
  // The arm moves (the robot reports it at home: the motion cannot arrive, and it takes ~2 s anyway); the
  // person goes on being recognised.
  tick_for(*bridge_, rate, 0.3, [&] {publish(task_.left_home, task_.right_home); bridge_->deliver(behavior("idle"));});
  ASSERT_EQ(bridge_->status().phase, Phase::running);
  ASSERT_GT(right_.size(), 0u);
  const auto stopped_at = Clock::now();
  const double timeout = BridgeOptions{}.joint_state_timeout;
  tick_for(*bridge_, rate, timeout + 0.05, [&] {bridge_->deliver(behavior("idle"));});
  // Cut short: paused, and waiting again at the same step as soon as the next behaviour comes.
  EXPECT_NE(bridge_->status().phase, Phase::running);
  EXPECT_EQ(bridge_->status().step, 0);
  EXPECT_NE(bridge_->status().last_ignored.find("joint states of the right arm stopped mid-motion"), std::string::npos)
    << bridge_->status().last_ignored;
  std::this_thread::sleep_for(200ms);
  const auto after_watchdog = right_.size();
  tick_for(*bridge_, rate, 0.5, [&] {bridge_->deliver(behavior("idle"));});
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(right_.size(), after_watchdog) << "commands streamed after the watchdog stopped the motion";
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - stopped_at).count(), 5.0);
}

TEST_F(ClosedLoopTest, behaviours_stopping_mid_motion_stop_the_streaming)
{
  make_bridge();
  const double rate = task_.settings.command_rate_hz;
  ASSERT_TRUE(publish_until_taken(task_.left_home, task_.right_home));
  trigger_first_step();
  tick_for(*bridge_, rate, 0.2, [&] {publish(task_.left_home, task_.right_home);});
  ASSERT_EQ(bridge_->status().phase, Phase::running);
  tick_for(*bridge_, rate, task_.settings.stale_seconds + 0.1, [&] {publish(task_.left_home, task_.right_home);});
  EXPECT_EQ(bridge_->status().phase, Phase::paused);
  EXPECT_NE(bridge_->status().last_ignored.find("behaviours stopped mid-motion"), std::string::npos)
    << bridge_->status().last_ignored;
}

TEST_F(ClosedLoopTest, implausible_behaviours_are_refused_and_counted)
{
  make_bridge();
  ASSERT_TRUE(publish_until_taken(task_.left_home, task_.right_home));
  auto huge = behavior("right arm up", 1e308);
  auto nan = behavior("right arm up", std::numeric_limits<double>::quiet_NaN());
  auto index = behavior("right arm up");
  index.class_index(5);
  auto mismatch = behavior("right arm up");
  mismatch.scores({0.1, 0.9});
  auto unlabelled = behavior("");
  for (const auto * b : {&huge, &nan, &index, &mismatch, &unlabelled}) {
    for (int i = 0; i < task_.settings.hold_decisions; ++i) {bridge_->deliver(*b);}
  }
  bridge_->tick();
  EXPECT_EQ(bridge_->behaviors_rejected(), static_cast<std::uint64_t>(5 * task_.settings.hold_decisions));
  EXPECT_EQ(bridge_->behaviors_received(), 0u);
  EXPECT_EQ(bridge_->status().phase, Phase::waiting);
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(right_.size(), 0u);
}

TEST_F(ClosedLoopTest, one_person_is_followed_and_two_persons_decisions_never_add_up_to_a_hold)
{
  make_bridge();
  ASSERT_TRUE(publish_until_taken(task_.left_home, task_.right_home));
  const auto of = [&](std::uint32_t person) {
      auto b = behavior("right arm up");
      b.person_id(person);
      return b;
    };
  // Person 1 holds for one decision less than needed, person 2 interleaved: no trigger.
  for (int i = 0; i + 1 < task_.settings.hold_decisions; ++i) {
    bridge_->deliver(of(1));
    bridge_->deliver(of(2));
  }
  bridge_->tick();
  EXPECT_EQ(bridge_->status().phase, Phase::waiting);
  // Person 1, followed, completes the hold: the first step starts.
  bridge_->deliver(of(1));
  EXPECT_EQ(bridge_->status().phase, Phase::running) << bridge_->status().last_ignored;
}

TEST_F(ClosedLoopTest, a_class_index_that_changes_its_label_is_refused)
{
  make_bridge();
  ASSERT_TRUE(publish_until_taken(task_.left_home, task_.right_home));
  bridge_->deliver(behavior("right arm up"));   // index 0 is "right arm up" from now on
  auto liar = behavior("left arm up");          // the same index, another label
  for (int i = 0; i < task_.settings.hold_decisions; ++i) {bridge_->deliver(liar);}
  EXPECT_EQ(bridge_->behaviors_rejected(), static_cast<std::uint64_t>(task_.settings.hold_decisions));
  EXPECT_EQ(bridge_->behaviors_received(), 1u);
}

TEST_F(ClosedLoopTest, a_reloaded_model_with_other_classes_has_its_labels_learnt_afresh)
{
  make_bridge();
  ASSERT_TRUE(publish_until_taken(task_.left_home, task_.right_home));
  bridge_->deliver(behavior("right arm up"));   // two classes: index 0 is "right arm up"
  auto taught = behavior("left arm up");        // the recogniser's new model: three classes, index 0 another
  taught.scores({0.9, 0.1, 0.05});
  bridge_->deliver(taught);
  EXPECT_EQ(bridge_->behaviors_rejected(), 0u);
  EXPECT_EQ(bridge_->behaviors_received(), 2u);
  auto liar = taught;                           // within the new model, an index still keeps its label
  liar.label("right pour");
  bridge_->deliver(liar);
  EXPECT_EQ(bridge_->behaviors_rejected(), 1u);
}

}  // namespace
