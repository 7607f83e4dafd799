// Benchmarks on the real Baxter data: training one fold (n x n and d x d forms, and a plain n x n
// implementation as the baseline), feature extraction, and classifying one observation.
// Skips with a message when the data set is absent. Data folder: $FABL_DATASETS or the build-time default.

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <algorithm>
#include <fstream>
#include <iostream>
#include <random>

#include <Eigen/Cholesky>

#include "fabl_core/datasets/baxter_reader.hpp"
#include "fabl_core/features/histogram_features.hpp"
#include "fabl_core/skeleton/joint_layout.hpp"
#include "fabl_core/features/pyramid_features.hpp"
#include "fabl_core/streaming/streaming_recognizer.hpp"
#include "fabl_core/learning/training.hpp"

namespace
{

struct Fold
{
  fabl_core::Dataset dataset;
  fabl_core::FablModel model;          // trained on subject 2, for classification
  std::vector<const fabl_core::LabeledSequence *> train, test;
  Eigen::MatrixXd X, Y, X_test;        // [d x n], [n x c], [d x n_test]
  fabl_core::GroupStructure groups;
  fabl_core::SolverSettings solver;    // the authors' settings
};

Fold & fold()
{
  static Fold f;
  return f;
}

bool load(const std::string & datasets)
{
  const std::string dir = datasets + "/baxter_fabl";
  if (!std::filesystem::is_directory(dir)) {return false;}
  auto & f = fold();
  const auto layout = fabl_core::load_joint_layout(std::string(FABL_CONFIG_SOURCE_DIR) + "/layouts/openni15.yaml");
  f.dataset = fabl_core::read_baxter_dataset(dir, layout);
  std::vector<int> labels;
  for (const auto & s : f.dataset.sequences) {
    (s.subject == 2 ? f.train : f.test).push_back(&s);
    if (s.subject == 2) {labels.push_back(s.label);}
  }
  fabl_core::TrainingOptions options;
  options.solver.intercept = fabl_core::InterceptMode::paper;
  f.solver = options.solver;
  f.model = fabl_core::train_model(f.train, layout, f.dataset.class_names, options);
  f.X = fabl_core::feature_matrix(f.model, f.train);
  f.X_test = fabl_core::feature_matrix(f.model, f.test);
  f.Y = fabl_core::one_hot(labels, f.model.class_count());
  f.groups = fabl_core::histogram_feature_groups(f.model.recipe, layout.size());
  return true;
}

void BM_TrainFold(benchmark::State & state, fabl_core::SolveForm form)
{
  auto s = fold().solver;
  s.form = form;
  int iterations = 0;
  for (auto _ : state) {
    const auto fit = fabl_core::fit_fabl(fold().X, fold().Y, fold().groups, s);
    iterations = fit.iterations;
    benchmark::DoNotOptimize(fit.weights.data());
  }
  state.counters["irls_iterations"] = iterations;
  state.counters["n"] = static_cast<double>(fold().X.cols());
  state.counters["d"] = static_cast<double>(fold().X.rows());
}

/// Baseline: the n x n form as one would first write it, a fresh d-long Gram product per class and
/// iteration (what the cell decomposition in fabl_solver.cpp avoids). Same iteration count as the
/// library run, so the two times compare like for like.
void BM_TrainFold_PlainSamplesForm(benchmark::State & state)
{
  const auto & f = fold();
  const auto & g = f.groups;
  const Eigen::MatrixXd R = f.Y.rowwise() - f.Y.colwise().mean();
  const auto ref = fabl_core::fit_fabl(f.X, f.Y, g, f.solver);
  const int d = static_cast<int>(f.X.rows()), n = static_cast<int>(f.X.cols()), c = static_cast<int>(f.Y.cols());
  for (auto _ : state) {
    Eigen::MatrixXd W = Eigen::MatrixXd::Zero(d, c);
    Eigen::MatrixXd p = Eigen::MatrixXd::Ones(g.joint_count, c), v = Eigen::MatrixXd::Ones(g.modality_count, c);
    for (int it = 0; it < ref.iterations; ++it) {
      for (int i = 0; i < c; ++i) {
        Eigen::VectorXd a_inv(d);
        for (int k = 0; k < d; ++k) {
          a_inv(k) = 1.0 / (f.solver.gamma_joint * p(g.joint_of[k], i) + f.solver.gamma_modality * v(g.modality_of[k], i));
        }
        const Eigen::MatrixXd Xs = a_inv.cwiseSqrt().asDiagonal() * f.X;
        Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n);
        M.selfadjointView<Eigen::Lower>().rankUpdate(Xs.transpose());
        const Eigen::VectorXd z = M.selfadjointView<Eigen::Lower>().llt().solve(R.col(i));
        W.col(i) = a_inv.asDiagonal() * (f.X * z);
        const Eigen::MatrixXd wi = W.col(i);
        p.col(i) = (fabl_core::joint_norms(wi, g).array() + f.solver.epsilon).inverse();
        v.col(i) = (fabl_core::modality_norms(wi, g).array() + f.solver.epsilon).inverse();
      }
    }
    benchmark::DoNotOptimize(W.data());
  }
  state.counters["irls_iterations"] = ref.iterations;
}

