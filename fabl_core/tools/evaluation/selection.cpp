// Hyperparameter selection by cross-validation inside one fold's training sequences.
//
// Cost: every candidate is fitted on every inner fold. The features of a pyramid depth do not depend on
// the fold (nor on the gammas), so they are extracted once per depth; each (depth, inner fold) task then
// standardises once and fits every gamma pair, the tasks spread over the cores. Inner fits train on whole
// sequences: temporal crops (TrainingOptions::temporal_crop) would triple n, and the samples form's cost
// with it 27-fold; the model trained with the chosen settings has its crops.

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <string>

#include "common/parallel_for.hpp"
#include "fabl_core/errors.hpp"
#include "fabl_core/evaluation/evaluation.hpp"

namespace fabl_core
{

namespace
{

/// Inner folds as indices into the training sequences: leave one training subject out (with more subjects
/// than max_folds, the subjects in ascending order dealt round-robin into max_folds folds), or for a single
/// subject a round-robin split of its sequences (sorted by id, so that repetitions of every action spread
/// over the folds).
std::vector<std::vector<int>> inner_folds(const std::vector<const LabeledSequence *> & training, int single_subject_folds,
  int max_folds)
{
  std::set<int> subjects;
  for (const auto * s : training) {subjects.insert(s->subject);}
  std::vector<std::vector<int>> test;
  if (subjects.size() >= 2) {
    const std::size_t folds = std::min(subjects.size(), static_cast<std::size_t>(std::max(2, max_folds)));
    test.resize(folds);
    std::size_t k = 0;
    for (int subj : subjects) {
      auto & fold = test[k++ % folds];
      for (std::size_t i = 0; i < training.size(); ++i) {
        if (training[i]->subject == subj) {fold.push_back(static_cast<int>(i));}
      }
    }
  } else {
    std::vector<int> order(training.size());
    for (std::size_t i = 0; i < order.size(); ++i) {order[i] = static_cast<int>(i);}
    std::sort(order.begin(), order.end(), [&](int a, int b) {return training[static_cast<std::size_t>(a)]->id < training[static_cast<std::size_t>(b)]->id;});
    test.resize(static_cast<std::size_t>(std::max(2, single_subject_folds)));
    for (std::size_t i = 0; i < order.size(); ++i) {test[i % test.size()].push_back(order[i]);}
  }
  return test;
}

/// The training sequences that are not among @p test (indices into them): an inner fold's training set.
std::vector<const LabeledSequence *> fold_training(const std::vector<const LabeledSequence *> & training,
  const std::vector<int> & test)
{
  std::vector<const LabeledSequence *> train;
  for (std::size_t i = 0; i < training.size(); ++i) {
    if (std::find(test.begin(), test.end(), static_cast<int>(i)) == test.end()) {train.push_back(training[i]);}
  }
  return train;
}

/// Per inner fold, the confusion of a model trained the ordinary way with @p o on the fold's other
/// training sequences (the folds spread over the cores, one solver thread each).
std::vector<ConfusionMatrix> inner_cross_validation(
  const std::vector<const LabeledSequence *> & training, const std::vector<std::vector<int>> & fold_test,
  const JointLayout & layout, const std::vector<std::string> & class_names, const TrainingOptions & o, int threads)
{
  const int folds = static_cast<int>(fold_test.size());
  std::vector<ConfusionMatrix> per_fold(static_cast<std::size_t>(folds), ConfusionMatrix(static_cast<int>(class_names.size())));
  detail::parallel_for(folds, threads, [&](int f, int) {
      const auto & test = fold_test[static_cast<std::size_t>(f)];
      const auto train = fold_training(training, test);
      if (train.empty() || test.empty()) {return;}
      const FablModel m = train_model(train, layout, class_names, o);
      for (int i : test) {
        const auto * s = training[static_cast<std::size_t>(i)];
        per_fold[static_cast<std::size_t>(f)].add(s->label, m.classify(s->skeleton).label);
      }
    });
  return per_fold;
}

/// Per body-part count in @p counts, per inner fold, the confusion of a model trained the ordinary way
/// with @p o and keep_joints = that count: the same as inner_cross_validation() with each count in turn,
/// but the model on all joints that ranks the body parts is trained once per inner fold, not once per count.
std::vector<std::vector<ConfusionMatrix>> body_part_cross_validation(
  const std::vector<const LabeledSequence *> & training, const std::vector<std::vector<int>> & fold_test,
  const JointLayout & layout, const std::vector<std::string> & class_names, const TrainingOptions & o,
  const std::vector<int> & counts, int threads)
{
  const int folds = static_cast<int>(fold_test.size());
  std::vector<std::vector<ConfusionMatrix>> per_count(counts.size(),
    std::vector<ConfusionMatrix>(static_cast<std::size_t>(folds), ConfusionMatrix(static_cast<int>(class_names.size()))));
  detail::parallel_for(folds, threads, [&](int f, int) {
      const auto & test = fold_test[static_cast<std::size_t>(f)];
      const auto train = fold_training(training, test);
      if (train.empty() || test.empty()) {return;}
      TrainingOptions all = o;
      all.keep_joints = 0;
      const FablModel full = train_model(train, layout, class_names, all);
      for (std::size_t c = 0; c < counts.size(); ++c) {
        TrainingOptions selected = all;
        selected.selected_joints = most_important_joints(full, counts[c]);
        const FablModel m = train_model(train, layout, class_names, selected);
        for (int i : test) {
          const auto * s = training[static_cast<std::size_t>(i)];
          per_count[c][static_cast<std::size_t>(f)].add(s->label, m.classify(s->skeleton).label);
        }
      }
    });
  return per_count;
}

struct Candidate
{
  int levels;
  double gamma_modality, gamma_joint;
  std::vector<ConfusionMatrix> folds;   ///< one per inner fold

