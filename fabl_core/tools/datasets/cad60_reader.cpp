#include "fabl_core/datasets/cad60_reader.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "fabl_core/errors.hpp"
#include "datasets/reader_helpers.hpp"

namespace fabl_core
{

namespace
{

constexpr int kOrientedJoints = 11;
constexpr int kValuesPerOrientedJoint = 14;   // 9 orientation, 1 confidence, x y z, 1 confidence
constexpr int kPlainJoints = 4;
constexpr int kValuesPerPlainJoint = 4;       // x y z, confidence
constexpr int kValuesPerLine = 1 + kOrientedJoints * kValuesPerOrientedJoint + kPlainJoints * kValuesPerPlainJoint;
constexpr double kMillimetre = 1e-3;

std::string trim(const std::string & s)
{
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

/// Comma-separated fields, dropping empty trailing ones (the format ends lines with a comma).
std::vector<std::string> fields_of(const std::string & line)
{
  std::vector<std::string> f;
  std::stringstream ss(line);
  for (std::string t; std::getline(ss, t, ','); ) {f.push_back(trim(t));}
  while (!f.empty() && f.back().empty()) {f.pop_back();}
  return f;
}

}  // namespace

SkeletonSequence read_cad60_sequence(const std::string & path, double frame_rate)
{
  std::ifstream in(path);
  if (!in) {throw ParseError(path, 0, "cannot open sequence file");}
  std::vector<double> coords;
  std::string line;
  std::size_t line_no = 0;
  bool ended = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty()) {continue;}
    if (t == "END") {
      ended = true;
      break;
    }
    const auto f = fields_of(t);
    if (static_cast<int>(f.size()) != kValuesPerLine) {
      throw ParseError(path, line_no, "expected " + std::to_string(kValuesPerLine) + " comma-separated values, found " +
              std::to_string(f.size()));
    }
    std::vector<double> v(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
      char * end = nullptr;
      errno = 0;
      v[i] = std::strtod(f[i].c_str(), &end);
      if (end == f[i].c_str() || *end != '\0' || errno == ERANGE) {
        throw ParseError(path, line_no, "value " + std::to_string(i + 1) + " '" + f[i] + "' is not a number");
      }
      if (!std::isfinite(v[i])) {throw ParseError(path, line_no, "value " + std::to_string(i + 1) + " is not finite");}
    }
    for (int j = 0; j < kOrientedJoints; ++j) {
      const int at = 1 + j * kValuesPerOrientedJoint + 10;   // after orientation (9) and its confidence
      for (int a = 0; a < 3; ++a) {coords.push_back(kMillimetre * v[static_cast<std::size_t>(at + a)]);}
    }
    for (int j = 0; j < kPlainJoints; ++j) {
      const int at = 1 + kOrientedJoints * kValuesPerOrientedJoint + j * kValuesPerPlainJoint;
      for (int a = 0; a < 3; ++a) {coords.push_back(kMillimetre * v[static_cast<std::size_t>(at + a)]);}
    }
  }
  if (!ended) {throw ParseError(path, line_no, "missing END line (file truncated?)");}
  if (coords.empty()) {throw ParseError(path, 0, "sequence has no frames");}
  return detail::sequence_from_coordinates(coords, kCad60Joints, frame_rate);
}

Dataset read_cad60_dataset(const std::string & directory, const JointLayout & layout,
  const std::vector<std::string> & exclude, std::vector<std::string> * skipped)
{
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(directory, ec)) {throw ParseError(directory, 0, "not a directory (CAD-60 data expected)");}
  if (layout.size() != kCad60Joints) {
    throw ParseError(directory, 0, "CAD-60 has 15 joints, layout '" + layout.name + "' has " + std::to_string(layout.size()));
  }
  const std::regex person_re(R"(data(\d+))");
  std::vector<std::pair<int, fs::path>> persons;
  for (const auto & e : fs::directory_iterator(directory)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (e.is_directory() && std::regex_match(name, m, person_re)) {persons.emplace_back(std::stoi(m[1].str()), e.path());}
  }
  if (persons.empty()) {throw ParseError(directory, 0, "no person folders data1 .. data4");}
  std::sort(persons.begin(), persons.end());
  Dataset ds;
  ds.name = "cad60";
  ds.layout = layout;
  std::map<std::string, int> class_index;
  for (const auto & [subject, dir] : persons) {
    const auto label_file = (dir / "activityLabel.txt").string();
    std::ifstream in(label_file);
    if (!in) {throw ParseError(label_file, 0, "cannot open the activity labels");}
    std::map<std::string, std::string> labels;   // sequence id -> activity
    std::string line;
    std::size_t line_no = 0;
    while (std::getline(in, line)) {
      ++line_no;
      const auto f = fields_of(line);
      if (f.empty()) {continue;}
      if (f.size() < 2 || f[0].empty() || f[1].empty()) {
        throw ParseError(label_file, line_no, "expected '<sequence id>,<activity name>,'");
      }
      labels[f[0]] = f[1];
    }
    std::set<std::string> seen;
    for (const auto & [id, activity] : labels) {
      const auto file = dir / (id + ".txt");
      if (!fs::is_regular_file(file)) {
        if (skipped) {skipped->push_back(dir.filename().string() + "/" + id + ".txt: listed but missing");}
        continue;
      }
      seen.insert(id);
      if (std::find(exclude.begin(), exclude.end(), activity) != exclude.end()) {continue;}
      auto [it, fresh] = class_index.try_emplace(activity, static_cast<int>(ds.class_names.size()));
      if (fresh) {ds.class_names.push_back(activity);}
      LabeledSequence seq;
      seq.skeleton = read_cad60_sequence(file.string());
      seq.label = it->second;
      seq.subject = subject;
      seq.id = dir.filename().string() + "/" + id;
      ds.sequences.push_back(std::move(seq));
    }
    for (const auto & e : fs::directory_iterator(dir)) {
      const auto stem = e.path().stem().string();
      if (e.path().extension() == ".txt" && stem != "activityLabel" && seen.count(stem) == 0 && skipped) {
        skipped->push_back(dir.filename().string() + "/" + e.path().filename().string() + ": no label");
      }
    }
  }
  if (ds.sequences.empty()) {throw ParseError(directory, 0, "no labelled sequences found");}
  return ds;
}

}  // namespace fabl_core
