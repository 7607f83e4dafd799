#pragma once
/// @file fabl_model.hpp
/// A trained FABL model: everything needed to turn a skeleton sequence into class scores.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "fabl_core/learning/fabl_solver.hpp"
#include "fabl_core/features/histogram_features.hpp"
#include "fabl_core/skeleton/joint_layout.hpp"
#include "fabl_core/features/pyramid_features.hpp"

namespace fabl_core
{

/// Label and the score of every class of one observation.
struct Classification
{
  int label{-1};              ///< argmax of scores
  Eigen::VectorXd scores;     ///< [classes], x^T w_i + b_i
};

/// Which features a model computes.
enum class FeatureKind
{
  histogram,   ///< the authors' per-joint histograms (HistogramRecipe, HistogramRanges)
  pyramid,     ///< body-size-normalised temporal-pyramid statistics (PyramidRecipe), standardised
};
const char * to_string(FeatureKind kind);

struct FablModel
{
  JointLayout layout;
  FeatureKind kind{FeatureKind::histogram};
  HistogramRecipe recipe;             ///< histogram kind; recipe.name also names the recipe of either kind
  HistogramRanges ranges;             ///< histogram kind: raw [lo, hi] the features were computed with
  PyramidRecipe pyramid;              ///< pyramid kind
  /// Body-part selection (pyramid kind): the layout joints the features use, ascending, the torso among
  /// them; empty: all. Input sequences still have every joint of the layout; the others are ignored.
  std::vector<int> feature_joints;
  /// Standardisation fitted on the training features, x <- (x - mean) / scale; empty: none.
  Eigen::VectorXd feature_mean, feature_scale;
  /// With the standardisation, each standardised feature is then clamped to [-feature_clip, feature_clip]
  /// (TrainingOptions::feature_clip); 0: not clamped. Model files: standardization.clip, absent: 0.
  double feature_clip{0.0};
  SolverSettings solver;              ///< the settings it was trained with (gammas, intercept, ...)
  std::vector<std::string> class_names;
  Eigen::MatrixXd weights;            ///< [d x classes]
  Eigen::VectorXd bias;               ///< [classes]

  int feature_dimension() const {return static_cast<int>(weights.rows());}
  int class_count() const {return static_cast<int>(class_names.size());}

  /// Checks that all parts agree in shape and are finite.
  /// @throws InvalidInput naming the part at fault.
  void validate() const;
  /// The part of validate() about feature_joints: pyramid kind, distinct layout joints in layout order, the
  /// torso among them (training checks it before it computes features).
  /// @throws InvalidInput naming what is wrong.
  void validate_feature_joints() const;

  /// Length of the feature vector that layout, joint selection and recipe give.
  int expected_dimension() const;
  /// Joints the features use (feature_joints.size(), or the layout's when all) and the torso's position
  /// among them.
  int feature_joint_count() const;
  int feature_torso() const;
  /// Layout joint of feature joint @p k.
  int layout_joint(int k) const {return feature_joints.empty() ? k : feature_joints[static_cast<std::size_t>(k)];}
  /// @p sequence reduced to the feature joints (a copy; @p sequence itself when all are used).
  SkeletonSequence feature_sequence(const SkeletonSequence & sequence) const;
  /// The modality and joint of every feature.
  GroupStructure feature_groups() const;
  /// Name of modality @p m of feature_groups(), for reports.
  std::string modality_name(int m) const;

  /// The feature vector of @p sequence, [feature_dimension()].
  /// @throws InvalidInput when the sequence does not fit the layout or is empty.
  Eigen::VectorXd features(const SkeletonSequence & sequence) const;
  /// @p raw features scaled as features() scales them (by feature_mean and feature_scale, when set, then
  /// clamped to +-feature_clip when that is set).
  Eigen::VectorXd standardized(const Eigen::Ref<const Eigen::VectorXd> & raw) const;

  /// Scores of a feature vector. No checks: this is the hot path; the caller guarantees the size.
  Classification classify_features(const Eigen::Ref<const Eigen::VectorXd> & x) const;

  /// Features and classification of a whole sequence.
  Classification classify(const SkeletonSequence & sequence) const {return classify_features(features(sequence));}
};

}  // namespace fabl_core
