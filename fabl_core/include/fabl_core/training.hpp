#pragma once
/// @file training.hpp
/// From labelled sequences to a FablModel: histogram ranges, features, the solver.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fabl_core/fabl_model.hpp"
#include "fabl_core/skeleton_sequence.hpp"

namespace fabl_core
{

struct TrainingOptions
{
  FeatureKind kind{FeatureKind::histogram};
  HistogramRecipe recipe;             ///< histogram kind; recipe.name names the recipe of either kind
  PyramidRecipe pyramid;              ///< pyramid kind
  /// Standardise every feature with the training mean and standard deviation (pyramid features mix
  /// scales; the authors' histograms are already normalised and are left as they are by default).
  bool standardize{false};
  SolverSettings solver;
  /// Ranges to use as they are (the authors published theirs); when empty they are fitted on the
  /// training sequences only, so that nothing is learned from test subjects.
  std::optional<HistogramRanges> fixed_ranges;
};

/// Feature matrix [d x n] of @p sequences, one column each.
Eigen::MatrixXd feature_matrix(const FablModel & model, const std::vector<const LabeledSequence *> & sequences);

/// Trains a model on @p training. @p fit, when given, receives the solver's report.
/// @throws InvalidInput for no sequences, labels outside class_names, sequences that do not fit the layout.
FablModel train_model(
  const std::vector<const LabeledSequence *> & training, const JointLayout & layout,
  const std::vector<std::string> & class_names, const TrainingOptions & options, FablFit * fit = nullptr);

}  // namespace fabl_core
