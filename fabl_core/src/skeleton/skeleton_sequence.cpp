#include "fabl_core/skeleton/skeleton_sequence.hpp"

#include <cmath>
#include <string>

#include "fabl_core/errors.hpp"

namespace fabl_core
{

void SkeletonSequence::validate() const
{
  if (joint_count <= 0) {throw InvalidInput("sequence has no joints");}
  if (positions.cols() != 3 * joint_count) {
    throw InvalidInput(
            "sequence has " + std::to_string(positions.cols()) + " coordinate columns, expected 3 x " +
            std::to_string(joint_count) + " joints");
  }
  if (static_cast<int>(timestamps.size()) != frames()) {
    throw InvalidInput(
            "sequence has " + std::to_string(timestamps.size()) + " timestamps for " + std::to_string(frames()) +
            " frames");
  }
  for (int t = 0; t < frames(); ++t) {
    for (int c = 0; c < positions.cols(); ++c) {
      if (!std::isfinite(positions(t, c))) {
        throw InvalidInput(
                "frame " + std::to_string(t) + ", joint " + std::to_string(c / 3) + ": coordinate is not finite");
      }
    }
    if (!std::isfinite(timestamps[static_cast<std::size_t>(t)]) ||
      (t > 0 && timestamps[static_cast<std::size_t>(t)] < timestamps[static_cast<std::size_t>(t - 1)]))
    {
      throw InvalidInput("frame " + std::to_string(t) + ": timestamp goes backwards or is not finite");
    }
  }
}

}  // namespace fabl_core