void BM_Classify(benchmark::State & state)
{
  const auto & f = fold();
  Eigen::Index k = 0;
  for (auto _ : state) {
    const auto c = f.model.classify_features(f.X_test.col(k));
    benchmark::DoNotOptimize(c.label);
    k = (k + 1) % f.X_test.cols();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["features"] = static_cast<double>(f.model.weights.rows());
  state.counters["classes"] = static_cast<double>(f.model.weights.cols());
}

/// Baseline: the same scores by a plain double loop, no Eigen.
void BM_Classify_PlainLoop(benchmark::State & state)
{
  const auto & f = fold();
  const auto & W = f.model.weights;
  const Eigen::Index d = W.rows(), c = W.cols();
  std::vector<double> scores(static_cast<std::size_t>(c));
  Eigen::Index k = 0;
  for (auto _ : state) {
    const double * x = f.X_test.col(k).data();
    int best = 0;
    for (Eigen::Index i = 0; i < c; ++i) {
      double s = f.model.bias(i);
      const double * w = W.col(i).data();
      for (Eigen::Index j = 0; j < d; ++j) {s += w[j] * x[j];}
      scores[static_cast<std::size_t>(i)] = s;
      if (s > scores[static_cast<std::size_t>(best)]) {best = static_cast<int>(i);}
    }
    benchmark::DoNotOptimize(best);
    k = (k + 1) % f.X_test.cols();
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_FeaturesOfOneSequence(benchmark::State & state)
{
  const auto & f = fold();
  std::size_t k = 0;
  long frames = 0;
  for (auto _ : state) {
    const auto & seq = f.test[k]->skeleton;
    benchmark::DoNotOptimize(f.model.features(seq).data());
    frames += seq.frames();
    k = (k + 1) % f.test.size();
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}

/// A 20-joint (Kinect v1) stream: the real MSR Action3D recordings played back to back when the data
/// set is there, else a smooth synthetic motion (0.5 Hz swings of a few centimetres). The model has random
/// weights over ranges fitted on the stream: the streaming cost does not depend on what the weights are.
struct StreamFixture
{
  std::shared_ptr<fabl_core::FablModel> model;
  /// The same weights over ranges fitted on the recordings one by one, as training on segmented
  /// sequences fits them: narrower first-frame ranges, so more bins in use per window.
  std::shared_ptr<fabl_core::FablModel> model_recording_ranges;
  fabl_core::SkeletonSequence sequence;
  std::string source;
};

/// Reads up to @p files MSR Action3D skeleton files (lines "x y z c", 20 per frame), skipping all-zero frames;
/// @p starts receives the index of each file's first frame.
std::vector<Eigen::VectorXd> msr_frames(const std::string & dir, int files, std::vector<std::size_t> & starts)
{
  std::vector<Eigen::VectorXd> frames;
  if (!std::filesystem::is_directory(dir)) {return frames;}
  std::vector<std::filesystem::path> paths;
  for (const auto & e : std::filesystem::directory_iterator(dir)) {paths.push_back(e.path());}
  std::sort(paths.begin(), paths.end());
  for (int i = 0; i < files && i < static_cast<int>(paths.size()); ++i) {
    std::ifstream in(paths[static_cast<std::size_t>(i)]);
    starts.push_back(frames.size());
    Eigen::VectorXd f(60);
    double x, y, z, c;
    int j = 0;
    while (in >> x >> y >> z >> c) {
      f.segment<3>(3 * j) << x, y, z;
      if (++j == 20) {
        if (f.cwiseAbs().sum() > 0) {frames.push_back(f);}
        j = 0;
      }
    }
  }
  return frames;
}

const StreamFixture & stream_fixture()
{
  static const StreamFixture f = [] {
      StreamFixture s;
      const auto layout = fabl_core::load_joint_layout(std::string(FABL_CONFIG_SOURCE_DIR) + "/layouts/kinect_v1_20.yaml");
      const int J = layout.size();
      const char * env = std::getenv("FABL_DATASETS");
      std::vector<std::size_t> starts;
      auto frames = msr_frames(std::string(env ? env : FABL_DATASETS_DIR) + "/msr_action3d/MSRAction3DSkeletonReal3D", 60, starts);
      s.source = frames.empty() ? "synthetic" : "MSR Action3D";
      if (frames.empty()) {
        std::mt19937 rng(42);
        std::normal_distribution<double> jitter(0.0, 0.002);
        starts = {0, 1500};
        for (int t = 0; t < 3000; ++t) {
          Eigen::VectorXd x(3 * J);
          for (int k = 0; k < 3 * J; ++k) {x(k) = 0.05 * std::sin(2 * M_PI * 0.5 * t / 30.0 + k) + 0.1 * k + jitter(rng);}
          frames.push_back(x);
        }
      }
      s.sequence.joint_count = J;
      s.sequence.positions.resize(static_cast<Eigen::Index>(frames.size()), 3 * J);
      for (std::size_t t = 0; t < frames.size(); ++t) {
        s.sequence.positions.row(static_cast<Eigen::Index>(t)) = frames[t].transpose();
        s.sequence.timestamps.push_back(static_cast<double>(t) / 30.0);
      }
      s.model = std::make_shared<fabl_core::FablModel>();
      s.model->layout = layout;
      s.model->class_names = {"a", "b", "c", "d", "e", "f", "g", "h"};
      s.model->ranges = fabl_core::fit_histogram_ranges({&s.sequence}, layout.torso);
      const int d = s.model->recipe.dimension(J);
      s.model->weights = Eigen::MatrixXd::Random(d, 8);
      s.model->bias = Eigen::VectorXd::Random(8);
      std::vector<fabl_core::SkeletonSequence> recordings;
      starts.push_back(frames.size());
      for (std::size_t i = 0; i + 1 < starts.size(); ++i) {
        if (starts[i + 1] <= starts[i]) {continue;}
        fabl_core::SkeletonSequence r;
        r.joint_count = J;
        r.positions = s.sequence.positions.middleRows(static_cast<Eigen::Index>(starts[i]),
          static_cast<Eigen::Index>(starts[i + 1] - starts[i]));
        r.timestamps.assign(r.positions.rows(), 0.0);
        recordings.push_back(std::move(r));
      }
      std::vector<const fabl_core::SkeletonSequence *> ptrs;
      for (const auto & r : recordings) {ptrs.push_back(&r);}
      s.model_recording_ranges = std::make_shared<fabl_core::FablModel>(*s.model);
      s.model_recording_ranges->ranges = fabl_core::fit_histogram_ranges(ptrs, layout.torso);
      return s;
    }();
  return f;
}

/// One frame through the streaming recogniser: window update and a decision, 45-frame window.
void BM_StreamingFrame(benchmark::State & state, bool recording_ranges)
{
  const auto & f = stream_fixture();
  fabl_core::StreamingSettings settings;
  settings.window_frames = 45;
  settings.stride = static_cast<int>(state.range(0));
  fabl_core::StreamingRecognizer r(recording_ranges ? f.model_recording_ranges : f.model, settings);
  fabl_core::Decision d;
  const auto & P = f.sequence.positions;
  Eigen::VectorXd x(P.cols());
  long t = 0, decided = 0;
  for (auto _ : state) {
    const auto row = t % P.rows();
    x = P.row(row).transpose();
    decided += r.push(0, static_cast<double>(t) / 30.0, x, d).decided;
    ++t;
  }
  benchmark::DoNotOptimize(decided);
  state.SetItemsProcessed(state.iterations());
  state.counters["decisions"] = static_cast<double>(decided);
  state.SetLabel(f.source);
}

/// The default recipe (temporal pyramid, standardised), kept incrementally per segment. Same stream and
/// window; random weights. @p selection: the model's body-part selection (layout joints), empty: all 20;
/// @p second_moments, @p extremes, @p levels, @p angular_momentum, @p directions (direction_histograms):
/// PyramidRecipe's; @p couplings: those of the layout's mirrored joints (8 pairs of 20), as
/// TrainingOptions::couplings.
void BM_StreamingFramePyramidModel(benchmark::State & state, std::vector<int> selection, bool second_moments,
  bool extremes, int levels, bool angular_momentum, bool couplings, bool directions, double clip, double speed)
{
  const auto & f = stream_fixture();
  auto model = std::make_shared<fabl_core::FablModel>(*f.model);
  model->kind = fabl_core::FeatureKind::pyramid;
  model->recipe.name = "pyramid";
  model->pyramid.second_moments = second_moments;
  model->pyramid.extremes = extremes;
  model->pyramid.levels = levels;
  model->pyramid.angular_momentum = angular_momentum;
  model->pyramid.direction_histograms = directions;
  model->pyramid.speed_exponent = speed;
  model->feature_joints = selection;
  model->pyramid.couplings.clear();
  if (couplings) {model->pyramid.couplings = fabl_core::mirrored_joint_pairs(model->layout, selection);}
  const int d = model->pyramid.dimension(model->feature_joint_count());
  model->weights = Eigen::MatrixXd::Random(d, 8);
  model->feature_mean = Eigen::VectorXd::Zero(d);
  model->feature_scale = Eigen::VectorXd::Ones(d);
  model->feature_clip = clip;
  fabl_core::StreamingSettings settings;
  settings.window_frames = 45;
  settings.stride = static_cast<int>(state.range(0));
  fabl_core::StreamingRecognizer r(model, settings);
  fabl_core::Decision dec;
  const auto & P = f.sequence.positions;
  Eigen::VectorXd x(P.cols());
  long t = 0, decided = 0;
  for (auto _ : state) {
    x = P.row(t % P.rows()).transpose();
    decided += r.push(0, static_cast<double>(t) / 30.0, x, dec).decided;
    ++t;
  }
  benchmark::DoNotOptimize(decided);
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(f.source);
}

/// The floor of a pyramid decision in a full window: the product of a dense model (8 classes) with the
/// features it multiplies, nothing else: of the 2 800 features, the 600 means of the coarse segments are
/// folded onto the finest ones' weights, so 2 200 rows, 17 600 multiply-adds in double.
/// T = float is what a decision computes; double beside it as the baseline.
template<typename T>
void BM_PyramidScoresProductOnly(benchmark::State & state)
{
  using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;
  const fabl_core::PyramidRecipe recipe;
  const int d = recipe.dimension(20) - ((1 << (recipe.levels - 1)) - 1) * 10 * 20;
  const Matrix w = Matrix::Random(d, 8);
  Vector x = Vector::Random(d), scores(8);
  for (auto _ : state) {
    scores.noalias() = w.transpose() * x;
    benchmark::DoNotOptimize(scores.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}

/// Baseline: the same window recomputed from scratch per frame (batch features, then W^T x + b).
void BM_StreamingFrame_RecomputeBaseline(benchmark::State & state)
{
  const auto & f = stream_fixture();
  const auto & P = f.sequence.positions;
  const int W = 45;
  fabl_core::SkeletonSequence window;
  window.joint_count = f.sequence.joint_count;
  window.timestamps.resize(W);
  long t = W;
  for (auto _ : state) {
    const auto end = t % (P.rows() - W) + W;
    window.positions = P.middleRows(end - W, W);
    for (int i = 0; i < W; ++i) {window.timestamps[static_cast<std::size_t>(i)] = static_cast<double>(end - W + i);}
    benchmark::DoNotOptimize(f.model->classify(window).label);
    ++t;
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace

int main(int argc, char ** argv)
{
  // Argument: the decision stride (1: a decision with every frame, the figure of the target).
  benchmark::RegisterBenchmark("Streaming/frame_20_joints", BM_StreamingFrame, false)->Arg(1)->Arg(3)->Arg(1000000)
  ->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark("Streaming/frame_20_joints_recording_ranges", BM_StreamingFrame, true)->Arg(1)
  ->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark("Streaming/frame_20_joints_pyramid_model", BM_StreamingFramePyramidModel,
    std::vector<int>{}, false, false, 3, false, false, false, 0.0, 0.0)->Arg(1)->Arg(3)->Arg(1000000)->Unit(benchmark::kNanosecond);
  // With the second moments, which the default recipe's inner cross-validation adds on MSR Action3D.
  benchmark::RegisterBenchmark("Streaming/frame_20_joints_pyramid_model_second_moments", BM_StreamingFramePyramidModel,
    std::vector<int>{}, true, false, 3, false, false, false, 0.0, 0.0)->Arg(1)->Arg(1000000)->Unit(benchmark::kNanosecond);
  // With the segments' extremes, which models that `fabl train` makes have (read by a pass over the window).
  benchmark::RegisterBenchmark("Streaming/frame_20_joints_pyramid_model_extremes", BM_StreamingFramePyramidModel,
    std::vector<int>{}, false, true, 3, false, false, false, 0.0, 0.0)->Arg(1)->Arg(3)->Arg(1000000)->Unit(benchmark::kNanosecond);
  // What `fabl train` makes with no flags where the second moments are not chosen: 2 levels, extremes, the
  // left-right couplings, the feature clip, the speed normalisation; and each baseline below the same but for
  // one of them (its cost, in the same run).
  benchmark::RegisterBenchmark("Streaming/frame_20_joints_pyramid_model_cli_default", BM_StreamingFramePyramidModel,
    std::vector<int>{}, false, true, 2, false, true, false, 1.5, 0.25)->Arg(1)->Arg(3)->Arg(1000000)->Unit(benchmark::kNanosecond);
  // Without the speed normalisation (--speed-exponent 0, and models before it); without the clip as well
  // (--feature-clip 0); then without the couplings.
  benchmark::RegisterBenchmark("Streaming/frame_20_joints_pyramid_model_cli_default_no_speed", BM_StreamingFramePyramidModel,
    std::vector<int>{}, false, true, 2, false, true, false, 1.5, 0.0)->Arg(1)->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark("Streaming/frame_20_joints_pyramid_model_cli_default_unclipped", BM_StreamingFramePyramidModel,
    std::vector<int>{}, false, true, 2, false, true, false, 0.0, 0.0)->Arg(1)->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark("Streaming/frame_20_joints_pyramid_model_cli_default_no_couplings", BM_StreamingFramePyramidModel,
    std::vector<int>{}, false, true, 2, false, false, false, 1.5, 0.25)->Arg(1)->Unit(benchmark::kNanosecond);
  // The same where the second moments are chosen too (as on MSR Action3D), with the angular momentum and
  // the direction histograms; and without the latter (their cost).
  benchmark::RegisterBenchmark("Streaming/frame_20_joints_pyramid_model_cli_default_second_moments",
    BM_StreamingFramePyramidModel, std::vector<int>{}, true, true, 2, true, true, true, 1.5, 0.25)->Arg(1)->Arg(3)->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark("Streaming/frame_20_joints_pyramid_model_cli_default_second_moments_no_directions",
    BM_StreamingFramePyramidModel, std::vector<int>{}, true, true, 2, true, true, false, 1.5, 0.25)->Arg(1)->Unit(benchmark::kNanosecond);
  // The 10 joints (of 20) that `fabl train --dataset msr --subjects 1,3,5,7,9 --gamma-joint 10 --keep-joints 10`
  // keeps: right shoulder, spine (the torso), hip centre, both elbows, wrists and hands, head.
  benchmark::RegisterBenchmark("Streaming/frame_20_joints_pyramid_model_10_joints", BM_StreamingFramePyramidModel,
    std::vector<int>{1, 3, 6, 7, 8, 9, 10, 11, 12, 19}, false, false, 3, false, false, false, 0.0, 0.0)->Arg(1)->Arg(3)->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark("Streaming/pyramid_scores_product_only/float", BM_PyramidScoresProductOnly<float>)
  ->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark("Streaming/pyramid_scores_product_only/double_baseline", BM_PyramidScoresProductOnly<double>)
  ->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark("Streaming/recompute_window_baseline", BM_StreamingFrame_RecomputeBaseline)
  ->Unit(benchmark::kNanosecond);
  const char * env = std::getenv("FABL_DATASETS");
  const std::string datasets = env ? env : FABL_DATASETS_DIR;
  const bool have_data = load(datasets);
  if (!have_data) {
    std::cout << "bench_fabl: skipping the Baxter benchmarks: no data in " << datasets
              << "/baxter_fabl (set FABL_DATASETS to the folder holding baxter_fabl/)" << std::endl;
  } else {
  benchmark::RegisterBenchmark("TrainFold/samples_form", BM_TrainFold, fabl_core::SolveForm::samples)
  ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("TrainFold/plain_samples_form_baseline", BM_TrainFold_PlainSamplesForm)
  ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("TrainFold/features_form", BM_TrainFold, fabl_core::SolveForm::features)
  ->Unit(benchmark::kMillisecond)->Iterations(1);
  benchmark::RegisterBenchmark("Classify/eigen", BM_Classify)->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark("Classify/plain_loop_baseline", BM_Classify_PlainLoop)->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark("Features/one_sequence", BM_FeaturesOfOneSequence)->Unit(benchmark::kMicrosecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) {return 1;}
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
