#include "fabl_core/features/group_structure.hpp"

#include <string>

#include "fabl_core/errors.hpp"

namespace fabl_core
{

void GroupStructure::validate() const
{
  if (modality_of.size() != joint_of.size()) {
    throw InvalidInput(
            "group structure: " + std::to_string(modality_of.size()) + " modality indices but " +
            std::to_string(joint_of.size()) + " joint indices");
  }
  for (std::size_t k = 0; k < modality_of.size(); ++k) {
    if (modality_of[k] < 0 || modality_of[k] >= modality_count || joint_of[k] < 0 || joint_of[k] >= joint_count) {
      throw InvalidInput("group structure: coordinate " + std::to_string(k) + " has a group index out of range");
    }
  }
}

}  // namespace fabl_core
