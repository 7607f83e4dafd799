#pragma once
/// @file skeleton_sequence.hpp
/// A recorded or streamed sequence of 3D skeletons of one person.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace fabl_core
{

/// Row-major so that one frame (all joints, x y z interleaved) is contiguous in memory.
using FrameMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Frames × joints × 3 positions of one person, with a timestamp per frame.
struct SkeletonSequence
{
  int joint_count{0};
  FrameMatrix positions;            ///< [frames x (joints*3)], metres; columns x0 y0 z0 x1 y1 z1 ...
  std::vector<double> timestamps;   ///< [frames], seconds, non-decreasing

  int frames() const {return static_cast<int>(positions.rows());}
  Eigen::Vector3d position(int frame, int joint) const
  {
    return positions.row(frame).segment<3>(3 * joint).transpose();
  }
  /// Checks shapes, finiteness and timestamp order.
  /// @throws InvalidInput naming the frame and joint at fault.
  void validate() const;
};

/// A sequence with what is known about it for training and evaluation.
struct LabeledSequence
{
  SkeletonSequence skeleton;
  int label{-1};          ///< class index into Dataset::class_names
  int subject{0};         ///< the person who performed it; cross-validation splits by subject
  std::string id;         ///< e.g. the file stem "s1_a3_e7", for reports
};

}  // namespace fabl_core
