// Conversions between messages and fabl_core types, without DDS.

#include <gtest/gtest.h>

#include "fabl_dds_node/conversions.hpp"
#include "fabl_dds_node/log_text.hpp"

namespace
{

using fabl_dds_node::DropReason;

fabl_core::JointLayout two_joints()
{
  fabl_core::JointLayout l;
  l.name = "two";
  l.joints = {{"torso", -1, fabl_core::BodySide::center, -1}, {"hand", 0, fabl_core::BodySide::center, -1}};
  l.torso = 0;
  return l;
}

TEST(Conversions, time_round_trips_to_the_nanosecond)
{
  const auto t = fabl_dds_node::to_time(1700000000.123456789);
  EXPECT_EQ(t.sec(), 1700000000);
  EXPECT_NEAR(t.nanosec(), 123456789u, 200u);   // double has ~0.2 us resolution at 1.7e9 s
  EXPECT_NEAR(fabl_dds_node::to_seconds(t), 1700000000.123456789, 1e-6);
  EXPECT_EQ(fabl_dds_node::to_time(-5.0).sec(), 0);
  builtin_interfaces::msg::Time u;
  u.sec(2);
  u.nanosec(500000000);
  EXPECT_DOUBLE_EQ(fabl_dds_node::to_seconds(u), 2.5);
}

TEST(Conversions, skeleton_must_fit_the_layout)
{
  fabl_idl::msg::Skeleton s;
  s.positions({0, 0, 0, 1, 2, 3});
  DropReason r{};
  EXPECT_TRUE(fabl_dds_node::fits_layout(s, two_joints(), r));   // empty layout name: the model's
  s.layout("two");
  EXPECT_TRUE(fabl_dds_node::fits_layout(s, two_joints(), r));
  s.layout("kinect_v1_20");
  EXPECT_FALSE(fabl_dds_node::fits_layout(s, two_joints(), r));
  EXPECT_EQ(r, DropReason::unknown_layout);
  s.layout("two");
  s.positions({0, 0, 0, 1, 2});
  EXPECT_FALSE(fabl_dds_node::fits_layout(s, two_joints(), r));
  EXPECT_EQ(r, DropReason::wrong_joint_count);
  s.positions({0, 0, 0, 1, 2, 3});
  EXPECT_EQ(fabl_dds_node::positions_of(s)(4), 2.0);
}

TEST(Conversions, decision_becomes_a_behavior_message)
{
  fabl_core::Decision d;
  d.person = 4;
  d.stamp = 10.25;
  d.class_index = 1;
  d.best_class = 1;
  d.score = 0.9;
  d.margin = 0.4;
  d.scores = Eigen::Vector3d(0.1, 0.9, 0.5);
  d.frames = 45;
  fabl_idl::msg::Behavior b;
  // A stamp that a round trip through double seconds cannot keep (~1.8e9 s leaves ~0.2 us of resolution).
  std_msgs::msg::Header frame;
  frame.frame_id("camera");
  frame.stamp().sec(1797137971);
  frame.stamp().nanosec(828574123u);
  fabl_dds_node::to_behavior(d, {"wave", "pour", "serve"}, frame, b);
  EXPECT_EQ(b.label(), "pour");
  EXPECT_EQ(b.person_id(), 4u);
  EXPECT_EQ(b.class_index(), 1);
  EXPECT_EQ(b.scores(), (std::vector<double>{0.1, 0.9, 0.5}));
  EXPECT_EQ(b.frames(), 45u);
  EXPECT_EQ(b.header().frame_id(), "camera");
  EXPECT_EQ(b.header().stamp().sec(), 1797137971);
  EXPECT_EQ(b.header().stamp().nanosec(), 828574123u);   // exactly the frame's
  d.class_index = -1;
  fabl_dds_node::to_behavior(d, {"wave", "pour", "serve"}, frame, b);
  EXPECT_EQ(b.label(), fabl_dds_node::kNoBehavior);
  EXPECT_EQ(b.class_index(), -1);
}

TEST(Conversions, statistics_carry_every_counter)
{
  fabl_dds_node::InputCounters c;
  c.received = 10;
  c.accepted = 6;
  c.published = 3;
  c.timed_out = 1;
  c.dropped[static_cast<std::size_t>(DropReason::non_finite)] = 2;
  c.dropped[static_cast<std::size_t>(DropReason::duplicate)] = 2;
  fabl_idl::msg::RecognizerStatistics s;
  fabl_dds_node::to_statistics(c, {"a", "b"}, 2, 5.0, s);
  EXPECT_EQ(s.skeletons_received(), 10u);
  EXPECT_EQ(s.dropped_non_finite(), 2u);
  EXPECT_EQ(s.dropped_duplicate(), 2u);
  EXPECT_EQ(s.persons_tracked(), 2u);
  EXPECT_EQ(s.class_names().size(), 2u);
  EXPECT_EQ(c.summary(), "received 10, accepted 6, published 3, dropped 4 (non_finite 2, duplicate 2), timed out 1, lost 0");
}

TEST(Conversions, warnings_are_rate_limited_per_reason)
{
  fabl_dds_node::WarningLimiter w(5.0);
  EXPECT_TRUE(w.should_warn(DropReason::non_finite, 0.0));
  EXPECT_FALSE(w.should_warn(DropReason::non_finite, 4.9));
  EXPECT_TRUE(w.should_warn(DropReason::duplicate, 4.9));
  EXPECT_TRUE(w.should_warn(DropReason::non_finite, 5.0));
}

TEST(LogText, wire_text_cannot_forge_or_flood_a_log_line)
{
  // A command that once forged "[fabl_baxter_bridge] step 6/6: ..." in the bridge's log.
  EXPECT_EQ(fabl_dds_node::log_text("stop\n[fabl_baxter_bridge] step 6/6"), "stop\\x0a[fabl_baxter_bridge] step 6/6");
  EXPECT_EQ(fabl_dds_node::log_text("a\x1b[2Jb\\"), "a\\x1b[2Jb\\\\");
  EXPECT_EQ(fabl_dds_node::log_text(std::string(1000, 'x'), 4), "xxxx... (1000 bytes)");
  EXPECT_EQ(fabl_dds_node::log_text("reset"), "reset");
}

}  // namespace
