#include "fabl_core/datasets/utkinect_reader.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "datasets/reader_helpers.hpp"
#include "fabl_core/errors.hpp"

namespace fabl_core
{

std::vector<std::string> utkinect_action_names()
{
  return {"walk", "sitDown", "standUp", "pickUp", "carry", "throw", "push", "pull", "waveHands", "clapHands"};
}

namespace
{

double number(const std::string & text, const std::string & path, std::size_t line)
{
  char * end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || errno == ERANGE) {
    throw ParseError(path, line, "'" + text + "' is not a number");
  }
  return v;
}

}  // namespace

SkeletonSequence read_utkinect_recording(const std::string & path, std::vector<int> & frame_numbers, int * repeated)
{
  std::ifstream in(path);
  if (!in) {throw ParseError(path, 0, "cannot open recording");}
  frame_numbers.clear();
  std::vector<double> coords;
  int repeats = 0;
  std::string line;
  for (std::size_t line_no = 1; std::getline(in, line); ++line_no) {
    std::istringstream ss(line);
    std::vector<std::string> f;
    for (std::string t; ss >> t; ) {f.push_back(t);}
    if (f.empty()) {continue;}
    if (f.size() != 1 + 3 * kUtkinectJoints) {
      throw ParseError(path, line_no, "expected 61 fields 'frame x1 y1 z1 ... x20 y20 z20', found " + std::to_string(f.size()));
    }
    const double frame = number(f[0], path, line_no);
    if (!(frame >= 0.0 && frame <= 1e7) || frame != std::floor(frame)) {
      throw ParseError(path, line_no, "frame number '" + f[0] + "' is not a whole number >= 0");
    }
    const int n = static_cast<int>(frame);
    if (!frame_numbers.empty() && n < frame_numbers.back()) {
      throw ParseError(path, line_no, "frame " + f[0] + " comes after frame " + std::to_string(frame_numbers.back()));
    }
    if (!frame_numbers.empty() && n == frame_numbers.back()) {   // the same camera frame twice: keep the first
      ++repeats;
      continue;
    }
    for (std::size_t i = 1; i < f.size(); ++i) {
      const double v = number(f[i], path, line_no);
      if (!std::isfinite(v)) {throw ParseError(path, line_no, "coordinate is not finite");}
      coords.push_back(v);
    }
    frame_numbers.push_back(n);
  }
  if (frame_numbers.empty()) {throw ParseError(path, 0, "no frames");}
  auto s = detail::sequence_from_coordinates(coords, kUtkinectJoints, kUtkinectFrameRate);
  for (std::size_t t = 0; t < frame_numbers.size(); ++t) {s.timestamps[t] = frame_numbers[t] / kUtkinectFrameRate;}
  if (repeated) {*repeated = repeats;}
  return s;
}

Dataset read_utkinect_dataset(const std::string & directory, const JointLayout & layout, const std::string & label_file,
  std::vector<std::string> * skipped)
{
  namespace fs = std::filesystem;
  if (!fs::is_directory(directory)) {throw ParseError(directory, 0, "not a directory (the utkinect folder)");}
  if (layout.size() != kUtkinectJoints) {
    throw ParseError(directory, 0, "layout " + layout.name + " has " + std::to_string(layout.size()) +
      " joints; UTKinect recordings have 20 (layout kinect_sdk_20)");
  }
  const std::string labels = label_file.empty() ? (fs::path(directory) / "actionLabel.txt").string() : label_file;
  std::ifstream in(labels);
  if (!in) {throw ParseError(labels, 0, "cannot open the label file");}
  Dataset ds;
  ds.name = "utkinect";
  ds.layout = layout;
  ds.class_names = utkinect_action_names();
  std::map<std::string, int> action_index;
  for (std::size_t i = 0; i < ds.class_names.size(); ++i) {action_index[ds.class_names[i]] = static_cast<int>(i);}
  const std::regex recording_name(R"(s(\d+)_e(\d+))");
  const std::regex label_line(R"(\s*([A-Za-z]+)\s*:\s*(\S+)\s+(\S+)\s*)");
  std::string current, line;
  int subject = 0;
  SkeletonSequence recording;
  std::vector<int> frames;
  for (std::size_t line_no = 1; std::getline(in, line); ++line_no) {
    if (!line.empty() && line.back() == '\r') {line.pop_back();}
    if (line.find_first_not_of(" \t") == std::string::npos) {continue;}
    std::smatch m;
    if (std::regex_match(line, m, recording_name)) {
      current = line;
      subject = detail::recording_number(m[1].str(), labels, "subject");
      const auto path = (fs::path(directory) / ("joints_" + current + ".txt")).string();
      if (!fs::is_regular_file(path)) {throw ParseError(labels, line_no, "recording " + path + " is missing");}
      int repeated = 0;
      recording = read_utkinect_recording(path, frames, &repeated);
      continue;
    }
    if (!std::regex_match(line, m, label_line)) {
      throw ParseError(labels, line_no, "expected 'sSS_eEE' or 'action: start end', found '" + line + "'");
    }
    if (current.empty()) {throw ParseError(labels, line_no, "an action before any 'sSS_eEE' line");}
    const auto action = action_index.find(m[1].str());
    if (action == action_index.end()) {throw ParseError(labels, line_no, "unknown action '" + m[1].str() + "'");}
    const std::string id = current + "_" + m[1].str();
    if (m[2].str() == "NaN" || m[3].str() == "NaN") {
      if (skipped) {skipped->push_back(id + ": its frame range is NaN in " + fs::path(labels).filename().string());}
      continue;
    }
    const double start = number(m[2].str(), labels, line_no), end = number(m[3].str(), labels, line_no);
    if (!(start <= end)) {throw ParseError(labels, line_no, "start " + m[2].str() + " after end " + m[3].str());}
    std::vector<Eigen::Index> rows;
    for (std::size_t t = 0; t < frames.size(); ++t) {
      if (frames[t] >= start && frames[t] <= end) {rows.push_back(static_cast<Eigen::Index>(t));}
    }
    if (rows.empty()) {
      if (skipped) {skipped->push_back(id + ": no recorded frame in " + m[2].str() + ".." + m[3].str());}
      continue;
    }
    LabeledSequence seq;
    seq.label = action->second;
    seq.subject = subject;
    seq.id = id;
    seq.skeleton.joint_count = kUtkinectJoints;
    seq.skeleton.positions.resize(static_cast<Eigen::Index>(rows.size()), 3 * kUtkinectJoints);
    for (std::size_t r = 0; r < rows.size(); ++r) {
      seq.skeleton.positions.row(static_cast<Eigen::Index>(r)) = recording.positions.row(rows[r]);
      seq.skeleton.timestamps.push_back(recording.timestamps[static_cast<std::size_t>(rows[r])]);
    }
    ds.sequences.push_back(std::move(seq));
  }
  if (ds.sequences.empty()) {throw ParseError(labels, 0, "no labelled segments");}
  return ds;
}

}  // namespace fabl_core
