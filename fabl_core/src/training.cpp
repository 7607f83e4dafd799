#include "fabl_core/training.hpp"

#include <string>

#include "fabl_core/errors.hpp"

namespace fabl_core
{

Eigen::MatrixXd feature_matrix(const FablModel & model, const std::vector<const LabeledSequence *> & sequences)
{
  Eigen::MatrixXd X(model.recipe.dimension(model.layout.size()), static_cast<Eigen::Index>(sequences.size()));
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
  options.solver.validate();
  layout.validate();

  FablModel model;
  model.layout = layout;
  model.recipe = options.recipe;
  model.solver = options.solver;
  model.class_names = class_names;
  if (options.fixed_ranges) {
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
  const Eigen::MatrixXd X = feature_matrix(model, training);
  const Eigen::MatrixXd Y = one_hot(labels, static_cast<int>(class_names.size()));
  FablFit fit = fit_fabl(X, Y, histogram_feature_groups(model.recipe, layout.size()), options.solver);
  model.weights = std::move(fit.weights);
  model.bias = std::move(fit.bias);
  if (fit_out) {*fit_out = std::move(fit);}
  return model;
}

}  // namespace fabl_core
