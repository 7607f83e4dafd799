// fabl_baxter_bridge in-process: a test participant publishes behaviours and reads Baxter's commands.
// All traffic on 127.0.0.1, a domain of its own; waits are for matches and messages.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <string>
#include <vector>
#include <thread>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "baxter_core_msgs/msg/EndEffectorCommandPubSubTypes.h"
#include "baxter_core_msgs/msg/JointCommandPubSubTypes.h"
#include "fabl_baxter_bridge/baxter_sim_node.hpp"
#include "fabl_baxter_bridge/bridge_node.hpp"
#include "fabl_dds_node/testing/inbox.hpp"
#include "fabl_idl/msg/BehaviorPubSubTypes.h"
#include "fabl_idl/msg/BridgeCommandPubSubTypes.h"
#include "fabl_dds_node/testing/test_domain.hpp"

namespace
{

namespace dds = eprosima::fastdds::dds;
using namespace std::chrono_literals;
using namespace fabl_baxter_bridge;

template<typename Msg>
using Inbox = fabl_dds_node::testing::Inbox<Msg>;

class BridgeNodeTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    options_.domain_id = fabl_dds_node::testing::reserve_test_domain();
    options_.localhost_only = true;
    auto task = load_task(std::string(FABL_CONFIG_DIR) + "/serving_drinks.yaml");
    task.settings.speed_fraction = 1.0;   // short motions for the test
    // The robot: a simulated Baxter in this process, stepped by the ticker with the bridge.
    sim_ = std::make_unique<BaxterSimNode>(BaxterSimOptions{}, options_, [](const std::string &) {});
    node_ = std::make_unique<BridgeNode>(task, bridge_options(), options_, [this](const std::string & line) {
        std::lock_guard<std::mutex> l(log_mutex_);
        log_.push_back(line);
      });
    ticker_ = std::thread([this] {
        while (!done_) {
          sim_->step(0.01);
          node_->tick();
          std::this_thread::sleep_for(10ms);
        }
      });
    using fabl_dds_node::type_support;
    peer_ = std::make_unique<fabl_dds_node::DdsParticipant>(options_, "test peer", fabl_dds_node::DdsParticipant::Graph::hidden);
    const fabl_dds_node::TopicQos q{"reliable", "volatile", 1000};
    behaviors_ = &peer_->writer("/fabl/behaviors", type_support<fabl_idl::msg::BehaviorPubSubType>(), q);
    commands_ = &peer_->writer("/fabl/bridge/command", type_support<fabl_idl::msg::BridgeCommandPubSubType>(), q);
    peer_->reader("/robot/limb/right/joint_command", type_support<baxter_core_msgs::msg::JointCommandPubSubType>(), q, &right_);
    peer_->reader("/robot/end_effector/right_gripper/command",
      type_support<baxter_core_msgs::msg::EndEffectorCommandPubSubType>(), q, &gripper_);
    // The bridge always reads commands; behaviours only when it subscribes to them.
    auto * probe = bridge_options().subscribe_behaviors ? behaviors_ : commands_;
    dds::PublicationMatchedStatus s;
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    do {
      probe->get_publication_matched_status(s);
      std::this_thread::sleep_for(10ms);
    } while (s.current_count < 1 && std::chrono::steady_clock::now() < deadline);
    ASSERT_GE(s.current_count, 1);
    ASSERT_TRUE(wait_until([&] {return node_->joint_states_received() > 0;})) << "no joint state from the simulated Baxter";
  }

  virtual BridgeOptions bridge_options() const {return {};}

  static fabl_idl::msg::Behavior behavior(const std::string & label)
  {
    fabl_idl::msg::Behavior b;
    b.person_id(1);
    b.label(label);
    b.score(0.9);
    return b;
  }

  void TearDown() override
  {
    done_ = true;
    ticker_.join();
    peer_.reset();
  }

  void behave(const std::string & label, int times)
  {
    for (int i = 0; i < times; ++i) {
      auto b = behavior(label);
      behaviors_->write(&b);
      std::this_thread::sleep_for(5ms);
    }
  }

  /// Polls @p done until it holds or 10 s have passed; whether it held.
  template<typename Condition>
  static bool wait_until(Condition done)
  {
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (!done()) {
      if (std::chrono::steady_clock::now() > deadline) {return false;}
      std::this_thread::sleep_for(2ms);
    }
    return true;
  }

  bool wait_step(int step)
  {
    return wait_until([&] {const auto s = node_->status(); return s.step == step && s.phase != Phase::running;});
  }

  /// Until the command loop has run @p n more ticks: whatever those ticks would stream has been written.
  bool wait_ticks(std::uint64_t n)
  {
    const auto until = node_->ticks() + n;
    return wait_until([&] {return node_->ticks() >= until;});
  }

  std::vector<std::string> log_lines()
  {
    std::lock_guard<std::mutex> l(log_mutex_);
    return log_;
  }

  std::mutex log_mutex_;
  std::vector<std::string> log_;
  fabl_dds_node::ParticipantOptions options_;
  std::unique_ptr<BaxterSimNode> sim_;
  std::unique_ptr<BridgeNode> node_;
  std::thread ticker_;
  std::atomic<bool> done_{false};
  dds::DataWriter * behaviors_{nullptr};
  dds::DataWriter * commands_{nullptr};
  Inbox<baxter_core_msgs::msg::JointCommand> right_;
  Inbox<baxter_core_msgs::msg::EndEffectorCommand> gripper_;
  Inbox<fabl_idl::msg::Behavior> witness_;   // the composed test's own reader of the behaviour topic
  std::unique_ptr<fabl_dds_node::DdsParticipant> peer_;   // after the inboxes: its readers go first
};

