#include "fabl_core/reports/report_svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Eigenvalues>

namespace fabl_core
{

namespace
{

std::string fmt(const char * format, double a, double b = 0, double c = 0, double d = 0)
{
  char buf[256];
  std::snprintf(buf, sizeof(buf), format, a, b, c, d);
  return buf;
}

/// White to dark blue by v in [0, 1].
std::string blue(double v)
{
  v = std::clamp(v, 0.0, 1.0);
  const int r = static_cast<int>(255 - 222 * v), g = static_cast<int>(255 - 160 * v), b = static_cast<int>(255 - 75 * v);
  char buf[16];
  std::snprintf(buf, sizeof(buf), "#%02x%02x%02x", r, g, b);
  return buf;
}

std::string header(double w, double h, const std::string & title)
{
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + fmt("%.0f", w) +
         "\" height=\"" + fmt("%.0f", h) + "\" viewBox=\"0 0 " + fmt("%.0f %.0f", w, h) +
         "\" font-family=\"sans-serif\" font-size=\"12\">\n<title>" + xml_escape(title) + "</title>\n" +
         "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"10\" y=\"20\" font-size=\"15\" font-weight=\"bold\">" +
         xml_escape(title) + "</text>\n";
}

}  // namespace

std::string xml_escape(const std::string & s)
{
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string confusion_matrix_svg(const ConfusionMatrix & c, const std::vector<std::string> & names, const std::string & title)
{
  const int n = static_cast<int>(names.size());
  std::size_t longest = 4;
  for (const auto & s : names) {longest = std::max(longest, s.size());}
  const double cell = 40, label_w = 7.0 * static_cast<double>(longest) + 20, top = 40 + label_w;
  const double w = label_w + cell * n + 20, h = top + cell * n + 30;
  const Eigen::MatrixXd r = c.row_normalized();
  std::string s = header(w, h, title);
  for (int j = 0; j < n; ++j) {   // column labels, rotated
    const double x = label_w + cell * (j + 0.5), y = top - 6;
    s += "<text class=\"col-label\" x=\"" + fmt("%.1f", x) + "\" y=\"" + fmt("%.1f", y) + "\" transform=\"rotate(-60 " +
      fmt("%.1f %.1f", x, y) + ")\">" + xml_escape(names[static_cast<std::size_t>(j)]) + "</text>\n";
  }
  for (int i = 0; i < n; ++i) {
    const double y = top + cell * i;
    s += "<text class=\"row-label\" x=\"" + fmt("%.1f", label_w - 6) + "\" y=\"" + fmt("%.1f", y + cell * 0.6) +
      "\" text-anchor=\"end\">" + xml_escape(names[static_cast<std::size_t>(i)]) + "</text>\n";
    for (int j = 0; j < n; ++j) {
      const double v = r(i, j);
      s += "<rect x=\"" + fmt("%.1f", label_w + cell * j) + "\" y=\"" + fmt("%.1f", y) + "\" width=\"" + fmt("%.0f", cell) +
        "\" height=\"" + fmt("%.0f", cell) + "\" fill=\"" + blue(v) + "\" stroke=\"#999\"/>\n";
      if (c.counts(i, j) > 0) {
        s += "<text x=\"" + fmt("%.1f", label_w + cell * (j + 0.5)) + "\" y=\"" + fmt("%.1f", y + cell * 0.6) +
          "\" text-anchor=\"middle\" fill=\"" + (v > 0.5 ? "white" : "black") + "\">" + fmt("%.0f", 100 * v) + "</text>\n";
      }
    }
  }
  s += "<text x=\"" + fmt("%.1f", label_w) + "\" y=\"" + fmt("%.1f", h - 10) +
    "\">rows: true class; columns: predicted; cells: % of the row</text>\n</svg>\n";
  return s;
}

std::string joint_importance_svg(const JointLayout & layout, const Eigen::Ref<const Eigen::MatrixXd> & pose,
  const Eigen::Ref<const Eigen::MatrixXd> & norms, const std::vector<std::string> & names, const std::string & title)
{
  const int classes = static_cast<int>(names.size()), per_row = 4;
  const double panel = 200, w = panel * per_row + 20;
  const double h = 40 + panel * std::ceil(classes / static_cast<double>(per_row)) + 20;
  const Eigen::Vector2d lo = pose.colwise().minCoeff(), hi = pose.colwise().maxCoeff();
  const double span = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-9});
  std::string s = header(w, h, title);
  for (int c = 0; c < classes; ++c) {
    const double ox = 10 + panel * (c % per_row), oy = 40 + panel * (c / per_row);
    auto X = [&](int j) {return ox + 30 + (pose(j, 0) - lo.x()) / span * (panel - 60) + ((panel - 60) - (hi.x() - lo.x()) / span * (panel - 60)) / 2;};
    auto Y = [&](int j) {return oy + 30 + (hi.y() - pose(j, 1)) / span * (panel - 60);};
    s += "<g class=\"class-panel\"><text x=\"" + fmt("%.1f", ox + panel / 2) + "\" y=\"" + fmt("%.1f", oy + 14) +
      "\" text-anchor=\"middle\">" + xml_escape(names[static_cast<std::size_t>(c)]) + "</text>\n";
    for (int j = 0; j < layout.size(); ++j) {
      const int p = layout.joints[static_cast<std::size_t>(j)].parent;
      if (p >= 0) {
        s += "<line x1=\"" + fmt("%.1f", X(j)) + "\" y1=\"" + fmt("%.1f", Y(j)) + "\" x2=\"" + fmt("%.1f", X(p)) + "\" y2=\"" +
          fmt("%.1f", Y(p)) + "\" stroke=\"#bbb\" stroke-width=\"2\"/>\n";
      }
    }
    const double top = std::max(norms.col(c).maxCoeff(), 1e-300);
    for (int j = 0; j < layout.size(); ++j) {
      const double v = norms(j, c) / top;
      s += "<circle cx=\"" + fmt("%.1f", X(j)) + "\" cy=\"" + fmt("%.1f", Y(j)) + "\" r=\"" + fmt("%.1f", 2 + 9 * v) +
        "\" fill=\"" + blue(0.15 + 0.85 * v) + "\" stroke=\"#333\"><title>" +
        xml_escape(layout.joints[static_cast<std::size_t>(j)].name) + ": " + fmt("%.3g", norms(j, c)) + "</title></circle>\n";
    }
    s += "</g>\n";
  }
  s += "</svg>\n";
  return s;
}

