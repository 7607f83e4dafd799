#pragma once
/// @file incremental_pyramid.hpp
/// Internal to fabl_core: one person's sliding window of the default (temporal pyramid) recipe, kept up
/// to date frame by frame. Used by StreamingRecognizer for windows in frames and in seconds.
///
/// pyramid_features() takes, per modality coordinate and per segment of a temporal pyramid, the mean and
/// the standard deviation of the values, all scaled by 1 / the window's median body size. Each segment
/// covers window positions [p T / parts, (p + 1) T / parts); when the window slides (or grows, or shrinks)
/// a segment's ends move by a frame or so, and only the frames that enter or leave it change its running
/// statistics. O(segments x coordinates) per frame, no pass over the window:
///  - torso displacement, torso distance, the products of the torso displacement's axes (second
///    moments) and its left-right couplings (PyramidRecipe::couplings): per-frame values;
///  - first-frame displacement p(t) - p(first): its mean is the mean of p minus p(first) and its standard
///    deviation that of p, so the statistics are of positions and the first frame enters only at the end;
///  - velocity (central differences), the products of its axes and its left-right couplings: a frame's values are known once the
///    next frame is there; the two one-sided values at the window's ends are joined when the features are
///    read;
///  - every value is kept unscaled: the body size scales a segment's statistics of first-order values by
///    1 / s and of products by 1 / s^2 when they are read;
///  - the body size is a median of the window's per-frame numbers, kept sorted as frames enter and leave;
///  - each segment keeps the mean and the sum of squared deviations of its values, updated in Welford's
///    stable form (rounding relative to the deviations, so a coordinate far from zero that barely moves
///    keeps its digits); a segment of one frame reads its value directly (deviation exactly 0); all are
///    rebuilt two-pass from the window every rebuild_interval frames, so rounding cannot accumulate;
///  - once the window has at least as many frames as the finest level has segments, every coarser segment
///    is exactly the union of two finer ones: only the finest are followed frame by frame, and the others
///    are combined from them (Chan et al.'s pairwise formula) when the features are read;
///  - the angular momentum (PyramidRecipe::has_angular_momentum()), (pose - the window's mean pose) x
///    velocity: its segment mean is mean(pose x velocity) - mean pose x mean(velocity), so the frames keep
///    pose x velocity (with the velocities' timing and one-sided ends) and the window's mean pose (the
///    whole window's pose mean) enters only when the features are read;
///  - the direction histograms (PyramidRecipe::has_direction_histograms()), of the central-difference
///    velocities: per-frame values kept like pose x velocity, segment means only, the one-sided ends'
///    histograms joined when read;
///  - the speed normalisation (PyramidRecipe::speed_exponent): each frame keeps the summed speed of its
///    central-difference velocity (the torso's left out), and a read joins the window's sum with the two
///    one-sided ends' and scales every value made of the velocities by pyramid_speed_factor() (degree 1 or
///    2 in them, as the body size): ~45 additions a decision;
///  - the extremes (PyramidRecipe::extremes), a segment's minimum and maximum of each value but the
///    couplings (which have none): a minimum
///    cannot be updated when its frame leaves, so each finest segment keeps a queue of two stacks
///    (extremes_queue.hpp), O(coordinates) per frame amortised; the coarser segments' are the extremes of
///    their halves; a window shorter than the finest level (whose segments share frames) is scanned.
/// The features equal pyramid_features() of the same frames up to rounding (see the tests' tolerance).

#include <vector>

#include <Eigen/Core>

#include "fabl_core/features/pyramid_features.hpp"
#include "streaming/extremes_queue.hpp"

namespace fabl_core
{
namespace detail
{

class IncrementalPyramid
{
public:
  /// @p rebuild_interval: frames between two-pass rebuilds of the statistics.
  IncrementalPyramid(int joints, int torso, const PyramidRecipe & recipe, int rebuild_interval);

  int size() const {return static_cast<int>(frames_ - start_);}
  double oldest_stamp() const {return stamp_[static_cast<std::size_t>(slot(start_))];}

