#pragma once
/// @file report_svg.hpp
/// Pictures of an evaluation as standalone SVG text: the confusion matrix, the learned importance of
/// each joint drawn on the skeleton (the paper's Fig. 1b) and of each modality. Pure string building.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "fabl_core/datasets/dataset.hpp"
#include "fabl_core/evaluation/evaluation.hpp"

namespace fabl_core
{

/// Row-normalised confusion matrix, one row and one column per class, names on both axes.
/// Rows carry class="row-label", columns class="col-label" (tests and stylesheets find them).
std::string confusion_matrix_svg(const ConfusionMatrix & confusion, const std::vector<std::string> & class_names,
  const std::string & title);

/// One small skeleton per class; each joint's circle grows and darkens with its group norm (normalised by
/// the class's largest). @p pose is [joints x 2] drawing coordinates (x right, y up), @p norms [joints x classes].
std::string joint_importance_svg(const JointLayout & layout, const Eigen::Ref<const Eigen::MatrixXd> & pose,
  const Eigen::Ref<const Eigen::MatrixXd> & norms, const std::vector<std::string> & class_names, const std::string & title);

/// Bars of each modality's group norm per class; @p norms is [modalities x classes].
std::string modality_importance_svg(const Eigen::Ref<const Eigen::MatrixXd> & norms,
  const std::vector<std::string> & modality_names, const std::vector<std::string> & class_names, const std::string & title);

/// A drawing pose for @p dataset's layout: the mean pose relative to the torso, projected onto its two
/// axes of largest spread (the larger one vertical, head up).
Eigen::MatrixXd drawing_pose(const Dataset & dataset);

/// Escapes &, <, >, " for XML text and attributes.
std::string xml_escape(const std::string & s);

}  // namespace fabl_core
