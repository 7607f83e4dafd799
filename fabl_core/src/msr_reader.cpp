#include "fabl_core/msr_reader.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "fabl_core/errors.hpp"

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
  SkeletonSequence s;
  s.joint_count = kMsrJoints;
  const auto frames = static_cast<Eigen::Index>(coords.size() / (3 * kMsrJoints));
  s.positions = Eigen::Map<const FrameMatrix>(coords.data(), frames, 3 * kMsrJoints);
  for (Eigen::Index t = 0; t < frames; ++t) {s.timestamps.push_back(static_cast<double>(t) / frame_rate);}
  return s;
}

}  // namespace fabl_core