  /// Adds one frame [3 * joints], metres, taken at @p stamp (both checked finite by the caller).
  void push(double stamp, const double * frame);
  /// Removes the oldest frame (size() > 0).
  void pop_oldest();
  /// pyramid_features() of the window (size() > 0), before any standardisation of the model:
  /// [recipe.dimension(joints)]. For tests and diagnostics; decisions use unordered_features().
  void features(Eigen::Ref<Eigen::VectorXd> out);
  /// The same values in the window's own order, the order its statistics are kept in (so that every
  /// loop that makes them runs over contiguous memory): @p out [recipe.dimension(joints)] holds feature
  /// feature_order()[k] of pyramid_features() at k. A model whose weights are permuted by feature_order()
  /// scores them directly. Out: double (features()) or float (decisions: the statistics stay in double, only
  /// the values read out are rounded to float, so that the square roots and the product move half the bytes).
  /// @p coarse_means false leaves the coarse segments' means (the values before the rows of
  /// fold_coarse_means()) unwritten: a product with folded weights does not read them.
  template<typename Out>
  void unordered_features(Out * out, bool coarse_means = true);
  /// unordered_features() index -> pyramid_features() index, for @p joints joints and @p recipe.
  static std::vector<int> feature_order(int joints, const PyramidRecipe & recipe);

  /// Whether a window of @p frames frames follows only the finest segments (see finest_only()).
  static bool combines(const PyramidRecipe & recipe, int frames);
  /// In a window of @p frames frames for which combines() holds, a coarse segment's mean is a fixed
  /// combination of the finest segments' means (each weighted by its share of the frames). So the product
  /// of @p weights [unordered_features() rows x classes] with unordered_features() equals that of the rows
  /// returned here with the vector's last rows() values (all but the coarse segments' means, which come
  /// first): the coarse means' weights moved onto the finest means, 3/7 fewer means to multiply with 3 levels.
  static Eigen::MatrixXd fold_coarse_means(
    const Eigen::MatrixXd & weights, int joints, const PyramidRecipe & recipe, int frames);

private:
  /// The frames [begin, end) one set of running statistics describes.
  struct Range
  {
    long begin{0}, end{0};
  };

  int slot(long frame) const {return static_cast<int>(frame % capacity_);}
  const double * values(long frame) const {return &values_[static_cast<std::size_t>(slot(frame)) * width_];}
  const double * velocity(long frame) const {return &velocity_[static_cast<std::size_t>(slot(frame)) * vwidth_];}
  const double * turning(long frame) const {return &turning_[static_cast<std::size_t>(slot(frame)) * j3_];}
  const double * directions(long frame) const {return &directions_[static_cast<std::size_t>(slot(frame)) * dwidth_];}
  /// How segment i's mean of a per-frame value joins its core's running mean with the one-sided values of
  /// the window ends it touches. A segment of one frame is that frame's value: @p single 0 the head's, 1 the
  /// tail's, 2 that of frame have_[i].begin. Otherwise (single -1) core, head and tail are their shares of
  /// its frames (a core of no frames has share 0; its statistics are then stale but finite).
  struct EndShares
  {
    int single;
    double core, head, tail;
  };
  EndShares end_shares(int i) const;
  /// The angular momentum's segment means, scaled, [segments x 3J] segment by segment, into @p out.
  template<typename Out>
  void read_angular_momentum(double scale, double vscale, const double * head, const double * tail, Out * out);
  /// The direction histograms' segment means, scaled, [segments x dwidth_] segment by segment, into @p out.
  template<typename Out>
  void read_direction_histograms(double vscale, const double * head, const double * tail, Out * out);
  void frame_values(const double * x, double * row, double & body) const;
  /// The oldest frame the window or the statistics still need.
  long oldest_needed() const;
  /// Doubles the ring, keeping frames oldest_needed() (and frames_ - 2) to frames_.
  void grow();
  /// Moves every segment's statistics onto the segments of the current window (only the finest level's
  /// when finest_only()).
  void follow_window();
  /// Whether only the finest segments are followed, the coarser ones combined from them when read: each
  /// frame then updates 2^(levels-1) segments rather than 2^levels - 1.
  bool finest_only() const;
  /// The coarser segments' statistics and ranges from their two halves each (finest_only() windows).
  void combine_coarse_segments();
  /// Moves statistics @p mean, @p m2 [columns] of frames @p have onto frames @p want (from scratch when
  /// @p rebuild, when they do not overlap, or when that is less work). @p m2 null: the means alone.
  template<typename RowOf>
  void move_range(Range & have, Range want, bool rebuild, int columns, const RowOf & row_of, double * mean, double * m2);
  /// Median body size of the window: the element body_size()'s nth_element selects.
  double median_body_size() const {return sorted_body_[sorted_body_.size() / 2];}
  /// Segment i's means into @p mean (none when null) and standard deviations into @p deviation, both
  /// scaled (@p scale: 1 / body size; @p vscale: that times the speed factor, for the velocities' values),
  /// [values_per_segment_] each. @p first: positions of the window's first frame; @p head, @p tail:
  /// the one-sided velocities (and their products) at the window's ends [vwidth_].
  template<typename Out>
  void read_segment(int i, double scale, double vscale, const double * first, const double * head, const double * tail,
    Out * mean, Out * deviation) const;
  /// With PyramidRecipe::extremes: segment i's minima and maxima of the values kept per frame and of the
  /// velocities (the core's, and the one-sided value of a window end the segment touches), unscaled, into
  /// low_ and high_ [extremes_per_segment_]: from its queues (a finest segment, queued_extremes()) or by a
  /// pass over its frames in the ring.
  void segment_extremes(int i, const double * head, const double * tail);
  /// Whether the finest segments' extremes are followed by their queues: windows at least as long as the
  /// finest level has segments (shorter ones share frames between segments and are scanned).
  bool queued_extremes() const;
  /// low_ and high_, scaled as read_segment() scales the means, into @p minimum and @p maximum.
  template<typename Out>
  void read_extremes(double scale, double vscale, const double * first, Out * minimum, Out * maximum) const;
  /// Summed speed of the joints but the torso of velocity @p v [3J].
  double joint_speed(const double * v) const;

