#pragma once
/// @file message_definitions.hpp
/// The messages' definitions as rosbag2 stores them with each topic (encoding `ros2msg`): the type's .msg
/// text, then every message type it uses, each once, after a line of 80 '=' and `MSG: <package>/<Type>`.
/// Tools that decode bags without the types installed (rosbag2's MCAP readers, Foxglove, mcap-cli) read
/// the fields from there.

#include <cstddef>
#include <string>

namespace fabl_idl
{

/// The `ros2msg` definition of @p type ("package/msg/Type", as ROS 2 names types in bags); empty for a
/// type that this package does not define.
std::string ros2msg_definition(const std::string & type);

namespace detail
{
struct MessageText
{
  const char * type;   ///< package/msg/Type
  const char * text;   ///< the .msg file as written
};
extern const MessageText kMessageTexts[];
extern const std::size_t kMessageTextCount;
}  // namespace detail

}  // namespace fabl_idl
