#include "fabl_core/evaluation/evaluation.hpp"

#include <algorithm>
#include <set>
#include <string>

#include "fabl_core/errors.hpp"

namespace fabl_core
{

Eigen::MatrixXd ConfusionMatrix::row_normalized() const
{
  Eigen::MatrixXd r = counts.cast<double>();
  for (Eigen::Index i = 0; i < r.rows(); ++i) {
    const double s = r.row(i).sum();
    if (s > 0) {r.row(i) /= s;}
  }
  return r;
}

double ConfusionMatrix::mean_class_accuracy() const
{
  const Eigen::MatrixXd r = row_normalized();
  double sum = 0.0;
  int present = 0;
  for (Eigen::Index i = 0; i < r.rows(); ++i) {
    if (counts.row(i).sum() > 0) {
      sum += r(i, i);
      ++present;
    }
  }
  return present > 0 ? 100.0 * sum / present : 0.0;
}

double ConfusionMatrix::overall_accuracy() const
{
  const int n = total();
  return n > 0 ? 100.0 * counts.diagonal().sum() / n : 0.0;
}

std::vector<std::vector<int>> leave_one_subject_out(const Dataset & dataset)
{
  std::vector<std::vector<int>> folds;
  for (int s : dataset.subjects()) {folds.push_back({s});}
  return folds;
}

EvaluationResult cross_validate(
  const Dataset & dataset, const std::vector<std::vector<int>> & test_subject_folds,
  const TrainingOptions & options, const ProgressCallback & progress, const HyperparameterGrid * grid)
{
  EvaluationResult result;
  result.class_names = dataset.class_names;
  result.confusion = ConfusionMatrix(static_cast<int>(dataset.class_names.size()));
  const int folds = static_cast<int>(test_subject_folds.size());
  for (int f = 0; f < folds; ++f) {
    const auto & test_subjects = test_subject_folds[static_cast<std::size_t>(f)];
    std::vector<const LabeledSequence *> train, test;
    for (const auto & s : dataset.sequences) {
      const bool is_test = std::find(test_subjects.begin(), test_subjects.end(), s.subject) != test_subjects.end();
      (is_test ? test : train).push_back(&s);
    }
    if (train.empty() || test.empty()) {
      throw InvalidInput("fold " + std::to_string(f + 1) + " has " + std::to_string(train.size()) + " training and " +
              std::to_string(test.size()) + " test sequences; both must be non-empty");
    }
    TrainingOptions chosen = options;
    std::optional<Selection> selection;
    if (grid) {
      if (progress) {progress(f, folds, "selecting hyperparameters on the " + std::to_string(train.size()) + " training sequences");}
      selection = select_hyperparameters(train, dataset.layout, dataset.class_names, options, *grid);
      chosen = selection->applied_to(options);
    }
    if (progress) {progress(f, folds, "training on " + std::to_string(train.size()) + " sequences");}
    FablFit fit;
    const FablModel model = train_model(train, dataset.layout, dataset.class_names, chosen, &fit);
    if (progress) {progress(f, folds, "testing on " + std::to_string(test.size()) + " sequences");}

    FoldResult fold;
    fold.test_subjects = test_subjects;
    fold.selection = selection;
    fold.training_samples = static_cast<int>(train.size());
    fold.test_samples = static_cast<int>(test.size());
    fold.iterations = fit.iterations;
    fold.converged = fit.converged;
    fold.confusion = ConfusionMatrix(model.class_count());
    for (const auto * s : test) {
      const int predicted = model.classify(s->skeleton).label;
      fold.confusion.add(s->label, predicted);
      result.confusion.add(s->label, predicted);
    }
    result.folds.push_back(std::move(fold));
  }
  return result;
}

}  // namespace fabl_core
