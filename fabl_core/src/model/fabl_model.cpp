#include "fabl_core/model/fabl_model.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "fabl_core/errors.hpp"
#include "common/column_products.hpp"

namespace fabl_core
{

const char * to_string(FeatureKind kind) {return kind == FeatureKind::pyramid ? "pyramid" : "histogram";}

int FablModel::feature_joint_count() const
{
  return feature_joints.empty() ? layout.size() : static_cast<int>(feature_joints.size());
}

int FablModel::feature_torso() const
{
  if (feature_joints.empty()) {return layout.torso;}
  const auto it = std::find(feature_joints.begin(), feature_joints.end(), layout.torso);
  return it == feature_joints.end() ? -1 : static_cast<int>(it - feature_joints.begin());
}

SkeletonSequence FablModel::feature_sequence(const SkeletonSequence & sequence) const
{
  if (feature_joints.empty()) {return sequence;}
  SkeletonSequence out;
  out.joint_count = feature_joint_count();
  out.timestamps = sequence.timestamps;
  out.positions.resize(sequence.positions.rows(), 3 * out.joint_count);
  for (int k = 0; k < out.joint_count; ++k) {
    out.positions.middleCols(3 * k, 3) = sequence.positions.middleCols(3 * layout_joint(k), 3);
  }
  return out;
}

int FablModel::expected_dimension() const
{
  const int J = feature_joint_count();
  return kind == FeatureKind::pyramid ? pyramid.dimension(J) : recipe.dimension(J);
}

std::string FablModel::modality_name(int m) const
{
  return kind == FeatureKind::pyramid ? pyramid.modality_name(m) : fabl_core::modality_name(m);
}

GroupStructure FablModel::feature_groups() const
{
  const int J = feature_joint_count();
  return kind == FeatureKind::pyramid ? pyramid_feature_groups(pyramid, J) : histogram_feature_groups(recipe, J);
}

void FablModel::validate_feature_joints() const
{
  if (feature_joints.empty()) {return;}
  if (kind != FeatureKind::pyramid) {throw InvalidInput("model: a body-part selection needs the pyramid recipe");}
  for (std::size_t k = 0; k < feature_joints.size(); ++k) {
    const int j = feature_joints[k];
    if (j < 0 || j >= layout.size() || (k > 0 && j <= feature_joints[k - 1])) {
      throw InvalidInput("model: feature joints must be distinct joints of layout '" + layout.name + "' in layout order");
    }
  }
  if (feature_torso() < 0) {
    throw InvalidInput("model: the feature joints must include the torso '" +
            layout.joints[static_cast<std::size_t>(layout.torso)].name + "'");
  }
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
  validate_feature_joints();
  if (pyramid.has_couplings() && (kind != FeatureKind::pyramid || pyramid.couplings != mirrored_joint_pairs(layout, feature_joints))) {
    throw InvalidInput("model: the left-right couplings must be the mirrored joint pairs of layout '" + layout.name +
            "' among the feature joints (what a model file's 'couplings: true' stands for)");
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
  if (!(std::isfinite(feature_clip) && feature_clip >= 0.0)) {
    throw InvalidInput("model: feature clip " + std::to_string(feature_clip) + " is not a finite number >= 0");
  }
  if (feature_clip > 0.0 && feature_mean.size() == 0) {
    throw InvalidInput("model: a feature clip needs the standardisation it clamps (the model has none)");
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

Classification FablModel::classify_features(const Eigen::Ref<const Eigen::VectorXd> & x) const
{
  Classification c;
  c.scores.resize(weights.cols());
  if (x.innerStride() == 1) {
    detail::column_products(weights.data(), weights.rows(), weights.cols(), x.data(), c.scores.data());
  } else {
    const Eigen::VectorXd contiguous = x;
    detail::column_products(weights.data(), weights.rows(), weights.cols(), contiguous.data(), c.scores.data());
  }
  c.scores += bias;
  c.scores.maxCoeff(&c.label);
  return c;
}

Eigen::VectorXd FablModel::features(const SkeletonSequence & sequence) const
{
  if (sequence.joint_count != layout.size()) {
    throw InvalidInput("sequence has " + std::to_string(sequence.joint_count) + " joints, layout '" + layout.name +
            "' has " + std::to_string(layout.size()));
  }
  Eigen::VectorXd x = kind == FeatureKind::pyramid ?
    (feature_joints.empty() ? pyramid_features(sequence, layout.torso, pyramid) :
    pyramid_features(feature_sequence(sequence), feature_torso(), pyramid)) :
    histogram_features(sequence, layout.torso, recipe, ranges);
  return feature_mean.size() > 0 ? standardized(x) : x;
}

Eigen::VectorXd FablModel::standardized(const Eigen::Ref<const Eigen::VectorXd> & raw) const
{
  if (feature_mean.size() == 0) {return raw;}
  Eigen::VectorXd z = ((raw - feature_mean).array() / feature_scale.array()).matrix();
  if (feature_clip > 0.0) {z = z.cwiseMax(-feature_clip).cwiseMin(feature_clip);}
  return z;
}

}  // namespace fabl_core
