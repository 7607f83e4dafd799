#pragma once
/// @file evaluation.hpp
/// Subject-wise cross-validation and the accuracy figures the paper reports.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fabl_core/datasets/dataset.hpp"
#include "fabl_core/learning/training.hpp"

namespace fabl_core
{

/// counts(t, p): test samples of true class t predicted as p.
struct ConfusionMatrix
{
  Eigen::MatrixXi counts;

  explicit ConfusionMatrix(int classes = 0) : counts(Eigen::MatrixXi::Zero(classes, classes)) {}
  void add(int truth, int predicted) {counts(truth, predicted) += 1;}
  int total() const {return counts.sum();}
  /// Rows divided by their sums (rows without samples stay zero).
  Eigen::MatrixXd row_normalized() const;
  /// Mean of the row-normalised diagonal over the classes that have test samples, in percent; the paper's figure.
  double mean_class_accuracy() const;
  /// Correct / all, in percent.
  double overall_accuracy() const;
};

/// Candidate hyperparameters, tried by cross-validation inside the training data of each fold.
struct HyperparameterGrid
{
  std::vector<double> gamma_modality{0.01, 0.1, 1.0, 10.0};
  std::vector<double> gamma_joint{0.01, 0.1, 1.0, 10.0};
  /// Pyramid recipe only. 4 was in the grid until the second moments came; the selection had chosen 2
  /// levels in all 16 outer folds of the four data sets (training subjects only), so it left, to keep
  /// MSR Action3D cs20's selection within a minute.
  std::vector<int> levels{2, 3};
  /// Body-part selections tried once the others are chosen, with those fixed (pyramid recipe only;
  /// 0: all joints; counts at or above the layout's joint count are skipped). Ties go to the later,
  /// smaller selection: the cheaper model.
  std::vector<int> keep_joints{0, 12, 10, 8};
  /// Second moments (PyramidRecipe::second_moments) tried after the gammas and levels, with those fixed
  /// (pyramid recipe only; values equal to the options' own are the candidate already fitted): without
  /// them unless with them the inner accuracy is higher by more than the standard error of the paired,
  /// fold-by-fold differences (off with one_standard_error: the higher, ties to without).
  std::vector<bool> second_moments{false, true};
  /// The mirror augmentation (TrainingOptions::mirror) tried next, the same way and by the same rule, when
  /// this holds a value other than the options' own (layouts without left and right joints: never). Not by
  /// default: on the training subjects of MSR Action3D and UTKinect it lost as often as it won.
  std::vector<bool> mirror{false};
  /// Whole other recipes tried last, each against the choice so far: complete options (feature kind,
  /// recipe, gammas, crops), such as the paper's histograms. One is taken only if its inner accuracy is
  /// higher by more than the standard error of the paired, fold-by-fold differences (of several, the
  /// highest); the body-part selection is then not tried (it needs the pyramid recipe).
  std::vector<TrainingOptions> other_recipes;
  /// Inner folds when the training data hold a single subject (then split by sequence).
  int single_subject_folds{4};
  /// At most this many inner folds by subject: with more training subjects, several share a fold (dealt
  /// round-robin in ascending order). Each fold costs a fit of every candidate.
  int max_inner_folds{5};
  /// Of the candidates within one standard error (over the inner folds) of the best inner accuracy, take
  /// the simplest: the shallowest pyramid, then the largest gamma_joint, then gamma_modality. Off: the best
  /// (on a tie the deepest pyramid, then the larger gammas).
  bool one_standard_error{true};
  /// Fit the gammas of one depth and inner fold as a path, each from the previous fit's weights.
  bool warm_start{true};
  /// IRLS iteration limit of the inner fits (at most the options' own). They only rank candidates, and
  /// the last iterations of the sparse ones shrink groups already on their way to zero (MSR Action3D
  /// cs20: the same choice and accuracy with 20 as with 50, in half the time); the final model is fitted
  /// with the options' limit.
  int inner_max_iterations{20};
};

/// What the inner cross-validation chose for one outer fold.
struct Selection
{
  double gamma_modality{0.0};
  double gamma_joint{0.0};
  int levels{0};
  int keep_joints{0};           ///< body-part selection, 0: all joints
  bool second_moments{false};   ///< PyramidRecipe::second_moments
  bool mirror{false};           ///< TrainingOptions::mirror
  /// Set when one of HyperparameterGrid::other_recipes was chosen: the options to train with, whole
  /// (the fields above then describe the choice it beat).
  std::optional<TrainingOptions> other_recipe;
  double inner_accuracy{0.0};   ///< mean class accuracy of the choice in the inner folds, percent
  int candidates{0};

  /// @p options with this choice: the other recipe's options, or the gammas, the pyramid levels, the second
  /// moments, the mirror augmentation and the body-part selection.
  TrainingOptions applied_to(TrainingOptions options) const
  {
    if (other_recipe) {return *other_recipe;}
    options.solver.gamma_modality = gamma_modality;
    options.solver.gamma_joint = gamma_joint;
    options.pyramid.levels = levels;
    options.pyramid.second_moments = second_moments;
    options.mirror = mirror;
    options.keep_joints = keep_joints;
    return options;
  }
};

struct FoldResult
{
  std::vector<int> test_subjects;
  std::optional<Selection> selection;   ///< set when hyperparameters were selected
  int training_samples{0};
  int test_samples{0};
  int iterations{0};
  bool converged{false};
  ConfusionMatrix confusion;
};

struct EvaluationResult
{
  std::vector<std::string> class_names;
  std::vector<FoldResult> folds;
  ConfusionMatrix confusion;    ///< pooled over all folds, as the authors pool their two folds
};

/// Progress of a long evaluation: fold index (0-based), fold count, what is happening.
using ProgressCallback = std::function<void(int fold, int folds, const std::string & stage)>;

/// For each entry of @p test_subject_folds: trains on every other subject, tests on these.
/// @throws InvalidInput when a fold has no training or no test sequences.
/// With @p grid, each fold first selects gamma_modality, gamma_joint (levels, second moments and body
/// parts) by cross-validation on its training sequences only (leave one training subject out; by sequence
/// when there is one subject); the test subjects are never used for any choice.
EvaluationResult cross_validate(
  const Dataset & dataset, const std::vector<std::vector<int>> & test_subject_folds,
  const TrainingOptions & options, const ProgressCallback & progress = nullptr,
  const HyperparameterGrid * grid = nullptr);

/// The inner cross-validation on its own: picks the best candidate of @p grid for @p training.
/// @throws InvalidInput for fewer than two sequences.
Selection select_hyperparameters(
  const std::vector<const LabeledSequence *> & training, const JointLayout & layout,
  const std::vector<std::string> & class_names, const TrainingOptions & options, const HyperparameterGrid & grid);

/// One fold per subject (leave one subject out); for two subjects the paper's 2-fold protocol.
std::vector<std::vector<int>> leave_one_subject_out(const Dataset & dataset);

}  // namespace fabl_core
