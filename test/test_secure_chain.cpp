// Only the recogniser may move the arm: fabl_dds_node, fabl_baxter_bridge and fabl_baxter_sim run under
// DDS-Security (a keystore of scripts/create_keystore.sh, Enforce), while two participants without
// credentials - plain Fast DDS and plain Cyclone DDS - publish forged behaviours (held "right arm up", score
// 0.99) and stop/reset commands. They match no endpoint, the task does not move; then the test's tracker
// (enclave /fabl/tracker) performs the gesture and the arm moves as the real recogniser says. All on
// 127.0.0.1, a domain of the test's own.

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "cyclone_intruder.hpp"
#include "process.hpp"
#include "fabl_core/synthetic/synthetic_gestures.hpp"
#include "fabl_dds_node/conversions.hpp"
#include "fabl_dds_node/dds_participant.hpp"
#include "fabl_dds_node/testing/inbox.hpp"
#include "fabl_idl/msg/BehaviorPubSubTypes.h"
#include "fabl_idl/msg/BridgeCommandPubSubTypes.h"
#include "fabl_idl/msg/BridgeStatusPubSubTypes.h"
#include "fabl_idl/msg/SkeletonArrayPubSubTypes.h"
#include "fabl_dds_node/testing/test_domain.hpp"

namespace
{

using namespace std::chrono_literals;
namespace fs = std::filesystem;
namespace fdds = eprosima::fastdds::dds;
using fabl_workspace_test::Process;
const std::string kRoot = FABL_INSTALL_ROOT;

class SecureChain : public ::testing::Test
{
protected:
  void SetUp() override
  {
    dir_ = fs::temp_directory_path() / ("fabl_secure_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const std::string d = dir_.string(), fabl = FABL_EXECUTABLE;
    ASSERT_EQ(std::system(("bash " FABL_CREATE_KEYSTORE " " + d + "/keystore > /dev/null").c_str()), 0);
    ASSERT_EQ(std::system((fabl + " -q synth --out " + d + "/train --subjects 1,2,3,4 --repetitions 10 --idle-class").c_str()), 0);
    ASSERT_EQ(std::system((fabl + " -q train --data " + d + "/train -o " + d + "/model.yaml > /dev/null").c_str()), 0);
    domain_ = fabl_dds_node::testing::reserve_test_domain();
    ::setenv("ROS_DOMAIN_ID", std::to_string(domain_).c_str(), 1);
    ::setenv("ROS_LOCALHOST_ONLY", "1", 1);
    ::setenv("ROS_SECURITY_ENABLE", "true", 1);
    ::setenv("ROS_SECURITY_STRATEGY", "Enforce", 1);
    ::setenv("ROS_SECURITY_KEYSTORE", (dir_ / "keystore").c_str(), 1);
  }
  void TearDown() override
  {
    for (const char * v : {"ROS_SECURITY_ENABLE", "ROS_SECURITY_STRATEGY", "ROS_SECURITY_KEYSTORE"}) {::unsetenv(v);}
    fs::remove_all(dir_);
  }

  fabl_dds_node::ParticipantOptions options(const char * enclave, bool secure = true) const
  {
    fabl_dds_node::ParticipantOptions o;
    o.domain_id = domain_;
    o.localhost_only = true;
    o.security = secure;
    o.security_enforce = true;
    o.keystore = (dir_ / "keystore").string();
    o.enclave = enclave;
    return o;
  }

  fs::path dir_;
  int domain_{0};
};

TEST_F(SecureChain, forged_behaviours_and_commands_from_participants_without_credentials_move_nothing)
{
  Process sim({kRoot + "/fabl_baxter_bridge/bin/fabl_baxter_sim"}, (dir_ / "sim.log").string());
  Process bridge({kRoot + "/fabl_baxter_bridge/bin/fabl_baxter_bridge", "--task",
      kRoot + "/fabl_baxter_bridge/share/fabl_baxter_bridge/config/serving_drinks.yaml"}, (dir_ / "bridge.log").string());
  Process node({kRoot + "/fabl_dds_node/bin/fabl_dds_node", "--config",
      kRoot + "/fabl_dds_node/share/fabl_dds_node/config/fabl_dds_node.yaml", "-p", "model:=" + (dir_ / "model.yaml").string()},
    (dir_ / "node.log").string());
  using fabl_dds_node::type_support;
  const fabl_dds_node::TopicQos reliable{"reliable", "volatile", 100};
  // Before the participant whose reader calls it: the bridge publishes its status all the time, and a
  // listener destroyed before its reader would be called after its end (DdsParticipant::reader()).
  fabl_dds_node::testing::Inbox<fabl_idl::msg::BridgeStatus> status;
  fabl_dds_node::DdsParticipant observer(options("/fabl/observer"), "observer", fabl_dds_node::DdsParticipant::Graph::hidden);
  observer.reader("/fabl/bridge/status", type_support<fabl_idl::msg::BridgeStatusPubSubType>(), reliable, &status);
  ASSERT_TRUE(status.wait_for_count(1, 30s)) << "no status from the secure bridge\n" << bridge.log();

  // The intruders: Fast DDS and Cyclone DDS, no credentials.
  fabl_dds_node::DdsParticipant fast(options("/", false), "intruder", fabl_dds_node::DdsParticipant::Graph::hidden);
  auto & fast_behaviors = fast.writer("/fabl/behaviors", type_support<fabl_idl::msg::BehaviorPubSubType>(), reliable);
  auto & fast_commands = fast.writer("/fabl/bridge/command", type_support<fabl_idl::msg::BridgeCommandPubSubType>(), reliable);
  fabl_workspace_test::CycloneIntruder cyclone(domain_);

  for (int i = 0; i < 48; ++i) {   // 3.2 s at 15 Hz: held many times over
    fabl_idl::msg::Behavior b;
    b.person_id(1);
    b.label("right arm up");
    b.class_index(0);
    b.score(0.99);
    b.scores({0.99, 0.0});
    fast_behaviors.write(&b);
    cyclone.behavior("right arm up", 0.99);
    if (i % 12 == 11) {
      fabl_idl::msg::BridgeCommand command;
      command.command(i % 24 == 11 ? "stop" : "reset");
      fast_commands.write(&command);
      cyclone.command(i % 24 == 11 ? "stop" : "reset");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(66));
  }
  fdds::PublicationMatchedStatus pm;
  fast_behaviors.get_publication_matched_status(pm);
  EXPECT_EQ(pm.current_count, 0) << "the unauthenticated Fast DDS writer matched a reader";
  fast_commands.get_publication_matched_status(pm);
  EXPECT_EQ(pm.current_count, 0);
  EXPECT_EQ(cyclone.matched_behaviors(), 0u) << "the unauthenticated Cyclone writer matched a reader";
  EXPECT_EQ(cyclone.matched_commands(), 0u);
  const auto forged = status.messages();
  for (const auto & s : forged) {
    EXPECT_EQ(s.step(), 0u) << "a forged behaviour moved the task";
    EXPECT_NE(s.phase(), "stopped") << "a forged stop reached the bridge";
    EXPECT_NE(s.phase(), "running");
  }

  // The real chain: the tracker's person performs the first step's gesture.
  fabl_dds_node::DdsParticipant tracker(options("/fabl/tracker"), "tracker", fabl_dds_node::DdsParticipant::Graph::hidden);
  auto & skeletons = tracker.writer("/fabl/skeletons", type_support<fabl_idl::msg::SkeletonArrayPubSubType>(),
      {"best_effort", "volatile", 5});
  const auto subject = fabl_core::synthetic_subject(9);
  bool moved = false;
  for (std::uint32_t seed = 1; seed < 12 && !moved; ++seed) {
    for (const auto g : {fabl_core::SyntheticGesture::right_arm_up, fabl_core::SyntheticGesture::idle}) {
      const auto seq = fabl_core::synthesize_gesture(g, subject, seed);
      for (int t = 0; t < seq.frames(); ++t) {
        fabl_idl::msg::SkeletonArray m;
        fabl_idl::msg::Skeleton k;
        k.header().stamp(fabl_dds_node::to_time(
          std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count()));
        k.header().frame_id("camera");
        k.person_id(1);
        k.layout("openni15");
        k.positions().assign(seq.positions.row(t).data(), seq.positions.row(t).data() + seq.positions.cols());
        m.skeletons().push_back(k);
        skeletons.write(&m);
        std::this_thread::sleep_for(33ms);
      }
      const auto m = status.messages();
      moved = !m.empty() && (m.back().step() >= 1 || m.back().phase() == "running");
    }
  }
  EXPECT_TRUE(moved) << "the real recogniser's gesture did not start the task\n" << node.log() << bridge.log();
}

}  // namespace
