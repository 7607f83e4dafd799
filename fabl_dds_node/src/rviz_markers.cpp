#include "fabl_dds_node/rviz_markers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fabl_core/learning/fabl_solver.hpp"

namespace fabl_dds_node
{

namespace M = visualization_msgs::msg::Marker_Constants;

Eigen::MatrixXd joint_importance(const fabl_core::FablModel & model)
{
  const Eigen::MatrixXd norms = fabl_core::joint_norms(model.weights, model.feature_groups());   // [feature joints x c]
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(model.layout.size(), model.class_count());
  for (int k = 0; k < norms.rows(); ++k) {out.row(model.layout_joint(k)) = norms.row(k);}
  for (int c = 0; c < out.cols(); ++c) {
    const double top = out.col(c).maxCoeff();
    if (top > 0.0) {out.col(c) /= top;}
  }
  return out;
}

std::array<float, 3> importance_colour(double v)
{
  const double t = std::clamp(std::isfinite(v) ? v : 0.0, 0.0, 1.0);
  return {static_cast<float>(t), static_cast<float>(0.2 * (1.0 - std::abs(2.0 * t - 1.0))), static_cast<float>(1.0 - t)};
}

namespace
{

visualization_msgs::msg::Marker & add(visualization_msgs::msg::MarkerArray & out, const std_msgs::msg::Header & header,
  const char * ns, std::uint32_t person, std::int32_t type, const MarkerStyle & style)
{
  out.markers().emplace_back();
  auto & m = out.markers().back();
  m.header(header);
  m.ns(ns);
  m.id(static_cast<std::int32_t>(person & 0x7fffffffu));   // marker ids are int32
  m.type(type);
  m.action(M::ADD);
  m.pose().orientation().w(1.0);
  const double whole = std::floor(style.lifetime);
  m.lifetime().sec(static_cast<std::int32_t>(whole));
  m.lifetime().nanosec(static_cast<std::uint32_t>((style.lifetime - whole) * 1e9));
  return m;
}

geometry_msgs::msg::Point point(const Eigen::Ref<const Eigen::VectorXd> & p, int j)
{
  geometry_msgs::msg::Point q;
  q.x(p(3 * j));
  q.y(p(3 * j + 1));
  q.z(p(3 * j + 2));
  return q;
}

std_msgs::msg::ColorRGBA colour(float r, float g, float b, float a = 1.0f)
{
  std_msgs::msg::ColorRGBA c;
  c.r(r);
  c.g(g);
  c.b(b);
  c.a(a);
  return c;
}

}  // namespace

void append_person_markers(const fabl_core::FablModel & model, const Eigen::MatrixXd & importance,
  const std_msgs::msg::Header & header, const Eigen::Ref<const Eigen::VectorXd> & p,
  const fabl_core::Decision & d, const MarkerStyle & style, visualization_msgs::msg::MarkerArray & out)
{
  const auto & layout = model.layout;
  auto & bones = add(out, header, "fabl/skeleton", d.person, M::LINE_LIST, style);
  bones.scale().x(style.line_width);
  bones.color(colour(0.9f, 0.9f, 0.9f));
  for (int j = 0; j < layout.size(); ++j) {
    const int parent = layout.joints[static_cast<std::size_t>(j)].parent;
    if (parent < 0) {continue;}
    bones.points().push_back(point(p, parent));
    bones.points().push_back(point(p, j));
  }

  auto & joints = add(out, header, "fabl/joints", d.person, M::SPHERE_LIST, style);
  joints.scale().x(style.joint_size);
  joints.scale().y(style.joint_size);
  joints.scale().z(style.joint_size);
  joints.color(colour(1.0f, 1.0f, 1.0f));
  const int shown = d.rejected() ? d.best_class : d.class_index;
  for (int j = 0; j < layout.size(); ++j) {
    joints.points().push_back(point(p, j));
    const double v = shown >= 0 && shown < importance.cols() ? importance(j, shown) : 0.0;
    const auto rgb = importance_colour(v);
    joints.colors().push_back(colour(rgb[0], rgb[1], rgb[2]));
  }

  auto & label = add(out, header, "fabl/label", d.person, M::TEXT_VIEW_FACING, style);
  label.scale().z(style.text_height);
  label.color(d.rejected() ? colour(0.7f, 0.7f, 0.7f) : colour(1.0f, 1.0f, 0.3f));
  char text[160];
  const std::string name = d.rejected() ? "none" : model.class_names[static_cast<std::size_t>(d.class_index)];
  std::snprintf(text, sizeof(text), "%s %.2f", name.c_str(), d.score);
  label.text(text);
  const int head = layout.index_of("head");
  const int torso = layout.torso;
  Eigen::Vector3d at = p.segment<3>(3 * std::max(head, 0));
  if (head >= 0 && torso >= 0 && torso != head) {
    const Eigen::Vector3d up = p.segment<3>(3 * head) - p.segment<3>(3 * torso);
    if (up.norm() > 1e-6) {at += style.label_offset * up.normalized();}
  }
  label.pose().position().x(at.x());
  label.pose().position().y(at.y());
  label.pose().position().z(at.z());
}

}  // namespace fabl_dds_node
