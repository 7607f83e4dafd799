#include "fabl_core/datasets/baxter_reader.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "fabl_core/errors.hpp"
#include "datasets/reader_helpers.hpp"

namespace fabl_core
{

std::vector<std::string> baxter_action_names()
{
  return {"right arm up", "left arm up", "right pour", "left pour",
    "right serve", "left serve", "right arm down", "left arm down"};
}

namespace
{

/// Largest frame number of a recording: days at 30 Hz, and exactly representable in a double and a long.
constexpr double kMaxFrameNumber = 1e12;
/// Far above any layout's joint count, and far inside int's range.
constexpr double kMaxJointNumber = 1e6;

/// Parses one whitespace-separated field as a finite double; fails naming the field.
double parse_field(const std::string & token, const std::string & path, std::size_t line_no, const char * field)
{
  char * end = nullptr;
  errno = 0;
  const double v = std::strtod(token.c_str(), &end);
  if (end == token.c_str() || *end != '\0' || errno == ERANGE) {
    throw ParseError(path, line_no, std::string(field) + " '" + token + "' is not a number");
  }
  if (!std::isfinite(v)) {throw ParseError(path, line_no, std::string(field) + " is not finite ('" + token + "')");}
  return v;
}

}  // namespace

SkeletonSequence read_baxter_sequence(const std::string & path, int joint_count, double frame_rate)
{
  if (joint_count <= 0) {throw InvalidInput("read_baxter_sequence: joint_count must be positive");}
  std::ifstream in(path);
  if (!in) {throw ParseError(path, 0, "cannot open recording");}

  std::vector<double> coords;
  std::string line;
  std::size_t line_no = 0;
  long previous_frame = 0;
  int expected_joint = 1;
  std::vector<std::string> fields;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') {line.pop_back();}
    if (line.find_first_not_of(" \t") == std::string::npos) {continue;}  // blank lines carry nothing
    std::istringstream ss(line);
    fields.clear();
    for (std::string tok; ss >> tok; ) {fields.push_back(tok);}
    if (fields.size() != 5) {
      throw ParseError(path, line_no, "expected 5 fields 'frame joint x y z', found " + std::to_string(fields.size()));
    }
    const double frame_v = parse_field(fields[0], path, line_no, "frame");
    const double joint_v = parse_field(fields[1], path, line_no, "joint");
    if (frame_v != std::floor(frame_v) || joint_v != std::floor(joint_v)) {
      throw ParseError(path, line_no, "frame and joint must be whole numbers");
    }
    // Before the conversions: a double outside the integer's range does not convert.
    if (!(frame_v >= 0.0 && frame_v <= kMaxFrameNumber)) {
      throw ParseError(path, line_no, "frame " + fields[0] + " is outside 0.." + std::to_string(static_cast<long>(kMaxFrameNumber)));
    }
    if (!(std::abs(joint_v) <= kMaxJointNumber)) {   // the check against the layout below says more
      throw ParseError(path, line_no, "joint " + fields[1] + " is not a joint number");
    }
    const long frame = static_cast<long>(frame_v);
    const int joint = static_cast<int>(joint_v);
    if (joint != expected_joint) {
      throw ParseError(path, line_no, "expected joint " + std::to_string(expected_joint) + " of " +
              std::to_string(joint_count) + ", found joint " + std::to_string(joint));
    }
    if (joint == 1 && frame <= previous_frame && !coords.empty()) {
      throw ParseError(path, line_no, "frame " + std::to_string(frame) + " does not follow frame " +
              std::to_string(previous_frame));
    }
    if (joint > 1 && frame != previous_frame) {
      throw ParseError(path, line_no, "joint " + std::to_string(joint) + " belongs to frame " +
              std::to_string(previous_frame) + " but says frame " + std::to_string(frame));
    }
    previous_frame = frame;
    coords.push_back(parse_field(fields[2], path, line_no, "x"));
    coords.push_back(parse_field(fields[3], path, line_no, "y"));
    coords.push_back(parse_field(fields[4], path, line_no, "z"));
    expected_joint = joint == joint_count ? 1 : joint + 1;
  }
  if (coords.empty()) {throw ParseError(path, 0, "recording has no frames");}
  if (expected_joint != 1) {
    throw ParseError(path, line_no, "last frame is truncated: it ends after joint " +
            std::to_string(expected_joint - 1) + " of " + std::to_string(joint_count));
  }

  return detail::sequence_from_coordinates(coords, joint_count, frame_rate);
}

Dataset read_baxter_dataset(const std::string & directory, const JointLayout & layout)
{
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(directory, ec)) {throw ParseError(directory, 0, "not a directory (Baxter data expected here)");}

  Dataset ds;
  ds.name = "baxter";
  ds.layout = layout;
  ds.class_names = baxter_action_names();
  const std::regex name_re(R"(s(\d+)_a(\d+)_e(\d+)\.txt)");
  const auto files = detail::files_matching(directory, name_re);
  if (files.empty()) {throw ParseError(directory, 0, "no recordings named s{S}_a{A}_e{E}.txt");}
  for (const auto & f : files) {
    std::smatch m;
    const std::string name = f.filename().string();
    std::regex_match(name, m, name_re);
    const int action = detail::recording_number(m[2].str(), f.string(), "action");
    if (action < 1 || action > kBaxterIdleAction) {
      throw ParseError(f.string(), 0, "action number " + std::to_string(action) + " is outside 1.." +
              std::to_string(kBaxterIdleAction));
    }
    if (action == kBaxterIdleAction && ds.class_names.size() < static_cast<std::size_t>(kBaxterIdleAction)) {
      ds.class_names.push_back(kBaxterIdleName);
    }
    LabeledSequence seq;
    seq.skeleton = read_baxter_sequence(f.string(), layout.size());
    seq.label = action - 1;
    seq.subject = detail::recording_number(m[1].str(), f.string(), "subject");
    seq.id = f.stem().string();
    ds.sequences.push_back(std::move(seq));
  }
  return ds;
}

}  // namespace fabl_core
