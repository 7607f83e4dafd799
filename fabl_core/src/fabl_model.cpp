#include "fabl_core/fabl_model.hpp"

#include <string>

#include "fabl_core/errors.hpp"

namespace fabl_core
{

void FablModel::validate() const
{
  layout.validate();
  recipe.validate();
  solver.validate();
  if (ranges.joint_count != layout.size()) {
    throw InvalidInput("model: ranges are for " + std::to_string(ranges.joint_count) + " joints, the layout has " +
            std::to_string(layout.size()));
  }
  ranges.validate();
  if (class_names.size() < 2) {throw InvalidInput("model: needs at least 2 classes");}
  const int d = recipe.dimension(layout.size());
  if (weights.rows() != d || weights.cols() != class_count()) {
    throw InvalidInput("model: weights are " + std::to_string(weights.rows()) + " x " + std::to_string(weights.cols()) +
            ", expected " + std::to_string(d) + " features x " + std::to_string(class_count()) + " classes");
  }
  if (bias.size() != class_count()) {
    throw InvalidInput("model: bias has " + std::to_string(bias.size()) + " entries, expected " +
            std::to_string(class_count()));
  }
  if (!weights.allFinite() || !bias.allFinite()) {throw InvalidInput("model: weights or bias are not finite");}
}

Eigen::VectorXd FablModel::features(const SkeletonSequence & sequence) const
{
  if (sequence.joint_count != layout.size()) {
    throw InvalidInput("sequence has " + std::to_string(sequence.joint_count) + " joints, layout '" + layout.name +
            "' has " + std::to_string(layout.size()));
  }
  return histogram_features(sequence, layout.torso, recipe, ranges);
}

}  // namespace fabl_core
