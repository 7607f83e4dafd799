#include "fabl_core/fabl_model.hpp"

#include <string>

#include "fabl_core/errors.hpp"

namespace fabl_core
{

const char * to_string(FeatureKind kind) {return kind == FeatureKind::pyramid ? "pyramid" : "histogram";}

int FablModel::expected_dimension() const
{
  return kind == FeatureKind::pyramid ? pyramid.dimension(layout.size()) : recipe.dimension(layout.size());
}

GroupStructure FablModel::feature_groups() const
{
  return kind == FeatureKind::pyramid ? pyramid_feature_groups(pyramid, layout.size()) :
         histogram_feature_groups(recipe, layout.size());
}

void FablModel::validate() const
{
  layout.validate();
  solver.validate();
  if (kind == FeatureKind::histogram) {
    recipe.validate();
    if (ranges.joint_count != layout.size()) {
      throw InvalidInput("model: ranges are for " + std::to_string(ranges.joint_count) + " joints, the layout has " +
              std::to_string(layout.size()));
    }
    ranges.validate();
  } else {
    pyramid.validate();
  }
  if (class_names.size() < 2) {throw InvalidInput("model: needs at least 2 classes");}
  const int d = expected_dimension();
  if (feature_mean.size() != feature_scale.size() || (feature_mean.size() != 0 && feature_mean.size() != d)) {
    throw InvalidInput("model: standardisation has " + std::to_string(feature_mean.size()) + " means and " +
            std::to_string(feature_scale.size()) + " scales for " + std::to_string(d) + " features");
  }
  if (!feature_mean.allFinite() || !feature_scale.allFinite() || (feature_scale.size() > 0 && feature_scale.minCoeff() <= 0)) {
    throw InvalidInput("model: standardisation is not finite or has a scale <= 0");
  }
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
  Eigen::VectorXd x = kind == FeatureKind::pyramid ? pyramid_features(sequence, layout.torso, pyramid) :
    histogram_features(sequence, layout.torso, recipe, ranges);
  if (feature_mean.size() > 0) {x = ((x - feature_mean).array() / feature_scale.array()).matrix();}
  return x;
}

}  // namespace fabl_core
