#pragma once
/// @file training.hpp
/// From labelled sequences to a FablModel: histogram ranges, features, the solver.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fabl_core/model/fabl_model.hpp"
#include "fabl_core/skeleton/skeleton_sequence.hpp"

namespace fabl_core
{

struct TrainingOptions
{
  FeatureKind kind{FeatureKind::histogram};
  HistogramRecipe recipe;             ///< histogram kind; recipe.name names the recipe of either kind
  PyramidRecipe pyramid;              ///< pyramid kind (its couplings are set by `couplings` below)
  /// Pyramid kind: the left-right couplings (PyramidRecipe::couplings) of the layout's mirrored joint pairs
  /// among the joints trained on; none when the layout has no mirrored joints.
  bool couplings{false};
  /// Standardise every feature with the training mean and standard deviation (pyramid features mix
  /// scales; the authors' histograms are already normalised and are left as they are by default).
  bool standardize{false};
  /// With standardize, each standardised feature clamped to [-feature_clip, feature_clip] (0: not), in
  /// training and in every use of the model (FablModel::feature_clip). A linear score is a sum over
  /// thousands of features; one far outside the training spread (a tracker glitch, a build or a style no
  /// training subject had) can outvote the rest. Clamped, no feature moves a score by more than its weight
  /// times the clip. The CLI's default recipe clamps at 1.5 (kDefaultFeatureClip, cli_common.hpp).
  double feature_clip{0.0};
  SolverSettings solver;
  /// Ranges to use as they are (the authors published theirs); when empty they are fitted on the
  /// training sequences only, so that nothing is learned from test subjects.
  std::optional<HistogramRanges> fixed_ranges;
  /// Body-part selection (pyramid kind): > 0 keeps this many joints, the torso and the most important
  /// others (FABL's joint norms of a model trained on all joints, summed over the classes), and trains
  /// the model again on them alone. 0, or at least the layout's joint count: all joints.
  int keep_joints{0};
  /// The joints to train on as they are (layout indices, ascending, with the torso); what keep_joints
  /// chooses. Empty: all (or keep_joints' choice).
  std::vector<int> selected_joints;
  /// Temporal crops, a data augmentation: each training sequence also trains as itself without its
  /// first and, again, without its last `temporal_crop` of frames (a fraction, 0 <= f < 0.5; 0: none). A
  /// streaming window rarely starts or ends where a gesture does, and a recording seldom frames it the
  /// same way twice; the crops teach the model that the gesture is the same. Training only: the model,
  /// its features and the streaming recogniser do not change.
  double temporal_crop{0.0};
  /// Mirror augmentation: each training sequence (not its crops) also trains mirrored, as if
  /// done with the other hand (mirrored_sequence()). People of either handedness meet a robot; a model
  /// trained on right-handers alone takes a left-hander's punch for another action. Training only, as the
  /// crops; it needs a layout with left and right joints.
  bool mirror{false};
};

/// @p sequence mirrored through its body's plane of symmetry: each sided joint takes its mirror's track,
/// reflected through the plane through the mean torso position whose normal is the mean of the right
/// joints' offsets from their left mirrors over all frames. Lengths, angles and timing are kept; left
/// and right change places, whichever way the camera looks. The id gains "_mirrored".
/// @throws InvalidInput when @p layout has no sided joints, or left and right coincide in every frame.
LabeledSequence mirrored_sequence(const LabeledSequence & sequence, const JointLayout & layout);

/// The crops of @p sequence that TrainingOptions::temporal_crop adds: none when @p fraction is 0 or the
/// sequence too short to lose a frame at each end and keep two; else two, without the first and
/// without the last floor(fraction x frames) frames, in that order.
/// @throws InvalidInput for a fraction outside [0, 0.5).
std::vector<LabeledSequence> temporal_crops(const LabeledSequence & sequence, double fraction);
/// How many sequences temporal_crops() makes of @p sequence (0 or 2), without making them.
int temporal_crop_count(const LabeledSequence & sequence, double fraction);

/// The joints a body-part selection keeps: the torso and the @p count - 1 joints whose weights in
/// @p model (trained on all joints) have the largest norm over all classes and modalities; ascending.
/// @throws InvalidInput for a count below 2.
std::vector<int> most_important_joints(const FablModel & model, int count);

/// Feature matrix [d x n] of @p sequences, one column each.
Eigen::MatrixXd feature_matrix(const FablModel & model, const std::vector<const LabeledSequence *> & sequences);

/// The steps of train_model, for callers that reuse features (hyperparameter selection): a model with
/// everything but its weights and standardisation (histogram ranges fitted on @p training unless fixed),
/// whose features() are the raw features. No body-part selection (keep_joints) here.
/// @throws InvalidInput as train_model.
FablModel untrained_model(
  const std::vector<const LabeledSequence *> & training, const JointLayout & layout,
  const std::vector<std::string> & class_names, const TrainingOptions & options);

/// Fits @p model (from untrained_model) on its raw features @p X [d x n] of sequences labelled
/// @p labels: the standardisation (when options.standardize) and the solver, with options.solver, from
/// @p start_weights when given (fit_fabl's warm start: a model fitted on the same X with other gammas).
void fit_on_features(FablModel & model, Eigen::MatrixXd X, const std::vector<int> & labels,
  const TrainingOptions & options, FablFit * fit = nullptr, const Eigen::MatrixXd * start_weights = nullptr);

/// Trains a model on @p training. @p fit, when given, receives the solver's report.
/// @throws InvalidInput for no sequences, labels outside class_names, sequences that do not fit the layout.
FablModel train_model(
  const std::vector<const LabeledSequence *> & training, const JointLayout & layout,
  const std::vector<std::string> & class_names, const TrainingOptions & options, FablFit * fit = nullptr);

}  // namespace fabl_core
