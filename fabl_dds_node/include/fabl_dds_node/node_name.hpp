#pragma once
/// @file node_name.hpp
/// A ROS 2 node's name and namespace.

#include <string>

namespace fabl_dds_node
{

/// A node's name and namespace, checked as ROS 2 checks them.
struct NodeName
{
  std::string name;
  std::string ns{"/"};

  /// "/ns/name" (or "/name").
  std::string fully_qualified() const;
  /// @throws fabl_core::ConfigError naming what is wrong (ROS 2's rules: a name of letters, digits and
  /// underscores not starting with a digit; a namespace absolute, of such tokens separated by /).
  void validate() const;
};

}  // namespace fabl_dds_node
