#include "fabl_core/datasets/generic_reader.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "fabl_core/errors.hpp"
#include "datasets/reader_helpers.hpp"

namespace fabl_core
{

namespace
{

std::vector<std::string> split_csv(const std::string & line)
{
  std::vector<std::string> f;
  std::stringstream ss(line);
  for (std::string t; std::getline(ss, t, ','); ) {
    const auto b = t.find_first_not_of(" \t\r");
    const auto e = t.find_last_not_of(" \t\r");
    f.push_back(b == std::string::npos ? std::string() : t.substr(b, e - b + 1));
  }
  return f;
}

bool parse_number(const std::string & s, double & v)
{
  char * end = nullptr;
  errno = 0;
  v = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0' && errno != ERANGE;
}

}  // namespace

SkeletonSequence read_generic_sequence(const std::string & path, int joint_count)
{
  std::ifstream in(path);
  if (!in) {throw ParseError(path, 0, "cannot open sequence file");}
  const std::size_t columns = 1 + 3 * static_cast<std::size_t>(joint_count);
  std::vector<double> coords, stamps;
  std::string line;
  std::size_t line_no = 0;
  bool first_content = true;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') {continue;}
    const auto f = split_csv(line);
    double probe = 0;
    if (first_content && !parse_number(f[0], probe)) {   // a header line
      first_content = false;
      continue;
    }
    first_content = false;
    if (f.size() != columns) {
      throw ParseError(path, line_no, "expected " + std::to_string(columns) + " columns (t and x y z of " +
              std::to_string(joint_count) + " joints), found " + std::to_string(f.size()));
    }
    for (std::size_t i = 0; i < f.size(); ++i) {
      double v = 0;
      if (!parse_number(f[i], v)) {throw ParseError(path, line_no, "column " + std::to_string(i + 1) + " '" + f[i] + "' is not a number");}
      if (!std::isfinite(v)) {throw ParseError(path, line_no, "column " + std::to_string(i + 1) + " is not finite");}
      if (i == 0) {
        if (!stamps.empty() && v < stamps.back()) {throw ParseError(path, line_no, "timestamp goes backwards");}
        stamps.push_back(v);
      } else {
        coords.push_back(v);
      }
    }
  }
  if (stamps.empty()) {throw ParseError(path, 0, "sequence has no frames");}
  SkeletonSequence s;
  s.joint_count = joint_count;
  s.positions = Eigen::Map<const FrameMatrix>(coords.data(), static_cast<Eigen::Index>(stamps.size()), 3 * joint_count);
  s.timestamps = stamps;
  return s;
}

Dataset read_generic_dataset(const std::string & manifest, const JointLayout & layout, const LayoutResolver & resolve)
{
  namespace fs = std::filesystem;
  std::ifstream in(manifest);
  if (!in) {throw ParseError(manifest, 0, "cannot open manifest");}
  const fs::path base = fs::path(manifest).parent_path();
  Dataset ds;
  ds.name = "generic";
  ds.layout = layout;
  std::map<std::string, int> classes;
  std::string line;
  std::size_t line_no = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') {continue;}
    const auto f = split_csv(line);
    if (!header) {
      if (f.size() < 3 || f[0] != "file" || f[1] != "label" || f[2] != "subject" || (f.size() == 4 && f[3] != "layout") ||
        f.size() > 4)
      {
        throw ParseError(manifest, line_no, "expected the header 'file,label,subject' or 'file,label,subject,layout'");
      }
      header = true;
      continue;
    }
    if (f.size() < 3 || f.size() > 4 || f[0].empty() || f[1].empty()) {
      throw ParseError(manifest, line_no, "expected file,label,subject[,layout]");
    }
    double subject = 0;
    if (!parse_number(f[2], subject) || subject != std::floor(subject) || !(subject >= 0.0) ||
      subject > static_cast<double>(detail::kMaxRecordingNumber))
    {
      throw ParseError(manifest, line_no, "subject '" + f[2] + "' is not a whole number in 0.." +
        std::to_string(detail::kMaxRecordingNumber));
    }
    const fs::path file = fs::path(f[0]).is_absolute() ? fs::path(f[0]) : base / f[0];
    LabeledSequence seq;
    if (f.size() == 4 && !f[3].empty() && f[3] != layout.name) {
      JointLayout own;
      try {
        own = resolve(f[3]);
      } catch (const FablError & e) {
        throw ParseError(manifest, line_no, e.what());
      }
      try {
        seq.skeleton = map_to_layout(read_generic_sequence(file.string(), own.size()), own, layout);
      } catch (const InvalidInput & e) {
        throw ParseError(manifest, line_no, e.what());
      }
    } else {
      seq.skeleton = read_generic_sequence(file.string(), layout.size());
    }
    auto [it, fresh] = classes.try_emplace(f[1], static_cast<int>(ds.class_names.size()));
    if (fresh) {ds.class_names.push_back(f[1]);}
    seq.label = it->second;
    seq.subject = static_cast<int>(subject);
    seq.id = f[0];
    ds.sequences.push_back(std::move(seq));
  }
  if (ds.sequences.empty()) {throw ParseError(manifest, 0, "manifest lists no sequences");}
  return ds;
}

}  // namespace fabl_core
