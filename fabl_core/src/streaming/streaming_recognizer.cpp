#include "fabl_core/streaming/streaming_recognizer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fabl_core/errors.hpp"
#include "streaming/incremental_histograms.hpp"
#include "streaming/frame_ring.hpp"
#include "streaming/incremental_pyramid.hpp"
#include "common/column_products.hpp"

namespace fabl_core
{

const char * to_string(FrameStatus s)
{
  switch (s) {
    case FrameStatus::accepted: return "accepted";
    case FrameStatus::wrong_joint_count: return "wrong_joint_count";
    case FrameStatus::non_finite: return "non_finite";
    case FrameStatus::timestamp_backwards: return "timestamp_backwards";
    case FrameStatus::duplicate_timestamp: return "duplicate_timestamp";
  }
  return "unknown";
}

void StreamingSettings::validate() const
{
  auto fail = [](const std::string & key, const std::string & value, const char * expected) {
      throw ConfigError("streaming setting '" + key + "' = " + value + ": expected " + expected);
    };
  if (window_seconds == 0.0 && (window_frames < 2 || window_frames > kMaxWindowFrames)) {
    fail("window_frames", std::to_string(window_frames), ("an integer in 2.." + std::to_string(kMaxWindowFrames)).c_str());
  }
  if (!(window_seconds >= 0.0) || !(window_seconds <= kMaxWindowSeconds)) {
    fail("window_seconds", std::to_string(window_seconds),
      ("a value in 0.." + std::to_string(static_cast<int>(kMaxWindowSeconds)) + " (0: use window_frames)").c_str());
  }
  if (min_frames < 0) {fail("min_frames", std::to_string(min_frames), "an integer >= 0");}
  if (window_seconds == 0.0 && min_frames > window_frames) {
    fail("min_frames", std::to_string(min_frames), "at most window_frames");
  }
  if (stride < 1) {fail("stride", std::to_string(stride), "an integer >= 1");}
  if (std::isnan(min_score)) {fail("min_score", "nan", "a number");}
  if (!(min_margin >= 0.0)) {fail("min_margin", std::to_string(min_margin), "a value >= 0");}
  if (!(person_timeout > 0.0)) {fail("person_timeout", std::to_string(person_timeout), "a value > 0 (seconds)");}
  if (refresh_interval < 1) {fail("refresh_interval", std::to_string(refresh_interval), "an integer >= 1");}
}

/// What all persons share: the histogram tables of a histogram model, the folded weights of a pyramid model.
struct StreamingRecognizer::Layout
{
  int joints{0}, classes{0};   // joints: of the model's layout, what a frame has
  /// Pyramid models: the joints their features use (all, or the model's body-part selection) and, for a
  /// selection, where each one's coordinates are in a frame.
  int feature_joints{0};
  std::vector<int> gather;
  /// Histogram models without standardisation only. Pyramid models have incremental windows of their own
  /// (see Person); standardised histogram models (no tool makes them; the library can) keep their frames,
  /// turned into features at each decision (a batch computation per decision: affordable at 30 Hz per
  /// person, and no tool makes such models).
  std::unique_ptr<detail::HistogramTables> tables;
  /// Pyramid models: the standardisation folded into the weights, scores = W'^T x + b' on raw features
  /// (W' = W / scale row-wise, b' = b - W'^T mean), so that a decision needs no standardised copy; rows
  /// in the order of IncrementalPyramid::unordered_features(). In float, as the features a decision reads
  /// out: the product is bound by the weights' bytes (2 200 x 8 of them for the default model), and float
  /// halves them; scores then differ from the batch scores by float rounding (~1e-6), far below any
  /// threshold or margin that matters.
  Eigen::MatrixXf folded_weights;   // [d x classes]
  Eigen::VectorXd folded_bias;
  /// Windows in frames, once full: folded_weights with the coarse segments' means folded onto the finest
  /// ones' (IncrementalPyramid::fold_coarse_means(), in double, then rounded to float); they score the
  /// last rows() features. Empty when the window is in seconds or too short for it.
  Eigen::MatrixXf full_window_weights;
  /// Pyramid models with a feature clip (FablModel::feature_clip): the clamp in raw units, mean -+ clip x
  /// scale per feature, in the rows' order; a decision's product clamps each raw feature to them as it reads
  /// it. The coarse means are then clamped as themselves, so full_window_weights stays empty.
  Eigen::VectorXf clip_lo, clip_hi;
};

struct StreamingRecognizer::Person
{
  double last_stamp{-std::numeric_limits<double>::infinity()};
  int since_decision{0};
  /// Histogram models: the incremental window.
  std::unique_ptr<detail::IncrementalHistograms> histograms;
  /// Pyramid models: the incremental window, and its feature vectors (raw: at decisions in the window's
  /// own order, in window_features() in the model's; standardized: window_features() only).
  std::unique_ptr<detail::IncrementalPyramid> pyramid;
  Eigen::VectorXd selected;            // [3 x feature joints] a frame's coordinates of the selected joints
  Eigen::VectorXf decision_features;   // [d] what a decision scores, in the window's own order
  Eigen::VectorXf scores;              // [classes] its product with the weights
  Eigen::VectorXd raw, standardized;
  /// The window's stamps and raw positions (what recompute mode scores; what replace_model() carries over).
  detail::FrameRing ring;

