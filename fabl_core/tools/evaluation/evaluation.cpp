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

Selection select_hyperparameters(
  const std::vector<const LabeledSequence *> & training, const JointLayout & layout,
  const std::vector<std::string> & class_names, const TrainingOptions & options, const HyperparameterGrid & grid)
{
  if (training.size() < 2) {throw InvalidInput("hyperparameter selection needs at least two training sequences");}
  // Inner folds: leave one training subject out, or for a single subject a round-robin split of its
  // sequences (sorted by id, so that repetitions of every action spread over the folds).
  std::set<int> subjects;
  for (const auto * s : training) {subjects.insert(s->subject);}
  std::vector<std::vector<const LabeledSequence *>> fold_test;
  if (subjects.size() >= 2) {
    for (int subj : subjects) {
      fold_test.emplace_back();
      for (const auto * s : training) {if (s->subject == subj) {fold_test.back().push_back(s);}}
    }
  } else {
    auto sorted = training;
    std::sort(sorted.begin(), sorted.end(), [](const auto * a, const auto * b) {return a->id < b->id;});
    fold_test.resize(static_cast<std::size_t>(std::max(2, grid.single_subject_folds)));
    for (std::size_t i = 0; i < sorted.size(); ++i) {fold_test[i % fold_test.size()].push_back(sorted[i]);}
  }
  const std::vector<int> levels = options.kind == FeatureKind::pyramid ? grid.levels : std::vector<int>{options.pyramid.levels};
  // Mean class accuracy of @p o over the inner folds.
  const auto inner_accuracy = [&](const TrainingOptions & o) {
      ConfusionMatrix c(static_cast<int>(class_names.size()));
      for (const auto & test : fold_test) {
        std::vector<const LabeledSequence *> train;
        for (const auto * s : training) {
          if (std::find(test.begin(), test.end(), s) == test.end()) {train.push_back(s);}
        }
        if (train.empty() || test.empty()) {continue;}
        const FablModel m = train_model(train, layout, class_names, o);
        for (const auto * s : test) {c.add(s->label, m.classify(s->skeleton).label);}
      }
      return c.mean_class_accuracy();
    };
  Selection best;
  best.inner_accuracy = -1.0;
  best.keep_joints = options.keep_joints;
  for (int lv : levels) {
    for (double gm : grid.gamma_modality) {
      for (double gj : grid.gamma_joint) {
        TrainingOptions o = options;
        o.pyramid.levels = lv;
        o.solver.gamma_modality = gm;
        o.solver.gamma_joint = gj;
        const double accuracy = inner_accuracy(o);
        ++best.candidates;
        // Ties go to the candidate tried last: levels ascend outermost, then the gammas, so the deepest
        // pyramid wins a tie, and within one depth the larger gammas (the sparser model).
        if (accuracy >= best.inner_accuracy) {
          best.inner_accuracy = accuracy;
          best.gamma_modality = gm;
          best.gamma_joint = gj;
          best.levels = lv;
        }
      }
    }
  }
  // Then the body-part selection with those fixed (unless the caller fixed it): one more inner
  // cross-validation per count rather than a grid that many times larger.
  if (options.kind == FeatureKind::pyramid && options.keep_joints == 0) {
    for (int k : grid.keep_joints) {
      if (k <= 0 || k >= layout.size()) {continue;}
      TrainingOptions o = options;
      o.pyramid.levels = best.levels;
      o.solver.gamma_modality = best.gamma_modality;
      o.solver.gamma_joint = best.gamma_joint;
      o.keep_joints = k;
      const double accuracy = inner_accuracy(o);
      ++best.candidates;
      if (accuracy >= best.inner_accuracy) {   // ties: the smaller selection, the cheaper model
        best.inner_accuracy = accuracy;
        best.keep_joints = k;
      }
    }
  }
  return best;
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
