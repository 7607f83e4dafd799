// Parameter file and overrides: the shipped file loads, and every bad key or value is named.

#include <unistd.h>

#include <gtest/gtest.h>

#include <fstream>

#include "fabl_core/errors.hpp"
#include "fabl_dds_node/node_config.hpp"

namespace
{

using fabl_dds_node::NodeConfig;

std::string write(const std::string & text)
{
  // One file per process: ctest runs every test case as a process of its own, in parallel.
  const auto path = ::testing::TempDir() + "node_config_test_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

void expect_config_error(const std::function<void()> & f, const std::string & fragment)
{
  try {
    f();
    FAIL() << "expected ConfigError mentioning " << fragment;
  } catch (const fabl_core::ConfigError & e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(NodeConfig, shipped_parameter_file_loads_with_ros2_qos_profiles)
{
  auto c = fabl_dds_node::load_node_config(std::string(FABL_CONFIG_DIR) + "/fabl_dds_node.yaml");
  EXPECT_EQ(c.skeleton_topic, "/fabl/skeletons");
  EXPECT_EQ(c.streaming.window_frames, 45);
  EXPECT_EQ(c.skeleton_qos.reliability, "best_effort");
  EXPECT_EQ(c.skeleton_qos.depth, 5);
  EXPECT_EQ(c.behavior_qos.reliability, "reliable");
  EXPECT_EQ(c.behavior_qos.depth, 10);
  // The model is left to the command line.
  expect_config_error([&] {c.validate();}, "key 'model'");
  fabl_dds_node::apply_override(c, "model:=/tmp/m.yaml");
  EXPECT_NO_THROW(c.validate());
}

TEST(NodeConfig, overrides_take_ros2_and_plain_syntax)
{
  NodeConfig c;
  fabl_dds_node::apply_override(c, "window_frames:=30");
  fabl_dds_node::apply_override(c, "qos.skeletons.depth=7");
  fabl_dds_node::apply_override(c, "min_score:=-0.5");
  fabl_dds_node::apply_override(c, "publish_rejected:=false");
  EXPECT_EQ(c.streaming.window_frames, 30);
  EXPECT_EQ(c.skeleton_qos.depth, 7);
  EXPECT_DOUBLE_EQ(c.streaming.min_score, -0.5);
  EXPECT_FALSE(c.publish_rejected);
  expect_config_error([&] {fabl_dds_node::apply_override(c, "publish_rejected:=sometimes");}, "publish_rejected");
}

TEST(NodeConfig, unknown_keys_are_errors_naming_the_key)
{
  expect_config_error([] {NodeConfig c; fabl_dds_node::apply_override(c, "windw_frames:=3");}, "unknown key 'windw_frames'");
  const auto path = write("fabl_dds_node:\n  ros__parameters:\n    model: m.yaml\n    qos:\n      skeletons: {depht: 3}\n");
  expect_config_error([&] {fabl_dds_node::load_node_config(path);}, "qos.skeletons.depht");
  expect_config_error([&] {fabl_dds_node::load_node_config(path);}, ":5:");
}

TEST(NodeConfig, out_of_range_values_name_the_key)
{
  NodeConfig c;
  c.model = "m.yaml";
  fabl_dds_node::apply_override(c, "stride:=0");
  expect_config_error([&] {c.validate();}, "'stride'");
  c = NodeConfig{};
  c.model = "m.yaml";
  fabl_dds_node::apply_override(c, "qos.behaviors.reliability:=sometimes");
  expect_config_error([&] {c.validate();}, "qos.behaviors.reliability");
  c = NodeConfig{};
  c.model = "m.yaml";
  fabl_dds_node::apply_override(c, "person_timeout:=-1");
  expect_config_error([&] {c.validate();}, "person_timeout");
  expect_config_error([] {NodeConfig d; fabl_dds_node::apply_override(d, "window_frames:=many");}, "window_frames");
  c = NodeConfig{};
  c.model = "m.yaml";
  c.skeleton_topic = "fabl skeletons";
  expect_config_error([&] {c.validate();}, "not an absolute ROS topic name");
}

TEST(NodeConfig, missing_node_section_and_malformed_yaml_are_errors)
{
  expect_config_error([] {fabl_dds_node::load_node_config(write("other_node:\n  ros__parameters: {}\n"));},
    "fabl_dds_node: ros__parameters");
  expect_config_error([] {fabl_dds_node::load_node_config(write("fabl_dds_node: [\n"));}, "malformed YAML");
  expect_config_error([] {fabl_dds_node::load_node_config("/nonexistent.yaml");}, "cannot open");
}

TEST(NodeConfig, relative_model_path_is_relative_to_the_file)
{
  const auto path = write("fabl_dds_node:\n  ros__parameters:\n    model: models/m.yaml\n");
  const auto c = fabl_dds_node::load_node_config(path);
  EXPECT_EQ(c.model, path.substr(0, path.find_last_of('/') + 1) + "models/m.yaml");
}

TEST(NodeConfig, command_line_resolution_applies_file_then_overrides_then_model)
{
  const auto path = write("fabl_dds_node:\n  ros__parameters:\n    model: a.yaml\n    stride: 2\n");
  auto c = fabl_dds_node::resolve_node_config(path, {"stride:=3", "window_frames:=30"});
  EXPECT_EQ(c.streaming.stride, 3);
  EXPECT_EQ(c.streaming.window_frames, 30);
  EXPECT_NE(c.model.find("a.yaml"), std::string::npos);
  c = fabl_dds_node::resolve_node_config(path, {"model:=b.yaml"}, "/models/c: d.yaml");   // taken as it is
  EXPECT_EQ(c.model, "/models/c: d.yaml");
  // Validated: no model at all, or an override out of range, names the key.
  expect_config_error([] {fabl_dds_node::resolve_node_config("", {});}, "model");
  expect_config_error([&] {fabl_dds_node::resolve_node_config(path, {"stride:=0"});}, "stride");
}

TEST(NodeConfig, ros_topics_map_to_dds_topics_with_rt_prefix)
{
  EXPECT_EQ(fabl_dds_node::dds_topic_name("/fabl/skeletons"), "rt/fabl/skeletons");
  EXPECT_THROW(fabl_dds_node::dds_topic_name("fabl/skeletons"), fabl_core::ConfigError);
  EXPECT_THROW(fabl_dds_node::dds_topic_name("/fabl//x"), fabl_core::ConfigError);
}

TEST(NodeConfig, qos_overrides_in_ros2_form_set_the_endpoints_qos)
{
  // Nested as ROS 2 writes them, before the topic they name is set: applied after it, wherever it stands.
  const auto path = write(
    "fabl_dds_node:\n  ros__parameters:\n    model: m.yaml\n"
    "    qos_overrides:\n      /camera/skeletons:\n        subscription:\n          reliability: reliable\n          depth: 50\n"
    "    skeleton_topic: /camera/skeletons\n");
  auto c = fabl_dds_node::load_node_config(path);
  EXPECT_EQ(c.skeleton_qos.reliability, "reliable");
  EXPECT_EQ(c.skeleton_qos.depth, 50);
  fabl_dds_node::apply_override(c, "qos_overrides./fabl/behaviors.publisher.durability:=transient_local");
  EXPECT_EQ(c.behavior_qos.durability, "transient_local");
  expect_config_error([&] {fabl_dds_node::apply_override(c, "qos_overrides./other.publisher.depth:=3");},
    "the subscription /camera/skeletons and the publisher /fabl/behaviors");
  expect_config_error([&] {fabl_dds_node::apply_override(c, "qos_overrides./fabl/behaviors.subscription.depth:=3");},
    "this node's endpoints");
  expect_config_error([&] {fabl_dds_node::apply_override(c, "qos_overrides./fabl/behaviors.publisher.deadline:=3");},
    "unknown policy 'deadline'");
  expect_config_error([&] {fabl_dds_node::apply_override(c, "qos_overrides./fabl/behaviors.publisher.history:=keep_all");},
    "only keep_last");
  expect_config_error([&] {fabl_dds_node::apply_override(c, "qos_overrides.depth:=3");}, "expected qos_overrides.<topic>");
  c.behavior_qos.depth = 0;
  expect_config_error([&] {c.validate();}, "depth");
}

TEST(NodeConfig, parameter_files_are_found_by_full_name_name_or_wildcard)
{
  const fabl_dds_node::NodeName renamed{"recognizer", "/perception"};
  auto c = fabl_dds_node::load_node_config(write("/perception/recognizer:\n  ros__parameters:\n    stride: 4\n"), renamed);
  EXPECT_EQ(c.streaming.stride, 4);
  c = fabl_dds_node::load_node_config(write("recognizer:\n  ros__parameters:\n    stride: 5\n"), renamed);
  EXPECT_EQ(c.streaming.stride, 5);
  c = fabl_dds_node::load_node_config(write("/**:\n  ros__parameters:\n    stride: 6\n"), renamed);
  EXPECT_EQ(c.streaming.stride, 6);
  expect_config_error([&] {fabl_dds_node::load_node_config(write("fabl_dds_node:\n  ros__parameters: {}\n"), renamed);},
    "expected 'recognizer: ros__parameters");
}

TEST(NodeConfig, parameter_files_of_the_wrong_shape_are_errors_naming_the_file)
{
  // From ../shared/fuzz_findings: a file that is one scalar; an alias that contains itself (flatten()
  // recursed until the stack ran out); a window of 600 million frames (overflowed the window's sizes).
  const auto scalar = write("fabl_dds_node\n");
  expect_config_error([&] {fabl_dds_node::load_node_config(scalar);}, "expected 'fabl_dds_node: ros__parameters");
  expect_config_error([&] {fabl_dds_node::load_node_config(scalar);}, scalar);
  const auto alias = write("fabl_dds_node:\n  ros__parameters: &p\n    q: *p\n");
  expect_config_error([&] {fabl_dds_node::load_node_config(alias);}, "nested deeper than 8 levels");
  const auto huge = write("fabl_dds_node:\n  ros__parameters:\n    model: m.yaml\n    window_frames: 600000000\n");
  expect_config_error([&] {fabl_dds_node::resolve_node_config(huge, {});}, "window_frames");
  const auto list_key = write("fabl_dds_node:\n  ros__parameters:\n    ? [a, b]\n    : 1\n");
  expect_config_error([&] {fabl_dds_node::load_node_config(list_key);}, "expected a name");
  const std::string shared = FABL_FUZZ_FINDINGS_DIR;
  for (const char * name : {"params_scalar.yaml", "params_recursive_alias.yaml", "params_window_frames_huge.yaml"}) {
    const std::string path = shared + "/" + name;
    if (!std::ifstream(path)) {
      std::printf("note: %s absent: only the restated fixtures are checked\n", path.c_str());
      continue;
    }
    expect_config_error([&] {fabl_dds_node::resolve_node_config(path, {"model:=m.yaml"});}, path);
  }
}

}  // namespace
