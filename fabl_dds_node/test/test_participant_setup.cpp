// The ROS 2 environment a participant is made from: domain, discovery range and static peers, enclave.

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "fabl_core/errors.hpp"
#include "fabl_dds_node/participant_setup.hpp"

namespace
{

using fabl_dds_node::DiscoveryRange;
using fabl_dds_node::participant_options_from_environment;

class ParticipantEnvironment : public ::testing::Test
{
protected:
  void SetUp() override
  {
    for (const char * v : kVariables) {unsetenv(v);}
  }
  void TearDown() override
  {
    for (const char * v : kVariables) {unsetenv(v);}
  }
  static constexpr const char * kVariables[] = {"ROS_DOMAIN_ID", "ROS_LOCALHOST_ONLY", "ROS_AUTOMATIC_DISCOVERY_RANGE",
    "ROS_STATIC_PEERS", "ROS_SECURITY_ENCLAVE_OVERRIDE", "ROS_SECURITY_ENABLE", "ROS_SECURITY_STRATEGY",
    "ROS_SECURITY_KEYSTORE"};

  static void expect_error(const std::string & fragment)
  {
    try {
      participant_options_from_environment("n");
      ADD_FAILURE() << "expected an error mentioning " << fragment;
    } catch (const fabl_core::ConfigError & e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  }
};

TEST_F(ParticipantEnvironment, defaults_are_ros2s)
{
  const auto o = participant_options_from_environment("fabl_replay");
  EXPECT_EQ(o.domain_id, 0);
  EXPECT_FALSE(o.localhost_only);
  EXPECT_EQ(o.discovery, DiscoveryRange::subnet);
  EXPECT_TRUE(o.static_peers.empty());
  EXPECT_EQ(o.enclave, "/fabl/" + o.name);
  EXPECT_EQ(o.node.fully_qualified(), "/fabl_replay");
}

TEST_F(ParticipantEnvironment, jazzy_discovery_variables_take_precedence_over_localhost_only)
{
  setenv("ROS_LOCALHOST_ONLY", "1", 1);
  EXPECT_TRUE(participant_options_from_environment("n").localhost_only);
  setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "OFF", 1);
  setenv("ROS_STATIC_PEERS", "10.1.0.2;localhost;;10.1.0.3", 1);
  const auto o = participant_options_from_environment("n");
  EXPECT_FALSE(o.localhost_only);   // Jazzy ignores the deprecated variable when the range is set
  EXPECT_EQ(o.discovery, DiscoveryRange::off);
  EXPECT_EQ(o.static_peers, (std::vector<std::string>{"10.1.0.2", "127.0.0.1", "10.1.0.3"}));
  setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST", 1);
  setenv("ROS_STATIC_PEERS", "127.0.0.1", 1);
  EXPECT_TRUE(participant_options_from_environment("n").localhost_only);
  setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "SYSTEM_DEFAULT", 1);
  EXPECT_EQ(participant_options_from_environment("n").discovery, DiscoveryRange::system_default);
}

TEST_F(ParticipantEnvironment, bad_values_name_the_variable)
{
  setenv("ROS_DOMAIN_ID", "300", 1);
  expect_error("ROS_DOMAIN_ID='300'");
  unsetenv("ROS_DOMAIN_ID");
  setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "EVERYWHERE", 1);
  expect_error("ROS_AUTOMATIC_DISCOVERY_RANGE='EVERYWHERE'");
  setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "SUBNET", 1);
  setenv("ROS_STATIC_PEERS", "robot.local", 1);
  expect_error("'robot.local' is not an IPv4 address");
  setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST", 1);
  setenv("ROS_STATIC_PEERS", "10.0.0.5", 1);
  expect_error("cannot be reached with the discovery range LOCALHOST");
  unsetenv("ROS_STATIC_PEERS");
  setenv("ROS_SECURITY_ENCLAVE_OVERRIDE", "fabl/node", 1);
  expect_error("starts with /");
  setenv("ROS_SECURITY_ENCLAVE_OVERRIDE", "/fabl/node", 1);
  EXPECT_EQ(participant_options_from_environment("n").enclave, "/fabl/node");
}

TEST_F(ParticipantEnvironment, ros2s_security_variables)
{
  setenv("ROS_SECURITY_ENABLE", "true", 1);
  setenv("ROS_SECURITY_STRATEGY", "Enforce", 1);
  setenv("ROS_SECURITY_KEYSTORE", "/keys", 1);
  auto o = participant_options_from_environment("fabl_dds_node");
  EXPECT_TRUE(o.security);
  EXPECT_TRUE(o.security_enforce);
  EXPECT_EQ(o.keystore, "/keys");
  EXPECT_EQ(o.enclave, "/fabl/fabl_dds_node");
  setenv("ROS_SECURITY_STRATEGY", "Permissive", 1);
  EXPECT_FALSE(participant_options_from_environment("n").security_enforce);
  setenv("ROS_SECURITY_STRATEGY", "enforce", 1);
  expect_error("ROS_SECURITY_STRATEGY='enforce': expected Enforce or Permissive");
  setenv("ROS_SECURITY_STRATEGY", "Enforce", 1);
  unsetenv("ROS_SECURITY_KEYSTORE");
  expect_error("ROS_SECURITY_KEYSTORE is not set");
  setenv("ROS_SECURITY_ENABLE", "1", 1);   // ROS 2 takes only "true"
  EXPECT_FALSE(participant_options_from_environment("n").security);
}

}  // namespace
