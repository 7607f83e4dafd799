#include "fabl_core/training.hpp"

#include <string>

#include "fabl_core/errors.hpp"

namespace fabl_core
{

/// A training feature whose spread is below this is constant: it is not scaled.
constexpr double kMinFeatureScale = 1e-9;

Eigen::MatrixXd feature_matrix(const FablModel & model, const std::vector<const LabeledSequence *> & sequences)
{
  Eigen::MatrixXd X(model.expected_dimension(), static_cast<Eigen::Index>(sequences.size()));
  for (std::size_t s = 0; s < sequences.size(); ++s) {
    try {
      X.col(static_cast<Eigen::Index>(s)) = model.features(sequences[s]->skeleton);
    } catch (const InvalidInput & e) {
      throw InvalidInput("sequence '" + sequences[s]->id + "': " + e.what());
    }
  }
  return X;
}

FablModel train_model(
  const std::vector<const LabeledSequence *> & training, const JointLayout & layout,
  const std::vector<std::string> & class_names, const TrainingOptions & options, FablFit * fit_out)
{
  if (training.empty()) {throw InvalidInput("no training sequences");}
  options.recipe.validate();
  options.pyramid.validate();
  options.solver.validate();
  layout.validate();

  FablModel model;
  model.layout = layout;
  model.kind = options.kind;
  model.recipe = options.recipe;
  model.pyramid = options.pyramid;
  model.solver = options.solver;
  model.class_names = class_names;
  if (options.kind == FeatureKind::pyramid) {
    model.ranges.joint_count = layout.size();   // unused by this kind
  } else if (options.fixed_ranges) {
    model.ranges = *options.fixed_ranges;
  } else {
    std::vector<const SkeletonSequence *> skeletons;
    for (const auto * s : training) {skeletons.push_back(&s->skeleton);}
    model.ranges = fit_histogram_ranges(skeletons, layout.torso);
  }
  if (model.ranges.joint_count != layout.size()) {
    throw InvalidInput("histogram ranges are for " + std::to_string(model.ranges.joint_count) +
            " joints, layout '" + layout.name + "' has " + std::to_string(layout.size()));
  }

  std::vector<int> labels;
  for (const auto * s : training) {labels.push_back(s->label);}
  Eigen::MatrixXd X = feature_matrix(model, training);
  if (options.standardize) {
    // Fitted on the training sequences only; a constant feature keeps scale 1 (it is centred to 0).
    model.feature_mean = X.rowwise().mean();
    X.colwise() -= model.feature_mean;
    model.feature_scale = (X.array().square().rowwise().mean().sqrt()).matrix();
    for (Eigen::Index k = 0; k < model.feature_scale.size(); ++k) {
      if (!(model.feature_scale(k) > kMinFeatureScale)) {model.feature_scale(k) = 1.0;}
    }
    X.array().colwise() /= model.feature_scale.array();
  }
  const Eigen::MatrixXd Y = one_hot(labels, static_cast<int>(class_names.size()));
  FablFit fit = fit_fabl(X, Y, model.feature_groups(), options.solver);
  model.weights = std::move(fit.weights);
  model.bias = std::move(fit.bias);
  if (fit_out) {*fit_out = std::move(fit);}
  return model;
}

}  // namespace fabl_core
