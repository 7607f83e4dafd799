#pragma once
/// @file ros_arguments.hpp
/// ROS 2's command-line arguments, as `ros2 run` and launch files pass them, for executables that are not
/// rclcpp programs: everything between `--ros-args` and `--` (or the end) is ROS's, the rest the program's.
///   -r / --remap [node:]from:=to   topic remapping; __node:=NAME and __ns:=/NS rename the node
///   -p / --param name:=value       a parameter (as the program's own -p)
///   --params-file FILE             a ROS 2 parameter file
///   -e / --enclave ENCLAVE         the security enclave
/// Names resolve as in ROS 2: an absolute name as it is, a relative one inside the node's namespace,
/// ~/name inside the node's own name.

#include <string>
#include <utility>
#include <vector>

#include "fabl_dds_node/ros_graph.hpp"

namespace fabl_dds_node
{

struct RosArguments
{
  NodeName node;                                               ///< after __node / __ns remapping
  std::vector<std::pair<std::string, std::string>> remaps;     ///< topic rules, from -> to, as written
  std::vector<std::string> params;                             ///< name:=value
  std::vector<std::string> params_files;
  std::string enclave;                                         ///< empty: not given
  std::vector<std::string> program_args;                       ///< argv[0] and the program's own arguments

  /// @p topic resolved against the node and remapped by the first rule that matches it.
  std::string resolve_topic(const std::string & topic) const;
  /// program_args as an argv for the program's own parser (pointing into program_args).
  std::vector<const char *> program_argv() const;
};

/// Splits @p argv into ROS's arguments and the program's; @p default_node names the node unless
/// __node / __ns say otherwise. @throws fabl_core::ConfigError naming the argument at fault.
RosArguments parse_ros_arguments(int argc, const char * const * argv, const NodeName & default_node);

/// @p name resolved as ROS 2 resolves a topic name of @p node (absolute, relative or ~/private).
std::string resolve_name(const std::string & name, const NodeName & node);

}  // namespace fabl_dds_node
