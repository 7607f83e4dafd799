#pragma once
/// @file group_structure.hpp
/// The two partitions of the feature coordinates that FABL's structured norms act on.

#include <vector>

namespace fabl_core
{

/// Assigns every feature coordinate k to one group of each partition: a feature modality
/// (modality_of[k]) and a body part (joint_of[k]). A joint's group spans its features in every modality.
struct GroupStructure
{
  std::vector<int> modality_of;   ///< [d], in 0..modality_count-1
  std::vector<int> joint_of;      ///< [d], in 0..joint_count-1
  int modality_count{0};
  int joint_count{0};

  int dimension() const {return static_cast<int>(modality_of.size());}
  /// @throws InvalidInput when the vectors disagree in length or an index is out of range.
  void validate() const;
};

}  // namespace fabl_core