std::string modality_importance_svg(const Eigen::Ref<const Eigen::MatrixXd> & norms,
  const std::vector<std::string> & modalities, const std::vector<std::string> & names, const std::string & title)
{
  const int classes = static_cast<int>(names.size()), m = static_cast<int>(modalities.size());
  const double row = 16.0 * m + 14, label_w = 150, bar_w = 300, w = label_w + bar_w + 220, h = 50 + row * classes;
  const double top = std::max(norms.maxCoeff(), 1e-300);
  std::string s = header(w, h, title);
  for (int c = 0; c < classes; ++c) {
    const double y0 = 40 + row * c;
    s += "<text class=\"row-label\" x=\"" + fmt("%.1f", label_w - 8) + "\" y=\"" + fmt("%.1f", y0 + 12) +
      "\" text-anchor=\"end\">" + xml_escape(names[static_cast<std::size_t>(c)]) + "</text>\n";
    for (int k = 0; k < m; ++k) {
      const double y = y0 + 16.0 * k;
      s += "<rect x=\"" + fmt("%.1f", label_w) + "\" y=\"" + fmt("%.1f", y) + "\" width=\"" +
        fmt("%.1f", bar_w * norms(k, c) / top) + "\" height=\"12\" fill=\"" + blue(0.3 + 0.7 * k / std::max(1, m - 1)) + "\"/>\n";
      s += "<text x=\"" + fmt("%.1f", label_w + bar_w * norms(k, c) / top + 4) + "\" y=\"" + fmt("%.1f", y + 10) + "\">" +
        xml_escape(modalities[static_cast<std::size_t>(k)]) + " " + fmt("%.3g", norms(k, c)) + "</text>\n";
    }
  }
  s += "</svg>\n";
  return s;
}

Eigen::MatrixXd drawing_pose(const Dataset & ds)
{
  const int J = ds.layout.size();
  Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(J, 3);
  long frames = 0;
  for (const auto & seq : ds.sequences) {
    const auto & s = seq.skeleton;
    for (int t = 0; t < s.frames(); ++t) {
      const Eigen::Vector3d torso = s.position(t, ds.layout.torso);
      for (int j = 0; j < J; ++j) {mean.row(j) += (s.position(t, j) - torso).transpose();}
      ++frames;
    }
  }
  if (frames > 0) {mean /= static_cast<double>(frames);}
  // Axes by spread: a standing person is taller than wide, and thin along the camera's depth.
  Eigen::Vector3d spread = (mean.rowwise() - mean.colwise().mean()).cwiseAbs2().colwise().sum().transpose();
  int up = 0, across = 0;
  spread.maxCoeff(&up);
  double best = -1;
  for (int a = 0; a < 3; ++a) {
    if (a != up && spread(a) > best) {best = spread(a); across = a;}
  }
  Eigen::MatrixXd pose(J, 2);
  pose.col(0) = mean.col(across);
  pose.col(1) = mean.col(up);
  const int head = ds.layout.index_of("head");
  if (head >= 0 && pose(head, 1) < 0) {pose.col(1) *= -1.0;}
  // Mirror so that the subject's right side is drawn on the viewer's left, as when facing the person.
  const int rh = ds.layout.index_of("right_hand");
  if (rh >= 0 && pose(rh, 0) > 0) {pose.col(0) *= -1.0;}
  return pose;
}

}  // namespace fabl_core
