// ROS 2's command-line arguments: --ros-args sections, node renaming, topic remapping, name resolution.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fabl_core/errors.hpp"
#include "fabl_dds_node/ros_arguments.hpp"

namespace
{

using fabl_dds_node::NodeName;
using fabl_dds_node::parse_ros_arguments;

fabl_dds_node::RosArguments parse(const std::vector<const char *> & args)
{
  std::vector<const char *> argv{"prog"};
  argv.insert(argv.end(), args.begin(), args.end());
  return parse_ros_arguments(static_cast<int>(argv.size()), argv.data(), {"fabl_dds_node", "/"});
}

TEST(RosArguments, program_arguments_pass_through_around_ros_sections)
{
  const auto a = parse({"--model", "m.yaml", "--ros-args", "-p", "stride:=3", "--", "-p", "window_frames:=9"});
  EXPECT_EQ(a.program_args, (std::vector<std::string>{"prog", "--model", "m.yaml", "-p", "window_frames:=9"}));
  EXPECT_EQ(a.params, std::vector<std::string>{"stride:=3"});
  const auto argv = a.program_argv();
  ASSERT_EQ(argv.size(), 5u);
  EXPECT_STREQ(argv[2], "m.yaml");
}

TEST(RosArguments, node_and_namespace_are_remapped_and_name_resolution_follows)
{
  const auto a = parse({"--ros-args", "-r", "__node:=recognizer", "--remap", "__ns:=/robot/perception",
    "-r", "skeletons:=/camera/bodies", "-r", "other_node:/fabl/behaviors:=/ignored"});
  EXPECT_EQ(a.node.fully_qualified(), "/robot/perception/recognizer");
  // Relative rule and name, both inside the namespace; absolute names untouched unless a rule names them.
  EXPECT_EQ(a.resolve_topic("skeletons"), "/camera/bodies");
  EXPECT_EQ(a.resolve_topic("/robot/perception/skeletons"), "/camera/bodies");
  EXPECT_EQ(a.resolve_topic("/fabl/behaviors"), "/fabl/behaviors");   // that rule was for another node
  EXPECT_EQ(a.resolve_topic("~/status"), "/robot/perception/recognizer/status");
  EXPECT_EQ(fabl_dds_node::resolve_name("x", NodeName{"n", "/"}), "/x");
}

TEST(RosArguments, bad_arguments_name_what_is_wrong)
{
  const auto expect_error = [](const std::vector<const char *> & args, const std::string & fragment) {
      try {
        parse(args);
        ADD_FAILURE() << "expected an error mentioning " << fragment;
      } catch (const fabl_core::ConfigError & e) {
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      }
    };
  expect_error({"--ros-args", "-r"}, "expected a rule from:=to after it");
  expect_error({"--ros-args", "-r", "nonsense"}, "expected [node:]from:=to");
  expect_error({"--ros-args", "--bogus"}, "unknown argument '--bogus'");
  expect_error({"--ros-args", "-r", "__node:=9lives"}, "node name '9lives'");
  expect_error({"--ros-args", "-r", "__ns:=relative"}, "expected an absolute namespace");
  expect_error({"--ros-args", "-r", "__ns:=/a//b"}, "tokens");
  expect_error({"--ros-args", "-r", "__ns:=/a/"}, "trailing /");
}

}  // namespace
