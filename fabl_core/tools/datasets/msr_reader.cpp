#include "fabl_core/datasets/msr_reader.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

#include "fabl_core/errors.hpp"
#include "datasets/reader_helpers.hpp"

namespace fabl_core
{

SkeletonSequence read_msr_sequence(const std::string & path, double frame_rate)
{
  std::ifstream in(path);
  if (!in) {throw ParseError(path, 0, "cannot open recording");}
  std::vector<double> coords, frame;
  std::string line;
  std::size_t line_no = 0;
  int joint = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ss(line);
    std::vector<std::string> f;
    for (std::string t; ss >> t; ) {f.push_back(t);}
    if (f.empty()) {continue;}
    if (f.size() != 4) {throw ParseError(path, line_no, "expected 4 fields 'x y z c', found " + std::to_string(f.size()));}
    for (int i = 0; i < 3; ++i) {
      char * end = nullptr;
      errno = 0;
      const double v = std::strtod(f[static_cast<std::size_t>(i)].c_str(), &end);
      if (*end != '\0' || end == f[static_cast<std::size_t>(i)].c_str() || errno == ERANGE) {
        throw ParseError(path, line_no, "'" + f[static_cast<std::size_t>(i)] + "' is not a number");
      }
      if (!std::isfinite(v)) {throw ParseError(path, line_no, "coordinate is not finite");}
      frame.push_back(v);
    }
    if (++joint == kMsrJoints) {
      bool all_zero = true;
      for (double v : frame) {all_zero = all_zero && v == 0.0;}
      if (!all_zero) {coords.insert(coords.end(), frame.begin(), frame.end());}
      frame.clear();
      joint = 0;
    }
  }
  if (joint != 0) {throw ParseError(path, line_no, "last frame is truncated: " + std::to_string(joint) + " of 20 joints");}
  if (coords.empty()) {throw ParseError(path, 0, "recording has no frame with data (all frames are zero)");}
  return detail::sequence_from_coordinates(coords, kMsrJoints, frame_rate);
}

std::vector<std::string> msr_action_names()
{
  return {"high arm wave", "horizontal arm wave", "hammer", "hand catch", "forward punch", "high throw", "draw x",
    "draw tick", "draw circle", "hand clap", "two hand wave", "side boxing", "bend", "forward kick", "side kick",
    "jogging", "tennis swing", "tennis serve", "golf swing", "pick up & throw"};
}

Dataset read_msr_dataset(const std::string & directory, const JointLayout & layout, const std::string & list_file,
  std::vector<std::string> * skipped)
{
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(directory, ec)) {throw ParseError(directory, 0, "not a directory (MSR Action3D skeletons expected)");}
  if (layout.size() != kMsrJoints) {
    throw ParseError(directory, 0, "MSR Action3D has 20 joints, layout '" + layout.name + "' has " +
      std::to_string(layout.size()));
  }
  std::set<std::string> wanted;
  if (!list_file.empty()) {
    std::ifstream in(list_file);
    if (!in) {throw ParseError(list_file, 0, "cannot open the sequence list");}
    for (std::string id; in >> id; ) {wanted.insert(id);}
  }
  Dataset ds;
  ds.name = "msr";
  ds.layout = layout;
  ds.class_names = msr_action_names();
  const std::regex name_re(R"(a(\d+)_s(\d+)_e(\d+)_skeleton3D\.txt)");
  const auto files = detail::files_matching(directory, name_re);
  if (files.empty()) {throw ParseError(directory, 0, "no files named aAA_sSS_eEE_skeleton3D.txt");}
  for (const auto & f : files) {
    std::smatch m;
    const std::string name = f.filename().string();
    std::regex_match(name, m, name_re);
    const std::string id = name.substr(0, name.find("_skeleton3D"));
    if (!wanted.empty() && wanted.count(id) == 0) {continue;}
    const int action = detail::recording_number(m[1].str(), f.string(), "action");
    if (action < 1 || action > 20) {throw ParseError(f.string(), 0, "action number outside 1..20");}
    LabeledSequence seq;
    try {
      seq.skeleton = read_msr_sequence(f.string());
    } catch (const ParseError & e) {
      if (std::string(e.what()).find("no frame with data") == std::string::npos) {throw;}
      if (skipped) {skipped->push_back(id);}
      continue;
    }
    seq.label = action - 1;
    seq.subject = detail::recording_number(m[2].str(), f.string(), "subject");
    seq.id = id;
    ds.sequences.push_back(std::move(seq));
  }
  return ds;
}

}  // namespace fabl_core
