#include "fabl_core/features/histogram_features.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "fabl_core/errors.hpp"

namespace fabl_core
{

const char * modality_name(int m)
{
  // The pyramid recipe's second moments follow FABL's four.
  static const char * const names[kModalityCount + 3] = {
    "torso_displacement", "frame_displacement", "first_frame_displacement", "torso_distance",
    "pose_products", "velocity_products", "angular_momentum"};
  return (m >= 0 && m < kModalityCount + 3) ? names[m] : "unknown";
}

void HistogramRecipe::validate() const
{
  for (int m = 0; m < kModalityCount; ++m) {
    if (bins[static_cast<std::size_t>(m)] < 2 || bins[static_cast<std::size_t>(m)] > kMaxBins) {
      throw ConfigError(std::string("recipe '") + name + "': bins of " + modality_name(m) + " must be in 2.." +
        std::to_string(kMaxBins) + ", not " + std::to_string(bins[static_cast<std::size_t>(m)]));
    }
    // The shrunk range must keep a positive width.
    if (!(shrink_bins >= 0.0) || 2.0 * shrink_bins >= bins[static_cast<std::size_t>(m)]) {
      throw ConfigError(
              "recipe '" + name + "': shrink_bins " + std::to_string(shrink_bins) + " must be >= 0 and below half of " +
              std::to_string(bins[static_cast<std::size_t>(m)]) + " bins of " + modality_name(m));
    }
  }
}

int HistogramRecipe::dimension(int joints) const
{
  int per_joint = 0;
  for (int m = 0; m < kModalityCount; ++m) {per_joint += axes_of(m) * bins[static_cast<std::size_t>(m)];}
  return joints * per_joint;
}

void HistogramRanges::validate() const
{
  for (int m = 0; m < kModalityCount; ++m) {
    const auto & l = lo[static_cast<std::size_t>(m)];
    const auto & h = hi[static_cast<std::size_t>(m)];
    if (l.rows() != joint_count || h.rows() != joint_count || l.cols() != axes_of(m) || h.cols() != axes_of(m)) {
      throw InvalidInput(std::string("histogram ranges of ") + modality_name(m) + " have the wrong shape");
    }
    for (int j = 0; j < joint_count; ++j) {
      for (int a = 0; a < axes_of(m); ++a) {
        if (!std::isfinite(l(j, a)) || !std::isfinite(h(j, a)) || l(j, a) > h(j, a)) {
          throw InvalidInput(
                  std::string("histogram range of ") + modality_name(m) + ", joint " + std::to_string(j + 1) +
                  ", axis " + std::to_string(a) + " is not a finite interval");
        }
      }
    }
  }
}

std::array<Eigen::MatrixXd, kModalityCount> modality_values(const SkeletonSequence & s, int torso)
{
  const int T = s.frames();
  const int J = s.joint_count;
  std::array<Eigen::MatrixXd, kModalityCount> v;
  for (int m = 0; m < kModalityCount; ++m) {v[static_cast<std::size_t>(m)].resize(T, J * axes_of(m));}
  for (int t = 0; t < T; ++t) {
    const Eigen::Vector3d p_torso = s.position(t, torso);
    for (int j = 0; j < J; ++j) {
      const Eigen::Vector3d p = s.position(t, j);
      const Eigen::Vector3d rel = p - p_torso;
      const Eigen::Vector3d step = t > 0 ? Eigen::Vector3d(p - s.position(t - 1, j)) : Eigen::Vector3d::Zero();
      const Eigen::Vector3d from_first = p - s.position(0, j);
      v[0].row(t).segment<3>(3 * j) = rel.transpose();
      v[1].row(t).segment<3>(3 * j) = step.transpose();
      v[2].row(t).segment<3>(3 * j) = from_first.transpose();
      v[3](t, j) = rel.norm();
    }
  }
  return v;
}

HistogramRanges fit_histogram_ranges(const std::vector<const SkeletonSequence *> & sequences, int torso)
{
  if (sequences.empty()) {throw InvalidInput("cannot fit histogram ranges on no sequences");}
  const int J = sequences.front()->joint_count;
  HistogramRanges r;
  r.joint_count = J;
  for (int m = 0; m < kModalityCount; ++m) {
    r.lo[static_cast<std::size_t>(m)] = Eigen::MatrixXd::Constant(J, axes_of(m), std::numeric_limits<double>::infinity());
    r.hi[static_cast<std::size_t>(m)] = Eigen::MatrixXd::Constant(J, axes_of(m), -std::numeric_limits<double>::infinity());
  }
  for (const auto * s : sequences) {
    if (s->joint_count != J) {throw InvalidInput("cannot fit histogram ranges on sequences of different joint counts");}
    if (s->frames() == 0) {continue;}
    const auto v = modality_values(*s, torso);
    for (int m = 0; m < kModalityCount; ++m) {
      const Eigen::RowVectorXd mn = v[static_cast<std::size_t>(m)].colwise().minCoeff();
      const Eigen::RowVectorXd mx = v[static_cast<std::size_t>(m)].colwise().maxCoeff();
      for (int j = 0; j < J; ++j) {
        for (int a = 0; a < axes_of(m); ++a) {
          auto & lo = r.lo[static_cast<std::size_t>(m)](j, a);
          auto & hi = r.hi[static_cast<std::size_t>(m)](j, a);
          lo = std::min(lo, mn(j * axes_of(m) + a));
          hi = std::max(hi, mx(j * axes_of(m) + a));
        }
      }
    }
  }
  for (int m = 0; m < kModalityCount; ++m) {
    auto & lo = r.lo[static_cast<std::size_t>(m)];
    auto & hi = r.hi[static_cast<std::size_t>(m)];
    for (int j = 0; j < J; ++j) {
      for (int a = 0; a < axes_of(m); ++a) {
        if (!std::isfinite(lo(j, a)) || hi(j, a) - lo(j, a) < kZeroSpan) {
          lo(j, a) = kDummyLo;
          hi(j, a) = kDummyHi;
        }
      }
    }
  }
  return r;
}

void normalize_histogram(Eigen::Ref<Eigen::VectorXd> h)
{
  const double total = h.sum();
  if (total > 0.0) {h /= total;}
  h.array() -= h.mean();
  const double norm = h.norm();
  if (norm > 0.0) {h /= norm;}
}

Eigen::VectorXd histogram_features(
  const SkeletonSequence & s, int torso, const HistogramRecipe & recipe, const HistogramRanges & ranges)
{
  s.validate();
  if (s.frames() == 0) {throw InvalidInput("cannot compute features of a sequence without frames");}
  if (ranges.joint_count != s.joint_count) {
    throw InvalidInput(
            "histogram ranges are for " + std::to_string(ranges.joint_count) + " joints, the sequence has " +
            std::to_string(s.joint_count));
  }
  if (torso < 0 || torso >= s.joint_count) {throw InvalidInput("torso index out of range");}
  const int J = s.joint_count;
  const auto values = modality_values(s, torso);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(recipe.dimension(J));
  int offset = 0;
  for (int m = 0; m < kModalityCount; ++m) {
    const int B = recipe.bins[static_cast<std::size_t>(m)];
    const auto & v = values[static_cast<std::size_t>(m)];
    for (int j = 0; j < J; ++j) {
      for (int a = 0; a < axes_of(m); ++a, offset += B) {
        const double lo = ranges.lo[static_cast<std::size_t>(m)](j, a);
        const double hi = ranges.hi[static_cast<std::size_t>(m)](j, a);
        const double margin = (hi - lo) * recipe.shrink_bins / B;
        const double inv_width = B / (hi - lo - 2.0 * margin);
        auto h = f.segment(offset, B);
        const int col = j * axes_of(m) + a;
        for (int t = 0; t < v.rows(); ++t) {h(histogram_bin(v(t, col), lo + margin, inv_width, B)) += 1.0;}
        normalize_histogram(h);
      }
    }
  }
  return f;
}

GroupStructure histogram_feature_groups(const HistogramRecipe & recipe, int joints)
{
  GroupStructure g;
  g.modality_count = kModalityCount;
  g.joint_count = joints;
  for (int m = 0; m < kModalityCount; ++m) {
    const int per_joint = axes_of(m) * recipe.bins[static_cast<std::size_t>(m)];
    for (int j = 0; j < joints; ++j) {
      for (int k = 0; k < per_joint; ++k) {
        g.modality_of.push_back(m);
        g.joint_of.push_back(j);
      }
    }
  }
  return g;
}

HistogramRanges load_histogram_ranges_csv(const std::string & path, int joints)
{
  std::ifstream in(path);
  if (!in) {throw ParseError(path, 0, "cannot open ranges file");}
  // Authors' names: modality and axis per feature column.
  const std::map<std::string, std::pair<int, int>> columns = {
    {"HJPD_x", {0, 0}}, {"HJPD_y", {0, 1}}, {"HJPD_z", {0, 2}},
    {"temporal_x", {1, 0}}, {"temporal_y", {1, 1}}, {"temporal_z", {1, 2}},
    {"temporal0_x", {2, 0}}, {"temporal0_y", {2, 1}}, {"temporal0_z", {2, 2}},
    {"distance_", {3, 0}}};
  HistogramRanges r;
  r.joint_count = joints;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int m = 0; m < kModalityCount; ++m) {
    r.lo[static_cast<std::size_t>(m)] = Eigen::MatrixXd::Constant(joints, axes_of(m), nan);
    r.hi[static_cast<std::size_t>(m)] = Eigen::MatrixXd::Constant(joints, axes_of(m), nan);
  }
  std::string line;
  std::size_t line_no = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') {line.pop_back();}
    if (line.empty() || line[0] == '#') {continue;}
    if (!header_seen) {
      if (line != "feature,joint,lo,hi") {throw ParseError(path, line_no, "expected the header 'feature,joint,lo,hi'");}
      header_seen = true;
      continue;
    }
    std::stringstream ss(line);
    std::string name, joint_s, lo_s, hi_s, extra;
    if (!std::getline(ss, name, ',') || !std::getline(ss, joint_s, ',') || !std::getline(ss, lo_s, ',') ||
      !std::getline(ss, hi_s, ',') || std::getline(ss, extra, ','))
    {
      throw ParseError(path, line_no, "expected 4 comma-separated fields: feature,joint,lo,hi");
    }
    const auto it = columns.find(name);
    if (it == columns.end()) {throw ParseError(path, line_no, "unknown feature '" + name + "'");}
    int joint = 0;
    double lo = 0, hi = 0;
    try {
      std::size_t used = 0;
      joint = std::stoi(joint_s, &used);
      if (used != joint_s.size()) {throw std::invalid_argument("joint");}
      lo = std::stod(lo_s, &used);
      if (used != lo_s.size()) {throw std::invalid_argument("lo");}
      hi = std::stod(hi_s, &used);
      if (used != hi_s.size()) {throw std::invalid_argument("hi");}
    } catch (const std::exception &) {
      throw ParseError(path, line_no, "non-numeric joint, lo or hi in '" + line + "'");
    }
    if (joint < 1 || joint > joints) {
      throw ParseError(path, line_no, "joint " + std::to_string(joint) + " outside 1.." + std::to_string(joints));
    }
    if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi) {throw ParseError(path, line_no, "lo, hi is not a finite interval");}
    auto [m, a] = it->second;
    r.lo[static_cast<std::size_t>(m)](joint - 1, a) = lo;
    r.hi[static_cast<std::size_t>(m)](joint - 1, a) = hi;
  }
  for (int m = 0; m < kModalityCount; ++m) {
    for (int j = 0; j < joints; ++j) {
      for (int a = 0; a < axes_of(m); ++a) {
        if (std::isnan(r.lo[static_cast<std::size_t>(m)](j, a))) {
          throw ParseError(
                  path, 0, std::string("no range for ") + modality_name(m) + ", joint " + std::to_string(j + 1) +
                  ", axis " + std::to_string(a));
        }
        // A zero span would make zero-width bins; the authors' file never has one, other files might.
        if (r.hi[static_cast<std::size_t>(m)](j, a) - r.lo[static_cast<std::size_t>(m)](j, a) < kZeroSpan) {
          r.lo[static_cast<std::size_t>(m)](j, a) = kDummyLo;
          r.hi[static_cast<std::size_t>(m)](j, a) = kDummyHi;
        }
      }
    }
  }
  return r;
}

}  // namespace fabl_core
