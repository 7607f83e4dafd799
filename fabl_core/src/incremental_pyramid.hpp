#pragma once
/// @file incremental_pyramid.hpp
/// Internal to fabl_core: one person's sliding window of the default (temporal pyramid) recipe, kept up
/// to date frame by frame. Used by StreamingRecognizer for windows of a fixed number of frames.
///
/// pyramid_features() takes, per modality coordinate and per segment of a temporal pyramid, the mean and
/// the standard deviation of the values, all scaled by 1 / the window's median body size. With a fixed
/// window length every segment covers fixed window positions, so sliding the window by one frame moves
/// each segment by one frame: the frame that leaves it is subtracted from its running sums of values and
/// squares and the frame that enters is added. O(segments x coordinates) per frame, no pass over the window:
///  - torso displacement, torso distance: per-frame values;
///  - first-frame displacement p(t) - p(first): its mean is the mean of p minus p(first) and its standard
///    deviation that of p, so the sums are over positions and the first frame enters only at the end;
///  - velocity (central differences): a frame's value is known once the next frame is there; the two
///    one-sided values at the window's ends are added when the features are read;
///  - the body size is a median of 45 per-frame numbers, selected when the features are read;
///  - each segment keeps the mean and the sum of squared deviations of its values, updated in Welford's
///    stable form (rounding relative to the deviations, so a coordinate far from zero that barely moves
///    keeps its digits); a segment of one frame reads its value directly (deviation exactly 0); all are
///    rebuilt two-pass from the window every rebuild_interval frames, so rounding cannot accumulate.
/// The features equal pyramid_features() of the same frames up to rounding (see the tests' tolerance).

#include <vector>

#include <Eigen/Core>

#include "fabl_core/pyramid_features.hpp"
#include "fabl_core/skeleton_sequence.hpp"

namespace fabl_core
{
namespace detail
{

class IncrementalPyramid
{
public:
  /// @p window_frames >= 2: the window length; @p rebuild_interval: frames between rebuilds of the sums.
  IncrementalPyramid(int joints, int torso, const PyramidRecipe & recipe, int window_frames, int rebuild_interval);

  int size() const {return static_cast<int>(std::min<long>(frames_, window_));}

  /// Adds one frame [3 * joints], metres (checked finite by the caller); a full window drops its oldest.
  void push(const double * frame);
  /// pyramid_features() of the window, before any standardisation of the model: [recipe.dimension(joints)].
  void features(Eigen::Ref<Eigen::VectorXd> out);

private:
  struct Segment
  {
    int begin, end;            // window positions [begin, end)
    int core_begin, core_end;  // positions whose velocity is a central difference: [max(begin, 1), min(end, T - 1))
  };

  int slot(long frame) const {return static_cast<int>(frame % window_);}
  const double * values(long frame) const {return &values_[static_cast<std::size_t>(slot(frame)) * width_];}
  const double * velocity(long frame) const {return &velocity_[static_cast<std::size_t>(slot(frame)) * j3_];}
  void frame_values(const double * x, double * row, double & body) const;
  void rebuild();
  void slide(const double * entering_row);
  void read_window(double * out);
  /// Means and variances (not yet deviations) of value column k of the row layout, less @p shift, times @p scale.
  void torso_or_position(int k, double shift, double scale, double * out) const;

  int joints_, torso_, window_, j3_, width_;   // width_: values kept per frame, [rel 3J | position 3J | distance J]
  PyramidRecipe recipe_;
  int rebuild_interval_;
  std::vector<Segment> segments_;   // level-major, as in pyramid_features()
  std::vector<double> inverse_length_;   // [segments] 1 / frames
  long frames_{0};                  // frames pushed; frame f lives in slot f % window
  std::vector<double> values_;      // [window x width]
  std::vector<double> velocity_;    // [window x 3J], central difference of each frame once its successor is in
  std::vector<double> body_;        // [window] per-frame body size
  bool valid_{false};               // the sums describe the current window
  int since_rebuild_{0};
  std::vector<double> mean_, m2_;   // [segments x width] mean and sum of squared deviations (Welford)
  std::vector<double> vmean_, vm2_; // [segments x 3J], of the core's central-difference velocities
  std::vector<double> row_, scratch_;        // [width], [window]
  std::vector<double> variance_;             // [features / 2]
};

}  // namespace detail
}  // namespace fabl_core
