#include "fabl_dds_node/markers_svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "fabl_core/errors.hpp"

namespace fabl_dds_node
{

namespace M = visualization_msgs::msg::Marker_Constants;

namespace
{

std::string escape(const std::string & s)
{
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string rgb(const std_msgs::msg::ColorRGBA & c)
{
  char s[32];
  const auto v = [](float x) {return static_cast<int>(std::lround(255.0 * std::clamp(static_cast<double>(x), 0.0, 1.0)));};
  std::snprintf(s, sizeof(s), "#%02x%02x%02x", v(c.r()), v(c.g()), v(c.b()));
  return s;
}

}  // namespace

std::string markers_svg(const visualization_msgs::msg::MarkerArray & markers, const std::string & view, int width, int height)
{
  if (view != "yz" && view != "xy") {throw fabl_core::ConfigError("view '" + view + "': expected yz or xy");}
  // (right, up) of a point: yz looks along -x at the person (their right, +y, on the picture's left).
  const auto project = [&](const geometry_msgs::msg::Point & p) {
      return view == "yz" ? std::make_pair(-p.y(), p.z()) : std::make_pair(p.x(), -p.y());
    };
  double lo_u = std::numeric_limits<double>::max(), hi_u = -lo_u, lo_v = lo_u, hi_v = -lo_u;
  const auto extend = [&](const geometry_msgs::msg::Point & p) {
      const auto [u, v] = project(p);
      lo_u = std::min(lo_u, u); hi_u = std::max(hi_u, u);
      lo_v = std::min(lo_v, v); hi_v = std::max(hi_v, v);
    };
  for (const auto & m : markers.markers()) {
    for (const auto & p : m.points()) {extend(p);}
    if (m.type() == M::TEXT_VIEW_FACING) {extend(m.pose().position());}
  }
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << width << ' ' << height << "\">\n<rect width=\"100%\" height=\"100%\" fill=\"#202020\"/>\n";
  if (lo_u > hi_u) {return svg.str() + "</svg>\n";}
  const double margin = 40.0;
  const double scale = std::min((width - 2 * margin) / std::max(hi_u - lo_u, 1e-3), (height - 2 * margin) / std::max(hi_v - lo_v, 1e-3));
  const auto at = [&](const geometry_msgs::msg::Point & p) {
      const auto [u, v] = project(p);
      return std::make_pair(width / 2.0 + (u - (lo_u + hi_u) / 2) * scale, height / 2.0 - (v - (lo_v + hi_v) / 2) * scale);
    };
  svg.setf(std::ios::fixed);
  svg.precision(1);
  for (const auto & m : markers.markers()) {
    if (m.type() == M::LINE_LIST) {
      for (std::size_t i = 0; i + 1 < m.points().size(); i += 2) {
        const auto [x1, y1] = at(m.points()[i]);
        const auto [x2, y2] = at(m.points()[i + 1]);
        svg << "<line x1=\"" << x1 << "\" y1=\"" << y1 << "\" x2=\"" << x2 << "\" y2=\"" << y2 << "\" stroke=\""
            << rgb(m.color()) << "\" stroke-width=\"" << std::max(1.0, m.scale().x() * scale) << "\"/>\n";
      }
    } else if (m.type() == M::SPHERE_LIST) {
      for (std::size_t i = 0; i < m.points().size(); ++i) {
        const auto [x, y] = at(m.points()[i]);
        const auto & c = i < m.colors().size() ? m.colors()[i] : m.color();
        svg << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"" << std::max(2.0, m.scale().x() * scale / 2)
            << "\" fill=\"" << rgb(c) << "\"/>\n";
      }
    } else if (m.type() == M::TEXT_VIEW_FACING) {
      const auto [x, y] = at(m.pose().position());
      svg << "<text x=\"" << x << "\" y=\"" << y << "\" fill=\"" << rgb(m.color()) << "\" font-family=\"sans-serif\" "
          << "font-size=\"" << std::max(10.0, m.scale().z() * scale) << "\" text-anchor=\"middle\">" << escape(m.text())
          << "</text>\n";
    }
  }
  return svg.str() + "</svg>\n";
}

}  // namespace fabl_dds_node
