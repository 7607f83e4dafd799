#pragma once
/// @file rviz_markers.hpp
/// RViz's picture of the node's decisions (visualization_msgs/MarkerArray), three markers per person, all
/// with the person id as marker id and a lifetime, so that they vanish with the person:
/// - ns "fabl/skeleton": LINE_LIST of the layout's bones;
/// - ns "fabl/label": TEXT_VIEW_FACING "<behaviour> <score>" above the head (along torso -> head);
/// - ns "fabl/joints": SPHERE_LIST of the joints, coloured by how much the recognised class relies on each
///   (its learned joint norm over the class's largest: blue 0 -> red 1; the paper's Fig. 1b, live).

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fabl_core/model/fabl_model.hpp"
#include "fabl_core/streaming/streaming_recognizer.hpp"
#include "std_msgs/msg/Header.h"
#include "visualization_msgs/msg/MarkerArray.h"

namespace fabl_dds_node
{

/// [layout joints x classes]: each class's joint norms ‖W_joint,c‖ over its largest (joints without
/// features 0).
Eigen::MatrixXd joint_importance(const fabl_core::FablModel & model);

/// An RGB colour of @p importance in 0..1, blue to red.
std::array<float, 3> importance_colour(double importance);

struct MarkerStyle
{
  double lifetime{0.5};       ///< s
  double line_width{0.02};    ///< m
  double joint_size{0.06};    ///< m
  double text_height{0.12};   ///< m
  double label_offset{0.3};   ///< m beyond the head
};

/// Appends the three markers of one person's decision to @p out. @p positions: x, y, z of each joint of
/// the model's layout, in @p header's frame.
void append_person_markers(const fabl_core::FablModel & model, const Eigen::MatrixXd & importance,
  const std_msgs::msg::Header & header, const Eigen::Ref<const Eigen::VectorXd> & positions,
  const fabl_core::Decision & decision, const MarkerStyle & style, visualization_msgs::msg::MarkerArray & out);

}  // namespace fabl_dds_node
