// Joint layouts: the shipped files, and errors that name the file, line and key.

#include <gtest/gtest.h>

#include "fabl_core/errors.hpp"
#include "fabl_core/skeleton/joint_layout.hpp"

namespace
{

const std::string kLayouts = std::string(FABL_CONFIG_SOURCE_DIR) + "/layouts/";

TEST(JointLayout, openni15_has_the_torso_third_and_mirrored_arms)
{
  const auto l = fabl_core::load_joint_layout(kLayouts + "openni15.yaml");
  EXPECT_EQ(l.name, "openni15");
  ASSERT_EQ(l.size(), 15);
  EXPECT_EQ(l.torso, 2);   // joint 3 in the 1-based files
  // Joints 4-6 of the files are the subject's right arm.
  EXPECT_EQ(l.joints[3].name, "right_shoulder");
  EXPECT_EQ(l.joints[5].side, fabl_core::BodySide::right);
  EXPECT_EQ(l.joints[5].mirror, l.index_of("left_hand"));
  EXPECT_EQ(l.joints[5].parent, l.index_of("right_elbow"));
}

TEST(JointLayout, kinect_v1_20_uses_the_spine_as_torso)
{
  const auto l = fabl_core::load_joint_layout(kLayouts + "kinect_v1_20.yaml");
  ASSERT_EQ(l.size(), 20);
  EXPECT_EQ(l.joints[static_cast<std::size_t>(l.torso)].name, "spine");
  EXPECT_EQ(l.joints[19].name, "head");
  EXPECT_EQ(l.joints[l.index_of("right_hand")].mirror, l.index_of("left_hand"));
}

TEST(JointLayout, round_trips_through_yaml)
{
  const auto l = fabl_core::load_joint_layout(kLayouts + "openni15.yaml");
  const auto again = fabl_core::parse_joint_layout(fabl_core::joint_layout_to_yaml(l), "round trip");
  ASSERT_EQ(again.size(), l.size());
  for (int i = 0; i < l.size(); ++i) {
    EXPECT_EQ(again.joints[i].name, l.joints[i].name);
    EXPECT_EQ(again.joints[i].parent, l.joints[i].parent);
    EXPECT_EQ(again.joints[i].mirror, l.joints[i].mirror);
    EXPECT_EQ(again.joints[i].side, l.joints[i].side);
  }
  EXPECT_EQ(again.torso, l.torso);
}

TEST(JointLayout, find_by_name_searches_the_folders)
{
  EXPECT_EQ(fabl_core::find_joint_layout("openni15", {"/nonexistent", kLayouts}).size(), 15);
  EXPECT_THROW(fabl_core::find_joint_layout("no_such_layout", {kLayouts}), fabl_core::ConfigError);
}

void expect_parse_error(const std::string & yaml, std::size_t line, const std::string & fragment)
{
  try {
    fabl_core::parse_joint_layout(yaml, "test.yaml");
    FAIL() << "expected ParseError";
  } catch (const fabl_core::ParseError & e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.yaml"), std::string::npos) << e.what();
  }
}

TEST(JointLayout, rejects_unknown_parent)
{
  expect_parse_error("name: x\ntorso: a\njoints:\n  - {name: a}\n  - {name: b, parent: c}\n", 5, "no joint called 'c'");
}

TEST(JointLayout, rejects_duplicate_joint)
{
  expect_parse_error("name: x\ntorso: a\njoints:\n  - {name: a}\n  - {name: a, parent: a}\n", 5, "appears twice");
}

TEST(JointLayout, rejects_unknown_key)
{
  expect_parse_error("name: x\ntorso: a\njoints:\n  - {name: a, colour: red}\n", 4, "unknown key 'colour'");
}

TEST(JointLayout, rejects_missing_torso_and_cycles)
{
  expect_parse_error("name: x\njoints:\n  - {name: a}\n", 1, "missing key 'torso'");
  expect_parse_error("name: x\ntorso: a\njoints:\n  - {name: a, parent: b}\n  - {name: b, parent: a}\n", 1, "cycle");
}

TEST(JointLayout, rejects_one_sided_mirrors)
{
  expect_parse_error(
    "name: x\ntorso: a\njoints:\n  - {name: a}\n  - {name: l, parent: a, side: left, mirror: r}\n"
    "  - {name: r, parent: a, side: right, mirror: a}\n", 1, "mirror");
}

TEST(JointLayout, malformed_yaml_names_the_line)
{
  expect_parse_error("name: x\njoints: [\n  {name: a\n", 4, "malformed YAML");
}

}  // namespace
