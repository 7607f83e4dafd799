// The trackers' messages become skeletons: the Azure Kinect driver's markers and an OpenNI tracker's TF
// frames, with what cannot become one counted (tracker_input.hpp).

#include <gtest/gtest.h>

#include "fabl_core/errors.hpp"
#include "tracker_recordings.hpp"

using fabl_dds_node::DropReason;
using fabl_dds_node::InputDrop;

TEST(TrackerInput, input_kinds_their_topics_and_layouts)
{
  using fabl_dds_node::InputKind;
  EXPECT_EQ(fabl_dds_node::parse_input_kind("azure_kinect_markers"), InputKind::azure_kinect_markers);
  EXPECT_EQ(fabl_dds_node::conventional_topic(InputKind::azure_kinect_markers), "/body_tracking_data");
  EXPECT_EQ(fabl_dds_node::conventional_topic(InputKind::openni_tf), "/tf");
  EXPECT_EQ(fabl_dds_node::tracker_layout_name(InputKind::openni_tf), "openni15");
  try {
    fabl_dds_node::parse_input_kind("kinect");
    FAIL();
  } catch (const fabl_core::ConfigError & e) {
    EXPECT_NE(std::string(e.what()).find("input: 'kinect'"), std::string::npos) << e.what();
  }
}

TEST(TrackerInput, azure_markers_become_one_skeleton_per_body_in_the_drivers_joint_order)
{
  const auto rec = tracker_test::recording();
  auto m = tracker_test::as_markers(rec, 5, 3);
  const auto second = tracker_test::as_markers(rec, 5, 12);
  m.markers().insert(m.markers().end(), second.markers().begin(), second.markers().end());
  fabl_idl::msg::SkeletonArray out;
  std::vector<InputDrop> drops;
  fabl_dds_node::markers_to_skeletons(m, out, drops);
  EXPECT_TRUE(drops.empty());
  ASSERT_EQ(out.skeletons().size(), 2u);
  EXPECT_EQ(out.skeletons()[0].person_id(), 3u);
  EXPECT_EQ(out.skeletons()[1].person_id(), 12u);
  EXPECT_EQ(out.skeletons()[0].layout(), "azure_kinect_32");
  EXPECT_EQ(out.skeletons()[0].header().frame_id(), "depth_camera_link");
  ASSERT_EQ(out.skeletons()[0].positions().size(), 96u);
  // Joint 26 (head) of body 3 is marker 326.
  EXPECT_EQ(out.skeletons()[0].positions()[3 * 26 + 2], m.markers()[26].pose().position().z());
  // Mapped onto openni15, the recording's own frame comes back exactly.
  const auto mapping = fabl_core::layout_mapping(tracker_test::layout("azure_kinect_32"), tracker_test::layout("openni15"));
  std::vector<double> mapped(45);
  fabl_core::apply_layout_mapping(mapping, out.skeletons()[0].positions().data(), mapped.data());
  for (int c = 0; c < 45; ++c) {EXPECT_EQ(mapped[static_cast<std::size_t>(c)], rec.positions(5, c)) << c;}
}

TEST(TrackerInput, out_of_range_marker_ids_and_missing_joints_are_counted_drops)
{
  const auto rec = tracker_test::recording();
  auto m = tracker_test::as_markers(rec, 0, 1);
  auto incomplete = tracker_test::as_markers(rec, 0, 2);
  incomplete.markers().pop_back();                       // body 2 without joint 31
  m.markers().insert(m.markers().end(), incomplete.markers().begin(), incomplete.markers().end());
  auto bad = m.markers().front();
  bad.id(150);                                           // "joint 50" of body 1
  m.markers().push_back(bad);
  bad.id(-7);
  m.markers().push_back(bad);
  auto deletion = m.markers().front();
  deletion.action(visualization_msgs::msg::Marker_Constants::DELETEALL);
  deletion.id(999999);
  m.markers().push_back(deletion);                       // not a joint: passed over, not a drop
  fabl_idl::msg::SkeletonArray out;
  std::vector<InputDrop> drops;
  fabl_dds_node::markers_to_skeletons(m, out, drops);
  ASSERT_EQ(out.skeletons().size(), 1u);
  EXPECT_EQ(out.skeletons()[0].person_id(), 1u);
  ASSERT_EQ(drops.size(), 3u);
  EXPECT_EQ(drops[0].reason, DropReason::bad_marker_id);
  EXPECT_NE(drops[0].what.find("marker id 150"), std::string::npos) << drops[0].what;
  EXPECT_EQ(drops[1].reason, DropReason::bad_marker_id);
  EXPECT_EQ(drops[2].reason, DropReason::incomplete_skeleton);
  EXPECT_NE(drops[2].what.find("body 2 with 31 of 32"), std::string::npos) << drops[2].what;
}

