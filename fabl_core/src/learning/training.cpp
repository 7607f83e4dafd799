#include "fabl_core/learning/training.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "fabl_core/errors.hpp"

namespace fabl_core
{

/// A training feature whose spread is below this is constant: it is not scaled.
constexpr double kMinFeatureScale = 1e-9;
/// Mean left-to-right offset (metres per frame) below which a sequence has no plane of symmetry.
constexpr double kMinMirrorSpan = 1e-9;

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

std::vector<int> most_important_joints(const FablModel & model, int count)
{
  if (count < 2) {throw InvalidInput("a body-part selection keeps at least 2 joints (the torso and one more)");}
  const Eigen::MatrixXd norms = joint_norms(model.weights, model.feature_groups());   // [feature joints x classes]
  std::vector<std::pair<double, int>> ranked;
  for (int k = 0; k < model.feature_joint_count(); ++k) {
    const int j = model.layout_joint(k);
    if (j != model.layout.torso) {ranked.emplace_back(norms.row(k).norm(), j);}
  }
  // Largest norm first; equal norms by layout order, so that the choice does not depend on the sort.
  std::sort(ranked.begin(), ranked.end(), [](const auto & a, const auto & b) {
      return a.first != b.first ? a.first > b.first : a.second < b.second;
    });
  std::vector<int> keep{model.layout.torso};
  for (std::size_t i = 0; i < ranked.size() && static_cast<int>(keep.size()) < count; ++i) {keep.push_back(ranked[i].second);}
  std::sort(keep.begin(), keep.end());
  return keep;
}

namespace
{

void check_temporal_crop(double fraction)
{
  if (!(fraction >= 0.0 && fraction < 0.5)) {
    throw InvalidInput("temporal_crop = " + std::to_string(fraction) + ", expected a fraction in [0, 0.5)");
  }
}

void check_feature_clip(double clip)
{
  if (!(std::isfinite(clip) && clip >= 0.0)) {
    throw InvalidInput("feature_clip = " + std::to_string(clip) + ", expected a number >= 0 (0: no clamping)");
  }
}

}  // namespace

int temporal_crop_count(const LabeledSequence & sequence, double fraction)
{
  check_temporal_crop(fraction);
  const int T = sequence.skeleton.frames();
  const int cut = static_cast<int>(fraction * T);
  return cut < 1 || T - cut < 2 ? 0 : 2;
}

std::vector<LabeledSequence> temporal_crops(const LabeledSequence & sequence, double fraction)
{
  if (temporal_crop_count(sequence, fraction) == 0) {return {};}
  const int T = sequence.skeleton.frames();
  const int cut = static_cast<int>(fraction * T);
  std::vector<LabeledSequence> out;
  for (const int first : {cut, 0}) {
    LabeledSequence c = sequence;
    c.skeleton.positions = sequence.skeleton.positions.middleRows(first, T - cut);
    const auto begin = sequence.skeleton.timestamps.begin() + first;
    c.skeleton.timestamps.assign(begin, begin + (T - cut));
    c.id += first > 0 ? "/crop_start" : "/crop_end";
    out.push_back(std::move(c));
  }
  return out;
}

LabeledSequence mirrored_sequence(const LabeledSequence & sequence, const JointLayout & layout)
{
  const auto & P = sequence.skeleton.positions;
  if (sequence.skeleton.joint_count != layout.size()) {
    throw InvalidInput("mirroring " + sequence.id + ": " + std::to_string(sequence.skeleton.joint_count) +
            " joints, layout '" + layout.name + "' has " + std::to_string(layout.size()));
  }
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  bool sided = false;
  for (int j = 0; j < layout.size(); ++j) {
    const auto & joint = layout.joints[static_cast<std::size_t>(j)];
    if (joint.side != BodySide::right) {continue;}
    sided = true;
    for (Eigen::Index t = 0; t < P.rows(); ++t) {
      normal += (P.block<1, 3>(t, 3 * j) - P.block<1, 3>(t, 3 * joint.mirror)).transpose();
    }
  }
  if (!sided) {throw InvalidInput("layout '" + layout.name + "' has no left and right joints to mirror");}
  if (!(normal.norm() > kMinMirrorSpan * static_cast<double>(std::max<Eigen::Index>(1, P.rows())))) {
    throw InvalidInput("mirroring " + sequence.id + ": its left and right joints coincide, no plane of symmetry");
  }
  normal.normalize();
  const Eigen::Vector3d centre = P.middleCols(3 * layout.torso, 3).colwise().mean().transpose();
  LabeledSequence out = sequence;
  out.id += "_mirrored";
  for (int j = 0; j < layout.size(); ++j) {
    const int mirror = layout.joints[static_cast<std::size_t>(j)].mirror;
    const int source = mirror >= 0 ? mirror : j;
    for (Eigen::Index t = 0; t < P.rows(); ++t) {
      const Eigen::Vector3d p = P.block<1, 3>(t, 3 * source).transpose();
      out.skeleton.positions.block<1, 3>(t, 3 * j) = (p - 2.0 * (p - centre).dot(normal) * normal).transpose();
    }
  }
  return out;
}

FablModel untrained_model(
  const std::vector<const LabeledSequence *> & training, const JointLayout & layout,
  const std::vector<std::string> & class_names, const TrainingOptions & options)
{
  if (training.empty()) {throw InvalidInput("no training sequences");}
  options.recipe.validate();
  options.pyramid.validate();
  options.solver.validate();
  layout.validate();
  check_temporal_crop(options.temporal_crop);
  check_feature_clip(options.feature_clip);

  FablModel model;
  model.layout = layout;
  model.kind = options.kind;
  model.recipe = options.recipe;
  model.pyramid = options.pyramid;
  model.solver = options.solver;
  model.class_names = class_names;
  model.feature_joints = options.selected_joints;
  model.validate_feature_joints();
  model.pyramid.couplings.clear();
  if (options.kind == FeatureKind::pyramid && options.couplings) {
    model.pyramid.couplings = mirrored_joint_pairs(layout, model.feature_joints);
  }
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

  return model;
}

void fit_on_features(FablModel & model, Eigen::MatrixXd X, const std::vector<int> & labels,
  const TrainingOptions & options, FablFit * fit_out, const Eigen::MatrixXd * start_weights)
{
  model.solver = options.solver;
  check_feature_clip(options.feature_clip);
  if (options.standardize) {
    // Fitted on the training sequences only; a constant feature keeps scale 1 (it is centred to 0).
    model.feature_mean = X.rowwise().mean();
    X.colwise() -= model.feature_mean;
    model.feature_scale = (X.array().square().rowwise().mean().sqrt()).matrix();
    for (Eigen::Index k = 0; k < model.feature_scale.size(); ++k) {
      if (!(model.feature_scale(k) > kMinFeatureScale)) {model.feature_scale(k) = 1.0;}
    }
    X.array().colwise() /= model.feature_scale.array();
    model.feature_clip = options.feature_clip;
    if (model.feature_clip > 0.0) {X = X.cwiseMax(-model.feature_clip).cwiseMin(model.feature_clip);}
  }
  const Eigen::MatrixXd Y = one_hot(labels, model.class_count());
  FablFit fit = start_weights ? fit_fabl(X, Y, model.feature_groups(), options.solver, *start_weights) :
    fit_fabl(X, Y, model.feature_groups(), options.solver);
  model.weights = std::move(fit.weights);
  model.bias = std::move(fit.bias);
  if (fit_out) {*fit_out = std::move(fit);}
}

FablModel train_model(
  const std::vector<const LabeledSequence *> & training, const JointLayout & layout,
  const std::vector<std::string> & class_names, const TrainingOptions & options, FablFit * fit_out)
{
  if (training.empty()) {throw InvalidInput("no training sequences");}
  if (options.keep_joints < 0) {throw InvalidInput("keep_joints must be >= 0 (0: all joints)");}
  if (options.keep_joints > 0 && options.keep_joints < layout.size()) {
    if (options.kind != FeatureKind::pyramid) {throw InvalidInput("a body-part selection (keep_joints) needs the pyramid recipe");}
    // FABL's joint norms of the model on all joints rank the body parts; the selected ones are trained
    // on again alone, so that their weights (and standardisation) are fitted without the others.
    TrainingOptions all = options;
    all.keep_joints = 0;
    const FablModel full = train_model(training, layout, class_names, all);
    TrainingOptions selected = all;
    selected.selected_joints = most_important_joints(full, options.keep_joints);
    return train_model(training, layout, class_names, selected, fit_out);
  }
  FablModel model = untrained_model(training, layout, class_names, options);
  // The sequences as they are, then the crops of each in turn (the order select_hyperparameters keeps).
  std::vector<LabeledSequence> crops;
  for (const auto * s : training) {
    for (auto & c : temporal_crops(*s, options.temporal_crop)) {crops.push_back(std::move(c));}
  }
  if (options.mirror) {
    // Then each sequence mirrored, without crops of its own: the training subjects' folds do as well with
    // them as without (fabl_core/README.md), and they would make the fit of 6 n samples instead of 4 n.
    for (const auto * s : training) {crops.push_back(mirrored_sequence(*s, layout));}
  }
  std::vector<const LabeledSequence *> fitted = training;
  for (const auto & c : crops) {fitted.push_back(&c);}
  std::vector<int> labels;
  for (const auto * s : fitted) {labels.push_back(s->label);}
  fit_on_features(model, feature_matrix(model, fitted), labels, options, fit_out);
  return model;
}

}  // namespace fabl_core
