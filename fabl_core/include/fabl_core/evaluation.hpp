#pragma once
/// @file evaluation.hpp
/// Subject-wise cross-validation and the accuracy figures the paper reports.

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fabl_core/dataset.hpp"
#include "fabl_core/training.hpp"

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

struct FoldResult
{
  std::vector<int> test_subjects;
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
EvaluationResult cross_validate(
  const Dataset & dataset, const std::vector<std::vector<int>> & test_subject_folds,
  const TrainingOptions & options, const ProgressCallback & progress = nullptr);

/// One fold per subject (leave one subject out); for two subjects the paper's 2-fold protocol.
std::vector<std::vector<int>> leave_one_subject_out(const Dataset & dataset);

}  // namespace fabl_core