TEST(TrackerInput, openni_tf_frames_sent_one_by_one_make_a_skeleton_when_the_fifteenth_arrives)
{
  const auto rec = tracker_test::recording();
  fabl_dds_node::OpenniTfAssembler a;
  fabl_idl::msg::SkeletonArray out;
  std::vector<InputDrop> drops;
  tf2_msgs::msg::TFMessage robot;                        // a robot's own frames on /tf: not a tracker's
  robot.transforms().emplace_back();
  robot.transforms().back().child_frame_id("left_gripper");
  robot.transforms().emplace_back();
  robot.transforms().back().child_frame_id("head_camera");
  a.add(robot, out, drops);
  EXPECT_TRUE(out.skeletons().empty());
  EXPECT_EQ(a.pending_users(), 0u);
  const auto frames = tracker_test::as_tf(rec, 9, 4);
  for (std::size_t i = 0; i + 1 < frames.size(); ++i) {
    a.add(frames[i], out, drops);
    EXPECT_TRUE(out.skeletons().empty()) << i;
  }
  a.add(frames.back(), out, drops);
  ASSERT_EQ(out.skeletons().size(), 1u);
  EXPECT_TRUE(drops.empty());
  const auto & s = out.skeletons()[0];
  EXPECT_EQ(s.person_id(), 4u);
  EXPECT_EQ(s.layout(), "openni15");
  EXPECT_EQ(s.header().frame_id(), "openni_depth_frame");
  for (int c = 0; c < 45; ++c) {EXPECT_EQ(s.positions()[static_cast<std::size_t>(c)], rec.positions(9, c));}
  // With a prefix (kinect/head_4) and all in one message, the same.
  tf2_msgs::msg::TFMessage all;
  for (auto f : tracker_test::as_tf(rec, 10, 4)) {
    f.transforms()[0].child_frame_id("kinect/" + f.transforms()[0].child_frame_id());
    all.transforms().push_back(f.transforms()[0]);
  }
  a.add(all, out, drops);
  EXPECT_EQ(out.skeletons().size(), 1u);
}

TEST(TrackerInput, a_tf_tree_without_a_torso_is_dropped_naming_the_missing_frame)
{
  const auto rec = tracker_test::recording();
  fabl_dds_node::OpenniTfAssembler a;
  fabl_idl::msg::SkeletonArray out;
  std::vector<InputDrop> drops;
  auto frames = tracker_test::as_tf(rec, 0, 1);
  frames.erase(frames.begin() + 2);                      // torso_1
  for (const auto & f : frames) {a.add(f, out, drops);}
  EXPECT_TRUE(out.skeletons().empty());
  EXPECT_TRUE(drops.empty());                            // it may still come
  a.add(tracker_test::as_tf(rec, 1, 1)[0], out, drops);  // the next stamp: it did not
  ASSERT_EQ(drops.size(), 1u);
  EXPECT_EQ(drops[0].reason, DropReason::incomplete_skeleton);
  EXPECT_NE(drops[0].what.find("user 1: TF frames missing: torso"), std::string::npos) << drops[0].what;
}

TEST(TrackerInput, made_up_user_ids_cannot_grow_the_pending_frames_without_bound)
{
  fabl_dds_node::OpenniTfAssembler a(4);
  fabl_idl::msg::SkeletonArray out;
  std::vector<InputDrop> drops;
  tf2_msgs::msg::TFMessage m;
  for (int u = 0; u < 10; ++u) {
    m.transforms().emplace_back();
    m.transforms().back().child_frame_id("head_" + std::to_string(u));
  }
  m.transforms().emplace_back();
  m.transforms().back().child_frame_id("head_99999999999999999999");   // no user id: not a tracker's frame
  a.add(m, out, drops);
  EXPECT_EQ(a.pending_users(), 4u);
  ASSERT_EQ(drops.size(), 6u);
  EXPECT_EQ(drops[0].reason, DropReason::too_many_persons);
}
