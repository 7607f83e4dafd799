#include "fabl_core/datasets/generic_reader.hpp"

#include <cctype>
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

/// The manifest's columns by name, from its header line.
std::map<std::string, std::size_t> manifest_columns(const std::vector<std::string> & f, const std::string & manifest,
  std::size_t line_no)
{
  std::map<std::string, std::size_t> column;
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
  return column;
}

bool is_content(const std::string & line)
{
  return line.find_first_not_of(" \t\r") != std::string::npos && line[0] != '#';
}

std::string lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) {return static_cast<char>(std::tolower(c));});
  return s;
}

/// A header names the time column (t, time, stamp or timestamp) and each joint's three coordinates in the
/// layout's order: <joint>_x (or <joint>.x), or positionally x1,y1,z1,x2... Case does not matter.
void check_header(const std::vector<std::string> & f, const JointLayout & layout, const std::string & path,
  std::size_t line_no)
{
  const std::size_t columns = 1 + 3 * layout.joints.size();
  if (f.size() != columns) {
    throw ParseError(path, line_no, "the header has " + std::to_string(f.size()) + " columns; layout " + layout.name +
            " needs " + std::to_string(columns) + " (t and x y z of " + std::to_string(layout.joints.size()) + " joints)");
  }
  const auto t = lower(f[0]);
  if (t != "t" && t != "time" && t != "stamp" && t != "timestamp") {
    throw ParseError(path, line_no, "header column 1 '" + f[0] + "': expected the time, 't'");
  }
  const char axes[3] = {'x', 'y', 'z'};
  for (std::size_t j = 0; j < layout.joints.size(); ++j) {
    const auto name = lower(layout.joints[j].name);
    for (std::size_t a = 0; a < 3; ++a) {
      const auto & got = f[1 + 3 * j + a];
      const auto c = lower(got);
      const std::string axis(1, axes[a]);
      if (c == name + "_" + axis || c == name + "." + axis || c == axis + std::to_string(j + 1)) {continue;}
      throw ParseError(path, line_no, "header column " + std::to_string(2 + 3 * j + a) + " '" + got + "': expected '" +
              layout.joints[j].name + "_" + axis + "' (joint " + std::to_string(j + 1) + " of layout " + layout.name +
              ", or '" + axis + std::to_string(j + 1) + "'); the file's joints are not in the layout's order");
    }
  }
}

/// Calls row(columns, fields, line number) for each row of the manifest after its header line (columns
/// by name: file, label, subject required; layout, and start with end, optional), until it returns false.
template<typename Row>
void for_each_manifest_row(const std::string & manifest, Row && row)
{
  std::ifstream in(manifest);
  if (!in) {throw ParseError(manifest, 0, "cannot open manifest");}
  std::map<std::string, std::size_t> column;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!is_content(line)) {continue;}
    const auto f = split_csv(line);
    if (column.empty()) {
      column = manifest_columns(f, manifest, line_no);
    } else if (!row(column, f, line_no)) {
      return;
    }
  }
}

}  // namespace

std::string generic_manifest_layout(const std::string & manifest)
{
  std::string layout;
  for_each_manifest_row(manifest, [&](auto & column, const std::vector<std::string> & f, std::size_t) {
      const auto it = column.find("layout");
      if (it != column.end() && it->second < f.size()) {layout = f[it->second];}
      return layout.empty() && it != column.end();
    });
  return layout;
}

SkeletonSequence read_generic_sequence(const std::string & path, const JointLayout & layout,
  const GenericReadOptions & options, std::size_t * dropped_frames)
{
  std::ifstream in(path);
  if (!in) {throw ParseError(path, 0, "cannot open sequence file");}
  const int joint_count = layout.size();
  const std::size_t columns = 1 + 3 * static_cast<std::size_t>(joint_count);
  std::vector<double> coords, stamps, frame(columns);
  std::string line;
  std::size_t line_no = 0, dropped = 0;
  bool first_content = true;
  while (std::getline(in, line)) {
    ++line_no;
    if (!is_content(line)) {continue;}
    const auto f = split_csv(line);
    double probe = 0;
    if (first_content && !parse_number(f[0], probe)) {   // a header line
      check_header(f, layout, path, line_no);
      first_content = false;
      continue;
    }
    first_content = false;
    if (f.size() != columns) {
      throw ParseError(path, line_no, "expected " + std::to_string(columns) + " columns (t and x y z of " +
              std::to_string(joint_count) + " joints), found " + std::to_string(f.size()));
    }
    bool finite = true;
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (!parse_number(f[i], frame[i])) {
        throw ParseError(path, line_no, "column " + std::to_string(i + 1) + " '" + f[i] + "' is not a number");
      }
      if (!std::isfinite(frame[i])) {
        if (i == 0 || !options.drop_nan_frames) {
          throw ParseError(path, line_no, "column " + std::to_string(i + 1) + " is not finite" +
                  (i == 0 ? "" : " (--drop-nan-frames drops such frames)"));
        }
        finite = false;
      }
    }
    if (!stamps.empty() && frame[0] < stamps.back()) {throw ParseError(path, line_no, "timestamp goes backwards");}
    if (!finite) {
      ++dropped;
      continue;
    }
    stamps.push_back(frame[0]);
    coords.insert(coords.end(), frame.begin() + 1, frame.end());
  }
  if (dropped_frames) {*dropped_frames = dropped;}
  if (stamps.empty()) {
    throw ParseError(path, 0, dropped > 0 ? "sequence has no frames without NaN (" + std::to_string(dropped) + " dropped)" :
            "sequence has no frames");
  }
  SkeletonSequence s;
  s.joint_count = joint_count;
  s.positions = Eigen::Map<const FrameMatrix>(coords.data(), static_cast<Eigen::Index>(stamps.size()), 3 * joint_count);
  s.timestamps = stamps;
  return s;
}

Dataset read_generic_dataset(const std::string & manifest, const JointLayout & layout, const LayoutResolver & resolve,
  const GenericReadOptions & options, std::vector<std::string> * notes)
{
  namespace fs = std::filesystem;
  const fs::path base = fs::path(manifest).parent_path();
  Dataset ds;
  ds.name = "generic";
  ds.layout = layout;
  std::map<std::string, int> classes;
  for_each_manifest_row(manifest, [&](std::map<std::string, std::size_t> & column, const std::vector<std::string> & f,
    std::size_t line_no) {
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
    std::size_t dropped = 0;
    const std::string own_layout = cell("layout");
    if (!own_layout.empty() && own_layout != layout.name) {
      JointLayout own;
      try {
        own = resolve(own_layout);
      } catch (const FablError & e) {
        throw ParseError(manifest, line_no, e.what());
      }
      try {
        seq.skeleton = map_to_layout(read_generic_sequence(file.string(), own, options, &dropped), own, layout);
      } catch (const InvalidInput & e) {
        throw ParseError(manifest, line_no, e.what());
      }
      ds.note_mapping(own.name, layout.name);
    } else {
      seq.skeleton = read_generic_sequence(file.string(), layout, options, &dropped);
    }
    if (dropped > 0 && notes) {
      notes->push_back(file.string() + ": dropped " + std::to_string(dropped) + " frames with NaN or infinite coordinates");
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
    return true;
  });
  if (ds.sequences.empty()) {throw ParseError(manifest, 0, "manifest lists no sequences");}
  return ds;
}

}  // namespace fabl_core
