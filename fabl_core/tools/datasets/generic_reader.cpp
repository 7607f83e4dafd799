#include "fabl_core/datasets/generic_reader.hpp"

#include <cerrno>
#include <algorithm>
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
  // Columns by name from the header: file, label, subject required; layout, and start with end, optional.
  std::map<std::string, std::size_t> column;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') {continue;}
    const auto f = split_csv(line);
    if (column.empty()) {
      for (std::size_t i = 0; i < f.size(); ++i) {
        const bool known = f[i] == "file" || f[i] == "label" || f[i] == "subject" || f[i] == "layout" ||
          f[i] == "start" || f[i] == "end";
        if (!known || !column.emplace(f[i], i).second) {column.clear(); break;}
      }
      if (!column.count("file") || !column.count("label") || !column.count("subject") ||
        column.count("start") != column.count("end"))
      {
        throw ParseError(manifest, line_no, "expected the header 'file,label,subject', optionally with 'layout' and "
          "'start,end' (seconds: a segment of a longer recording), e.g. 'file,label,subject,layout,start,end'");
      }
      continue;
    }
    const auto cell = [&](const char * name) -> std::string {
        const auto it = column.find(name);
        return it == column.end() || it->second >= f.size() ? std::string() : f[it->second];
      };
    // Optional columns may be left off the end of a row.
    if (f.size() > column.size() || f.size() <= std::max({column["file"], column["label"], column["subject"]}) ||
      cell("file").empty() || cell("label").empty())
    {
      throw ParseError(manifest, line_no, "expected the " + std::to_string(column.size()) + " columns the header names");
    }
    double subject = 0;
    if (!parse_number(cell("subject"), subject) || subject != std::floor(subject) || !(subject >= 0.0) ||
      subject > static_cast<double>(detail::kMaxRecordingNumber))
    {
      throw ParseError(manifest, line_no, "subject '" + cell("subject") + "' is not a whole number in 0.." +
        std::to_string(detail::kMaxRecordingNumber));
    }
    const fs::path file = fs::path(cell("file")).is_absolute() ? fs::path(cell("file")) : base / cell("file");
    LabeledSequence seq;
    const std::string own_layout = cell("layout");
    if (!own_layout.empty() && own_layout != layout.name) {
      JointLayout own;
      try {
        own = resolve(own_layout);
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
    if (!cell("start").empty() || !cell("end").empty()) {
      double start = 0, end = 0;
      if (!parse_number(cell("start"), start) || !parse_number(cell("end"), end) || !std::isfinite(start) ||
        !std::isfinite(end) || end < start)
      {
        throw ParseError(manifest, line_no, "start '" + cell("start") + "' and end '" + cell("end") +
          "' must be seconds with start <= end");
      }
      std::vector<Eigen::Index> keep;
      for (std::size_t t = 0; t < seq.skeleton.timestamps.size(); ++t) {
        if (seq.skeleton.timestamps[t] >= start && seq.skeleton.timestamps[t] <= end) {keep.push_back(static_cast<Eigen::Index>(t));}
      }
      if (keep.empty()) {
        throw ParseError(manifest, line_no, "no frames of " + file.string() + " between " + cell("start") + " and " +
          cell("end") + " s");
      }
      SkeletonSequence cut;
      cut.joint_count = seq.skeleton.joint_count;
      cut.positions.resize(static_cast<Eigen::Index>(keep.size()), seq.skeleton.positions.cols());
      for (std::size_t r = 0; r < keep.size(); ++r) {
        cut.positions.row(static_cast<Eigen::Index>(r)) = seq.skeleton.positions.row(keep[r]);
        cut.timestamps.push_back(seq.skeleton.timestamps[static_cast<std::size_t>(keep[r])]);
      }
      seq.skeleton = std::move(cut);
    }
    const std::vector<std::string> f2 = {cell("file"), cell("label")};
    auto [it, fresh] = classes.try_emplace(f2[1], static_cast<int>(ds.class_names.size()));
    if (fresh) {ds.class_names.push_back(f2[1]);}
    seq.label = it->second;
    seq.subject = static_cast<int>(subject);
    seq.id = f2[0] + (cell("start").empty() ? "" : "@" + cell("start") + "-" + cell("end"));
    ds.sequences.push_back(std::move(seq));
  }
  if (ds.sequences.empty()) {throw ParseError(manifest, 0, "manifest lists no sequences");}
  return ds;
}

}  // namespace fabl_core
