#pragma once
/// @file streaming_recognizer.hpp
/// Real-time recognition of many persons from a stream of skeleton frames.
///
/// Each person has a sliding window of the last frames. For histogram models a new frame adds its bins and
/// the oldest removes its own, the first-frame displacement histograms are recounted from the window's
/// extremes and exact bin edges rather than by binning every value, and the class scores are kept as
/// running sums of per-histogram terms, so neither the window's features nor W^T x are recomputed per
/// frame (src/incremental_histograms.hpp says how). On any window the features equal
/// histogram_features() of the same frames, count for count.
///
/// For pyramid models (the default recipe) each pyramid segment's running mean and sum of squared
/// deviations follow the window frame by frame, in frames or in seconds (src/incremental_pyramid.hpp); the
/// features equal pyramid_features() of the same frames up to rounding (~1e-12). A decision reads them out
/// in float and multiplies them with the model's weights in float (half the bytes of double; the statistics
/// stay in double), so its scores differ from FablModel::classify() of the same frames by float rounding
/// (~1e-6 for scores of order 1). A model with a body-part selection (FablModel::feature_joints)
/// takes frames of its whole layout and keeps only the selected joints in its windows.

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "fabl_core/model/fabl_model.hpp"

namespace fabl_core
{

struct StreamingSettings
{
  /// Longest windows: 10 minutes of frames at 30 Hz, or of time. A behaviour is seconds long; the bounds
  /// keep a typo in a parameter file from sizing every person's window in gigabytes.
  static constexpr int kMaxWindowFrames = 18000;
  static constexpr double kMaxWindowSeconds = 600.0;
  int window_frames{45};        ///< window length in frames (used when window_seconds is 0); 1.5 s at 30 Hz
  double window_seconds{0.0};   ///< > 0: the window holds the frames of the last window_seconds instead
  int min_frames{0};            ///< decide only with at least this many frames; 0: window_frames (or 2 in seconds mode)
  int stride{1};                ///< decide every stride-th accepted frame of a person
  /// Reject option: below either threshold the decision is "none", so that a robot does not act on
  /// random motion. The scores are those of the model (one-hot regression targets: about 1 for a clear match).
  double min_score{-std::numeric_limits<double>::infinity()};
  double min_margin{0.0};       ///< best minus second-best score
  double person_timeout{1.0};   ///< s without frames after which expire() forgets a person
  /// Running sums are recomputed from the window this often (frames per person), so that rounding cannot
  /// accumulate over hours of streaming: from the integer bin counts for histogram models; for pyramid
  /// models the segment statistics are rebuilt at least every 128 frames whatever this says.
  int refresh_interval{4096};
  /// @throws ConfigError naming the setting and value.
  void validate() const;
};

/// Why a frame was accepted or dropped.
enum class FrameStatus
{
  accepted,
  wrong_joint_count,
  non_finite,
  timestamp_backwards,
  duplicate_timestamp,
};
const char * to_string(FrameStatus status);

struct Decision
{
  std::uint32_t person{0};
  double stamp{0.0};            ///< of the newest frame in the window
  int class_index{-1};          ///< -1: rejected ("none")
  int best_class{-1};           ///< argmax of scores, also when rejected
  double score{0.0};            ///< scores(best_class)
  double margin{0.0};           ///< best minus second-best
  Eigen::VectorXd scores;       ///< [classes]
  int frames{0};                ///< frames the decision rests on

  bool rejected() const {return class_index < 0;}
};

struct PushOutcome
{
  FrameStatus status{FrameStatus::accepted};
  bool decided{false};          ///< the Decision passed to push() was filled
};

class StreamingRecognizer
{
public:
  /// @throws ConfigError for invalid settings; InvalidInput for an invalid model.
  StreamingRecognizer(std::shared_ptr<const FablModel> model, const StreamingSettings & settings);
  ~StreamingRecognizer();
  StreamingRecognizer(StreamingRecognizer &&) noexcept;
  StreamingRecognizer & operator=(StreamingRecognizer &&) noexcept;

  /// Adds one frame of @p person. @p frame is [3 * joints], x y z per joint in the model's layout, metres;
  /// @p stamp in seconds. A bad frame changes nothing and says why. When a decision is due it is written to
  /// @p decision (whose storage is reused, so the hot path does not allocate).
  PushOutcome push(std::uint32_t person, double stamp, const Eigen::Ref<const Eigen::VectorXd> & frame, Decision & decision);

  /// Recognises with @p model from now on, keeping every person: each one's window is carried over frame by
  /// frame (its raw frames), so that the next decision is the new model's over the same window. The model
  /// must have the same layout (joint count), since the windows hold frames of it.
  /// @throws InvalidInput for an invalid model or another layout; nothing changes then.
  void replace_model(std::shared_ptr<const FablModel> model);

  /// Forgets every person whose newest frame is older than now - person_timeout; returns them.
  std::vector<std::uint32_t> expire(double now);
  /// Forgets one person (e.g. the tracker lost it).
  void forget(std::uint32_t person);

  std::size_t person_count() const;
  /// Frames in @p person's window (0 for an unknown person).
  int window_size(std::uint32_t person) const;
  /// The feature vector of @p person's current window, as histogram_features() would compute it.
  /// For tests and inspection; not used on the hot path. (It brings the person's lazily updated
  /// first-frame histograms up to date, which changes no result.) @throws InvalidInput for an unknown person.
  Eigen::VectorXd window_features(std::uint32_t person) const;

  const FablModel & model() const {return *model_;}
  const StreamingSettings & settings() const {return settings_;}

  struct Layout;   // precomputed histogram geometry and weights, shared by all persons
  struct Person;   // one person's window and running sums

private:
  void finish(const Person & p, std::uint32_t id, Decision & d) const;
  /// Pyramid models: the window's standardised features, in @p p's storage.
  const Eigen::VectorXd & standardized_features(Person & p) const;
  SkeletonSequence window_sequence(const Person & p) const;

  std::shared_ptr<const FablModel> model_;
  StreamingSettings settings_;
  std::unique_ptr<Layout> layout_;
  std::unordered_map<std::uint32_t, std::unique_ptr<Person>> persons_;
};

}  // namespace fabl_core
