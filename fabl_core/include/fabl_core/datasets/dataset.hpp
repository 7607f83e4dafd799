#pragma once
/// @file dataset.hpp
/// A labelled collection of skeleton sequences recorded with one joint layout.

#include <string>
#include <vector>

#include "fabl_core/skeleton/joint_layout.hpp"
#include "fabl_core/skeleton/skeleton_sequence.hpp"

namespace fabl_core
{

/// Sequences recorded in another layout and mapped onto the data set's (by the layouts' `maps_to`).
struct LayoutMappingNote
{
  std::string from;
  std::string to;
  int sequences{0};
};

struct Dataset
{
  std::string name;
  JointLayout layout;
  std::vector<std::string> class_names;
  std::vector<LabeledSequence> sequences;
  std::vector<LayoutMappingNote> mappings;   ///< empty: every sequence was recorded in `layout`

  /// Counts one more sequence mapped from @p from onto @p to.
  void note_mapping(const std::string & from, const std::string & to);

  /// The distinct subjects, ascending.
  std::vector<int> subjects() const;
};

}  // namespace fabl_core