  ConfusionMatrix pooled(int classes) const
  {
    ConfusionMatrix c(classes);
    for (const auto & f : folds) {c.counts += f.counts;}
    return c;
  }
  /// Standard error of the mean class accuracy over the inner folds that have test sequences.
  double standard_error() const {return paired_standard_error(nullptr);}
  /// The same of the differences to @p other's accuracy fold by fold (null: none): two candidates on the
  /// same folds share each fold's difficulty, which this leaves out.
  double paired_standard_error(const Candidate * other) const
  {
    std::vector<double> a;
    for (std::size_t f = 0; f < folds.size(); ++f) {
      if (folds[f].total() > 0) {
        a.push_back(folds[f].mean_class_accuracy() - (other ? other->folds[f].mean_class_accuracy() : 0.0));
      }
    }
    if (a.size() < 2) {return 0.0;}
    double mean = 0.0, sq = 0.0;
    for (double v : a) {mean += v;}
    mean /= static_cast<double>(a.size());
    for (double v : a) {sq += (v - mean) * (v - mean);}
    return std::sqrt(sq / static_cast<double>(a.size() - 1) / static_cast<double>(a.size()));
  }
};

/// Whether @p a is the simpler model: a shallower pyramid (fewer features), then stronger norms (sparser
/// weights), the joint norm first. Equal ones are not simpler, so the earlier candidate stays.
bool simpler(const Candidate & a, const Candidate & b)
{
  if (a.levels != b.levels) {return a.levels < b.levels;}
  if (a.gamma_joint != b.gamma_joint) {return a.gamma_joint > b.gamma_joint;}
  return a.gamma_modality > b.gamma_modality;
}

}  // namespace

Selection select_hyperparameters(
  const std::vector<const LabeledSequence *> & training, const JointLayout & layout,
  const std::vector<std::string> & class_names, const TrainingOptions & options, const HyperparameterGrid & grid)
{
  if (training.size() < 2) {throw InvalidInput("hyperparameter selection needs at least two training sequences");}
  const auto fold_test = inner_folds(training, grid.single_subject_folds, grid.max_inner_folds);
  const int folds = static_cast<int>(fold_test.size());
  const int classes = static_cast<int>(class_names.size());
  const std::vector<int> levels = options.kind == FeatureKind::pyramid ? grid.levels : std::vector<int>{options.pyramid.levels};
  const int threads = detail::resolve_threads(options.solver.threads);
  const int inner_iterations = std::max(1, std::min(options.solver.max_iterations, grid.inner_max_iterations));
  TrainingOptions whole = options;
  whole.temporal_crop = 0.0;

  std::vector<Candidate> candidates;
  for (int lv : levels) {
    for (double gm : grid.gamma_modality) {
      for (double gj : grid.gamma_joint) {
        candidates.push_back({lv, gm, gj, std::vector<ConfusionMatrix>(static_cast<std::size_t>(folds), ConfusionMatrix(classes))});
      }
    }
  }
  const std::size_t per_depth = grid.gamma_modality.size() * grid.gamma_joint.size();

  // The raw features of every training sequence, per depth, when they do not depend on the fold (pyramid
  // features, or histograms with fixed ranges); histograms with fitted ranges are fitted per fold.
  const bool fixed_selection = options.keep_joints > 0 && options.keep_joints < layout.size();
  const bool shared_features = !fixed_selection &&
    (options.kind == FeatureKind::pyramid || options.fixed_ranges.has_value());
  std::vector<FablModel> depth_model(levels.size());
  std::vector<Eigen::MatrixXd> depth_features(levels.size());
  if (shared_features) {
    for (std::size_t l = 0; l < levels.size(); ++l) {
      TrainingOptions o = whole;
      o.pyramid.levels = levels[l];
      depth_model[l] = untrained_model(training, layout, class_names, o);
      depth_features[l].resize(depth_model[l].expected_dimension(), static_cast<Eigen::Index>(training.size()));
      detail::parallel_for(static_cast<int>(training.size()), threads, [&](int i, int) {
          depth_features[l].col(i) = depth_model[l].features(training[static_cast<std::size_t>(i)]->skeleton);
        });
    }
  }

  // One task per (depth, inner fold): every gamma pair on it, one thread each.
  const int tasks = static_cast<int>(levels.size()) * folds;
  detail::parallel_for(tasks, threads, [&](int task, int) {
      const auto l = static_cast<std::size_t>(task / folds);
      const auto f = static_cast<std::size_t>(task % folds);
      const auto & test = fold_test[f];
      std::vector<const LabeledSequence *> train_seqs, test_seqs;
      std::vector<int> train_idx, labels;
      for (std::size_t i = 0; i < training.size(); ++i) {
        if (std::find(test.begin(), test.end(), static_cast<int>(i)) == test.end()) {
          train_idx.push_back(static_cast<int>(i));
          train_seqs.push_back(training[i]);
          labels.push_back(training[i]->label);
        }
      }
      if (train_idx.empty() || test.empty()) {return;}
      for (int i : test) {test_seqs.push_back(training[static_cast<std::size_t>(i)]);}
      TrainingOptions o = whole;
      o.pyramid.levels = levels[l];
      o.solver.threads = 1;   // the tasks take the cores
      o.solver.max_iterations = inner_iterations;
      if (fixed_selection) {
        // A body-part selection fixed by the caller ranks the joints with a model of its own per fit:
        // the ordinary way, per candidate.
        for (std::size_t g = 0; g < per_depth; ++g) {
          auto & cand = candidates[l * per_depth + g];
          o.solver.gamma_modality = cand.gamma_modality;
          o.solver.gamma_joint = cand.gamma_joint;
          const FablModel m = train_model(train_seqs, layout, class_names, o);
          for (const auto * s : test_seqs) {cand.folds[f].add(s->label, m.classify(s->skeleton).label);}
        }
        return;
      }
      FablModel base;
      Eigen::MatrixXd X, X_test;
      if (shared_features) {
        base = depth_model[l];
        X.resize(depth_features[l].rows(), static_cast<Eigen::Index>(train_idx.size()));
        for (std::size_t k = 0; k < train_idx.size(); ++k) {X.col(static_cast<Eigen::Index>(k)) = depth_features[l].col(train_idx[k]);}
        X_test.resize(X.rows(), static_cast<Eigen::Index>(test.size()));
        for (std::size_t k = 0; k < test.size(); ++k) {X_test.col(static_cast<Eigen::Index>(k)) = depth_features[l].col(test[k]);}
      } else {
        base = untrained_model(train_seqs, layout, class_names, o);
        X = feature_matrix(base, train_seqs);
        X_test = feature_matrix(base, test_seqs);
      }
      // The gammas in grid order, each fit warm-started from the previous one (same X): a path.
      Eigen::MatrixXd previous;
      for (std::size_t g = 0; g < per_depth; ++g) {
        auto & cand = candidates[l * per_depth + g];
        o.solver.gamma_modality = cand.gamma_modality;
        o.solver.gamma_joint = cand.gamma_joint;
        FablModel m = base;
        fit_on_features(m, X, labels, o, nullptr, g > 0 && grid.warm_start ? &previous : nullptr);
        previous = m.weights;
        for (Eigen::Index k = 0; k < X_test.cols(); ++k) {
          cand.folds[f].add(test_seqs[static_cast<std::size_t>(k)]->label, m.classify_features(m.standardized(X_test.col(k))).label);
        }
      }
    });

  // The best pooled inner accuracy; then, with the one-standard-error rule, the simplest candidate whose
  // accuracy is within one standard error of it (small data cannot tell closer candidates apart).
  std::size_t best = 0;
  std::vector<double> accuracy(candidates.size());
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    accuracy[c] = candidates[c].pooled(classes).mean_class_accuracy();
    // Ties go to the candidate tried last: the deepest pyramid, and within one depth the larger gammas.
    if (accuracy[c] >= accuracy[best]) {best = c;}
  }
  std::size_t chosen = best;
  if (grid.one_standard_error) {
    const double floor = accuracy[best] - candidates[best].standard_error();
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      if (accuracy[c] >= floor && simpler(candidates[c], candidates[chosen])) {chosen = c;}
    }
  }
  Selection sel;
  sel.gamma_modality = candidates[chosen].gamma_modality;
  sel.gamma_joint = candidates[chosen].gamma_joint;
  sel.levels = candidates[chosen].levels;
  sel.inner_accuracy = accuracy[chosen];
  sel.candidates = static_cast<int>(candidates.size());
  sel.keep_joints = options.keep_joints;
  sel.second_moments = options.pyramid.second_moments;
  sel.mirror = options.mirror;

  // Then the second moments, and then the mirror augmentation, with those fixed: one more inner
  // cross-validation per value rather than a grid twice as large. Each is added only if better by more
  // than a standard error (the second moments add 60 % features, the mirror doubles n) of the paired,
  // fold-by-fold differences: the rule above compares many candidates, this one two models on the same
  // folds, whose unpaired spread is mostly how hard each fold is.
  Candidate current = candidates[chosen];   // the inner folds of the choice so far
  const auto yes_or_no = [&](bool value, bool own, const std::function<void(TrainingOptions &, Selection &)> & set) {
    if (value == own) {return;}
    TrainingOptions o = sel.applied_to(whole);
    Selection changed = sel;
    set(o, changed);
    o.solver.threads = 1;
    o.solver.max_iterations = inner_iterations;
    Candidate other{sel.levels, sel.gamma_modality, sel.gamma_joint,
      inner_cross_validation(training, fold_test, layout, class_names, o, threads)};
    ++sel.candidates;
    const double a = other.pooled(classes).mean_class_accuracy();
    const double margin = grid.one_standard_error ? other.paired_standard_error(&current) : 0.0;
    // The simpler model is the one without (value true here means the options had none).
    if (value ? a > sel.inner_accuracy + margin : a + margin >= sel.inner_accuracy) {
      changed.inner_accuracy = a;
      changed.candidates = sel.candidates;
      sel = changed;
      current = std::move(other);
    }
  };
  if (options.kind == FeatureKind::pyramid) {
    for (const bool sm : grid.second_moments) {
      yes_or_no(sm, options.pyramid.second_moments, [sm](TrainingOptions & o, Selection & s) {
          o.pyramid.second_moments = sm;
          s.second_moments = sm;
        });
    }
  }
  const bool sided = std::any_of(layout.joints.begin(), layout.joints.end(), [](const Joint & j) {return j.mirror >= 0;});
  for (const bool mirror : grid.mirror) {
    if (mirror && !sided) {continue;}
    yes_or_no(mirror, options.mirror, [mirror](TrainingOptions & o, Selection & s) {
        o.mirror = mirror;
        s.mirror = mirror;
      });
  }

  // Then whole other recipes against that choice, with the same paired rule: a different model family
  // has to show it is better on these subjects, not merely as good.
  double best_other = 0.0;
  for (const auto & other : grid.other_recipes) {
    TrainingOptions o = other;
    o.temporal_crop = 0.0;
    o.solver.threads = 1;
    o.solver.max_iterations = std::max(1, std::min(other.solver.max_iterations, grid.inner_max_iterations));
    Candidate c{other.pyramid.levels, other.solver.gamma_modality, other.solver.gamma_joint,
      inner_cross_validation(training, fold_test, layout, class_names, o, threads)};
    ++sel.candidates;
    const double a = c.pooled(classes).mean_class_accuracy();
    const double margin = grid.one_standard_error ? c.paired_standard_error(&current) : 0.0;
    if (a > sel.inner_accuracy + margin && (!sel.other_recipe || a > best_other)) {
      sel.other_recipe = other;
      best_other = a;
    }
  }
  if (sel.other_recipe) {
    sel.inner_accuracy = best_other;
    return sel;
  }

  // Then the body-part selection with those fixed (unless the caller fixed it): one more inner
  // cross-validation per count rather than a grid that many times larger.
  if (options.kind == FeatureKind::pyramid && options.keep_joints == 0) {
    std::vector<int> counts;
    for (int k : grid.keep_joints) {
      if (k > 0 && k < layout.size()) {counts.push_back(k);}
    }
    TrainingOptions o = sel.applied_to(whole);
    o.solver.threads = 1;
    o.solver.max_iterations = inner_iterations;
    const auto per_count = body_part_cross_validation(training, fold_test, layout, class_names, o, counts, threads);
    for (std::size_t c = 0; c < counts.size(); ++c) {
      ConfusionMatrix pooled(classes);
      for (const auto & f : per_count[c]) {pooled.counts += f.counts;}
      ++sel.candidates;
      const double a = pooled.mean_class_accuracy();
      if (a >= sel.inner_accuracy) {   // ties: the smaller selection, the cheaper model
        sel.inner_accuracy = a;
        sel.keep_joints = counts[c];
      }
    }
  }
  return sel;
}

}  // namespace fabl_core
