#include "fabl_core/streaming_recognizer.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "fabl_core/errors.hpp"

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
  if (window_seconds == 0.0 && window_frames < 2) {fail("window_frames", std::to_string(window_frames), "an integer >= 2");}
  if (!(window_seconds >= 0.0) || !std::isfinite(window_seconds)) {
    fail("window_seconds", std::to_string(window_seconds), "a finite value >= 0 (0: use window_frames)");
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

/// Histogram h (feature order: modality, joint, axis) covers features [offset, offset + bins).
struct StreamingRecognizer::Layout
{
  /// Features other than the authors' histograms have no incremental form here: the window is kept and
  /// its features computed at each decision (33 us for 45 frames of 20 joints, fine at 30 Hz per person).
  bool recompute{false};
  int joints{0}, classes{0}, torso{0}, histograms{0};
  int base[kModalityCount]{};           // first histogram of each modality
  std::vector<int> offset, bins;        // [H]
  std::vector<double> lo, inv_width;    // [H], the shrunk range's start and 1 / bin width
  std::vector<std::uint8_t> zero_bin;   // [H], bin of the value 0 (the first frame's displacement)
  std::vector<double> wt;               // [d x C] row-major: the classes' weights of feature k, contiguous
  std::vector<double> wsum;             // [H x C], sum over the histogram's bins
  Eigen::VectorXd bias;

  int bin(int h, double v) const {return histogram_bin(v, lo[h], inv_width[h], bins[h]);}
};

struct StreamingRecognizer::Person
{
  // Ring buffer of the window's frames.
  int capacity{0}, head{0}, size{0};
  std::vector<double> stamp, pos;                  // [cap], [cap x 3J]
  std::vector<std::uint8_t> bin_rel, bin_step, bin_dist;   // [cap x 3J], [cap x 3J], [cap x J]
  // Running sums.
  std::vector<int> counts;                         // [d]
  std::vector<double> sumsq;                       // [H], sum of squared counts (exact integers)
  std::vector<double> dot;                         // [H x C], counts . weights
  // The window's positions again, per (joint, axis) and contiguous, for re-binning the first-frame
  // displacements whenever the first frame changes.
  std::vector<double> column;                      // [3J x cap]
  double last_stamp{-std::numeric_limits<double>::infinity()};
  long accepted{0};
  int since_decision{0};
  int since_refresh{0};

  int slot(int i) const {return (head + i) % capacity;}
};

namespace
{

using Layout = StreamingRecognizer::Layout;
using Person = StreamingRecognizer::Person;

template<int kClasses>
inline void add_weights(double * dot, const double * w, int classes, int delta)
{
  const int c = kClasses > 0 ? kClasses : classes;
  for (int i = 0; i < c; ++i) {dot[i] += delta * w[i];}
}

/// Count of bin b of histogram h changes by delta: update the count, the sum of squares and the
/// running dot products with the weights. Called some 600 times per 20-joint frame, hence inline and a
/// fixed-size loop for the common 8-class case.
inline void change(const Layout & L, Person & p, int h, int b, int delta)
{
  const int k = L.offset[h] + b;
  const int c = p.counts[k];
  p.counts[k] = c + delta;
  p.sumsq[h] += static_cast<double>(delta) * (2.0 * c + delta);
  double * dot = &p.dot[static_cast<std::size_t>(h) * L.classes];
  const double * w = &L.wt[static_cast<std::size_t>(k) * L.classes];
  if (L.classes == 8) {add_weights<8>(dot, w, 8, delta);} else {add_weights<0>(dot, w, L.classes, delta);}
}

void grow(const Layout & L, Person & p)
{
  const int cap = std::max(8, 2 * p.capacity);
  const int J3 = 3 * L.joints;
  // Recompute mode keeps only positions and stamps; the incremental per-frame bins are not needed.
  const std::size_t hist_cap = L.recompute ? 0 : static_cast<std::size_t>(cap);
  std::vector<double> stamp(cap), pos(static_cast<std::size_t>(cap) * J3);
  std::vector<std::uint8_t> rel(hist_cap * J3), step(hist_cap * J3), dist(hist_cap * L.joints);
  std::vector<double> column(hist_cap * J3);
  for (int i = 0; i < p.size; ++i) {
    const int s = p.slot(i);
    stamp[i] = p.stamp[s];
    std::copy_n(&p.pos[static_cast<std::size_t>(s) * J3], J3, &pos[static_cast<std::size_t>(i) * J3]);
    if (L.recompute) {continue;}
    for (int ja = 0; ja < J3; ++ja) {
      column[static_cast<std::size_t>(ja) * cap + i] = p.column[static_cast<std::size_t>(ja) * p.capacity + s];
    }
    std::copy_n(&p.bin_rel[static_cast<std::size_t>(s) * J3], J3, &rel[static_cast<std::size_t>(i) * J3]);
    std::copy_n(&p.bin_step[static_cast<std::size_t>(s) * J3], J3, &step[static_cast<std::size_t>(i) * J3]);
    std::copy_n(&p.bin_dist[static_cast<std::size_t>(s) * L.joints], L.joints, &dist[static_cast<std::size_t>(i) * L.joints]);
  }
  p.stamp.swap(stamp);
  p.pos.swap(pos);
  p.bin_rel.swap(rel);
  p.bin_step.swap(step);
  p.bin_dist.swap(dist);
  p.column.swap(column);
  p.capacity = cap;
  p.head = 0;
}

void add_frame(const Layout & L, Person & p, double stamp, const double * x)
{
  if (p.size == p.capacity) {grow(L, p);}
  const int J = L.joints, J3 = 3 * J;
  const int s = p.slot(p.size);
  const double * prev = p.size > 0 ? &p.pos[static_cast<std::size_t>(p.slot(p.size - 1)) * J3] : nullptr;
  p.stamp[s] = stamp;
  double * pos = &p.pos[static_cast<std::size_t>(s) * J3];
  std::copy_n(x, J3, pos);
  const double * torso = x + 3 * L.torso;
  std::uint8_t * rel = &p.bin_rel[static_cast<std::size_t>(s) * J3];
  std::uint8_t * step = &p.bin_step[static_cast<std::size_t>(s) * J3];
  std::uint8_t * dist = &p.bin_dist[static_cast<std::size_t>(s) * J];
  for (int j = 0; j < J; ++j) {
    double sq = 0.0;
    for (int a = 0; a < 3; ++a) {
      const int ja = 3 * j + a;
      const double r = x[ja] - torso[a];
      sq += r * r;
      const int h_rel = L.base[0] + ja;
      rel[ja] = static_cast<std::uint8_t>(L.bin(h_rel, r));
      change(L, p, h_rel, rel[ja], +1);
      const int h_step = L.base[1] + ja;
      if (prev) {
        step[ja] = static_cast<std::uint8_t>(L.bin(h_step, x[ja] - prev[ja]));
        change(L, p, h_step, step[ja], +1);
      } else {
        step[ja] = L.zero_bin[h_step];   // the window's first frame counts as zero displacement
        change(L, p, h_step, L.zero_bin[h_step], +1);
      }
      p.column[static_cast<std::size_t>(ja) * p.capacity + s] = x[ja];
    }
    const int h_dist = L.base[3] + j;
    dist[j] = static_cast<std::uint8_t>(L.bin(h_dist, std::sqrt(sq)));
    change(L, p, h_dist, dist[j], +1);
  }
  ++p.size;
}

void remove_oldest(const Layout & L, Person & p)
{
  const int J = L.joints, J3 = 3 * J;
  const int s = p.head;
  const std::uint8_t * rel = &p.bin_rel[static_cast<std::size_t>(s) * J3];
  const std::uint8_t * dist = &p.bin_dist[static_cast<std::size_t>(s) * J];
  const bool has_next = p.size > 1;
  const std::uint8_t * next_step = has_next ? &p.bin_step[static_cast<std::size_t>(p.slot(1)) * J3] : nullptr;
  for (int ja = 0; ja < J3; ++ja) {
    change(L, p, L.base[0] + ja, rel[ja], -1);
    const int h_step = L.base[1] + ja;
    // The oldest frame counted as zero displacement; if another frame follows, it becomes the first and
    // counts as zero instead of its own displacement (the two zero-bin changes cancel).
    change(L, p, h_step, has_next ? next_step[ja] : L.zero_bin[h_step], -1);
  }
  for (int j = 0; j < J; ++j) {change(L, p, L.base[3] + j, dist[j], -1);}
  p.head = (p.head + 1) % p.capacity;
  --p.size;
}

/// Re-bins the first-frame displacements against the (possibly new) first frame. Every value moves
/// with the reference, so each is binned again, with the very expression histogram_features() uses,
/// into four interleaved count arrays (consecutive values often share a bin; one array would serialise
/// on it); only the bins whose totals differ touch the running sums.
void recount_first_frame_displacement(const Layout & L, Person & p)
{
  constexpr int kLanes = 4;
  const int J3 = 3 * L.joints;
  const double * first = &p.pos[static_cast<std::size_t>(p.head) * J3];
  int local[kLanes][256];
  int bins[512];
  const int n = std::min(p.size, 512);
  // The window's slots: [head, head + size) modulo capacity, as at most two contiguous runs.
  const int run1 = std::min(p.size, p.capacity - p.head);
  for (int ja = 0; ja < J3; ++ja) {
    const int h = L.base[2] + ja;
    const int B = L.bins[h];
    const double lo = L.lo[h], inv_width = L.inv_width[h], r = first[ja];
    const double * col = &p.column[static_cast<std::size_t>(ja) * p.capacity];
    if (p.size > 512) {   // long seconds-mode windows: plain loop
      for (int b = 0; b < B; ++b) {local[0][b] = 0;}
      for (int i = 0; i < p.size; ++i) {++local[0][histogram_bin(col[p.slot(i)] - r, lo, inv_width, B)];}
      for (int b = 0; b < B; ++b) {
        const int delta = local[0][b] - p.counts[L.offset[h] + b];
        if (delta != 0) {change(L, p, h, b, delta);}
      }
      continue;
    }
    // Binning first (vectorises), then counting into interleaved lanes.
    for (int i = 0; i < run1; ++i) {bins[i] = histogram_bin(col[p.head + i] - r, lo, inv_width, B);}
    for (int i = run1; i < n; ++i) {bins[i] = histogram_bin(col[i - run1] - r, lo, inv_width, B);}
    for (auto & lane : local) {std::fill_n(lane, B, 0);}
    int i = 0;
    for (; i + kLanes <= n; i += kLanes) {
      ++local[0][bins[i]];
      ++local[1][bins[i + 1]];
      ++local[2][bins[i + 2]];
      ++local[3][bins[i + 3]];
    }
    for (; i < n; ++i) {++local[0][bins[i]];}
    const int * counts = &p.counts[L.offset[h]];
    for (int b = 0; b < B; ++b) {
      const int delta = local[0][b] + local[1][b] + local[2][b] + local[3][b] - counts[b];
      if (delta != 0) {change(L, p, h, b, delta);}
    }
  }
}

void refresh(const Layout & L, Person & p)
{
  for (int h = 0; h < L.histograms; ++h) {
    double * dot = &p.dot[static_cast<std::size_t>(h) * L.classes];
    std::fill_n(dot, L.classes, 0.0);
    for (int b = 0; b < L.bins[h]; ++b) {
      const int k = L.offset[h] + b;
      const double * w = &L.wt[static_cast<std::size_t>(k) * L.classes];
      for (int i = 0; i < L.classes; ++i) {dot[i] += p.counts[k] * w[i];}
    }
  }
}

/// Recompute mode: only the positions and stamps of the window are kept.
void store_frame(const Layout & L, Person & p, double stamp, const double * x)
{
  if (p.size == p.capacity) {grow(L, p);}
  const int s = p.slot(p.size);
  p.stamp[s] = stamp;
  std::copy_n(x, 3 * L.joints, &p.pos[static_cast<std::size_t>(s) * 3 * L.joints]);
  ++p.size;
}

void drop_oldest(Person & p)
{
  p.head = (p.head + 1) % p.capacity;
  --p.size;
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
  const auto & m = *model_;
  L.joints = m.layout.size();
  L.classes = m.class_count();
  L.torso = m.layout.torso;
  L.bias = m.bias;
  if (m.kind != FeatureKind::histogram || m.feature_mean.size() > 0) {
    L.recompute = true;
    return;
  }
  int h = 0, offset = 0;
  for (int mod = 0; mod < kModalityCount; ++mod) {
    L.base[mod] = h;
    const int B = m.recipe.bins[static_cast<std::size_t>(mod)];
    if (B > 255) {throw InvalidInput("streaming recogniser: at most 255 bins per histogram");}
    for (int j = 0; j < L.joints; ++j) {
      for (int a = 0; a < axes_of(mod); ++a, ++h, offset += B) {
        const double lo = m.ranges.lo[static_cast<std::size_t>(mod)](j, a);
        const double hi = m.ranges.hi[static_cast<std::size_t>(mod)](j, a);
        const double margin = (hi - lo) * m.recipe.shrink_bins / B;   // as histogram_features()
        L.offset.push_back(offset);
        L.bins.push_back(B);
        L.lo.push_back(lo + margin);
        L.inv_width.push_back(B / (hi - lo - 2.0 * margin));
      }
    }
  }
  L.histograms = h;
  L.zero_bin.resize(static_cast<std::size_t>(h));
  for (int i = 0; i < h; ++i) {
    L.zero_bin[i] = static_cast<std::uint8_t>(L.bin(i, 0.0));
  }
  const int d = m.feature_dimension();
  L.wt.resize(static_cast<std::size_t>(d) * L.classes);
  for (int k = 0; k < d; ++k) {
    for (int i = 0; i < L.classes; ++i) {L.wt[static_cast<std::size_t>(k) * L.classes + i] = m.weights(k, i);}
  }
  L.wsum.assign(static_cast<std::size_t>(h) * L.classes, 0.0);
  for (int i = 0; i < h; ++i) {
    for (int b = 0; b < L.bins[i]; ++b) {
      for (int c = 0; c < L.classes; ++c) {
        L.wsum[static_cast<std::size_t>(i) * L.classes + c] += L.wt[static_cast<std::size_t>(L.offset[i] + b) * L.classes + c];
      }
    }
  }
  L.bias = m.bias;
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
  if (!std::isfinite(stamp) || !frame.allFinite()) {
    out.status = FrameStatus::non_finite;
    return out;
  }
  auto & slot = persons_[id];
  if (!slot) {
    slot = std::make_unique<Person>();
    if (!L.recompute) {
      auto & p = *slot;
      p.counts.assign(static_cast<std::size_t>(model_->feature_dimension()), 0);
      p.sumsq.assign(static_cast<std::size_t>(L.histograms), 0.0);
      p.dot.assign(static_cast<std::size_t>(L.histograms) * L.classes, 0.0);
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
  if (L.recompute) {
    store_frame(L, p, stamp, x);
    if (settings_.window_seconds > 0.0) {
      while (p.size > 1 && stamp - p.stamp[p.head] > settings_.window_seconds) {drop_oldest(p);}
    } else {
      while (p.size > settings_.window_frames) {drop_oldest(p);}
    }
    ++p.accepted;
    if (p.size >= settings_.min_frames && ++p.since_decision >= settings_.stride) {
      p.since_decision = 0;
      scores_from_window(p, decision);
      finish(p, id, decision);
      out.decided = true;
    }
    return out;
  }
  add_frame(L, p, stamp, x);
  if (settings_.window_seconds > 0.0) {
    while (p.size > 1 && stamp - p.stamp[p.head] > settings_.window_seconds) {remove_oldest(L, p);}
  } else {
    while (p.size > settings_.window_frames) {remove_oldest(L, p);}
  }
  recount_first_frame_displacement(L, p);
  ++p.accepted;
  if (++p.since_refresh >= settings_.refresh_interval) {
    refresh(L, p);
    p.since_refresh = 0;
  }
  if (p.size >= settings_.min_frames && ++p.since_decision >= settings_.stride) {
    p.since_decision = 0;
    decide(p, id, decision);
    out.decided = true;
  }
  return out;
}

void StreamingRecognizer::decide(Person & p, std::uint32_t id, Decision & d) const
{
  const auto & L = *layout_;
  d.scores = L.bias;   // reuses d's storage once it has the right size
  double * s = d.scores.data();
  const double T = p.size;
  for (int h = 0; h < L.histograms; ++h) {
    // Histogram h normalised: (c - T/B) / |c - T/B|, and |c - T/B|^2 = sum c^2 - T^2/B.
    const double mean = T / L.bins[h];
    const double norm_sq = p.sumsq[h] - T * mean;
    if (norm_sq <= 1e-9) {continue;}   // uniform counts: the normalised histogram is zero
    const double inv = 1.0 / std::sqrt(norm_sq);
    const double * dot = &p.dot[static_cast<std::size_t>(h) * L.classes];
    const double * ws = &L.wsum[static_cast<std::size_t>(h) * L.classes];
    for (int i = 0; i < L.classes; ++i) {s[i] += (dot[i] - mean * ws[i]) * inv;}
  }
  finish(p, id, d);
}

void StreamingRecognizer::finish(const Person & p, std::uint32_t id, Decision & d) const
{
  const auto & L = *layout_;
  const double * s = d.scores.data();
  int best = 0;
  for (int i = 1; i < L.classes; ++i) {
    if (s[i] > s[best]) {best = i;}
  }
  double second = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < L.classes; ++i) {
    if (i != best) {second = std::max(second, s[i]);}
  }
  d.person = id;
  d.stamp = p.last_stamp;
  d.best_class = best;
  d.score = s[best];
  d.margin = s[best] - second;
  d.frames = p.size;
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
  return it == persons_.end() ? 0 : it->second->size;
}

SkeletonSequence StreamingRecognizer::window_sequence(const Person & p) const
{
  const int J3 = 3 * layout_->joints;
  SkeletonSequence w;
  w.joint_count = layout_->joints;
  w.positions.resize(p.size, J3);
  w.timestamps.resize(static_cast<std::size_t>(p.size));
  for (int i = 0; i < p.size; ++i) {
    const int s = p.slot(i);
    w.positions.row(i) = Eigen::Map<const Eigen::RowVectorXd>(&p.pos[static_cast<std::size_t>(s) * J3], J3);
    w.timestamps[static_cast<std::size_t>(i)] = p.stamp[s];
  }
  return w;
}

void StreamingRecognizer::scores_from_window(const Person & p, Decision & d) const
{
  d.scores = model_->classify(window_sequence(p)).scores;
}

Eigen::VectorXd StreamingRecognizer::window_features(std::uint32_t person) const
{
  const auto it = persons_.find(person);
  if (it == persons_.end()) {throw InvalidInput("streaming recogniser: unknown person " + std::to_string(person));}
  const auto & L = *layout_;
  const auto & p = *it->second;
  if (L.recompute) {return model_->features(window_sequence(p));}
  Eigen::VectorXd f(model_->feature_dimension());
  for (int h = 0; h < L.histograms; ++h) {
    auto seg = f.segment(L.offset[h], L.bins[h]);
    for (int b = 0; b < L.bins[h]; ++b) {seg(b) = p.counts[L.offset[h] + b];}
    normalize_histogram(seg);
  }
  return f;
}

}  // namespace fabl_core
