#pragma once
/// @file dataset.hpp
/// A labelled collection of skeleton sequences recorded with one joint layout.

#include <string>
#include <vector>

#include "fabl_core/skeleton/joint_layout.hpp"
#include "fabl_core/skeleton/skeleton_sequence.hpp"

namespace fabl_core
{

struct Dataset
{
  std::string name;
  JointLayout layout;
  std::vector<std::string> class_names;
  std::vector<LabeledSequence> sequences;

  /// The distinct subjects, ascending.
  std::vector<int> subjects() const;
};

}  // namespace fabl_core