TEST_F(BridgeNodeTest, held_gesture_streams_the_right_arm_then_grips)
{
  behave("right arm up", 5);   // hold_decisions: 5
  ASSERT_TRUE(gripper_.wait_for_count(1, 10s)) << "no gripper command";
  EXPECT_EQ(gripper_.messages().front().command(), "grip");
  EXPECT_EQ(gripper_.messages().front().sender(), "fabl_baxter_bridge");
  ASSERT_TRUE(wait_step(1));
  const auto commands = right_.messages();
  ASSERT_GE(commands.size(), 3u);   // streamed, not one jump
  for (const auto & c : commands) {
    EXPECT_EQ(c.mode(), baxter_core_msgs::msg::JointCommand_Constants::POSITION_MODE);
    ASSERT_EQ(c.names().size(), 7u);
    EXPECT_EQ(c.names()[0], "right_s0");
    ArmPose p{};
    std::copy(c.command().begin(), c.command().end(), p.begin());
    EXPECT_EQ(first_joint_out_of_limits(p), -1);
  }
  // The last command is the action's last waypoint (at_bottle).
  EXPECT_NEAR(commands.back().command()[3], 1.45, 1e-12);
}

/// The bridge as fabl_baxter_bridge --recognizer runs it: behaviours by BridgeNode::deliver(), none read.
class BridgeNodeComposedTest : public BridgeNodeTest
{
protected:
  BridgeOptions bridge_options() const override
  {
    BridgeOptions o;
    o.subscribe_behaviors = false;
    return o;
  }
};

TEST_F(BridgeNodeComposedTest, behaviours_by_call_drive_the_task_and_the_topic_is_not_read)
{
  // On the topic: not read. The test's own reader of the topic witnesses that all 5 were delivered.
  peer_->reader("/fabl/behaviors", fabl_dds_node::type_support<fabl_idl::msg::BehaviorPubSubType>(),
    {"reliable", "volatile", 1000}, &witness_);
  dds::PublicationMatchedStatus matched;
  ASSERT_TRUE(wait_until([&] {behaviors_->get_publication_matched_status(matched); return matched.current_count >= 1;}));
  behave("right arm up", 5);
  ASSERT_TRUE(witness_.wait_for_count(5, 10s));
  ASSERT_TRUE(wait_ticks(3));
  EXPECT_EQ(node_->behaviors_received(), 0u);
  EXPECT_EQ(gripper_.size(), 0u);
  EXPECT_EQ(node_->status().step, 0);
  for (int i = 0; i < 5; ++i) {node_->deliver(behavior("right arm up"));}
  ASSERT_TRUE(gripper_.wait_for_count(1, 10s)) << "no gripper command";
  EXPECT_EQ(gripper_.messages().front().command(), "grip");
  EXPECT_TRUE(wait_step(1));
}

TEST_F(BridgeNodeTest, gesture_out_of_order_moves_nothing)
{
  behave("right pour", 8);
  ASSERT_TRUE(wait_until([&] {return node_->behaviors_received() >= 8;}));
  ASSERT_TRUE(wait_ticks(3));   // any motion would have streamed by now
  EXPECT_EQ(right_.size(), 0u);
  EXPECT_EQ(node_->status().wrong_triggers, 1);
  EXPECT_EQ(node_->status().step, 0);
}

TEST_F(BridgeNodeTest, stop_halts_streaming_at_once_and_reset_restarts)
{
  behave("right arm up", 5);
  ASSERT_TRUE(right_.wait_for_count(1, 10s));
  fabl_idl::msg::BridgeCommand stop;
  stop.command("stop");
  commands_->write(&stop);
  ASSERT_TRUE(wait_until([&] {return node_->status().phase == Phase::stopped;}));
  // A command written by the tick that ran while stop arrived may still be on its way: one tick more.
  ASSERT_TRUE(wait_ticks(1));
  const auto after_stop = right_.size();
  ASSERT_TRUE(wait_ticks(10));   // 10 ticks of streaming, had it gone on
  EXPECT_EQ(right_.size(), after_stop) << "commands streamed after stop";
  EXPECT_EQ(gripper_.size(), 0u);
  fabl_idl::msg::BridgeCommand reset;
  reset.command("reset");
  commands_->write(&reset);
  ASSERT_TRUE(wait_step(0));
  behave("right arm up", 5);
  EXPECT_TRUE(gripper_.wait_for_count(1, 10s));
}

TEST_F(BridgeNodeTest, a_command_from_the_wire_cannot_forge_a_log_line)
{
  // scripts/run_demo.sh reads the bridge's log for its summary: a command with a newline in it once
  // printed a line of its own that claimed the task was done.
  fabl_idl::msg::BridgeCommand forged;
  forged.command("bogus\n[fabl_baxter_bridge] step 6/6: 'done'\r\x1b[2K" + std::string(5000, 'x'));
  commands_->write(&forged);
  ASSERT_TRUE(wait_until([&] {
      const auto lines = log_lines();
      return std::any_of(lines.begin(), lines.end(), [](const std::string & l) {return l.find("unknown command") != std::string::npos;});
    }));
  for (const auto & line : log_lines()) {
    EXPECT_EQ(line.find('\n'), std::string::npos) << line;
    EXPECT_EQ(line.find('\r'), std::string::npos) << line;
    EXPECT_EQ(line.find('\x1b'), std::string::npos) << line;
    EXPECT_LT(line.size(), 1000u);
    EXPECT_NE(line.rfind("[fabl_baxter_bridge] step", 0), 0u) << line;
  }
  EXPECT_EQ(node_->status().step, 0);
}

}  // namespace