  int frames() const {return histograms ? histograms->size() : pyramid ? pyramid->size() : ring.size();}
};

namespace
{

using Person = StreamingRecognizer::Person;

/// Frames between two-pass rebuilds of an incremental pyramid window's statistics (one pass over the
/// window, like a few dozen frames' updates): often enough that what rounding a large value leaves behind when it slides out
/// of a segment does not stay for long.
constexpr int kPyramidRebuildFrames = 128;

/// Drops the oldest frames of window @p w until it is what the settings say: the last window_frames
/// frames, or those of the last window_seconds before @p newest (always at least the newest frame).
template<typename Window>
void trim(const StreamingSettings & settings, double newest, Window & w)
{
  if (settings.window_seconds > 0.0) {
    while (w.size() > 1 && newest - w.oldest_stamp() > settings.window_seconds) {w.pop_oldest();}
  } else {
    while (w.size() > settings.window_frames) {w.pop_oldest();}
  }
}

}  // namespace

StreamingRecognizer::StreamingRecognizer(std::shared_ptr<const FablModel> model, const StreamingSettings & settings)
: model_(std::move(model)), settings_(settings), layout_(std::make_unique<Layout>())
{
  if (!model_) {throw InvalidInput("streaming recogniser: no model");}
  settings_.validate();
  model_->validate();
  if (settings_.min_frames == 0) {settings_.min_frames = settings_.window_seconds > 0.0 ? 2 : settings_.window_frames;}
  auto & L = *layout_;
  L.joints = model_->layout.size();
  L.feature_joints = model_->feature_joint_count();
  for (int k = 0; k < static_cast<int>(model_->feature_joints.size()); ++k) {
    for (int a = 0; a < 3; ++a) {L.gather.push_back(3 * model_->layout_joint(k) + a);}
  }
  L.classes = model_->class_count();
  if (model_->kind == FeatureKind::histogram && model_->feature_mean.size() == 0) {
    L.tables = std::make_unique<detail::HistogramTables>(*model_);
  }
  if (model_->kind == FeatureKind::pyramid) {
    Eigen::MatrixXd w = model_->weights;
    Eigen::VectorXd b = model_->bias;
    if (model_->feature_mean.size() > 0) {
      w.array().colwise() /= model_->feature_scale.array();
      b -= w.transpose() * model_->feature_mean;
    }
    // Rows in the incremental window's own order, so that its values are scored where they are made.
    const auto order = detail::IncrementalPyramid::feature_order(L.feature_joints, model_->pyramid);
    if (static_cast<Eigen::Index>(order.size()) != w.rows()) {
      throw std::logic_error("streaming recogniser: pyramid feature order does not match the model's dimension");
    }
    Eigen::MatrixXd ordered(w.rows(), w.cols());
    for (std::size_t k = 0; k < order.size(); ++k) {ordered.row(static_cast<Eigen::Index>(k)) = w.row(order[k]);}
    L.folded_weights = ordered.cast<float>();
    L.folded_bias = b;
    const bool clipped = model_->feature_clip > 0.0;   // validate(): only with the standardisation
    if (clipped) {
      L.clip_lo.resize(w.rows());
      L.clip_hi.resize(w.rows());
      for (std::size_t k = 0; k < order.size(); ++k) {
        const double mean = model_->feature_mean(order[k]), reach = model_->feature_clip * model_->feature_scale(order[k]);
        L.clip_lo(static_cast<Eigen::Index>(k)) = static_cast<float>(mean - reach);
        L.clip_hi(static_cast<Eigen::Index>(k)) = static_cast<float>(mean + reach);
      }
    }
    if (!clipped && settings_.window_seconds <= 0.0 &&
      detail::IncrementalPyramid::combines(model_->pyramid, settings_.window_frames))
    {
      L.full_window_weights = detail::IncrementalPyramid::fold_coarse_means(
        ordered, L.feature_joints, model_->pyramid, settings_.window_frames).cast<float>();
    }
  }
}

const Eigen::VectorXd & StreamingRecognizer::standardized_features(Person & p) const
{
  p.pyramid->features(p.raw);
  if (model_->feature_mean.size() == 0) {return p.raw;}
  p.standardized = model_->standardized(p.raw);   // as FablModel::features()
  return p.standardized;
}

StreamingRecognizer::~StreamingRecognizer() = default;
StreamingRecognizer::StreamingRecognizer(StreamingRecognizer &&) noexcept = default;
StreamingRecognizer & StreamingRecognizer::operator=(StreamingRecognizer &&) noexcept = default;

PushOutcome StreamingRecognizer::push(
  std::uint32_t id, double stamp, const Eigen::Ref<const Eigen::VectorXd> & frame, Decision & decision)
{
  const auto & L = *layout_;
  PushOutcome out;
  if (frame.size() != 3 * L.joints) {
    out.status = FrameStatus::wrong_joint_count;
    return out;
  }
  // x * 0 is 0 for every finite x and NaN for NaN and infinities: one vectorised sum instead of
  // allFinite()'s test and branch per value.
  if (!std::isfinite(stamp) || !std::isfinite((frame.array() * 0.0).sum())) {
    out.status = FrameStatus::non_finite;
    return out;
  }
  auto & slot = persons_[id];
  if (!slot) {
    slot = std::make_unique<Person>();
    slot->ring = detail::FrameRing(L.joints);
    if (L.tables) {
      slot->histograms = std::make_unique<detail::IncrementalHistograms>(
        *L.tables, settings_.window_seconds > 0.0 ? 0 : settings_.window_frames, settings_.refresh_interval);
    } else if (model_->kind == FeatureKind::pyramid) {
      slot->pyramid = std::make_unique<detail::IncrementalPyramid>(L.feature_joints, model_->feature_torso(), model_->pyramid,
        std::min(settings_.refresh_interval, kPyramidRebuildFrames));
      slot->selected.resize(static_cast<Eigen::Index>(L.gather.size()));
      slot->decision_features.resize(model_->feature_dimension());
      slot->scores.resize(L.classes);
      slot->raw.resize(model_->feature_dimension());
      slot->standardized.resize(model_->feature_dimension());
    }
  }
  Person & p = *slot;
  if (stamp < p.last_stamp) {
    out.status = FrameStatus::timestamp_backwards;
    return out;
  }
  if (stamp == p.last_stamp) {
    out.status = FrameStatus::duplicate_timestamp;
    return out;
  }
  p.last_stamp = stamp;

  // Frame() may be strided (a column of a row-major matrix); copy only then.
  const double * x = frame.data();
  Eigen::VectorXd contiguous;
  if (frame.innerStride() != 1) {
    contiguous = frame;
    x = contiguous.data();
  }
  // The raw frames of the window are kept in every mode: recompute mode scores them, and replace_model()
  // carries them over to another model.
  p.ring.push(stamp, x);
  trim(settings_, stamp, p.ring);
  if (p.pyramid) {
    if (!L.gather.empty()) {   // a body-part selection: only the selected joints enter the window
      for (std::size_t k = 0; k < L.gather.size(); ++k) {p.selected[static_cast<Eigen::Index>(k)] = x[L.gather[k]];}
      x = p.selected.data();
    }
    p.pyramid->push(stamp, x);
    trim(settings_, stamp, *p.pyramid);
  } else if (p.histograms) {
    p.histograms->push(stamp, x);   // a full window of window_frames drops its oldest frame here
    trim(settings_, stamp, *p.histograms);
  }
  if (p.frames() >= settings_.min_frames && ++p.since_decision >= settings_.stride) {
    p.since_decision = 0;
    decision.scores.resize(L.classes);   // reuses the storage once it has the right size
    if (p.histograms) {
      p.histograms->scores(decision.scores.data());
    } else if (p.pyramid) {
      auto & x = p.decision_features;
      const bool full = L.full_window_weights.size() > 0 && p.pyramid->size() == settings_.window_frames;
      p.pyramid->unordered_features(x.data(), !full);
      const auto & w = full ? L.full_window_weights : L.folded_weights;
      if (L.clip_lo.size() > 0) {   // clamped as the product reads them (full is false then)
        detail::clamped_column_products(w.data(), w.rows(), w.cols(), x.data(), L.clip_lo.data(), L.clip_hi.data(),
          p.scores.data());
      } else {
        detail::column_products(w.data(), w.rows(), w.cols(), x.data() + (x.size() - w.rows()), p.scores.data());
      }
      decision.scores = p.scores.cast<double>() + L.folded_bias;
    } else {
      decision.scores = model_->classify(window_sequence(p)).scores;
    }
    finish(p, id, decision);
    out.decided = true;
  }
  return out;
}

void StreamingRecognizer::finish(const Person & p, std::uint32_t id, Decision & d) const
{
  const auto & L = *layout_;
  const double * s = d.scores.data();
  // The best and the second best in one pass, by selects rather than branches (which scores vary too much
  // from frame to frame to predict).
  int best = 0;
  double top = s[0], second = -std::numeric_limits<double>::infinity();
  for (int i = 1; i < L.classes; ++i) {
    const double x = s[i];
    const bool better = x > top;
    second = better ? top : std::max(second, x);
    best = better ? i : best;
    top = better ? x : top;
  }
  d.person = id;
  d.stamp = p.last_stamp;
  d.best_class = best;
  d.score = s[best];
  d.margin = s[best] - second;
  d.frames = p.frames();
  d.class_index = (d.score < settings_.min_score || d.margin < settings_.min_margin) ? -1 : best;
}

std::vector<std::uint32_t> StreamingRecognizer::expire(double now)
{
  std::vector<std::uint32_t> gone;
  for (auto it = persons_.begin(); it != persons_.end(); ) {
    if (it->second->last_stamp < now - settings_.person_timeout) {
      gone.push_back(it->first);
      it = persons_.erase(it);
    } else {
      ++it;
    }
  }
  return gone;
}

void StreamingRecognizer::forget(std::uint32_t person) {persons_.erase(person);}

std::size_t StreamingRecognizer::person_count() const {return persons_.size();}

int StreamingRecognizer::window_size(std::uint32_t person) const
{
  const auto it = persons_.find(person);
  return it == persons_.end() ? 0 : it->second->frames();
}

SkeletonSequence StreamingRecognizer::window_sequence(const Person & p) const {return p.ring.sequence();}

void StreamingRecognizer::replace_model(std::shared_ptr<const FablModel> model)
{
  if (!model) {throw InvalidInput("streaming recogniser: no model");}
  if (model->layout.size() != model_->layout.size() || model->layout.name != model_->layout.name) {
    throw InvalidInput("streaming recogniser: the new model's layout " + model->layout.name + " (" +
            std::to_string(model->layout.size()) + " joints) is not the current " + model_->layout.name + " (" +
            std::to_string(model_->layout.size()) + ")");
  }
  StreamingRecognizer next(std::move(model), settings_);
  Decision scratch;
  for (const auto & [id, person] : persons_) {
    const auto window = window_sequence(*person);
    for (int t = 0; t < window.frames(); ++t) {
      next.push(id, window.timestamps[static_cast<std::size_t>(t)], window.positions.row(t).transpose(), scratch);
    }
  }
  *this = std::move(next);
}

Eigen::VectorXd StreamingRecognizer::window_features(std::uint32_t person) const
{
  const auto it = persons_.find(person);
  if (it == persons_.end()) {throw InvalidInput("streaming recogniser: unknown person " + std::to_string(person));}
  auto & p = *it->second;
  if (p.histograms) {return p.histograms->features();}
  if (p.pyramid) {return standardized_features(p);}
  return model_->features(window_sequence(p));
}

}  // namespace fabl_core
