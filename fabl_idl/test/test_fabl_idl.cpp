// The generated types carry ROS 2's names and serialise as plain CDR in the layout ROS 2 uses.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastrtps/rtps/common/SerializedPayload.h>

#include "fabl_idl/message_definitions.hpp"
#include "fabl_idl/msg/BehaviorPubSubTypes.h"
#include "fabl_idl/msg/SkeletonArrayPubSubTypes.h"

namespace
{

TEST(FablIdl, types_are_registered_under_ros2_names)
{
  fabl_idl::msg::SkeletonArrayPubSubType skeletons;
  fabl_idl::msg::BehaviorPubSubType behavior;
  EXPECT_STREQ(skeletons.getName(), "fabl_idl::msg::dds_::SkeletonArray_");
  EXPECT_STREQ(behavior.getName(), "fabl_idl::msg::dds_::Behavior_");
}

TEST(FablIdl, header_serialises_as_ros2_std_msgs_header)
{
  // ROS 2 CDR of a Behavior starts with the encapsulation (00 01: plain CDR, little endian, options 0),
  // then Header = Time {int32 sec, uint32 nanosec} and string frame_id (uint32 length incl. NUL, bytes).
  fabl_idl::msg::Behavior b;
  b.header().stamp().sec(7);
  b.header().stamp().nanosec(500);
  b.header().frame_id("cam");
  b.person_id(3);
  b.label("pour");
  fabl_idl::msg::BehaviorPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&b)());
  ASSERT_TRUE(type.serialize(&b, &payload));
  const unsigned char * d = payload.data;
  EXPECT_EQ(d[0], 0x00);
  EXPECT_EQ(d[1], 0x01);
  auto u32 = [&](int at) {return static_cast<uint32_t>(d[at] | d[at + 1] << 8 | d[at + 2] << 16 | d[at + 3] << 24);};
  EXPECT_EQ(u32(4), 7u);      // sec
  EXPECT_EQ(u32(8), 500u);    // nanosec
  EXPECT_EQ(u32(12), 4u);     // strlen("cam") + 1
  EXPECT_EQ(std::string(reinterpret_cast<const char *>(d + 16), 3), "cam");
  EXPECT_EQ(u32(20), 3u);     // person_id, after the string's NUL and padding to 4

  fabl_idl::msg::Behavior back;
  ASSERT_TRUE(type.deserialize(&payload, &back));
  EXPECT_EQ(back.label(), "pour");
  EXPECT_EQ(back.header().frame_id(), "cam");
}

TEST(FablIdl, idl_comes_from_the_ros2_translator)
{
  std::ifstream in(std::string(FABL_IDL_RAW_DIR) + "/fabl_idl/msg/Skeleton.idl");
  ASSERT_TRUE(in) << "translator output missing";
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_NE(s.str().find("generated from rosidl_adapter"), std::string::npos);
  EXPECT_NE(s.str().find("std_msgs::msg::Header header;"), std::string::npos);
  EXPECT_NE(s.str().find("sequence<double> positions;"), std::string::npos);
}

/// The types named after "MSG: " in a ros2msg definition, in order.
std::vector<std::string> sections(const std::string & definition)
{
  std::vector<std::string> out;
  const std::string separator = std::string(80, '=') + "\nMSG: ";
  for (auto at = definition.find(separator); at != std::string::npos; at = definition.find(separator, at + 1)) {
    const auto begin = at + separator.size();
    out.push_back(definition.substr(begin, definition.find('\n', begin) - begin));
  }
  return out;
}

TEST(FablIdl, a_definition_carries_every_type_it_uses_once_as_rosbag2_stores_it)
{
  // MarkerArray uses Marker, which uses types of four packages, some twice (Header, Point) and some by
  // their short name within visualization_msgs (MeshFile, UVCoordinate).
  const auto d = fabl_idl::ros2msg_definition("visualization_msgs/msg/MarkerArray");
  ASSERT_EQ(d.rfind("# visualization_msgs/msg/MarkerArray", 0), 0u) << d.substr(0, 200);
  auto used = sections(d);
  EXPECT_EQ(used.front(), "visualization_msgs/Marker");
  std::sort(used.begin(), used.end());
  const std::vector<std::string> expected{"builtin_interfaces/Duration", "builtin_interfaces/Time", "geometry_msgs/Point",
    "geometry_msgs/Pose", "geometry_msgs/Quaternion", "geometry_msgs/Vector3", "sensor_msgs/CompressedImage",
    "std_msgs/ColorRGBA", "std_msgs/Header", "visualization_msgs/Marker", "visualization_msgs/MeshFile",
    "visualization_msgs/UVCoordinate"};
  EXPECT_EQ(used, expected);
  EXPECT_NE(d.find("MSG: geometry_msgs/Quaternion\n# geometry_msgs/msg/Quaternion as ROS 2 defines it (identity by default).\nfloat64 x 0\n"),
    std::string::npos) << "a section holds its type's .msg text";

  // A type without message fields has no sections; the project's own, with the std_msgs they use.
  EXPECT_TRUE(sections(fabl_idl::ros2msg_definition("std_msgs/msg/String")).empty());
  EXPECT_EQ(sections(fabl_idl::ros2msg_definition("fabl_idl/msg/SkeletonArray")),
    (std::vector<std::string>{"std_msgs/Header", "builtin_interfaces/Time", "fabl_idl/Skeleton"}));
  EXPECT_EQ(fabl_idl::ros2msg_definition("no_such_msgs/msg/Thing"), "");
}

}  // namespace
