#pragma once
// Internal: the layout's YAML form, shared by layout files and model files (which embed their layout).

#include <string>

#include <yaml-cpp/yaml.h>

#include "fabl_core/skeleton/joint_layout.hpp"

namespace fabl_core::detail
{

/// @throws ParseError naming @p source and the line.
JointLayout joint_layout_from_yaml(const YAML::Node & root, const std::string & source);
void emit_joint_layout(YAML::Emitter & out, const JointLayout & layout);

}  // namespace fabl_core::detail