  /// Values kept per frame for @p recipe: [rel 3J | position 3J | distance J (| rel products 3J)
  /// (| rel couplings 3 pairs)].
  static int frame_width(int joints, const PyramidRecipe & recipe);
  /// Velocity values kept per frame: [velocity 3J (| velocity products 3J) (| velocity couplings 3 pairs)].
  static int velocity_width(int joints, const PyramidRecipe & recipe);

  int joints_, torso_, j3_, width_, vwidth_;   // width_, vwidth_: frame_width(), velocity_width()
  int values_per_segment_;          // width_ + vwidth_: a segment's means, [rel | position - first | distance
                                    // (| rel products) (| rel couplings) | velocity (| velocity products)
                                    // (| velocity couplings)]
  int xwidth_, xvwidth_;            // the values of each with extremes: all but the couplings (the last ones)
  int extremes_per_segment_;        // xwidth_ + xvwidth_: a segment's minima (and maxima), in that order
  PyramidRecipe recipe_;
  int rebuild_interval_;
  int segment_count_;
  long start_{0}, frames_{0};       // the window is frames [start_, frames_); frame f lives in slot f % capacity_
  int capacity_{0};
  std::vector<double> values_;      // [cap x width]
  std::vector<double> velocity_;    // [cap x vwidth], central difference of each frame once its successor is in
  std::vector<double> body_;        // [cap] per-frame body size
  std::vector<double> speed_;       // [cap] joint_speed() of each frame's velocity_, with it
  std::vector<double> sorted_body_; // the window's body sizes in ascending order (its median in O(1))
  std::vector<double> stamp_;       // [cap]
  std::vector<Range> have_, have_core_;   // [segments] frames the statistics below describe
  std::vector<double> mean_, m2_;   // [segments x width] mean and sum of squared deviations (Welford)
  std::vector<double> vmean_, vm2_; // [segments x vwidth], of the central-difference velocities inside the window
  bool turning_on_;                 // recipe_.has_angular_momentum()
  std::vector<double> turning_;     // [cap x 3J], pose x central-difference velocity, with velocity_
  std::vector<double> tmean_;       // [segments x 3J], mean of turning_ over the cores, have_core_
  std::vector<double> turning_scratch_;   // read_angular_momentum()'s [5 x 3J]
  int dwidth_;                      // the direction histograms' values per frame (0 without them)
  std::vector<double> directions_;  // [cap x dwidth], of the central-difference velocity, with velocity_
  std::vector<double> dmean_;       // [segments x dwidth], their means over the cores, have_core_
  std::vector<double> directions_scratch_;   // read_direction_histograms()'s [2 x dwidth]
  int since_rebuild_{0};           // frames since the statistics were last computed from scratch
  std::vector<double> ends_, unordered_;   // ends_: [head vwidth | tail vwidth]
  std::vector<double> low_, high_;   // [extremes_per_segment_] segment_extremes()' minima and maxima
  /// Per finest segment: the extremes of its frames' values (have_) and of its core's velocities (have_core_).
  std::vector<ExtremesQueue> value_extremes_, velocity_extremes_;
  /// The statistics describe the window as it is (set by follow_window(), cleared
  /// by push() and pop_oldest()): push() then need not follow it again.
  bool statistics_current_{false};
};

}  // namespace detail
}  // namespace fabl_core
