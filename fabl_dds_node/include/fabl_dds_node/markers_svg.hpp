#pragma once
/// @file markers_svg.hpp
/// One MarkerArray of the node's RViz output drawn as an SVG picture (LINE_LIST as lines, SPHERE_LIST as
/// coloured dots, TEXT_VIEW_FACING as text), for documentation and for looking at a bag without RViz.

#include <string>

#include "visualization_msgs/msg/MarkerArray.h"

namespace fabl_dds_node
{

/// @param view which two axes span the picture, right then up: "yz" (x is depth, as in the Baxter data and
///   fabl synth) or "xy" (z is depth; y points down, as in camera optical frames). @throws
///   fabl_core::ConfigError for another view.
std::string markers_svg(const visualization_msgs::msg::MarkerArray & markers, const std::string & view = "yz",
  int width = 480, int height = 480);

}  // namespace fabl_dds_node
